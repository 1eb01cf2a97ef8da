//! Interpolation weights ("fades") for lattice noise.
//!
//! A lattice noise blends the contributions of the lattice points around a point with a
//! weight per axis that is 1 at the point's own lattice point and 0 at the neighbour. For a
//! fractional offset `f ∈ [0, 1)` the near point gets `w(f)` and the far point `w(1 − f)`;
//! every fade here satisfies `w(f) + w(1 − f) = 1`, so the weights are a partition of unity.

use crate::lane::Real;

/// How a lattice noise blends neighbouring lattice points (two-point support kernels).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fade {
    /// The nearest lattice point only (blocky).
    Nearest,
    /// Linear: `w(t) = 1 − |t|` (C0).
    Linear,
    /// Perlin's cubic: `w(t) = 2|t|³ − 3t² + 1` (C1; the cubic Hermite / smoothstep).
    Cubic,
    /// Quintic: `w(t) = 1 − (6|t|⁵ − 15t⁴ + 10|t|³)` (C2; Perlin 2002).
    Quintic,
}

impl Fade {
    /// The weights `(w(f), w(1 − f))` of the near and far lattice points for offset `f`.
    ///
    /// The far weight is computed as the rising polynomial `s(f)` and the near one as
    /// `1 − s(f)`, so at `f = 0` they are exactly `(1, 0)`.
    #[inline(always)]
    #[must_use]
    pub fn weights<R: Real>(self, f: R) -> (R, R) {
        let s = match self {
            Fade::Nearest => R::select(f.lt(R::splat(0.5)), R::zero(), R::one()),
            Fade::Linear => f,
            Fade::Cubic => f * f * (R::splat(3.0) - R::splat(2.0) * f),
            Fade::Quintic => {
                f * f * f * (f * (f * R::splat(6.0) - R::splat(15.0)) + R::splat(10.0))
            }
        };
        (R::one() - s, s)
    }

    /// Derivative `d s / d f` of the rising weight (for analytic gradients).
    #[inline(always)]
    #[must_use]
    pub fn slope<R: Real>(self, f: R) -> R {
        match self {
            Fade::Nearest => R::zero(),
            Fade::Linear => R::one(),
            Fade::Cubic => R::splat(6.0) * f * (R::one() - f),
            Fade::Quintic => {
                let g = f * (R::one() - f);
                R::splat(30.0) * g * g
            }
        }
    }
}

/// Four-point cubic kernels (support `[−2, 2]`): the weights of the lattice points at
/// offsets `−1, 0, 1, 2` from the cell origin for a fractional offset `f ∈ [0, 1)`.
///
/// | kernel | formula (weights of points −1, 0, 1, 2) | continuity | interpolating |
/// | --- | --- | --- | --- |
/// | Catmull-Rom | `½(−f³+2f²−f)`, `½(3f³−5f²+2)`, `½(−3f³+4f²+f)`, `½(f³−f²)` | C1 | yes |
/// | cubic B-spline | `⅙(1−f)³`, `⅙(3f³−6f²+4)`, `⅙(−3f³+3f²+3f+1)`, `⅙f³` | C2 | no |
///
/// Sources: E. Catmull and R. Rom, "A class of local interpolating splines", 1974; the
/// uniform cubic B-spline as in R. Keys, "Cubic convolution interpolation for digital
/// image processing", IEEE TASSP 1981 (family). Both are partitions of unity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Spline4 {
    /// Catmull-Rom: interpolating, C1, overshoots (Σ|w| ≤ 1.25).
    CatmullRom,
    /// Uniform cubic B-spline: approximating, C2, weights non-negative.
    BSpline,
}

