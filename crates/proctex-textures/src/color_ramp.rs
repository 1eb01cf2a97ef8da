//! Colour ramps: a colour spline `B` over a scalar (the colour spline of Ebert et al., *Texturing and Modeling*, ch. 2).
//!
//! # Formula
//! With stops `(sᵢ, cᵢ)` sorted by position, a value `v` between `sᵢ` and `sᵢ₊₁` has the
//! local parameter `u = (v − sᵢ)/(sᵢ₊₁ − sᵢ)` and the colour `cᵢ + (cᵢ₊₁ − cᵢ)·φ(u)` with
//! `φ(u) = u` (linear), `φ(u) = 3u² − 2u³` (smooth) or `φ(u) = 0` (constant). Outside the
//! stops the end colours hold; with `repeat` the value wraps periodically over
//! `[s₀, s_last)` first, as the banded colour of marble and wood rings needs.
//!
//! # Example
//! ```
//! use proctex_textures::color_ramp::{ColorRamp, RampInterpolation};
//! let ramp = ColorRamp::new(vec![(0.0, [0.0; 3]), (1.0, [1.0; 3])], RampInterpolation::Linear, false)
//!     .unwrap();
//! assert_eq!(ramp.eval(0.25), [0.25; 3]);
//! ```

use crate::color::Rgb;

/// How a ramp interpolates between stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RampInterpolation {
    /// Hold each stop's colour up to the next stop.
    Constant,
    /// Linear blend.
    Linear,
    /// Smoothstep blend (C1 at the stops).
    Smooth,
}

/// A colour ramp.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorRamp {
    stops: Vec<(f32, Rgb)>,
    interpolation: RampInterpolation,
    repeat: bool,
}

impl ColorRamp {
    /// A ramp from stops with non-decreasing, finite positions (at least one stop).
    pub fn new(
        stops: Vec<(f32, Rgb)>,
        interpolation: RampInterpolation,
        repeat: bool,
    ) -> Result<Self, String> {
        if stops.is_empty() {
            return Err("a colour ramp needs at least one stop".into());
        }
        for w in stops.windows(2) {
            if w[1].0 < w[0].0 {
                return Err(format!(
                    "stop positions must not decrease ({} comes after {})",
                    w[1].0, w[0].0
                ));
            }
        }
        if stops
            .iter()
            .any(|s| !s.0.is_finite() || s.1.iter().any(|c| !c.is_finite()))
        {
            return Err("stop positions and colours must be finite".into());
        }
        Ok(ColorRamp {
            stops,
            interpolation,
            repeat,
        })
    }

    /// The stops, in order.
    #[must_use]
    pub fn stops(&self) -> &[(f32, Rgb)] {
        &self.stops
    }

    /// True when the ramp repeats with the period of its stops' span.
    #[must_use]
    pub fn repeats(&self) -> bool {
        self.repeat
    }

    /// The colour at `v`.
    #[must_use]
    pub fn eval(&self, v: f32) -> Rgb {
        let first = self.stops[0].0;
        let last = self.stops[self.stops.len() - 1].0;
        let mut v = if v.is_nan() { first } else { v };
        if self.repeat && last > first {
            let span = last - first;
            let u = (v - first) / span;
            v = first + (u - u.floor()) * span;
        }
        let i = stops_at_or_below(&self.stops, v);
        if i == 0 {
            return self.stops[0].1;
        }
        if i == self.stops.len() {
            return self.stops[i - 1].1;
        }
        let (s0, c0) = self.stops[i - 1];
        let (s1, c1) = self.stops[i];
        let u = if s1 > s0 { (v - s0) / (s1 - s0) } else { 0.0 };
        let w = match self.interpolation {
            RampInterpolation::Constant => 0.0,
            RampInterpolation::Linear => u,
            RampInterpolation::Smooth => u * u * (3.0 - 2.0 * u),
        };
        [0, 1, 2].map(|k| c0[k] + (c1[k] - c0[k]) * w)
    }

    /// Evaluates a block: `out[k][i]` is channel `k` of the colour at `input[i]`.
    pub fn eval_block(&self, input: &[f32], out: [&mut [f32]; 3]) {
        let [r, g, b] = out;
        for (i, &v) in input.iter().enumerate() {
            let c = self.eval(v);
            r[i] = c[0];
            g[i] = c[1];
            b[i] = c[2];
        }
    }
}

/// The number of `stops` at or below `v`. The stops are sorted, so those are a prefix: counted
/// without branches for a short ramp (a binary search's branches mispredict on noise), found
/// by bisection for a long one — the same index.
fn stops_at_or_below(stops: &[(f32, Rgb)], v: f32) -> usize {
    if stops.len() <= 16 {
        stops.iter().map(|s| usize::from(s.0 <= v)).sum()
    } else {
        stops.partition_point(|s| s.0 <= v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counted_stops_are_the_bisected_prefix() {
        let mut h = 7u32;
        let mut next = || {
            h = h.wrapping_mul(0x2c1b_3c6d).wrapping_add(0x297a_2d39);
            (h >> 8) as f32 / (1u32 << 24) as f32
        };
        for n in 1..=24 {
            // Sorted positions with repeats (quantised to eighths).
            let mut at: Vec<f32> = (0..n).map(|_| (next() * 8.0).floor() / 8.0).collect();
            at.sort_by(f32::total_cmp);
            let stops: Vec<(f32, Rgb)> = at.iter().map(|&a| (a, [a; 3])).collect();
            let probes = (0..64)
                .map(|_| next() * 1.5 - 0.25)
                .chain(at.iter().copied())
                .chain([f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -0.0]);
            for v in probes {
                assert_eq!(
                    stops_at_or_below(&stops, v),
                    stops.partition_point(|s| s.0 <= v),
                    "{n} stops, v = {v}"
                );
            }
        }
    }

    fn ramp(i: RampInterpolation, repeat: bool) -> ColorRamp {
        ColorRamp::new(
            vec![(0.0, [0.0; 3]), (0.5, [1.0, 0.0, 0.0]), (1.0, [1.0; 3])],
            i,
            repeat,
        )
        .unwrap()
    }

    #[test]
    fn stops_are_hit_and_ends_hold() {
        let r = ramp(RampInterpolation::Linear, false);
        assert_eq!(r.eval(0.5), [1.0, 0.0, 0.0]);
        assert_eq!(r.eval(-3.0), [0.0; 3]);
        assert_eq!(r.eval(7.0), [1.0; 3]);
        assert_eq!(r.eval(0.75), [1.0, 0.5, 0.5]);
        let s = ramp(RampInterpolation::Smooth, false);
        assert!((s.eval(0.125)[0] - 0.15625).abs() < 1e-6); // u = 1/4: 3/16 − 2/64
        assert_eq!(
            ramp(RampInterpolation::Constant, false).eval(0.49),
            [0.0; 3]
        );
    }

    #[test]
    fn repeat_wraps_periodically() {
        let r = ramp(RampInterpolation::Linear, true);
        assert_eq!(r.eval(0.25), r.eval(1.25));
        assert_eq!(r.eval(0.25), r.eval(-0.75));
    }

    #[test]
    fn bad_stops_are_rejected() {
        assert!(ColorRamp::new(vec![], RampInterpolation::Linear, false).is_err());
        let e = ColorRamp::new(
            vec![(1.0, [0.0; 3]), (0.0, [0.0; 3])],
            RampInterpolation::Linear,
            false,
        )
        .unwrap_err();
        assert!(e.contains("must not decrease"));
    }
}
