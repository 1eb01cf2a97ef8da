//! Wrap modes: how a texel index outside `0..n` is brought back into the table, per axis.
//!
//! With `n` texels along an axis and an integer index `i`:
//! - [`Wrap::Repeat`]: `i mod n` (the table tiles; period `n`);
//! - [`Wrap::Clamp`]: `clamp(i, 0, n − 1)` (the edge texel extends forever);
//! - [`Wrap::Mirror`]: reflection about the table edges with the edge texel repeated
//!   (half-sample symmetry, OpenGL's `MIRRORED_REPEAT`): with `k = i mod 2n`,
//!   `k < n ? k : 2n − 1 − k`; period `2n`.
//!
//! Every lookup applies the rule to each texel index its kernel reads (each tap), never to
//! the coordinate: a lookup is its kernel applied to the table extended by the wrap mode
//! (see [`crate::sample`]). Under [`Wrap::Clamp`] that is the clamp-to-edge convention of
//! GPUs, OpenImageIO and `scipy.ndimage`'s `mode="nearest"`: the signal continues with its
//! edge texels, nearest and bilinear are constant beyond the first and last texel centres,
//! and Catmull-Rom is one texel further out. The B-spline reads coefficients of the extended
//! signal, which under clamp continue beyond the table as a border
//! ([`crate::bspline`]). The mip-map levels and EWA ([`crate::mipmap`], [`crate::ewa`])
//! read each texel through the same rule.

/// How one axis treats indices outside the table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// Tile: `i mod n`.
    #[default]
    Repeat,
    /// Extend the edge texel: `clamp(i, 0, n − 1)`.
    Clamp,
    /// Reflect with the edge texel repeated: `…, 1, 0 | 0, 1, …, n−1 | n−1, n−2, …`.
    Mirror,
}

impl Wrap {
    /// The in-range index for `i` along an axis of `n ≥ 1` texels (`n = 0` returns 0).
    ///
    /// ```
    /// use proctex_tables::wrap::Wrap;
    /// assert_eq!(Wrap::Repeat.index(-1, 4), 3);
    /// assert_eq!(Wrap::Clamp.index(9, 4), 3);
    /// assert_eq!(Wrap::Mirror.index(-1, 4), 0);
    /// assert_eq!(Wrap::Mirror.index(4, 4), 3);
    /// ```
    #[must_use]
    #[inline]
    pub fn index(self, i: i64, n: usize) -> usize {
        if n == 0 {
            return 0;
        }
        let n = n as i64;
        let r = match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::Clamp => i.clamp(0, n - 1),
            Wrap::Mirror => {
                let k = i.rem_euclid(2 * n);
                if k < n {
                    k
                } else {
                    2 * n - 1 - k
                }
            }
        };
        r as usize
    }
}

/// Wrap modes for the two axes of a table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct WrapMode {
    /// Along `u` (texel index `i`, left to right).
    pub u: Wrap,
    /// Along `v` (texel index `j`, bottom to top).
    pub v: Wrap,
}

impl WrapMode {
    /// The same mode on both axes.
    #[must_use]
    pub const fn both(w: Wrap) -> Self {
        WrapMode { u: w, v: w }
    }
    /// Repeat on both axes (tileable tables).
    pub const REPEAT: WrapMode = WrapMode::both(Wrap::Repeat);
    /// Clamp on both axes.
    pub const CLAMP: WrapMode = WrapMode::both(Wrap::Clamp);
    /// Mirror on both axes.
    pub const MIRROR: WrapMode = WrapMode::both(Wrap::Mirror);
}

impl From<Wrap> for WrapMode {
    fn from(w: Wrap) -> Self {
        WrapMode::both(w)
    }
}
