//! Caustics: sunlight refracted by an animated water surface, gathered on the pool floor
//! into a light map, then a ray-traced view through the surface (after Watt, "Light-water interaction using backward beam tracing", SIGGRAPH 1990, gathered forward into a light map).
//!
//! # Water surface
//! The pool is one `L × L` tile of a periodic ocean: the height field, the floor and the
//! light map all repeat with period `L` in x and z, so a ray that leaves the tile re-enters
//! on the other side and no light is lost at the edges. The height (y up, mean level 0) is
//!
//! ```text
//! h(x, z, t) = Σ_k a_k · sin(2π (m_k x + n_k z)/L − ω_k t + φ_k)          (travelling waves)
//!            + A · Σ_j N_j(T(x − v_j t, z))                                 (two drifting noises)
//! ```
//!
//! The waves have integer wave numbers `(m_k, n_k)` (so they tile) and the deep-water
//! dispersion `ω = √(g |k|)` with `|k| = 2π √(m² + n²)/L`, `g = 9.81` (J. Tessendorf,
//! "Simulating Ocean Water", SIGGRAPH course notes, 2001). Each noise `N_j` is fBm of the
//! seed-form 4D [`Perlin`] noise evaluated on the Clifford torus
//! `T(x, z) = ρ (cos 2πx/L, sin 2πx/L, cos 2πz/L, sin 2πz/L)`, `ρ = f L / 2π`: a flat
//! (isometric up to the factor `f`) embedding of the periodic tile, so the noise tiles
//! exactly with `f` lattice cells per unit length and keeps its statistics. The noise uses
//! the quintic weight (C2, Perlin 2002) rather than the 1985 cubic: caustics follow the
//! surface's *curvature*, and the cubic weight's second derivative jumps on every lattice
//! plane, which shows as straight bright lines in the light map. The two noises
//! (different seeds) drift with different velocities `v_j` along x and z, so the
//! pattern changes shape over time instead of only sliding. The height is tabulated on a
//! `G × G` periodic grid and read back as a bicubic B-spline with its exact gradient (see
//! [`WaterSurface`]).
//!
//! # Light rays
//! A distant light sends parallel rays of direction `d` (unit, `d_y < 0`). Ray `(i, j)` of an
//! `M × M` set crosses the mean plane at `p₀` (a regular grid, jittered in its stratum or
//! uniformly random, see [`RaySampling`]); its entry point on the surface solves
//! `x = p₀ + h(x)·d_xz/d_y` by one fixed-point step from `p₀` (exact for a vertical light;
//! the error is about `|d_xz/d_y|²·|∇h|·|h|`, far below a texel for the default waves). At the
//! entry point with unit normal `n ∝ (−∂h/∂x, 1, −∂h/∂z)`, `c₁ = −n·d`, `η = 1/1.33`, the
//! refracted direction is (vector form of Snell's law; A. Glassner, *An Introduction to Ray
//! Tracing*, 1989, §4.4; pbrt 4th ed., §9.3.2)
//!
//! ```text
//! t = η d + (η c₁ − √(1 − η² (1 − c₁²))) n
//! ```
//!
//! (no total internal reflection since `η < 1`). The ray meets the floor `y = −D` at
//! `p + s t`, `s = (h + D)/(−t_y)`. Every ray carries the same power and there is no Fresnel
//! term, so the flux entering the water is exactly the sum of the rays. (A ray that would
//! meet the surface from below — impossible for the default slopes — passes unrefracted,
//! so it is still counted.)
//!
//! # Light map
//! Each landing point is splatted bilinearly into an `R × R` periodic map with integer
//! weights: the fractional texel position is quantised to 16 bits, `w₁ = ⌊f·2¹⁶⌋`,
//! `w₀ = 2¹⁶ − w₁`, and the four products (which sum to exactly `2³²`) are added to `u64`
//! texels. Integer addition is associative, so the per-thread maps sum to the same bits in
//! any order and for any thread count, and the map's total is exactly `rays · 2³²`.
//! [`LightMap::irradiance`] divides by the flat-surface expectation `rays · 2³² / R²`, so a
//! flat surface gives 1 everywhere.
//!
//! # Final image
//! A pinhole camera above the pool looks down; each camera ray meets the water surface
//! (three fixed-point steps from the mean plane), splits by Schlick's Fresnel approximation
//! `F = F₀ + (1 − F₀)(1 − cos θ)⁵`, `F₀ = ((1 − 1.33)/(1 + 1.33))²` (C. Schlick, Computer
//! Graphics Forum 13(3), 1994) into a reflected sky colour and a refracted ray that lights the
//! floor texture by `ambient + sun · E(x, z)` (bilinear, periodic lookup of the light map) and
//! is attenuated by `exp(−σ · path length)` in the water (Beer–Lambert).
//!
//! ```
//! use proctex_render::caustics::{CausticsParams, WaterSurface, trace_light_map};
//! let mut p = CausticsParams::default();
//! p.map_size = 16;
//! p.rays_per_side = 64;
//! p.grid = 32;
//! let surface = WaterSurface::new(&p);
//! let map = trace_light_map(&surface, &p, None).unwrap();
//! assert_eq!(map.total_weight(), (64u128 * 64) << 32); // every ray lands in the map
//! ```

