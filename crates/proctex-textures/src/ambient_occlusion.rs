//! Ambient occlusion of a height table by horizon search.
//!
//! For each texel `p` and each of `N` evenly spaced azimuths `φₖ = 2πk/N`, march `M` steps
//! of `Δ = R/M` texels along `dₖ = (cos φₖ, sin φₖ)` and keep the largest elevation of the
//! height field seen from `p`:
//!
//! ```text
//! tₖ = max(0, maxₘ s·(h(p + m·Δ·dₖ) − h(p)) / (m·Δ))      (tan of the horizon angle θₖ)
//! AO(p) = (1/N) Σₖ cos²θₖ = (1/N) Σₖ 1 / (1 + tₖ²)
//! ```
//!
//! `cos²θ` is the cosine-weighted share of one azimuthal slice of the hemisphere above the
//! horizon: with the elevation `ε`, `∫_θ^{π/2} sin ε cos ε dε / ∫_0^{π/2} sin ε cos ε dε =
//! 1 − sin²θ`. This is the horizon-based ambient occlusion of Bavoil, Sainz and Dimitrov,
//! "Image-space horizon-based ambient occlusion" (SIGGRAPH 2008 talks), with the cosine
//! weighting of Timonen and Westerholm, "Scalable height field self-shadowing"
//! (Eurographics 2010), taken about the flat normal `+Z`. A flat field gives 1; a texel at
//! the bottom of a pit with walls at 45° on every side gives ½.
//!
//! Heights are read bilinearly through the table's wrap mode (repeat for a tileable bake:
//! the map is seamless). `s` is the height of one table unit in texel spacings, as in
//! [`crate::normal_map`]. The result is the same for any thread count: each texel is
//! computed on its own, in a fixed order.

use proctex_tables::{Table, WrapMode};
use rayon::prelude::*;

/// Options of [`ambient_occlusion`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoOptions {
    /// Strength `s`: height units per texel spacing.
    pub strength: f32,
    /// Search radius `R` in texels (at least one step of one texel is taken).
    pub radius: f32,
    /// Azimuths `N` (at least 1).
    pub directions: usize,
    /// Steps `M` per azimuth (at least 1).
    pub steps: usize,
    /// How heights read past the edges.
    pub wrap: WrapMode,
}

impl Default for AoOptions {
    fn default() -> Self {
        AoOptions {
            strength: 1.0,
            radius: 16.0,
            directions: 16,
            steps: 16,
            wrap: WrapMode::REPEAT,
        }
    }
}

