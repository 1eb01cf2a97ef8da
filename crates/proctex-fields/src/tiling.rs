//! Tileable (periodic) lattice noise: integer periods per axis.
//!
//! A lattice noise is made periodic by wrapping each integer lattice coordinate modulo the
//! axis period *before* it is hashed or looked up: the lattice point `c` and `c + P·k` then
//! carry the same random data, and since the interpolation only depends on the fractional
//! offset inside the cell, `N(x + P·k·eₐ) = N(x)` holds exactly — to the last bit wherever
//! `x + P·k` is itself exactly representable (the fractional offset is then computed
//! without rounding). This is true periodicity, not a blend of shifted copies, so the
//! spectrum and the variance are those of the non-periodic noise.
//!
//! Periods are in lattice cells, i.e. after the noise's `frequency` scaling: a noise with
//! frequency `f` and period `P` repeats every `P / f` input units.
//!
//! A fractal sum ([`crate::fractal::Fractal`]) over a periodic source is periodic with the
//! source's period when every octave frequency is an integer (lacunarity 2, 3, …): octave
//! `i` sees the shift `P·fᵢ`, a multiple of `P`. With power-of-two lacunarity and zero
//! drift the repetition is exact to the bit; with other drifts the octave coordinates are
//! rounded after the shift, so the copies agree to about 1e-6 (seamless, not bit-equal).
//!
//! | parameter | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `period[a]` | period of axis `a` (x, y, z, t) in lattice cells | `0` | `0` = not periodic, else `1..=2³¹` |
//!
//! # Example
//! ```
//! use proctex_fields::{Field, tiling::Period, value::ValueNoise};
//! let n = ValueNoise::new(9, 2).with_period([4, 8, 0, 0]);
//! assert_eq!(n.eval(0.25, 1.5, 0.0, 0.0), n.eval(4.25, 9.5, 0.0, 0.0));
//! assert!(Period([4, 8, 0, 0]).is_periodic());
//! ```

use crate::lane::Uint;

/// Integer periods per axis `[x, y, z, t]` in lattice cells; `0` means not periodic.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Period(pub [u32; 4]);

impl Period {
    /// No axis is periodic.
    pub const NONE: Period = Period([0; 4]);

    /// True when at least one axis is periodic.
    #[inline]
    #[must_use]
    pub fn is_periodic(&self) -> bool {
        self.0.iter().any(|&p| p != 0)
    }

    /// The lattice coordinate `c` of axis `axis` wrapped into `[0, period)` (unchanged on a
    /// non-periodic axis).
    #[inline(always)]
    #[must_use]
    pub fn wrap<U: Uint>(&self, axis: usize, c: U) -> U {
        match self.0[axis] {
            0 => c,
            p => rem_lanes(c, p),
        }
    }

    /// `wrap(axis, c + k)` for a small signed step `k` (two's-complement addition).
    #[inline(always)]
    #[must_use]
    pub fn step<U: Uint>(&self, axis: usize, c: U, k: i32) -> U {
        self.wrap(axis, c.wadd(U::splat(k as u32)))
    }
}

/// `c.rem_euclid(m)` lane by lane, kept out of line: the division cannot be speculated,
/// so inlined into a kernel it makes the compiler split the lane loop into one branch per
/// lane even on the non-periodic path (which then cost several times the noise itself).
/// The division is scalar per lane at every instruction-set level, so the call costs
/// nothing that matters on the periodic path.
#[cold]
#[inline(never)]
#[must_use]
pub fn rem_lanes<U: Uint>(c: U, m: u32) -> U {
    c.rem_euclid(m)
}

impl Period {
    /// Every coordinate of the cell `c` wrapped on its axis ([`Period::wrap`]).
    #[inline(always)]
    #[must_use]
    pub fn wrap_cell<U: Uint, const D: usize>(&self, mut c: [U; D]) -> [U; D] {
        for (a, v) in c.iter_mut().enumerate() {
            *v = self.wrap(a, *v);
        }
        c
    }
}

/// Why a field cannot take the period asked for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TilingError {
    /// The lattice only repeats along `axis` after a multiple of `multiple` cells.
    NotMultiple {
        /// Axis index (0 = x, 1 = y, 2 = z, 3 = t).
        axis: usize,
        /// The period asked for.
        period: u32,
        /// What the period must be a multiple of.
        multiple: u32,
    },
    /// A period beyond what the field's integer arithmetic supports.
    TooLarge {
        /// Axis index.
        axis: usize,
        /// The period asked for.
        period: u32,
        /// The largest supported period.
        max: u32,
    },
    /// The field (or this mode of it) has no exact axis periods; the text says why.
    Unsupported(&'static str),
}

impl core::fmt::Display for TilingError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        const AXES: [&str; 4] = ["x", "y", "z", "t"];
        match self {
            TilingError::NotMultiple {
                axis,
                period,
                multiple,
            } => write!(
                f,
                "period {period} along {} is not a multiple of {multiple} (the lattice only \
                 repeats after a multiple of {multiple} cells)",
                AXES[(*axis).min(3)]
            ),
            TilingError::TooLarge { axis, period, max } => write!(
                f,
                "period {period} along {} exceeds the largest supported period {max}",
                AXES[(*axis).min(3)]
            ),
            TilingError::Unsupported(why) => write!(f, "not tileable: {why}"),
        }
    }
}

impl std::error::Error for TilingError {}