use std::sync::atomic::{AtomicUsize, Ordering};

use proctex_fields::fade::Fade;
use proctex_fields::fractal::{Fractal, FractalParams};
use proctex_fields::perlin::Perlin;
use proctex_fields::{Field, Points};
use rayon::prelude::*;

use crate::render::{mix64, Image, Progress};

/// How the light rays are placed on the mean water plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RaySampling {
    /// A regular `M × M` grid at the stratum centres.
    Grid,
    /// One ray per stratum, jittered inside it by a hash of `(seed, i, j)`.
    Jittered,
    /// Every ray uniform over the tile, independently (hash of `(seed, i, j)`): the
    /// plain Monte-Carlo estimator, whose error falls as `1/√N`.
    Random,
}

/// A travelling sine wave `a · sin(2π (m x + n z)/L − ω t + φ)`, `ω = √(g |k|)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wave {
    /// Wave number along x (cycles per tile).
    pub m: i32,
    /// Wave number along z (cycles per tile).
    pub n: i32,
    /// Amplitude.
    pub amplitude: f32,
    /// Phase at `t = 0` (radians).
    pub phase: f32,
}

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

/// Parameters of the water, the light and the light map.
#[derive(Clone, Debug, PartialEq)]
pub struct CausticsParams {
    /// Light map resolution `R` (`R × R` texels over the tile). Default 512.
    pub map_size: usize,
    /// `M`: `M²` light rays. Default 3435 (11 799 225 rays).
    pub rays_per_side: usize,
    /// Ray placement. Default [`RaySampling::Jittered`].
    pub sampling: RaySampling,
    /// Height grid resolution `G`. Default 512.
    pub grid: usize,
    /// Tile side `L` (world units). Default 2.
    pub pool_size: f32,
    /// Water depth `D` below the mean level. Default 1.
    pub depth: f32,
    /// Index of refraction of water. Default 1.33.
    pub ior: f32,
    /// Direction of travel of the sunlight (normalised when used; `y < 0`).
    /// Default `(0.15, −1, 0.1)`.
    pub light_dir: [f32; 3],
    /// Time (seconds) of the animated surface.
    pub time: f32,
    /// Seed of the noise and of the ray jitter.
    pub seed: u32,
    /// Noise amplitude `A`. Default 0.012.
    pub noise_amplitude: f32,
    /// Noise lattice cells per unit length `f`. Default 2.
    pub noise_frequency: f32,
    /// fBm octaves of each noise. Default 3.
    pub octaves: usize,
    /// Drift velocities `(vx, vz)` of the two noises (units per second).
    pub drift: [[f32; 2]; 2],
    /// The travelling waves.
    pub waves: Vec<Wave>,
    /// Worker threads (0 = rayon's global pool).
    pub threads: usize,
}

