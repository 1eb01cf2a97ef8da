//! White noise: an independent random value per lattice cell.
//!
//! # Formula
//! `N(x) = v(⌊f·x⌋)`: the value of the lattice cell containing the (frequency-scaled)
//! point, piecewise constant, uniform on `[−1, 1]`, and uncorrelated between cells — a
//! flat ("white") spectrum up to the lattice frequency. Two ways to draw `v(c)` (Ebert et al., *Texturing and Modeling*, ch. 2):
//!
//! - [`WhiteScheme::Table`], the classic table scheme: per seed, one random permutation
//!   `Pₐ` of `0..256` per axis and a table `V` of 256 values. The low 8 bits of each
//!   coordinate are threaded through the nested permutations,
//!   `v(c) = V[P₃[P₂[P₁[P₀[c₀] + c₁] + c₂] + c₃]]` (indices mod 256), as in Perlin 1985 and
//!   D. Peachey, *Texturing and Modeling*, ch. 2. The tables come from [`SplitMix`]
//!   (Fisher–Yates shuffles). `V` is stratified: `V[k] = −1 + 2(k + uₖ)/256` with jitter
//!   `uₖ ∈ [0, 1)`, so the 256 values have the moments of the uniform law to within
//!   `2⁻¹⁶` (mean 0, variance 1/3). The scheme repeats every 256 cells on each axis.
//! - [`WhiteScheme::Hash`], the modern integer hash: `v(c) = 2·u(h(c)) − 1` with the
//!   lattice hash [`crate::hash::lattice`] (Wellons' `lowbias32` finaliser) and `u` the top
//!   24 bits as a fraction; no table, no short period.
//!
//! # Range
//! `[−1, 1]`; mean 0 and variance 1/3 (the uniform law).
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `seed` | selects the values (and tables) | — | any `u32` |
//! | `dims` | dimension | — | `1..=4` (clamped) |
//! | `scheme` | [`WhiteScheme`] | `Hash` | enum |
//! | `frequency` | cells per unit | `1` | finite |
//! | `period` | per-axis period in cells ([`Period`]) | `[0; 4]` | `0` or `1..=2³¹` |
//!
//! # Example
//! ```
//! use proctex_fields::{Field, white::{WhiteNoise, WhiteScheme}};
//! let n = WhiteNoise::new(11, 2).with_scheme(WhiteScheme::Table);
//! let v = n.eval(3.5, -2.25, 0.0, 0.0);
//! assert!((-1.0..=1.0).contains(&v));
//! assert_eq!(v, n.eval(3.0, -3.0, 0.0, 0.0)); // constant over the cell (3, -3)
//! ```
//!
//! # In a graph
//! The `white` node (`proctex nodes white` lists every parameter):
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.noise]
//! type = "white"
//! dimensions = 2
//! frequency = 64
//! scheme = "hash"
//!
//! [outputs.value]
//! node = "noise"
//! ```

use crate::field::Kernel;
use crate::hash::{lattice, SplitMix};
use crate::lane::{Real, Uint};
use crate::tiling::Period;

/// Table size of the classic scheme (a power of two).
pub const WHITE_TABLE: usize = 256;

/// How white noise draws a cell's value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WhiteScheme {
    /// Nested random permutations of the low coordinate bits (period 256).
    Table,
    /// Integer hash of the coordinates.
    Hash,
}

/// White (cell-wise independent) noise. See the [module documentation](self).
#[derive(Clone, Debug)]
pub struct WhiteNoise {
    seed: u32,
    dims: usize,
    scheme: WhiteScheme,
    frequency: f32,
    period: Period,
    perm: [Vec<u32>; 4],
    values: Vec<f32>,
}

/// Salt so white noise and value noise with the same seed do not share lattice values.
const WHITE_SALT: u32 = 0x5748_4954;

/// A random permutation of `0..n` (Fisher–Yates with [`SplitMix`]).
pub(crate) fn shuffled(rng: &mut SplitMix, n: usize) -> Vec<u32> {
    let mut p: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        p.swap(i, j);
    }
    p
}

impl WhiteNoise {
    /// White noise of `dims` dimensions (clamped to 1..=4), hash scheme, frequency 1.
    #[must_use]
    pub fn new(seed: u32, dims: usize) -> Self {
        let mut rng = SplitMix::new(u64::from(seed) ^ 0x5748_4954_4500_0001);
        let perm = core::array::from_fn(|_| shuffled(&mut rng, WHITE_TABLE));
        let values = (0..WHITE_TABLE)
            .map(|k| -1.0 + 2.0 * ((k as f32 + rng.next_f32()) / WHITE_TABLE as f32))
            .collect();
        WhiteNoise {
            seed,
            dims: dims.clamp(1, 4),
            scheme: WhiteScheme::Hash,
            frequency: 1.0,
            period: Period::NONE,
            perm,
            values,
        }
    }
    /// Selects the scheme.
    #[must_use]
    pub fn with_scheme(mut self, scheme: WhiteScheme) -> Self {
        self.scheme = scheme;
        self
    }
    lattice_parameters!(frequency, period, dims);

    /// Guaranteed output bounds.
    #[must_use]
    pub fn output_range(&self) -> (f32, f32) {
        (-1.0, 1.0)
    }

    /// The value of the cell at integer coordinates (coordinates beyond `dims` ignored,
    /// missing ones taken as 0; wrapped by the period).
    #[must_use]
    pub fn cell_value<const N: usize>(&self, coords: [i32; N]) -> f32 {
        let c: [u32; 4] = core::array::from_fn(|a| {
            self.period
                .wrap(a, coords.get(a).copied().unwrap_or(0) as u32)
        });
        self.value::<f32>(&c[..self.dims])
    }

    #[inline(always)]
    fn value<R: Real>(&self, c: &[R::U]) -> R {
        match self.scheme {
            WhiteScheme::Table => {
                let mut h = R::U::splat(0);
                for (a, &ca) in c.iter().enumerate() {
                    h = R::U::gather_u(&self.perm[a], h.wadd(ca));
                }
                // `h` is an index below 256, exact as a float lane index.
                R::gather(&self.values, h)
            }
            WhiteScheme::Hash => {
                let s = self.seed ^ WHITE_SALT;
                let h = match c.len() {
                    1 => lattice(s, [c[0]]),
                    2 => lattice(s, [c[0], c[1]]),
                    3 => lattice(s, [c[0], c[1], c[2]]),
                    _ => lattice(s, [c[0], c[1], c[2], c[3]]),
                };
                h.unit_float() * R::splat(2.0) - R::one()
            }
        }
    }
}

impl Kernel for WhiteNoise {
    compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        let s = R::splat(self.frequency);
        let c: [R::U; 4] = crate::lane::gen_array(|a| self.period.wrap(a, (p[a] * s).floor_to_u()));
        self.value::<R>(&c[..self.dims])
    }
}
