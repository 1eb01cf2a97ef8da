//! The water surface: the periodic height field of waves and drifting noise, tabulated and
//! read back as a bicubic B-spline with its exact gradient.

use proctex_fields::fade::{Fade, Spline4};
use proctex_fields::fractal::{Fractal, FractalParams};
use proctex_fields::perlin::Perlin;
use proctex_fields::{Field, Points};
use rayon::prelude::*;

use super::{bad, periodic_cell, CausticsError, CausticsParams};

/// A fixed 4D rotation applied to the Clifford-torus embedding before the noise is
/// evaluated. Rotations keep the embedding isometric; without one, the noise lattice's
/// hyperplanes `q_a = k` meet the torus along lines of constant x or z, and the (small)
/// jumps of the noise's third derivative there show in the light map as an axis-aligned
/// plaid. Rotated, they meet it along irregular curves. The matrix is the orthogonal map
/// `v ↦ a·v·b` of the unit quaternions `a = (1, 1, 1, 1)/2` and `b = (3, 1, 1, 1)/√12`,
/// written out (left/right quaternion multiplications are rotations of ℝ⁴).
const TORUS_ROTATION: [[f32; 4]; 4] = {
    // L(a) (left multiplication by a = (w, x, y, z)) and R(b) matrices, product L(a)·R(b).
    const A: [f32; 4] = [0.5, 0.5, 0.5, 0.5];
    const S: f32 = 0.288_675_13; // 1/√12
    const B: [f32; 4] = [3.0 * S, S, S, S];
    let l = [
        [A[0], -A[1], -A[2], -A[3]],
        [A[1], A[0], -A[3], A[2]],
        [A[2], A[3], A[0], -A[1]],
        [A[3], -A[2], A[1], A[0]],
    ];
    let r = [
        [B[0], -B[1], -B[2], -B[3]],
        [B[1], B[0], B[3], -B[2]],
        [B[2], -B[3], B[0], B[1]],
        [B[3], B[2], -B[1], B[0]],
    ];
    let mut m = [[0.0f32; 4]; 4];
    let mut i = 0;
    while i < 4 {
        let mut j = 0;
        while j < 4 {
            m[i][j] = l[i][0] * r[0][j] + l[i][1] * r[1][j] + l[i][2] * r[2][j] + l[i][3] * r[3][j];
            j += 1;
        }
        i += 1;
    }
    m
};

/// The tabulated periodic water height field: a uniform bicubic B-spline whose control
/// points are the `G × G` samples.
///
/// `h(x, z) = Σ_{a,b=0..3} B_a(s) B_b(t) c[i−1+a, j−1+b]` with the cubic B-spline basis
/// `B₀ = (1−s)³/6`, `B₁ = (3s³ − 6s² + 4)/6`, `B₂ = (−3s³ + 3s² + 3s + 1)/6`, `B₃ = s³/6`
/// (de Boor, *A Practical Guide to Splines*, 1978), indices periodic. The spline is C2, so
/// the gradient (its exact derivative) is C1 and the density of refracted rays — which
/// depends on the curvature — has no jumps along grid lines, as a bilinear table would
/// give. The B-spline slightly smooths the samples (it approximates, not interpolates);
/// that is part of the surface's definition.
#[derive(Clone, Debug, PartialEq)]
pub struct WaterSurface {
    grid: usize,
    size: f32,
    /// `G / L`: grid cells per unit length.
    cells_per_unit: f32,
    /// Control points with a periodic border: `(G + 3)²`, padded index `p ↔ (p − 1) mod G`.
    padded: Vec<f32>,
}

/// Cubic B-spline weights and their derivatives at `t ∈ [0, 1]` ([`Spline4::BSpline`]).
#[inline(always)]
fn bspline(t: f32) -> ([f32; 4], [f32; 4]) {
    (Spline4::BSpline.weights(t), Spline4::BSpline.slopes(t))
}

