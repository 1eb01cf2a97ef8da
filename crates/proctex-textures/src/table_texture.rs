//! A table texture: context → mapping → table, magnified by interpolation and minified by
//! the mip-map (Williams, "Pyramidal parametrics", SIGGRAPH 1983; Greene & Heckbert 1986 for EWA).
//!
//! With the mapping's footprint measured in level-0 texels,
//! `ρ = max(|(W·∂u/∂x, H·∂v/∂x)|, |(W·∂u/∂y, H·∂v/∂y)|)`:
//! - `ρ ≤ 1` (magnified: a pixel is smaller than a texel): the interpolation decides the
//!   look ([`TableSampler`]: nearest, bilinear, Catmull-Rom or B-spline);
//! - `ρ > 1` (minified): the [`MipMap`] filters the footprint (trilinear or EWA).
//!
//! At `ρ = 1` the two agree for bilinear interpolation (both read level 0 bilinearly, except
//! that EWA's Gaussian is about a texel wide); for the other interpolations the switch can
//! show as a faint seam where the footprint crosses one texel.

use crate::context::TextureEvalContext;
use crate::mapping::{Mapping, Mapping2D, TexCoord2D};
use proctex_tables::{Interpolation, MipFilter, MipMap, Table, TableSampler, WrapMode};

/// A table seen through a mapping.
///
/// ```
/// use proctex_tables::{Interpolation, MipFilter, Table, WrapMode};
/// use proctex_textures::{context::TextureEvalContext, mapping::Mapping, table_texture::TableTexture};
/// let checker = Table::from_texels(8, 8, 1, |i, j, o| o[0] = ((i + j) % 2) as f32).unwrap();
/// let tex = TableTexture::new(checker, Interpolation::Nearest, WrapMode::REPEAT,
///     Mapping::default(), MipFilter::Trilinear);
/// // Close up: the texel itself. Far away (a pixel covers the tile): the mean.
/// let near = tex.eval(&TextureEvalContext::on_plane([0.5 / 8.0, 0.5 / 8.0, 0.0], 0.001));
/// let far = tex.eval(&TextureEvalContext::on_plane([0.5 / 8.0, 0.5 / 8.0, 0.0], 2.0));
/// assert_eq!(near[0], 0.0);
/// assert!((far[0] - 0.5).abs() < 1e-6);
/// ```
#[derive(Clone, Debug)]
pub struct TableTexture {
    sampler: TableSampler,
    mip: MipMap,
    mapping: Mapping,
    filter: MipFilter,
}

impl TableTexture {
    /// A texture over `table` (the pyramid is built here).
    #[must_use]
    pub fn new(
        table: Table,
        interpolation: Interpolation,
        wrap: WrapMode,
        mapping: Mapping,
        filter: MipFilter,
    ) -> Self {
        let mip = MipMap::new(table.clone(), wrap);
        TableTexture {
            sampler: TableSampler::new(table, interpolation, wrap),
            mip,
            mapping,
            filter,
        }
    }

    /// The value at a shading context (unused channels 0).
    #[must_use]
    pub fn eval(&self, ctx: &TextureEvalContext) -> [f32; 4] {
        self.eval_coords(&self.mapping.map(ctx))
    }

    /// The value at given texture coordinates and footprint.
    #[must_use]
    pub fn eval_coords(&self, tc: &TexCoord2D) -> [f32; 4] {
        let base = &self.mip.levels()[0];
        let (w, h) = (base.width() as f32, base.height() as f32);
        let f = tc.footprint;
        let rho = libm::hypotf(f.dudx * w, f.dvdx * h).max(libm::hypotf(f.dudy * w, f.dvdy * h));
        if rho.is_finite() && rho > 1.0 {
            self.mip.filter(tc.uv[0], tc.uv[1], f, self.filter)
        } else {
            self.sampler.eval(tc.uv[0], tc.uv[1])
        }
    }

    /// The mapping.
    #[must_use]
    pub fn mapping(&self) -> &Mapping {
        &self.mapping
    }
    /// The mip-map.
    #[must_use]
    pub fn mipmap(&self) -> &MipMap {
        &self.mip
    }
    /// The magnification sampler.
    #[must_use]
    pub fn sampler(&self) -> &TableSampler {
        &self.sampler
    }
}
