//! The node types, grouped by role (sources, patterns, combiners, modifiers, transformers,
//! colour). Each file holds the [`NodeSpec`]s of one family; [`ALL`] lists them for the
//! registry. To add a node type: write its spec and compile function in the family's file
//! (or a new file) and add it to [`ALL`].

use crate::registry::NodeSpec;

/// A choice parameter declared once: its words (the list the spec gives
/// `ParamKind::Choice`, in the order the docs show) and the value each word selects, read by
/// a generated function — so the list and the mapping cannot drift apart and no word falls
/// through to a default. The values may read other parameters through the named context.
///
/// ```text
/// choices! {
///     /// Doc of the word list.
///     WORDS, fn read(ctx) -> Type { "word" => value, … }
/// }
/// ```
macro_rules! choices {
    (
        $(#[$doc:meta])*
        $words:ident, fn $read:ident($ctx:ident) -> $T:ty { $($w:literal => $v:expr),+ $(,)? }
    ) => {
        $(#[$doc])*
        const $words: &[&str] = &[$($w),+];

        /// The value selected by the choice parameter `key` (its words: the list above).
        fn $read(
            $ctx: &crate::compile::NodeCtx<'_, '_>,
            key: &str,
        ) -> Result<$T, crate::error::GraphError> {
            Ok(match $ctx.choice(key)? {
                $($w => $v,)+
                other => return Err($ctx.unknown_choice(key, other)),
            })
        }
    };
}

mod color;
mod filtered_pattern;
mod fractal;
mod image;
mod lattice;
mod materials;
mod math;
mod noise_sparse;
mod pattern;
mod reaction_diffusion;
mod transform;

/// Every node type, in listing order.
pub(crate) static ALL: &[&NodeSpec] = &[
    &lattice::PERLIN,
    &lattice::VALUE,
    &lattice::WHITE,
    &lattice::SIMPLEX,
    &noise_sparse::WORLEY,
    &noise_sparse::SPARSE_CONVOLUTION,
    &noise_sparse::GABOR,
    &noise_sparse::FOURIER,
    &fractal::FRACTAL,
    &pattern::CHECKER,
    &pattern::STRIPES,
    &pattern::PLANE_DISTANCE,
    &pattern::AXIS_DISTANCE,
    &filtered_pattern::CHECKER_AA,
    &filtered_pattern::STRIPES_AA,
    &filtered_pattern::STAR,
    &filtered_pattern::DOTS,
    &filtered_pattern::BRICKS,
    &filtered_pattern::LINEAR_GRADIENT,
    &filtered_pattern::RADIAL_GRADIENT,
    &filtered_pattern::SPHERICAL_GRADIENT,
    &math::ADD,
    &math::SUBTRACT,
    &math::MULTIPLY,
    &math::MIN,
    &math::MAX,
    &math::MIX,
    &math::ABS,
    &math::CLAMP,
    &math::SCALE_BIAS,
    &transform::TRANSFORM,
    &noise_sparse::WARP,
    &color::COLOR_RAMP,
    &image::IMAGE,
    &reaction_diffusion::REACTION_DIFFUSION,
    &materials::WOOD,
    &materials::MARBLE,
];