/// The ambient occlusion of channel 0 of `height` (see the module doc): a 1-channel table
/// of the same size with values in `[0, 1]`, 1 where nothing rises above the horizon.
///
/// ```
/// use proctex_tables::Table;
/// use proctex_textures::ambient_occlusion::{ambient_occlusion, AoOptions};
/// let flat = Table::filled(8, 8, 1, 0.4).unwrap();
/// let ao = ambient_occlusion(&flat, &AoOptions::default());
/// assert!(ao.data().iter().all(|&v| v == 1.0));
/// ```
#[must_use]
pub fn ambient_occlusion(height: &Table, opt: &AoOptions) -> Table {
    let (w, h) = (height.width(), height.height());
    let s = if opt.strength.is_finite() {
        opt.strength
    } else {
        0.0
    };
    let n = opt.directions.max(1);
    let m = opt.steps.max(1);
    let radius = if opt.radius.is_finite() {
        opt.radius.max(1.0)
    } else {
        1.0
    };
    let step = radius / m as f32;
    // Every texel looks along the same offsets, so the integer part and the bilinear weights
    // of each (azimuth, step) sample are computed once: `(di, dj, fx, fy, 1/r)`.
    let taps: Vec<(i64, i64, f32, f32, f32)> = (0..n)
        .flat_map(|k| {
            let a = 2.0 * core::f64::consts::PI * k as f64 / n as f64;
            let d = [libm::cos(a) as f32, libm::sin(a) as f32];
            (1..=m).map(move |s| {
                let r = s as f32 * step;
                let (x, y) = (r * d[0], r * d[1]);
                let (x0, y0) = (x.floor(), y.floor());
                (x0 as i64, y0 as i64, x - x0, y - y0, 1.0 / r)
            })
        })
        .collect();
    // The heights with a border of `pad` texels filled through the wrap, `j` from the bottom,
    // so the inner loop reads without wrapping.
    let pad = radius.ceil() as usize + 2;
    let (pw, ph) = (w + 2 * pad, h + 2 * pad);
    let data = height.data();
    let mut padded = vec![0.0f32; pw * ph];
    for jp in 0..ph {
        let j = opt.wrap.v.index(jp as i64 - pad as i64, h);
        for ip in 0..pw {
            let i = opt.wrap.u.index(ip as i64 - pad as i64, w);
            padded[jp * pw + ip] = data[height.offset(i, j)];
        }
    }
    let mut out = vec![0.0f32; w * h];
    out.par_chunks_mut(w).enumerate().for_each(|(row, line)| {
        let j = h - 1 - row;
        for (i, o) in line.iter_mut().enumerate() {
            let at = |di: i64, dj: i64| {
                let ip = (i + pad) as i64 + di;
                let jp = (j + pad) as i64 + dj;
                padded[jp as usize * pw + ip as usize]
            };
            let h0 = at(0, 0);
            let mut sum = 0.0f32;
            for taps in taps.chunks_exact(m) {
                let mut t = 0.0f32;
                for &(di, dj, fx, fy, inv_r) in taps {
                    let a = at(di, dj) + fx * (at(di + 1, dj) - at(di, dj));
                    let b = at(di, dj + 1) + fx * (at(di + 1, dj + 1) - at(di, dj + 1));
                    let hq = a + fy * (b - a);
                    t = t.max(s * (hq - h0) * inv_r);
                }
                sum += 1.0 / (1.0 + t * t);
            }
            *o = sum / n as f32;
        }
    });
    Table::new(w, h, 1, out).unwrap_or_else(|_| height.clone())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proctex_tables::Wrap;

    #[test]
    fn a_pit_with_45_degree_walls_gives_one_half() {
        // h = |i − 8| + |j − 8| rises at 1 per texel along the axes; with s = 1 and a
        // radius inside the pit, the horizon along any direction d has
        // tan θ = |cos φ| + |sin φ|, so AO = mean 1/(1 + (|cos φ| + |sin φ|)²) < 1/2.
        // Along the axes alone (N = 4) every tan θ is 1: exactly 1/2.
        let t = Table::from_texels(17, 17, 1, |i, j, o| {
            o[0] = (i as f32 - 8.0).abs() + (j as f32 - 8.0).abs();
        })
        .unwrap();
        let opt = AoOptions {
            strength: 1.0,
            radius: 4.0,
            directions: 4,
            steps: 4,
            wrap: WrapMode::both(Wrap::Clamp),
        };
        let ao = ambient_occlusion(&t, &opt);
        assert!((ao.texel(8, 8)[0] - 0.5).abs() < 1e-6);
        // On a ridge-free slope the uphill side alone occludes: less than 1, more than 1/2.
        let v = ao.texel(8, 12)[0];
        assert!(v > 0.5 && v < 1.0, "{v}");
    }

    #[test]
    fn any_thread_count_gives_the_same_bits() {
        let t = Table::from_texels(33, 20, 1, |i, j, o| {
            o[0] = libm::sinf(i as f32 * 0.7) * libm::cosf(j as f32 * 0.3);
        })
        .unwrap();
        let opt = AoOptions {
            strength: 3.0,
            ..AoOptions::default()
        };
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| ambient_occlusion(&t, &opt));
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| ambient_occlusion(&t, &opt));
        assert_eq!(one, two);
        assert!(one.data().iter().all(|&v| (0.0..=1.0).contains(&v)));
    }
}