impl Default for CausticsParams {
    fn default() -> Self {
        CausticsParams {
            map_size: 512,
            rays_per_side: 3435,
            sampling: RaySampling::Jittered,
            grid: 512,
            pool_size: 2.0,
            depth: 1.0,
            ior: 1.33,
            light_dir: [0.15, -1.0, 0.1],
            time: 0.0,
            seed: 7,
            noise_amplitude: 0.012,
            noise_frequency: 2.0,
            octaves: 3,
            drift: [[0.12, 0.05], [-0.07, 0.1]],
            waves: vec![
                Wave {
                    m: 3,
                    n: 1,
                    amplitude: 0.004,
                    phase: 0.0,
                },
                Wave {
                    m: -1,
                    n: 4,
                    amplitude: 0.003,
                    phase: 1.3,
                },
                Wave {
                    m: 5,
                    n: -3,
                    amplitude: 0.0015,
                    phase: 2.1,
                },
            ],
            threads: 0,
        }
    }
}

/// Why a caustics computation was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CausticsError {
    /// A parameter is out of range.
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The worker pool could not be created.
    ThreadPool(String),
}

impl core::fmt::Display for CausticsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CausticsError::BadParameter { name, message } => {
                write!(f, "caustics `{name}`: {message}")
            }
            CausticsError::ThreadPool(e) => write!(f, "cannot start worker threads: {e}"),
        }
    }
}

impl std::error::Error for CausticsError {}

fn bad(name: &'static str, message: impl Into<String>) -> CausticsError {
    CausticsError::BadParameter {
        name,
        message: message.into(),
    }
}

impl CausticsParams {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`CausticsError::BadParameter`] naming the first parameter out of range.
    pub fn validate(&self) -> Result<(), CausticsError> {
        if !(1..=8192).contains(&self.map_size) {
            return Err(bad(
                "map_size",
                format!("must lie in 1..=8192, got {}", self.map_size),
            ));
        }
        if !(1..=1 << 15).contains(&self.rays_per_side) {
            return Err(bad(
                "rays_per_side",
                format!(
                    "must lie in 1..=32768 (so no texel can overflow), got {}",
                    self.rays_per_side
                ),
            ));
        }
        if !(2..=8192).contains(&self.grid) {
            return Err(bad(
                "grid",
                format!("must lie in 2..=8192, got {}", self.grid),
            ));
        }
        let pos = |name, v: f32| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(name, format!("must be positive and finite, got {v}")))
            }
        };
        pos("pool_size", self.pool_size)?;
        pos("depth", self.depth)?;
        if !(self.ior.is_finite() && self.ior >= 1.0) {
            return Err(bad("ior", format!("must be ≥ 1, got {}", self.ior)));
        }
        let d = self.light_dir;
        if !(d.iter().all(|v| v.is_finite()) && d[1] < 0.0) {
            return Err(bad(
                "light_dir",
                "must be finite and point downwards (y < 0)",
            ));
        }
        if !self.time.is_finite()
            || !self.noise_amplitude.is_finite()
            || !self.noise_frequency.is_finite()
        {
            return Err(bad(
                "time",
                "time, noise_amplitude and noise_frequency must be finite",
            ));
        }
        if self.octaves > 16 {
            return Err(bad("octaves", format!("at most 16, got {}", self.octaves)));
        }
        Ok(())
    }

    fn unit_light(&self) -> [f32; 3] {
        let [x, y, z] = self.light_dir;
        let l = (x * x + y * y + z * z).sqrt();
        [x / l, y / l, z / l]
    }
}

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

