//! Domain warping: a field evaluated at a point displaced by a vector of noises.
//!
//! # Formulas
//! Single warp ([`Warp`]), with displacement noises `n₁, n₂, n₃`, strength `s` and fixed
//! decorrelation offsets `oₐ` (so one noise used on three axes gives three different
//! displacements):
//!
//! ```text
//! p' = p + s · (n₁(p + o₁), n₂(p + o₂), n₃(p + o₃)),      W(p) = S(p')
//! ```
//!
//! Fractal (iterated, octaved) warp ([`FractalWarp`]): with lacunarity `L`, gain `g` and
//! `octaves` steps, each step displaces the point found by the previous one:
//!
//! ```text
//! q₀ = p,   q_{i+1} = q_i + s·gⁱ · (n₁(Lⁱ q_i + o₁ + δᵢ), n₂(Lⁱ q_i + o₂ + δᵢ), n₃(Lⁱ q_i + o₃ + δᵢ)),
//! W(p) = S(q_octaves)
//! ```
//!
//! with `δᵢ` the default fractal drift of octave `i` ([`crate::fractal::default_drift`]).
//! With `dims = 2` only x and y are displaced (for 2D textures); t is never displaced.
//! Source: Perlin 1985 (turbulence-warped
//! marble); Musgrave in Ebert et al., *Texturing and Modeling*, ch. 16 (domain distortion).
//!
//! # Output range
//! That of the source field `S` (a warp only moves the point).
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `source` | warped field `S` | — | any [`Kernel`] |
//! | `displacement` | `[n₁, n₂, n₃]` | — | any [`Kernel`]s of one type |
//! | `strength` | `s`, displacement scale | — | finite (non-finite becomes 0) |
//! | `dims` | displaced axes | 3 | 2 or 3 (clamped) |
//! | `octaves` | fractal steps | 4 | 1..=16 (clamped) |
//! | `lacunarity` | `L` | 2 | finite |
//! | `gain` | `g` | 0.5 | finite |
//!
//! # Example
//! ```
//! use proctex_fields::{Field, perlin::Perlin, worley::Worley, warp::{FractalWarp, Warp}};
//! let n = Perlin::new(9, 3).with_frequency(2.0);
//! let cells = Warp::new(Worley::new(1, 2), [n.clone(), n.clone(), n.clone()], 0.3).with_dims(2);
//! assert!(cells.eval(0.5, 0.5, 0.0, 0.0).is_finite());
//! let swirl = FractalWarp::new(Perlin::new(2, 3), [n.clone(), n.clone(), n], 0.5);
//! assert!(swirl.eval(0.5, 0.5, 0.5, 0.0).abs() < 3.0);
//! ```
//!
//! # In a graph
//! The `warp` node (`proctex nodes warp`) displaces its `source` by one scalar input per
//! axis, `p' = p + strength·(dx(p), dy(p), dz(p))`. It has no built-in decorrelation
//! offsets: give each axis its own noise (inline nodes get their own seeds from their
//! paths, `warped.dx` and `warped.dy`). The fractal warp is a chain of warps.
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.cells]
//! type = "worley"
//! dimensions = 2
//! frequency = 6
//!
//! [nodes.warped]
//! type = "warp"
//! source = { ref = "cells" }
//! dx = { type = "perlin", dimensions = 2, frequency = 2 }
//! dy = { type = "perlin", dimensions = 2, frequency = 2 }
//! strength = 0.3
//!
//! [outputs.value]
//! node = "warped"
//! ```

use crate::field::Kernel;
use crate::fractal::default_drift;
use crate::lane::Real;

/// Decorrelation offsets `o₁, o₂, o₃` of the three displacement noises.
pub const WARP_OFFSETS: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [5.2, 1.3, 7.1], [1.7, 9.2, 3.4]];

fn finite_or(v: f32, d: f32) -> f32 {
    if v.is_finite() {
        v
    } else {
        d
    }
}

/// Single domain warp `S(p + s·n(p))` (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Warp<S, W> {
    source: S,
    displacement: [W; 3],
    strength: f32,
    dims: usize,
}

impl<S: Kernel, W: Kernel> Warp<S, W> {
    /// Warps `source` by `strength · displacement` on all three spatial axes.
    #[must_use]
    pub fn new(source: S, displacement: [W; 3], strength: f32) -> Self {
        Warp {
            source,
            displacement,
            strength: finite_or(strength, 0.0),
            dims: 3,
        }
    }
    /// Displaces only the first `dims` axes (2 or 3, clamped).
    #[must_use]
    pub fn with_dims(mut self, dims: usize) -> Self {
        self.dims = dims.clamp(2, 3);
        self
    }
}

#[inline(always)]
fn displaced<R: Real, W: Kernel>(
    disp: &[W; 3],
    dims: usize,
    at: [R; 4],
    q: [R; 4],
    amp: R,
) -> [R; 4] {
    let mut out = q;
    for a in 0..dims {
        let o = WARP_OFFSETS[a];
        let pa = [
            at[0] + R::splat(o[0]),
            at[1] + R::splat(o[1]),
            at[2] + R::splat(o[2]),
            at[3],
        ];
        out[a] = q[a] + amp * disp[a].eval_lanes(pa);
    }
    out
}

impl<S: Kernel, W: Kernel> Kernel for Warp<S, W> {
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        let q = displaced(&self.displacement, self.dims, p, p, R::splat(self.strength));
        self.source.eval_lanes(q)
    }
}

/// Iterated, octaved domain warp (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct FractalWarp<S, W> {
    source: S,
    displacement: [W; 3],
    strength: f32,
    dims: usize,
    octaves: usize,
    lacunarity: f32,
    gain: f32,
}

impl<S: Kernel, W: Kernel> FractalWarp<S, W> {
    /// Four octaves, lacunarity 2, gain 0.5, all three axes.
    #[must_use]
    pub fn new(source: S, displacement: [W; 3], strength: f32) -> Self {
        FractalWarp {
            source,
            displacement,
            strength: finite_or(strength, 0.0),
            dims: 3,
            octaves: 4,
            lacunarity: 2.0,
            gain: 0.5,
        }
    }
    /// Displaces only the first `dims` axes (2 or 3, clamped).
    #[must_use]
    pub fn with_dims(mut self, dims: usize) -> Self {
        self.dims = dims.clamp(2, 3);
        self
    }
    /// Sets the number of steps (clamped to 1..=16).
    #[must_use]
    pub fn with_octaves(mut self, octaves: usize) -> Self {
        self.octaves = octaves.clamp(1, 16);
        self
    }
    /// Sets the lacunarity `L` (non-finite becomes 2).
    #[must_use]
    pub fn with_lacunarity(mut self, l: f32) -> Self {
        self.lacunarity = finite_or(l, 2.0);
        self
    }
    /// Sets the gain `g` (non-finite becomes 0.5).
    #[must_use]
    pub fn with_gain(mut self, g: f32) -> Self {
        self.gain = finite_or(g, 0.5);
        self
    }
}

impl<S: Kernel, W: Kernel> Kernel for FractalWarp<S, W> {
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        let mut q = p;
        let mut freq = 1.0f32;
        let mut amp = self.strength;
        for i in 0..self.octaves {
            let d = default_drift(i);
            let f = R::splat(freq);
            let at = [
                q[0] * f + R::splat(d[0]),
                q[1] * f + R::splat(d[1]),
                q[2] * f + R::splat(d[2]),
                q[3],
            ];
            q = displaced(&self.displacement, self.dims, at, q, R::splat(amp));
            freq *= self.lacunarity;
            amp *= self.gain;
        }
        self.source.eval_lanes(q)
    }
}
