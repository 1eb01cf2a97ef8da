//! Baking a height table into a tangent-space normal map (Blinn 1978; the tangent-space convention of glTF 2.0 and pbrt-v4 §10.5.3).
//!
//! The table is a height field over the texel grid, one texel apart in `u` (tangent, `+X`)
//! and `v` (bitangent, `+Y`, up since `v = 0` is the bottom row; see `docs/tables.md`). With
//! central differences through the table's wrap mode (a [`Wrap::Repeat`] table gives a
//! seamless map),
//!
//! ```text
//! ∂h/∂i = (h[i+1, j] − h[i−1, j]) / 2,   ∂h/∂j = (h[i, j+1] − h[i, j−1]) / 2
//! n = normalize(−s·∂h/∂i, −s·∂h/∂j, 1)
//! ```
//!
//! where the strength `s` is the height of one table unit measured in texel spacings (for a
//! tile of world size `L` over `W` texels and heights in world units, `s = W/L`; this makes the
//! map agree with [`crate::bump`] on the plane). The normal is the one of the surface
//! `(i, j, s·h)`.
//!
//! Encoding (both conventions): `rgb = n·½ + ½` with
//! - **OpenGL** (`+Y`, the default, as in Blender and Unity): `g = n_y·½ + ½`;
//! - **DirectX** (`−Y`, as in Unreal and 3ds Max): `g = −n_y·½ + ½`, the OpenGL map with
//!   green inverted.
//!
//! The output is a 3-channel linear [`Table`]; write it as 8- or 16-bit PNG *without* sRGB
//! encoding (normal maps are data). A height map output is simply the height [`Table`]
//! itself (e.g. from [`Table::from_uv_fn`]), written as 16-bit PNG or EXR by the writer.

use crate::vector::{normalize, Vec3};
use proctex_tables::{Table, Wrap, WrapMode};

/// Green-channel convention of a tangent-space normal map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum NormalMapConvention {
    /// `+Y` up (green = up).
    #[default]
    OpenGl,
    /// `−Y` (green inverted).
    DirectX,
}

/// Options of [`height_to_normal_map`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalMapOptions {
    /// Strength `s`: height units per texel spacing (0 gives a flat map).
    pub strength: f32,
    /// Green-channel convention.
    pub convention: NormalMapConvention,
    /// How the differences read past the edges (repeat for tileable heights).
    pub wrap: WrapMode,
    /// Height channel (clamped to the table's channels).
    pub channel: usize,
}

impl Default for NormalMapOptions {
    fn default() -> Self {
        NormalMapOptions {
            strength: 1.0,
            convention: NormalMapConvention::OpenGl,
            wrap: WrapMode::REPEAT,
            channel: 0,
        }
    }
}

/// Encodes a unit tangent-space normal: `rgb = n·½ + ½`, green flipped for DirectX.
#[must_use]
pub fn encode_normal(n: Vec3, convention: NormalMapConvention) -> [f32; 3] {
    let y = match convention {
        NormalMapConvention::OpenGl => n[1],
        NormalMapConvention::DirectX => -n[1],
    };
    [n[0] * 0.5 + 0.5, y * 0.5 + 0.5, n[2] * 0.5 + 0.5]
}

/// Decodes an encoded normal back to a unit vector (`+z` for a degenerate input).
#[must_use]
pub fn decode_normal(rgb: [f32; 3], convention: NormalMapConvention) -> Vec3 {
    let mut n = rgb.map(|c| 2.0 * c - 1.0);
    if convention == NormalMapConvention::DirectX {
        n[1] = -n[1];
    }
    normalize(n).unwrap_or([0.0, 0.0, 1.0])
}

/// The unit tangent-space normals of a height table, texel by texel (3 channels, not
/// encoded).
#[must_use]
pub fn height_to_normals(height: &Table, opt: &NormalMapOptions) -> Table {
    let (w, h) = (height.width(), height.height());
    let c = opt.channel.min(height.channels() - 1);
    let s = if opt.strength.is_finite() {
        opt.strength
    } else {
        0.0
    };
    let at = |i: i64, j: i64, wu: Wrap, wv: Wrap| height.texel(wu.index(i, w), wv.index(j, h))[c];
    let normal = |i: usize, j: usize, out: &mut [f32]| {
        let (ii, jj) = (i as i64, j as i64);
        let (wu, wv) = (opt.wrap.u, opt.wrap.v);
        let dhdi = 0.5 * (at(ii + 1, jj, wu, wv) - at(ii - 1, jj, wu, wv));
        let dhdj = 0.5 * (at(ii, jj + 1, wu, wv) - at(ii, jj - 1, wu, wv));
        let n = normalize([-s * dhdi, -s * dhdj, 1.0]).unwrap_or([0.0, 0.0, 1.0]);
        out.copy_from_slice(&n);
    };
    // The shape is that of an existing table with 3 channels, so this cannot fail; a
    // single flat texel stands in if it ever did.
    Table::from_texels(w, h, 3, normal)
        .or_else(|_| Table::new(1, 1, 3, vec![0.0, 0.0, 1.0]))
        .unwrap_or_else(|_| height.clone())
}

/// Bakes a height table into an encoded tangent-space normal map (3 channels in `[0, 1]`).
///
/// ```
/// use proctex_tables::Table;
/// use proctex_textures::normal_map::{height_to_normal_map, NormalMapOptions};
/// let flat = Table::filled(4, 4, 1, 0.3).unwrap();
/// let map = height_to_normal_map(&flat, &NormalMapOptions::default());
/// assert_eq!(map.texel(2, 1), &[0.5, 0.5, 1.0]);
/// ```
#[must_use]
pub fn height_to_normal_map(height: &Table, opt: &NormalMapOptions) -> Table {
    let mut t = height_to_normals(height, opt);
    for px in t.data_mut().chunks_exact_mut(3) {
        let e = encode_normal([px[0], px[1], px[2]], opt.convention);
        px.copy_from_slice(&e);
    }
    t
}
