//! Regular patterns: checkerboard and stripes.
//!
//! # Formulas
//! - Checkerboard: `C(p) = (⌊f·x⌋ + ⌊f·y⌋ [+ ⌊f·z⌋]) mod 2`, 0 or 1; a 2D board ignores z.
//! - Stripes along an axis `a` with duty cycle `δ`: with `u = frac(f·p_a)`,
//!   square `S = [u < δ]`, triangle `S = 1 − |2u − 1|`.
//!
//! Source: Ebert et al., *Texturing and Modeling*, ch. 2 (brick and stripe patterns); pbrt-v4
//! §10.5 (checkerboard). Antialiased variants belong with the materials layer.

use crate::field::Kernel;
use crate::lane::{Real, Uint};

/// A checkerboard of period `2 / frequency` with values 0 and 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checker {
    /// Squares per unit length.
    pub frequency: f32,
    /// 2 (ignores z) or 3.
    pub dims: usize,
}

impl Kernel for Checker {
    compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        let f = R::splat(self.frequency);
        let mut s = (p[0] * f).floor_to_u().wadd((p[1] * f).floor_to_u());
        if self.dims >= 3 {
            s = s.wadd((p[2] * f).floor_to_u());
        }
        (s & R::U::splat(1)).to_real_signed()
    }
}

/// Stripe profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StripeProfile {
    /// 1 on the first `duty` fraction of each period, 0 after.
    Square,
    /// A triangle wave from 0 to 1 and back.
    Triangle,
}

/// Stripes across one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stripes {
    /// Stripes per unit length.
    pub frequency: f32,
    /// Axis index 0..=2 (x, y, z) the stripes vary along.
    pub axis: usize,
    /// Fraction of the period that is 1 (square profile).
    pub duty: f32,
    /// Profile.
    pub profile: StripeProfile,
}

impl Kernel for Stripes {
    compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        let v = p[self.axis.min(3)] * R::splat(self.frequency);
        let u = v - v.floor();
        match self.profile {
            StripeProfile::Square => R::select(u.lt(R::splat(self.duty)), R::one(), R::zero()),
            StripeProfile::Triangle => R::one() - (u * R::splat(2.0) - R::one()).abs(),
        }
    }
}