impl Spline4 {
    /// The four weights for fractional offset `f`.
    #[inline(always)]
    #[must_use]
    pub fn weights<R: Real>(self, f: R) -> [R; 4] {
        let h = R::splat(0.5);
        let f2 = f * f;
        let f3 = f2 * f;
        match self {
            Spline4::CatmullRom => [
                h * (R::splat(2.0) * f2 - f3 - f),
                h * (R::splat(3.0) * f3 - R::splat(5.0) * f2 + R::splat(2.0)),
                h * (R::splat(4.0) * f2 - R::splat(3.0) * f3 + f),
                h * (f3 - f2),
            ],
            Spline4::BSpline => {
                let s = R::splat(1.0 / 6.0);
                let g = R::one() - f;
                [
                    s * (g * g * g),
                    s * (R::splat(3.0) * f3 - R::splat(6.0) * f2 + R::splat(4.0)),
                    s * (R::splat(3.0) * (f2 + f - f3) + R::one()),
                    s * f3,
                ]
            }
        }
    }

    /// The derivatives `d wₖ / d f` of the four weights.
    #[inline(always)]
    #[must_use]
    pub fn slopes<R: Real>(self, f: R) -> [R; 4] {
        let h = R::splat(0.5);
        let f2 = f * f;
        match self {
            Spline4::CatmullRom => [
                h * (R::splat(4.0) * f - R::splat(3.0) * f2 - R::one()),
                h * (R::splat(9.0) * f2 - R::splat(10.0) * f),
                h * (R::splat(8.0) * f - R::splat(9.0) * f2 + R::one()),
                h * (R::splat(3.0) * f2 - R::splat(2.0) * f),
            ],
            Spline4::BSpline => {
                let g = R::one() - f;
                [
                    -(h * (g * g)),
                    h * (R::splat(3.0) * f2 - R::splat(4.0) * f),
                    h * (R::splat(2.0) * f - R::splat(3.0) * f2 + R::one()),
                    h * f2,
                ]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fades_are_partitions_of_unity_and_match_formula() {
        for fade in [Fade::Linear, Fade::Cubic, Fade::Quintic] {
            assert_eq!(fade.weights(0.0f32), (1.0, 0.0));
            for i in 0..=20 {
                let f = i as f32 / 20.0;
                let (w0, w1) = fade.weights(f);
                assert!((w0 + w1 - 1.0).abs() < 1e-6);
                let reference = match fade {
                    Fade::Linear => 1.0 - f,
                    Fade::Cubic => 2.0 * f * f * f - 3.0 * f * f + 1.0,
                    _ => 1.0 - (6.0 * f.powi(5) - 15.0 * f.powi(4) + 10.0 * f.powi(3)),
                };
                assert!((w0 - reference).abs() < 1e-6, "{fade:?} {f}");
            }
        }
    }

    #[test]
    fn spline4_partition_of_unity_interpolation_and_slopes() {
        for k in [Spline4::CatmullRom, Spline4::BSpline] {
            for i in 0..20 {
                let f = i as f32 / 20.0;
                let w = k.weights(f);
                assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6, "{k:?} {f}");
                let h = 1e-3f32;
                let (a, b) = (k.weights(f + h), k.weights(f - h));
                let s = k.slopes(f);
                for j in 0..4 {
                    assert!(
                        ((a[j] - b[j]) / (2.0 * h) - s[j]).abs() < 1e-2,
                        "{k:?} {f} {j}"
                    );
                }
            }
        }
        assert_eq!(Spline4::CatmullRom.weights(0.0f32), [0.0, 1.0, 0.0, 0.0]);
        let b = Spline4::BSpline.weights(0.0f32);
        assert!((b[0] - 1.0 / 6.0).abs() < 1e-7 && (b[1] - 2.0 / 3.0).abs() < 1e-7);
    }

    #[test]
    fn slopes_match_finite_differences() {
        for fade in [Fade::Linear, Fade::Cubic, Fade::Quintic] {
            for i in 1..20 {
                let f = i as f64 / 20.0;
                let h = 1e-3f32;
                let (_, a) = fade.weights(f as f32 + h);
                let (_, b) = fade.weights(f as f32 - h);
                let fd = (a - b) / (2.0 * h);
                assert!((fd - fade.slope(f as f32)).abs() < 2e-2, "{fade:?} {f}");
            }
        }
    }
}