impl WaterSurface {
    /// The surface of `p` at time `p.time`, tabulated on `p.grid²` points in parallel.
    /// Parameters are not validated here (see [`CausticsParams::validate`]); a grid below
    /// 2 is raised to 2.
    #[must_use]
    pub fn new(p: &CausticsParams) -> Self {
        let g = p.grid.max(2);
        let l = p.pool_size;
        let two_pi = std::f32::consts::TAU;
        let rho = p.noise_frequency * l / two_pi;
        let fbm = |seed: u32| {
            let mut fp = FractalParams::fbm(p.octaves.max(1));
            fp.normalize = false;
            Fractal::new(Perlin::new(seed, 4).with_fade(Fade::Quintic), fp)
        };
        let noises = [fbm(p.seed), fbm(p.seed ^ 0x5eed_0001)];
        let heights: Vec<f32> = (0..g)
            .into_par_iter()
            .flat_map_iter(|j| {
                let z = j as f32 * l / g as f32;
                let mut row = vec![0.0f32; g];
                let mut q = [
                    vec![0.0f32; g],
                    vec![0.0f32; g],
                    vec![0.0f32; g],
                    vec![0.0f32; g],
                ];
                let mut out = vec![0.0f32; g];
                for (k, noise) in noises.iter().enumerate() {
                    let [vx, vz] = p.drift[k];
                    let az = two_pi * (z - vz * p.time) / l;
                    let (sz, cz) = libm::sincosf(az);
                    for i in 0..g {
                        let x = i as f32 * l / g as f32;
                        let (sx, cx) = libm::sincosf(two_pi * (x - vx * p.time) / l);
                        let e = [rho * cx, rho * sx, rho * cz, rho * sz];
                        for (r, qa) in TORUS_ROTATION.iter().zip(q.iter_mut()) {
                            qa[i] = r[0] * e[0] + r[1] * e[1] + r[2] * e[2] + r[3] * e[3];
                        }
                    }
                    noise.eval_block(Points::new(&q[0], &q[1], &q[2], &q[3]), &mut out);
                    for (h, v) in row.iter_mut().zip(&out) {
                        *h += p.noise_amplitude * v;
                    }
                }
                for w in &p.waves {
                    let kx = two_pi * w.m as f32 / l;
                    let kz = two_pi * w.n as f32 / l;
                    let omega = (9.81 * (kx * kx + kz * kz).sqrt()).sqrt();
                    for (i, h) in row.iter_mut().enumerate() {
                        let x = i as f32 * l / g as f32;
                        *h += w.amplitude * libm::sinf(kx * x + kz * z - omega * p.time + w.phase);
                    }
                }
                row
            })
            .collect();
        Self::from_heights(g, l, &heights).unwrap_or_else(|_| Self::flat(g, l))
    }

    /// A flat surface (height 0 everywhere).
    #[must_use]
    pub fn flat(grid: usize, size: f32) -> Self {
        let g = grid.max(2);
        let size = if size.is_finite() && size > 0.0 {
            size
        } else {
            1.0
        };
        WaterSurface::build(g, size, &vec![0.0; g * g])
    }

    /// A surface from `g × g` control heights (row-major, z rows of x samples) over a tile
    /// of side `size`.
    ///
    /// # Errors
    /// [`CausticsError::BadParameter`] when `g < 2`, `heights.len() != g²`, a height is not
    /// finite or `size` is not positive.
    pub fn from_heights(g: usize, size: f32, heights: &[f32]) -> Result<Self, CausticsError> {
        if g < 2 || heights.len() != g * g {
            return Err(bad(
                "heights",
                format!("need g² = {} heights (g ≥ 2), got {}", g * g, heights.len()),
            ));
        }
        if !(size.is_finite() && size > 0.0) {
            return Err(bad(
                "pool_size",
                format!("must be positive and finite, got {size}"),
            ));
        }
        if heights.iter().any(|h| !h.is_finite()) {
            return Err(bad("heights", "every height must be finite"));
        }
        Ok(Self::build(g, size, heights))
    }

