//! The light rays: refracted at the water surface, landed on the pool floor and splatted
//! with integer weights into a periodic light map.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use super::{periodic_cell, unit_hash, CausticsError, CausticsParams, RaySampling, WaterSurface};
use crate::render::{with_threads, Progress};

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
        let (i0, i1, fx) = periodic_cell(x * s - 0.5, r);
        let (j0, j1, fz) = periodic_cell(z * s - 0.5, r);
        let a = irradiance[j0 * r + i0];
        let b = irradiance[j0 * r + i1];
        let c = irradiance[j1 * r + i0];
        let d = irradiance[j1 * r + i1];
        let top = a + (b - a) * fx;
        let bot = c + (d - c) * fx;
        top + (bot - top) * fz
    }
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
        let (i0, i1, fx) = periodic_cell(x * self.scale - 0.5, r);
        let (j0, j1, fz) = periodic_cell(z * self.scale - 0.5, r);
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
    let weights = with_threads(p.threads, work).map_err(CausticsError::ThreadPool)?;
    Ok(LightMap::from_weights(r, (m * m) as u64, weights))
}