/// Cubic B-spline weights and their derivatives at `t ∈ [0, 1]`.
#[inline(always)]
fn bspline(t: f32) -> ([f32; 4], [f32; 4]) {
    let t2 = t * t;
    let t3 = t2 * t;
    let s = 1.0 - t;
    const SIXTH: f32 = 1.0 / 6.0;
    let w = [
        s * s * s * SIXTH,
        (3.0 * t3 - 6.0 * t2 + 4.0) * SIXTH,
        (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) * SIXTH,
        t3 * SIXTH,
    ];
    let d = [
        -0.5 * s * s,
        1.5 * t2 - 2.0 * t,
        -1.5 * t2 + t + 0.5,
        0.5 * t2,
    ];
    (w, d)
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
        let (i0, _, fx) = wrap_index(x * s, g);
        let (j0, _, fz) = wrap_index(z * s, g);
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
        let (i0, _, fx) = wrap_index(x * s, g);
        let (j0, _, fz) = wrap_index(z * s, g);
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

/// Index pair and fraction of a periodic coordinate `u` (in cells) on `n` cells.
#[inline(always)]
fn wrap_index(u: f32, n: usize) -> (usize, usize, f32) {
    let nf = n as f32;
    let mut u = if (0.0..nf).contains(&u) {
        u
    } else {
        u - nf * (u / nf).floor()
    };
    if u.is_nan() || u >= nf {
        // u == n after rounding, or NaN: fold into the first cell.
        u = if u.is_nan() { 0.0 } else { 0.0f32.max(u - nf) };
    }
    let i0 = (u as usize).min(n - 1);
    let f = u - i0 as f32;
    let i1 = if i0 + 1 == n { 0 } else { i0 + 1 };
    (i0, i1, f.clamp(0.0, 1.0))
}

/// The gathered light: integer splat weights per texel, and the relative irradiance.
#[derive(Clone, Debug, PartialEq)]
pub struct LightMap {
    size: usize,
    rays: u64,
    weights: Vec<u64>,
    irradiance: Vec<f32>,
}

impl LightMap {
    /// Resolution `R`.
    #[must_use]
    pub fn size(&self) -> usize {
        self.size
    }
    /// Number of rays traced.
    #[must_use]
    pub fn rays(&self) -> u64 {
        self.rays
    }
    /// Raw weights (units of `2⁻³²` ray), row-major in z then x.
    #[must_use]
    pub fn weights(&self) -> &[u64] {
        &self.weights
    }
    /// Sum of all weights: exactly `rays · 2³²` (energy conservation).
    #[must_use]
    pub fn total_weight(&self) -> u128 {
        self.weights.iter().map(|&w| u128::from(w)).sum()
    }
    /// Irradiance relative to a flat surface, `weight · R² / (rays · 2³²)` per texel,
    /// row-major in z then x.
    #[must_use]
    pub fn irradiance(&self) -> &[f32] {
        &self.irradiance
    }
    /// A map from its raw weights (`size²` of them) and ray count.
    fn from_weights(size: usize, rays: u64, weights: Vec<u64>) -> Self {
        let scale = (size * size) as f64 / (rays.max(1) as f64 * 4_294_967_296.0);
        let irradiance = weights.iter().map(|&w| (w as f64 * scale) as f32).collect();
        LightMap {
            size,
            rays,
            weights,
            irradiance,
        }
    }
    /// Relative irradiance at floor point `(x, z)` of a tile of side `size`: bilinear between
    /// texel centres `((i + ½) L/R)`, periodic.
    #[must_use]
    pub fn sample(&self, x: f32, z: f32, size: f32) -> f32 {
        let irradiance = &self.irradiance;
        let r = self.size;
        let s = r as f32 / size;
        let (i0, i1, fx) = wrap_index(x * s - 0.5, r);
        let (j0, j1, fz) = wrap_index(z * s - 0.5, r);
        let a = irradiance[j0 * r + i0];
        let b = irradiance[j0 * r + i1];
        let c = irradiance[j1 * r + i0];
        let d = irradiance[j1 * r + i1];
        let top = a + (b - a) * fx;
        let bot = c + (d - c) * fx;
        top + (bot - top) * fz
    }
}

/// Two numbers in `[0, 1)` from a hash of `(seed, i, j, k)`: one SplitMix64 finaliser of the
/// packed indices, keyed by a mix of the seed and the stream `k`.
#[inline(always)]
fn unit_hash(seed: u32, i: usize, j: usize, k: u64) -> (f32, f32) {
    let key = mix64(u64::from(seed) << 8 ^ k);
    let h = mix64(key ^ ((i as u64) << 32 | (j as u64 & 0xffff_ffff)));
    (
        (h >> 40) as f32 / 16_777_216.0,
        ((h >> 8) & 0xff_ffff) as f32 / 16_777_216.0,
    )
}

/// Refracts unit `d` at unit normal `n` (pointing to the incident side) with relative index
/// `eta = n₁/n₂`; `None` on total internal reflection.
#[inline(always)]
#[must_use]
pub fn refract(d: [f32; 3], n: [f32; 3], eta: f32) -> Option<[f32; 3]> {
    let c1 = -(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
    let k = 1.0 - eta * eta * (1.0 - c1 * c1);
    if k < 0.0 {
        return None;
    }
    let b = eta * c1 - k.sqrt();
    Some([
        eta * d[0] + b * n[0],
        eta * d[1] + b * n[1],
        eta * d[2] + b * n[2],
    ])
}

/// Traces one light ray entering at mean-plane point `(x0, z0)`; returns its floor landing
/// point `(x, z)`.
#[inline(always)]
fn land(s: &WaterSurface, p: &Precomp, x0: f32, z0: f32) -> (f32, f32) {
    let (mut x, mut z) = (x0, z0);
    if p.oblique {
        // One fixed-point step; its error, about |k|²·|∇h|·|h|, is ~1e-4 of a texel for
        // the default waves.
        let h = s.height(x, z);
        x = x0 + h * p.kx;
        z = z0 + h * p.kz;
    }
    let [h, hx, hz] = s.sample(x, z);
    let inv = 1.0 / (hx * hx + 1.0 + hz * hz).sqrt();
    let n = [-hx * inv, inv, -hz * inv];
    let d = p.d;
    let c1 = -(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
    let mut t = d;
    if c1 > 0.0 {
        if let Some(r) = refract(d, n, p.eta) {
            t = r;
        }
    }
    if t[1].is_nan() || t[1] >= -1e-4 {
        t = d;
    }
    let sdist = (h + p.depth) / -t[1];
    (x + sdist * t[0], z + sdist * t[2])
}

struct Precomp {
    d: [f32; 3],
    kx: f32,
    kz: f32,
    oblique: bool,
    eta: f32,
    depth: f32,
}

/// Splats landing points into a map, holding the weights of the last texel quad in
/// registers: consecutive rays of a row mostly land in the same quad, so most splats touch
/// no memory (and do not wait on the previous splat's store). Integer sums make the result
/// identical to splatting each ray directly.
struct Splatter<'a> {
    map: &'a mut [u64],
    r: usize,
    scale: f32,
    cells: [usize; 4],
    w: [u64; 4],
}

impl<'a> Splatter<'a> {
    fn new(map: &'a mut [u64], r: usize, scale: f32) -> Self {
        Splatter {
            map,
            r,
            scale,
            cells: [usize::MAX; 4],
            w: [0; 4],
        }
    }

    #[inline(always)]
    fn add(&mut self, x: f32, z: f32) {
        let r = self.r;
        let (i0, i1, fx) = wrap_index(x * self.scale - 0.5, r);
        let (j0, j1, fz) = wrap_index(z * self.scale - 0.5, r);
        let wx1 = u64::from(((fx * 65536.0) as u32).min(65536));
        let wz1 = u64::from(((fz * 65536.0) as u32).min(65536));
        let (wx0, wz0) = (65536 - wx1, 65536 - wz1);
        let c0 = j0 * r + i0;
        if c0 != self.cells[0] {
            self.flush();
            self.cells = [c0, j0 * r + i1, j1 * r + i0, j1 * r + i1];
        }
        self.w[0] += wx0 * wz0;
        self.w[1] += wx1 * wz0;
        self.w[2] += wx0 * wz1;
        self.w[3] += wx1 * wz1;
    }

    fn flush(&mut self) {
        if self.cells[0] != usize::MAX {
            for (c, w) in self.cells.iter().zip(&self.w) {
                self.map[*c] += w;
            }
        }
        self.cells = [usize::MAX; 4];
        self.w = [0; 4];
    }
}

/// Traces `rays_per_side²` light rays through `surface` and gathers them into a light map.
/// `progress` hears `(rows done, rows)` of the ray grid.
///
/// # Errors
/// [`CausticsError`] for an invalid parameter or when the worker pool cannot start.
pub fn trace_light_map(
    surface: &WaterSurface,
    p: &CausticsParams,
    progress: Option<Progress<'_>>,
) -> Result<LightMap, CausticsError> {
    p.validate()?;
    let d = p.unit_light();
    let pre = Precomp {
        d,
        kx: d[0] / d[1],
        kz: d[2] / d[1],
        oblique: d[0] != 0.0 || d[2] != 0.0,
        eta: 1.0 / p.ior,
        depth: p.depth,
    };
    let m = p.rays_per_side;
    let r = p.map_size;
    let l = p.pool_size;
    let cell = l / m as f32;
    let scale = r as f32 / l;
    let done = AtomicUsize::new(0);
    let work = || {
        // A few ray rows per job: enough jobs to balance, few enough partial maps.
        let min_len = (m / (4 * rayon::current_num_threads().max(1))).max(1);
        (0..m)
            .into_par_iter()
            .with_min_len(min_len)
            .fold(
                || vec![0u64; r * r],
                |mut map, j| {
                    let start = |i: usize| match p.sampling {
                        RaySampling::Grid => ((i as f32 + 0.5) * cell, (j as f32 + 0.5) * cell),
                        RaySampling::Jittered => {
                            let (a, b) = unit_hash(p.seed, i, j, 1);
                            ((i as f32 + a) * cell, (j as f32 + b) * cell)
                        }
                        RaySampling::Random => {
                            let (a, b) = unit_hash(p.seed, i, j, 2);
                            (a * l, b * l)
                        }
                    };
                    // Two independent rays per iteration: their dependency chains interleave,
                    // which the CPU overlaps (the splat order does not matter: the sums are
                    // integers). Measured ≈ 20% less CPU time than one ray at a time; four
                    // at a time was slower.
                    let mut sp = Splatter::new(&mut map, r, scale);
                    let mut i = 0;
                    while i + 1 < m {
                        let (ax, az) = start(i);
                        let (bx, bz) = start(i + 1);
                        let (ax, az) = land(surface, &pre, ax, az);
                        let (bx, bz) = land(surface, &pre, bx, bz);
                        sp.add(ax, az);
                        sp.add(bx, bz);
                        i += 2;
                    }
                    if i < m {
                        let (x0, z0) = start(i);
                        let (x, z) = land(surface, &pre, x0, z0);
                        sp.add(x, z);
                    }
                    sp.flush();
                    let k = done.fetch_add(1, Ordering::Relaxed) + 1;
                    if let Some(cb) = progress {
                        cb(k, m);
                    }
                    map
                },
            )
            .reduce(
                || vec![0u64; r * r],
                |mut a, b| {
                    for (x, y) in a.iter_mut().zip(&b) {
                        *x += *y;
                    }
                    a
                },
            )
    };
    let weights = if p.threads == 0 {
        work()
    } else {
        rayon::ThreadPoolBuilder::new()
            .num_threads(p.threads)
            .build()
            .map_err(|e| CausticsError::ThreadPool(e.to_string()))?
            .install(work)
    };
    Ok(LightMap::from_weights(r, (m * m) as u64, weights))
}

/// The view of the pool for [`render_caustics`].
#[derive(Clone, Debug, PartialEq)]
pub struct CausticsView {
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// `n` for `n²` stratified samples per pixel.
    pub samples_per_axis: usize,
    /// Camera height above the mean water level. Default 2.2.
    pub camera_height: f32,
    /// Horizontal offset of the camera from the tile centre along +z (a slight oblique
    /// view). Default 0.6.
    pub camera_offset: f32,
    /// Vertical field of view (degrees). Default 55.
    pub fov_deg: f32,
    /// Sun colour (linear RGB) multiplying the light map. Default `(0.8, 0.78, 0.72)`.
    pub sun: [f32; 3],
    /// Ambient light on the floor. Default `(0.12, 0.16, 0.2)`.
    pub ambient: [f32; 3],
    /// Sky colour seen in reflections. Default `(0.55, 0.7, 0.9)`.
    pub sky: [f32; 3],
    /// Absorption coefficient `σ` of the water per unit length. Default `(0.45, 0.12, 0.08)`.
    pub absorption: [f32; 3],
    /// Floor tiles per tile side. Default 8.
    pub floor_tiles: usize,
}

impl Default for CausticsView {
    fn default() -> Self {
        CausticsView {
            width: 512,
            height: 512,
            samples_per_axis: 2,
            camera_height: 2.2,
            camera_offset: 0.6,
            fov_deg: 55.0,
            sun: [0.8, 0.78, 0.72],
            ambient: [0.12, 0.16, 0.2],
            sky: [0.55, 0.7, 0.9],
            absorption: [0.45, 0.12, 0.08],
            floor_tiles: 8,
        }
    }
}

/// Floor albedo: square tiles with grout lines of 6% of a tile.
fn floor_albedo(x: f32, z: f32, l: f32, tiles: usize) -> [f32; 3] {
    let t = tiles.max(1) as f32 / l;
    let (u, v) = (x * t, z * t);
    let (fu, fv) = (u - u.floor(), v - v.floor());
    let grout = |f: f32| !(0.03..0.97).contains(&f);
    if grout(fu) || grout(fv) {
        [0.35, 0.38, 0.4]
    } else {
        // A faint per-tile shade from a hash of the tile.
        let (a, _) = unit_hash(3, u.floor() as i64 as usize, v.floor() as i64 as usize, 9);
        let k = 0.9 + 0.1 * a;
        [0.62 * k, 0.8 * k, 0.85 * k]
    }
}

/// Ray-traces the view of the pool: the camera looks down through the refracting surface at
/// the floor lit by `map`. Output: linear RGB, top row first (coverage 1 everywhere).
///
/// # Errors
/// [`CausticsError`] for a bad parameter or view size, or when the worker pool cannot start.
pub fn render_caustics(
    surface: &WaterSurface,
    map: &LightMap,
    p: &CausticsParams,
    view: &CausticsView,
) -> Result<Image, CausticsError> {
    p.validate()?;
    let (w, h) = (view.width, view.height);
    if w == 0 || h == 0 || w.saturating_mul(h) > 1 << 26 {
        return Err(bad("width", format!("image size {w} × {h} is not allowed")));
    }
    if !(1..=64).contains(&view.samples_per_axis) {
        return Err(bad(
            "samples_per_axis",
            format!("must lie in 1..=64, got {}", view.samples_per_axis),
        ));
    }
    let l = p.pool_size;
    let eta = 1.0 / p.ior;
    let r0 = (1.0 - p.ior) / (1.0 + p.ior);
    let f0 = r0 * r0;
    let eye = [0.5 * l, view.camera_height, 0.5 * l + view.camera_offset];
    let target = [0.5 * l, -p.depth, 0.5 * l];
    let fwd = norm3(sub3(target, eye));
    let right = norm3(cross3(fwd, [0.0, 1.0, 0.0]).map(|v| if v.is_nan() { 0.0 } else { v }));
    let right = if dot3(right, right) > 0.0 {
        right
    } else {
        [1.0, 0.0, 0.0]
    };
    let up = cross3(right, fwd);
    let tan = libm::tanf(view.fov_deg.to_radians() * 0.5);
    let aspect = w as f32 / h as f32;
    let n = view.samples_per_axis;
    let shade = |d: [f32; 3]| -> [f32; 3] {
        if d[1].is_nan() || d[1] >= 0.0 {
            return view.sky;
        }
        // Surface hit: s with eye_y + s d_y = h(x(s), z(s)), from the mean plane.
        let mut s = -eye[1] / d[1];
        for _ in 0..3 {
            let hh = surface.height(eye[0] + s * d[0], eye[2] + s * d[2]);
            s = (hh - eye[1]) / d[1];
        }
        let px = eye[0] + s * d[0];
        let pz = eye[2] + s * d[2];
        let [hh, hx, hz] = surface.sample(px, pz);
        let nn = norm3([-hx, 1.0, -hz]);
        let cos = (-dot3(d, nn)).clamp(0.0, 1.0);
        // Schlick's (1 − cos)⁵ by products (x·x⁴), plain IEEE operations.
        let x = 1.0 - cos;
        let x2 = x * x;
        let fresnel = f0 + (1.0 - f0) * (x * (x2 * x2));
        let t = refract(d, nn, eta).filter(|t| t[1] < -1e-4).unwrap_or(d);
        let sd = (hh + p.depth) / -t[1];
        let fx = px + sd * t[0];
        let fz = pz + sd * t[2];
        let e = map.sample(fx, fz, l);
        let alb = floor_albedo(fx, fz, l, view.floor_tiles);
        // Path in water: down to the floor (the light's own path is inside the map).
        core::array::from_fn(|k| {
            let floor = alb[k] * (view.ambient[k] + view.sun[k] * e);
            let trans = libm::expf(-view.absorption[k] * sd);
            fresnel * view.sky[k] + (1.0 - fresnel) * trans * floor
        })
    };
    let work = || -> Vec<f32> {
        (0..h)
            .into_par_iter()
            .flat_map_iter(|y| {
                let mut row = Vec::with_capacity(3 * w);
                for x in 0..w {
                    let mut acc = [0.0f32; 3];
                    for sy in 0..n {
                        for sx in 0..n {
                            let (jx, jy) = if n == 1 {
                                (0.5, 0.5)
                            } else {
                                unit_hash(p.seed, x, y, (sy * n + sx) as u64 + 100)
                            };
                            let fxp = x as f32 + (sx as f32 + jx) / n as f32;
                            let fyp = y as f32 + (sy as f32 + jy) / n as f32;
                            let nx = (2.0 * fxp / w as f32 - 1.0) * tan * aspect;
                            let ny = (1.0 - 2.0 * fyp / h as f32) * tan;
                            let d = norm3(core::array::from_fn(|k| {
                                fwd[k] + nx * right[k] + ny * up[k]
                            }));
                            let c = shade(d);
                            for k in 0..3 {
                                acc[k] += c[k];
                            }
                        }
                    }
                    let inv = 1.0 / (n * n) as f32;
                    row.extend(acc.map(|v| v * inv));
                }
                row
            })
            .collect()
    };
    let rgb = if p.threads == 0 {
        work()
    } else {
        rayon::ThreadPoolBuilder::new()
            .num_threads(p.threads)
            .build()
            .map_err(|e| CausticsError::ThreadPool(e.to_string()))?
            .install(work)
    };
    Ok(Image {
        width: w,
        height: h,
        rgb,
        coverage: vec![1.0; w * h],
    })
}

/// The whole pipeline: surface at `p.time`, light map, final view.
///
/// # Errors
/// As [`trace_light_map`] and [`render_caustics`].
pub fn caustics(
    p: &CausticsParams,
    view: &CausticsView,
    progress: Option<Progress<'_>>,
) -> Result<(LightMap, Image), CausticsError> {
    p.validate()?;
    let surface = WaterSurface::new(p);
    let map = trace_light_map(&surface, p, progress)?;
    let img = render_caustics(&surface, &map, p, view)?;
    Ok((map, img))
}

fn sub3(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot3(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross3(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm3(a: [f32; 3]) -> [f32; 3] {
    let l = dot3(a, a).sqrt();
    if l > 0.0 {
        a.map(|v| v / l)
    } else {
        a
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
    fn bspline_weights_partition_unity() {
        for k in 0..=10 {
            let (w, d) = bspline(k as f32 / 10.0);
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
            assert!(d.iter().sum::<f32>().abs() < 1e-6);
        }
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