    fn build(g: usize, size: f32, heights: &[f32]) -> Self {
        let stride = g + 3;
        let mut padded = Vec::with_capacity(stride * stride);
        for pj in 0..stride {
            let j = (pj + g - 1) % g;
            for pi in 0..stride {
                let i = (pi + g - 1) % g;
                padded.push(heights[j * g + i]);
            }
        }
        WaterSurface {
            grid: g,
            size,
            cells_per_unit: g as f32 / size,
            padded,
        }
    }

    /// Grid resolution `G`.
    #[must_use]
    pub fn grid(&self) -> usize {
        self.grid
    }

    /// `[h, ∂h/∂x, ∂h/∂z]` at `(x, z)` (periodic).
    #[inline(always)]
    #[must_use]
    pub fn sample(&self, x: f32, z: f32) -> [f32; 3] {
        let g = self.grid;
        let s = self.cells_per_unit;
        let (i0, _, fx) = periodic_cell(x * s, g);
        let (j0, _, fz) = periodic_cell(z * s, g);
        let (wx, dx) = bspline(fx);
        let (wz, dz) = bspline(fz);
        let stride = g + 3;
        let (mut h, mut hx, mut hz) = (0.0f32, 0.0f32, 0.0f32);
        for b in 0..4 {
            let row = &self.padded[(j0 + b) * stride + i0..(j0 + b) * stride + i0 + 4];
            let r = wx[0] * row[0] + wx[1] * row[1] + wx[2] * row[2] + wx[3] * row[3];
            let rd = dx[0] * row[0] + dx[1] * row[1] + dx[2] * row[2] + dx[3] * row[3];
            h += wz[b] * r;
            hz += dz[b] * r;
            hx += wz[b] * rd;
        }
        [h, hx * s, hz * s]
    }

    /// Height at `(x, z)` (periodic); the first component of [`Self::sample`].
    #[inline(always)]
    #[must_use]
    pub fn height(&self, x: f32, z: f32) -> f32 {
        let g = self.grid;
        let s = self.cells_per_unit;
        let (i0, _, fx) = periodic_cell(x * s, g);
        let (j0, _, fz) = periodic_cell(z * s, g);
        let (wx, _) = bspline(fx);
        let (wz, _) = bspline(fz);
        let stride = g + 3;
        let mut h = 0.0f32;
        for (b, wzb) in wz.iter().enumerate() {
            let row = &self.padded[(j0 + b) * stride + i0..(j0 + b) * stride + i0 + 4];
            h += wzb * (wx[0] * row[0] + wx[1] * row[1] + wx[2] * row[2] + wx[3] * row[3]);
        }
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torus_rotation_is_orthogonal() {
        let m = TORUS_ROTATION;
        for i in 0..4 {
            for j in 0..4 {
                let d: f32 = (0..4).map(|k| m[i][k] * m[j][k]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((d - want).abs() < 1e-6, "row {i}·row {j} = {d}");
            }
        }
        // It mixes every axis (no row is a coordinate axis).
        assert!(m
            .iter()
            .all(|r| r.iter().filter(|v| v.abs() > 0.05).count() >= 3));
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let p = CausticsParams {
            grid: 64,
            ..CausticsParams::default()
        };
        let s = WaterSurface::new(&p);
        let e = 1e-3;
        for (x, z) in [(0.11, 0.73), (1.5, 0.2), (1.99, 1.99), (0.0, 1.0)] {
            let [_, hx, hz] = s.sample(x, z);
            let fx = (s.height(x + e, z) - s.height(x - e, z)) / (2.0 * e);
            let fz = (s.height(x, z + e) - s.height(x, z - e)) / (2.0 * e);
            let tol = 2e-3 * (1.0 + hx.abs().max(hz.abs()));
            assert!(
                (hx - fx).abs() < tol && (hz - fz).abs() < tol,
                "({x},{z}): {hx},{hz} vs {fx},{fz}"
            );
            assert_eq!(s.sample(x, z)[0], s.height(x, z));
        }
    }
}
