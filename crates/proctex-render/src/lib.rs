//! # proctex-render — the preview ray tracer and the caustics demo (front-end layer)
//!
//! A small Whitted-style ray tracer for judging textures by eye (Whitted, "An improved illumination model for shaded display", CACM 1980; pbrt-v4 for the conventions): a pinhole
//! [`Camera`], [`Shape`]s (sphere, plane, box, triangle [`Mesh`] with a BVH, a procedural
//! torus, OBJ files through [`obj`]), Phong shading whose colour, `kD`, `kS` and `h` come
//! from a [`SurfaceShader`] per hit, bump mapping, point and directional [`Light`]s with
//! hard shadows, stratified supersampling, and tiles rendered in parallel with rayon. The
//! output is a linear-RGB `f32` [`Image`], top row first; the library never prints.
//!
//! - [`scene_file`]: TOML scene descriptions;
//! - [`preview()`]: the material-ball scene for one material;
//! - [`caustics`]: light refracted through an animated water surface onto a pool floor.
//!
//! Coordinates are right-handed with +y up; geometry is `f64`, fields are evaluated in
//! `f32` at the hit point.
//!
//! ```
//! use std::sync::Arc;
//! use proctex_render::{preview, ObjectKind, Phong, PreviewOptions, Vec3};
//! let mat = Arc::new(Phong::new(Vec3::new(0.8, 0.3, 0.2), 0.8, 0.3, 40.0));
//! let img = preview(mat, ObjectKind::Sphere, &PreviewOptions::new(24, 24, 1, 1), None).unwrap();
//! assert_eq!(img.rgb.len(), 24 * 24 * 3);
//! ```

pub mod camera;
pub mod caustics;
pub mod math;
pub mod mesh;
pub mod obj;
pub mod preview;
pub mod render;
pub mod scene;
pub mod scene_file;
pub mod shading;
pub mod shape;

pub use camera::{Camera, CameraRay};
pub use math::{Aabb, Ray, Transform, Vec3};
pub use mesh::{Mesh, MeshError};
pub use preview::{preview, preview_scene, ObjectKind, PreviewOptions};
pub use render::{render, Image, Progress, RenderError, RenderOptions};
pub use scene::{Light, Object, Scene, SceneHit};
pub use shading::{
    Checker, Phong, ShadingContext, SolidTexture, SurfaceSample, SurfaceShader, WithBump,
};
pub use shape::{LocalHit, Shape};
