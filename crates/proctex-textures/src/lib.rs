//! # proctex-textures — the textures layer
//!
//! What a surface asks for: a [`context::TextureEvalContext`] goes through a mapping (or
//! none, for solid textures) into a field or a table.
//!
//! - [`color`], [`color_ramp`]: colours and colour ramps; [`render`]: tiled rendering of
//!   fields into images;
//! - [`context`]: the evaluation context (point, normal, uv and their derivatives);
//!   [`vector`]: the `[f32; 3]` arithmetic it and the mappings use;
//! - [`mapping`]: planar, cylindrical, spherical, cube and triplanar mappings, and the
//!   texture-space transform of solid textures;
//! - [`table_texture`]: a table through a mapping, interpolated close up and mip-mapped far
//!   away;
//! - [`bump`]: bump mapping from a scalar height (`P' = P + B·N/|N|`);
//! - [`normal_map`]: baking a height table into a tangent-space normal map;
//! - [`reaction_diffusion`]: Gray-Scott and Turing reaction-diffusion computed into seamless
//!   tables.

// Kernels index several per-axis arrays in lock step; range loops say that best.
#![allow(clippy::needless_range_loop)]

pub mod ambient_occlusion;
pub mod bump;
pub mod color;
pub mod color_ramp;
pub mod context;
pub mod mapping;
pub mod normal_map;
pub mod reaction_diffusion;
pub mod render;
pub mod table_texture;
pub mod vector;
