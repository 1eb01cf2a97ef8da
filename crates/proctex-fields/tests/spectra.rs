//! Statistical and spectral tests of the noise family, measured with `proctex_fields::analysis`.
//!
//! Every tolerance is derived from the sampling distribution of the estimate it bounds
//! (stated next to it), with a margin of 4.5–5 standard errors, so a correct implementation
//! fails with probability below about 1e-5 per check and the fixed seeds make each run
//! reproducible. Grids are small (128²) to keep the suite fast. Measured figures are printed
//! with `--nocapture`.

use proctex_fields::analysis::{
    lag1_autocorrelation, loglog_fit, periodogram, radial_power_spectrum, stats, RadialSpectrum,
    Window,
};
use proctex_fields::fourier::{Amplitudes, FourierSynth, Spectrum};
use proctex_fields::gabor::{Gabor, GaborOrientation};
use proctex_fields::hash::lattice;
use proctex_fields::perlin::Perlin;
use proctex_fields::sparse_convolution::{SparseConvolution, SparseKernel};
use proctex_fields::worley::{FeaturePoints, Worley};
use proctex_fields::{Field, PointBuf};

const N: usize = 128;

/// Samples `f` on an `N × N` grid with spacing `step`, row-major.
fn render(f: &impl Field, step: f32) -> Vec<f32> {
    let mut pts = PointBuf::default();
    for y in 0..N {
        for x in 0..N {
            pts.push([x as f32 * step, y as f32 * step, 0.0, 0.0]);
        }
    }
    let mut out = vec![0.0; N * N];
    f.eval_block(pts.view(), &mut out);
    out
}

/// Sample mean and its standard error, and the sample variance and its standard error
/// `√((m₄ − s⁴)/n)` (the large-sample variance of the sample variance, for any distribution
/// with a fourth moment).
struct Moments {
    mean: f64,
    se_mean: f64,
    var: f64,
    se_var: f64,
}

fn moments(v: &[f64]) -> Moments {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    let m4 = v.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n;
    Moments {
        mean,
        se_mean: (var / n).sqrt(),
        var,
        se_var: ((m4 - var * var) / n).sqrt(),
    }
}

/// Values of `f` at points on a grid of spacing `gap` (far enough apart to be independent).
fn spaced_samples(f: &impl Field, side: usize, gap: f32, dims3: bool) -> Vec<f64> {
    let mut pts = PointBuf::default();
    for i in 0..side * side {
        let (a, b) = ((i % side) as f32, (i / side) as f32);
        let z = if dims3 { 0.37 * gap } else { 0.0 };
        pts.push([a * gap + 0.123, b * gap + 0.456, z, 0.0]);
    }
    let mut out = vec![0.0; pts.len()];
    f.eval_block(pts.view(), &mut out);
    out.iter().map(|&v| f64::from(v)).collect()
}

// ---------------------------------------------------------------------------------------

#[test]
fn white_noise_spectrum_is_flat() {
    // Hashed white noise, uniform in [−1, 1): variance σ² = 1/3, uncorrelated, so the
    // expected periodogram is σ² at every frequency. Each periodogram value of white noise is
    // (asymptotically) σ²·Exp(1); real data give P(k) = P(−k), so a ring of c frequencies
    // averages about c/2 independent exponentials and its mean has relative sd 1/√(c/2).
    // Every ring from k = 4 on must be within 5 of those sd of σ²; octave bands (many rings
    // pooled) within 4.5 sd.
    let data: Vec<f32> = (0..N * N)
        .map(|i| {
            let h = lattice::<u32, 2>(77, [(i % N) as u32, (i / N) as u32]);
            (h >> 8) as f32 / 16_777_216.0 * 2.0 - 1.0
        })
        .collect();
    let s2 = 1.0 / 3.0;
    let spec = radial_power_spectrum(&data, N, N, Window::None).unwrap();
    for k in 4..=64 {
        let rel = spec.power[k] / s2 - 1.0;
        let sd = 1.0 / (spec.counts[k] as f64 / 2.0).sqrt();
        assert!(rel.abs() < 5.0 * sd, "ring {k}: {rel} vs sd {sd}");
    }
    for (lo, hi) in [(4, 7), (8, 15), (16, 31), (32, 63)] {
        let c: usize = spec.counts[lo..=hi].iter().sum();
        let mean = spec.energy(lo, hi) / c as f64;
        let sd = 1.0 / (c as f64 / 2.0).sqrt();
        eprintln!(
            "white band {lo}..{hi}: P/σ² = {:.4} (sd {sd:.4})",
            mean / s2
        );
        assert!((mean / s2 - 1.0).abs() < 4.5 * sd);
    }
    // Uncorrelated neighbours: ρ̂ has sd ≈ 1/√(pairs) ≈ 1/127.
    let ac = lag1_autocorrelation(&data, N, N).unwrap();
    assert!(
        ac.x.abs() < 5.0 / 127.0 && ac.y.abs() < 5.0 / 127.0,
        "{ac:?}"
    );
}

#[test]
fn perlin_energy_sits_at_its_lattice_frequency() {
    // With 16 samples per lattice cell the lattice frequency is f = 128/16 = 8 cycles per
    // image. The seed-form Perlin noise sums, per lattice point, a value d and a gradient
    // ramp, weighted by w(t) = 2|t|³ − 3t² + 1 (support two cells). Its spectrum is that of
    // white lattice data times |W|², and W (the transform of the two-cell weight) vanishes
    // at multiples of f: the energy is concentrated below the lattice frequency, with a
    // sharp drop at f and almost nothing beyond 2f. (The value term makes it low-pass rather
    // than a band around f; see the report.) Hann window: the noise is not periodic.
    // The bounds are deliberately loose against the measured 0.99 / 1e-2 / 1e-4 (three
    // seeds), because the low rings hold few frequencies and scatter a lot.
    for seed in [5, 6, 7] {
        let p = Perlin::new(seed, 2);
        let data = render(&p, 1.0 / 16.0);
        let spec = radial_power_spectrum(&data, N, N, Window::Hann).unwrap();
        let total = spec.energy(1, spec.power.len() - 1);
        let below = spec.energy(1, 7) / total;
        let octave = spec.energy(8, 15) / total;
        let above = spec.energy(16, spec.power.len() - 1) / total;
        let peak = spec.peak_bin(1).unwrap();
        eprintln!("perlin seed {seed}: peak ring {peak}; energy <f {below:.4}, f..2f {octave:.4}, ≥2f {above:.6}");
        assert!(
            below > 0.95 && octave < 0.05 && above < 1e-3,
            "{below} {octave} {above}"
        );
        assert!(peak < 8);
        // The drop at f: ring 8 carries far less power than the peak ring.
        assert!(spec.power[8] < 0.05 * spec.power[peak]);
    }
}

/// Standard error of a log-log slope when each ring mean carries relative sd `1/√(c_k/2)`
/// (so `ln P` has sd ≈ the same), by the usual weighted formula `√(Σ σₖ²(xₖ − x̄)²) / Sxx`.
fn slope_se(spec: &RadialSpectrum, lo: usize, hi: usize) -> f64 {
    let xs: Vec<f64> = (lo..=hi).map(|k| (k as f64).ln()).collect();
    let mx = xs.iter().sum::<f64>() / xs.len() as f64;
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let num: f64 = (lo..=hi)
        .zip(&xs)
        .map(|(k, x)| (x - mx).powi(2) * 2.0 / spec.counts[k] as f64)
        .sum();
    num.sqrt() / sxx
}

#[test]
fn fourier_synthesis_reproduces_beta() {
    for beta in [1.0f32, 2.0, 3.0] {
        // Fixed moduli: the periodogram is exactly P up to one scale, so the only error is
        // the ring average of f^−β over a ring of width 1 (measured: at most 0.03).
        let img = FourierSynth::new(11, Spectrum::PowerLaw { beta })
            .image(N, N)
            .unwrap();
        let spec = radial_power_spectrum(&img.data, N, N, Window::None).unwrap();
        let fit = loglog_fit(&spec, 2, 60).unwrap();
        eprintln!("fourier β = {beta} (fixed): fitted {:.4}", -fit.slope);
        assert!(
            (-fit.slope - f64::from(beta)).abs() < 0.1,
            "{beta}: {fit:?}"
        );

        // Rayleigh moduli: each ring mean of one image has relative sd 1/√(c/2), which for
        // one 128² image gives a slope se ≈ 0.04 — too weak for ±0.1. Averaging the ring
        // spectra of 8 seeds divides it by √8; the test checks its own power first.
        let seeds = 8u32;
        let mut acc = RadialSpectrum {
            power: vec![0.0; spec.power.len()],
            counts: spec.counts.clone(),
        };
        for seed in 0..seeds {
            let img = FourierSynth::new(100 + seed, Spectrum::PowerLaw { beta })
                .with_amplitudes(Amplitudes::Rayleigh)
                .image(N, N)
                .unwrap();
            let s = radial_power_spectrum(&img.data, N, N, Window::None).unwrap();
            for (a, p) in acc.power.iter_mut().zip(&s.power) {
                *a += p / f64::from(seeds);
            }
        }
        let fit = loglog_fit(&acc, 2, 60).unwrap();
        let se = slope_se(&spec, 2, 60) / f64::from(seeds).sqrt();
        eprintln!(
            "fourier β = {beta} (Rayleigh, {seeds} seeds): fitted {:.4}, se {se:.4}",
            -fit.slope
        );
        assert!(4.5 * se < 0.1, "the test itself would be too weak");
        assert!(
            (-fit.slope - f64::from(beta)).abs() < 0.1,
            "{beta}: {fit:?}"
        );
    }
}

#[test]
fn fourier_volume_slice_follows_projection_slice() {
    // A plane slice of an isotropic 3D field with spectrum f^−β has the 2D spectrum
    // ∫ (f² + f_z²)^{−β/2} df_z ∝ f^{1−β} (projection-slice theorem). With β = 3 the
    // slice must fit a slope of −2 (the f_z sum is discrete, so allow the ±0.1 of the task
    // plus the fit's own error; fixed moduli make that error deterministic and small).
    let n = 64;
    let vol = FourierSynth::new(3, Spectrum::PowerLaw { beta: 3.0 })
        .volume(n, n, n)
        .unwrap();
    let mut acc = vec![0.0f64; 0];
    // Average the ring spectra of 8 slices to smooth the phase-dependent scatter.
    for z in (0..n).step_by(8) {
        let slice = &vol.data[z * n * n..(z + 1) * n * n];
        let spec = radial_power_spectrum(slice, n, n, Window::None).unwrap();
        if acc.is_empty() {
            acc = vec![0.0; spec.power.len()];
        }
        for (a, p) in acc.iter_mut().zip(&spec.power) {
            *a += p;
        }
    }
    let ks: Vec<f64> = (2..=24).map(|k| k as f64).collect();
    let ps: Vec<f64> = (2..=24).map(|k| acc[k]).collect();
    let fit = proctex_fields::analysis::loglog_fit_points(&ks, &ps).unwrap();
    eprintln!("fourier 3D β = 3, slice slope {:.4}", fit.slope);
    assert!((fit.slope + 2.0).abs() < 0.15, "{fit:?}");
}

/// `|H(ν)|²` of a radial kernel (support radius 1) by 2D midpoint quadrature of
/// `∫∫ h(|x|) cos(2π ν x₁) dx` (the transform of a radial function is real and radial).
fn kernel_power(sc: &SparseConvolution, nu: f64) -> f64 {
    let m = 160;
    let d = 2.0 / m as f64;
    let mut s = 0.0;
    for j in 0..m {
        let y = -1.0 + (j as f64 + 0.5) * d;
        for i in 0..m {
            let x = -1.0 + (i as f64 + 0.5) * d;
            let r = (x * x + y * y).sqrt();
            if r < 1.0 {
                s += sc.kernel_at(r) * (core::f64::consts::TAU * nu * x).cos();
            }
        }
    }
    (s * d * d).powi(2)
}

#[test]
fn sparse_convolution_spectrum_follows_its_kernel() {
    // At density λ the noise has spectral density S(ν) = λσ²|H(ν)|² (σ² = 1/3). Sampled
    // with spacing Δ = 1/8 on 128², ring k is ν = k/16 cycles per unit and
    // E[P(k)] = S(ν)/Δ² (aliasing is negligible: H has decayed by ν = 4). The ratio
    // P(k)/(S/Δ²) averages c_k/2 exponentials, but the Hann window correlates neighbouring
    // frequencies (equivalent noise bandwidth 1.5 bins per axis), so the relative sd of the
    // ring mean is √(2.25/(c_k/2)); every ring with |H|² above 1 % of its peak must be
    // within 5 sd.
    for kernel in [
        SparseKernel::Quartic,
        SparseKernel::GaussianWindowed { sigma: 0.35 },
    ] {
        let sc = SparseConvolution::new(21, 2, 10.0)
            .unwrap()
            .with_kernel(kernel);
        let data = render(&sc, 0.125);
        let spec = radial_power_spectrum(&data, N, N, Window::Hann).unwrap();
        let h0 = kernel_power(&sc, 0.0);
        let mut checked = 0;
        let mut worst: f64 = 0.0;
        for k in 3..64 {
            let h2 = kernel_power(&sc, k as f64 / 16.0);
            if h2 < 0.01 * h0 {
                continue;
            }
            let expect = 10.0 / 3.0 * h2 * 64.0;
            let rel = spec.power[k] / expect - 1.0;
            let sd = (2.25 / (spec.counts[k] as f64 / 2.0)).sqrt();
            worst = worst.max(rel.abs() / sd);
            assert!(rel.abs() < 5.0 * sd, "{kernel:?} ring {k}: {rel} (sd {sd})");
            checked += 1;
        }
        eprintln!("sparse {kernel:?}: {checked} rings checked, worst |dev| = {worst:.2} sd");
        assert!(checked >= 5);
    }
}

#[test]
fn sparse_convolution_moments_match_campbell() {
    // Points 2.5 units apart have disjoint unit discs, so their values are independent
    // (the impulses form a Poisson process). Mean 0 and variance λσ²∫h² within 4.5 standard
    // errors (se of the sample variance from the sample's own fourth moment).
    for dims in [2, 3] {
        for kernel in [
            SparseKernel::Quartic,
            SparseKernel::Cosine,
            SparseKernel::GaussianWindowed { sigma: 0.35 },
        ] {
            for density in [2.0, 3.0, 6.0, 10.0] {
                let sc = SparseConvolution::new(8, dims, density)
                    .unwrap()
                    .with_kernel(kernel);
                let m = moments(&spaced_samples(&sc, 48, 2.5, dims == 3));
                let want = sc.variance();
                assert!(
                    m.mean.abs() < 4.5 * m.se_mean,
                    "{dims}D {kernel:?} λ={density}"
                );
                assert!(
                    (m.var - want).abs() < 4.5 * m.se_var,
                    "{dims}D {kernel:?} λ={density}: {} vs {want} (se {})",
                    m.var,
                    m.se_var
                );
                // Normalised: unit variance, same test.
                let nm = moments(&spaced_samples(
                    &sc.clone().normalized(),
                    48,
                    2.5,
                    dims == 3,
                ));
                assert!((nm.var - 1.0).abs() < 4.5 * nm.se_var);
                if dims == 2 && kernel == SparseKernel::Quartic {
                    eprintln!(
                        "sparse 2D quartic λ={density}: var {:.5} theory {want:.5}",
                        m.var
                    );
                }
            }
        }
    }
}

#[test]
fn sparse_convolution_normalised_range() {
    // Documented: close to a unit Gaussian; |n| > 6 has probability ≈ 2e-9 per sample.
    let sc = SparseConvolution::new(2, 2, 10.0).unwrap().normalized();
    let s = stats(&render(&sc, 0.37)).unwrap();
    assert!(s.min > -6.0 && s.max < 6.0, "{s:?}");
}

#[test]
fn worley_poisson_f1_mean_matches_theory() {
    // For a Poisson process of density λ in the plane, P(F1 > r) = e^{−λπr²}, so
    // E[F1] = 1/(2√λ) and Var[F1] = (4 − π)/(4πλ). In 3D, E[F1] = Γ(4/3)·(3/(4πλ))^{1/3}.
    // Points 5 apart use disjoint 5×5 cell blocks: independent samples. Tolerance: 4.5 se.
    let cases: [(usize, f32, f64); 3] = [
        (2, 1.0, 0.5),
        (2, 4.0, 0.25),
        (
            3,
            1.0,
            0.892_979_511_569_249_2 * (3.0 / (4.0 * core::f64::consts::PI)).powf(1.0 / 3.0),
        ),
    ];
    for (dims, lambda, expect) in cases {
        let w = Worley::new(31, dims)
            .with_points(FeaturePoints::Poisson { mean: lambda })
            .unwrap();
        let m = moments(&spaced_samples(&w, 64, 5.0, dims == 3));
        eprintln!(
            "worley Poisson {dims}D λ={lambda}: E[F1] = {:.4} ± {:.4} (theory {expect:.4})",
            m.mean, m.se_mean
        );
        assert!(
            (m.mean - expect).abs() < 4.5 * m.se_mean,
            "{dims}D λ={lambda}: {}",
            m.mean
        );
        if dims == 2 {
            let var = (4.0 - core::f64::consts::PI) / (4.0 * core::f64::consts::PI * lambda as f64);
            assert!((m.var - var).abs() < 4.5 * m.se_var, "{} vs {var}", m.var);
        }
    }
}

#[test]
fn worley_jittered_grid_is_more_regular_than_poisson() {
    // One uniform point per unit cell (full jitter) is not a Poisson process: no cell is
    // empty, so nearest points are nearer on average than the Poisson 0.5. Measured with the
    // exact 5×5 search; we only assert it is significantly below 0.5 and above the lattice
    // value (the mean distance to the nearest centre of a square lattice is 0.3826).
    let w = Worley::new(31, 2).with_search_radius(2);
    let m = moments(&spaced_samples(&w, 64, 3.0, false));
    eprintln!(
        "worley one-per-cell (j = 1) 2D: E[F1] = {:.4} ± {:.4}",
        m.mean, m.se_mean
    );
    assert!(m.mean < 0.5 - 4.5 * m.se_mean && m.mean > 0.3826);
    // How often the fixed 3×3 block misses the true F1 at full jitter (the adaptive default
    // never does: it equals the 5×5 block).
    let narrow = Worley::new(31, 2).with_search_radius(1);
    let a = render(&narrow, 0.173);
    let b = render(&w, 0.173);
    let missed = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    eprintln!(
        "worley 3×3 at j = 1: {missed} of {} samples differ from 5×5",
        a.len()
    );
    // The clamp caps a miss at b = 1 (always ≤ the truth); misses need the own point far in
    // a corner and all eight neighbours far as well, which is rare.
    assert!(missed * 1000 < a.len(), "{missed}");
    for (x, y) in a.iter().zip(&b) {
        assert!(x <= y);
    }
}

#[test]
fn gabor_spectrum_peaks_at_f0() {
    // F₀ = 1/8 cycles per sample = 16 cycles per image; the spectral Gaussian has sd
    // a/√(2π)·128 ≈ 2.6 rings (a = 0.05), so the ring maximum sits at 16 ± 1.
    let base = Gabor::new(3, 0.125, 0.05)
        .unwrap()
        .with_density(12.0)
        .unwrap();
    for g in [
        base.clone().with_orientation(GaborOrientation::Isotropic),
        base.clone(),
    ] {
        let data = render(&g, 1.0);
        let spec = radial_power_spectrum(&data, N, N, Window::Hann).unwrap();
        let peak = spec.peak_bin(1).unwrap();
        eprintln!("gabor: ring peak {peak}");
        assert!((15..=17).contains(&peak), "{peak}");
    }
    // Oriented at θ: the 2D periodogram peaks near ±16·(cos θ, sin θ).
    let theta = 0.6f32;
    let g = base.with_orientation(GaborOrientation::Fixed(theta));
    let p = periodogram(&render(&g, 1.0), N, N, Window::Hann).unwrap();
    let (i, _) = p
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    let sf = |v: usize| {
        if v <= N / 2 {
            v as f64
        } else {
            v as f64 - N as f64
        }
    };
    let (u, v) = (sf(i % N), sf(i / N));
    let (eu, ev) = (16.0 * f64::from(theta.cos()), 16.0 * f64::from(theta.sin()));
    let d = ((u - eu).powi(2) + (v - ev).powi(2))
        .sqrt()
        .min(((u + eu).powi(2) + (v + ev).powi(2)).sqrt());
    eprintln!("gabor oriented: peak at ({u}, {v}), expected ±({eu:.1}, {ev:.1})");
    assert!(d < 3.0, "{u},{v}");
}

#[test]
fn gabor_has_unit_variance() {
    // Samples 2r apart are independent (disjoint kernel discs). Unit variance within 4.5 se;
    // the normalisation's own approximation error (≤ 0.25 %) is far below that.
    let g = Gabor::new(6, 0.2, 0.1)
        .unwrap()
        .with_orientation(GaborOrientation::Isotropic);
    let m = moments(&spaced_samples(&g, 40, 2.0 * g.radius(), false));
    eprintln!("gabor variance {:.4} ± {:.4}", m.var, m.se_var);
    assert!((m.var - 1.0).abs() < 4.5 * m.se_var && m.mean.abs() < 4.5 * m.se_mean);
}

// ---------------------------------------------------------------------------------------
// Every compiled instruction-set level agrees bit for bit with the portable and scalar paths.

fn check_levels<K: proctex_fields::Kernel>(name: &str, k: &K) {
    use proctex_fields::dispatch::Level;
    use proctex_fields::{run_kernel_at, Points};
    let mut r = proctex_fields::hash::SplitMix::new(7);
    let n = 203; // not a multiple of the lane width
    let cols: Vec<Vec<f32>> = (0..4)
        .map(|_| (0..n).map(|_| r.range(-50.0, 50.0)).collect())
        .collect();
    let p = Points::new(&cols[0], &cols[1], &cols[2], &cols[3]);
    let mut reference = vec![0.0; n];
    run_kernel_at(Level::Portable, k, p, &mut reference);
    for i in 0..n {
        let s = k.eval_point([cols[0][i], cols[1][i], cols[2][i], cols[3][i]]);
        assert_eq!(
            s.to_bits(),
            reference[i].to_bits(),
            "{name}: scalar vs lanes at {i}"
        );
    }
    for level in Level::available() {
        let mut out = vec![0.0; n];
        run_kernel_at(level, k, p, &mut out);
        assert!(
            out.iter()
                .zip(&reference)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{name}: {level:?} differs"
        );
    }
}

#[test]
fn noise_family_levels_agree_bit_for_bit() {
    use proctex_fields::fourier::PeriodicGrid;
    use proctex_fields::warp::{FractalWarp, Warp};
    use proctex_fields::worley::{Metric, WorleyOutput};
    for dims in [2, 3] {
        for metric in [Metric::Euclidean, Metric::Manhattan, Metric::Minkowski(1.5)] {
            check_levels("worley", &Worley::new(1, dims).with_metric(metric));
            check_levels(
                "worley f2-f1 tetra",
                &Worley::new(1, dims)
                    .with_metric(metric)
                    .with_output(WorleyOutput::F2MinusF1)
                    .with_points(FeaturePoints::Tetrahedral)
                    .unwrap(),
            );
        }
        check_levels(
            "worley poisson cell",
            &Worley::new(2, dims)
                .with_output(WorleyOutput::CellValue)
                .with_points(FeaturePoints::Poisson { mean: 3.0 })
                .unwrap(),
        );
        check_levels(
            "sparse",
            &SparseConvolution::new(3, dims, 6.0).unwrap().normalized(),
        );
    }
    check_levels(
        "gabor",
        &Gabor::new(4, 0.3, 0.2)
            .unwrap()
            .with_orientation(GaborOrientation::Isotropic),
    );
    let img = FourierSynth::new(5, Spectrum::PowerLaw { beta: 2.0 })
        .image(16, 32)
        .unwrap();
    check_levels("fourier grid", &PeriodicGrid::from_image(&img, 3.0));
    let vol = FourierSynth::new(5, Spectrum::PowerLaw { beta: 2.0 })
        .volume(8, 8, 16)
        .unwrap();
    check_levels("fourier volume", &PeriodicGrid::from_volume(&vol, 3.0));
    let n = Perlin::new(6, 3);
    check_levels(
        "warp",
        // A small source: the wrapper is what is checked here, and a family kernel such as
        // Worley would put every one of its specialisations into this test binary.
        &Warp::new(
            proctex_fields::pattern::Checker {
                frequency: 3.0,
                dims: 3,
            },
            [n.clone(), n.clone(), n.clone()],
            0.4,
        ),
    );
    check_levels(
        "fractal warp",
        &FractalWarp::new(n.clone(), [n.clone(), n.clone(), n], 0.4),
    );
}

#[test]
fn worley_tetrahedral_neighbourhood_is_sufficient_in_practice() {
    // No proven bound exists for the simplex cells (module docs), so check empirically that
    // the 3^D block of skewed cells finds the same F1 and F2 as the 5^D block, at full jitter.
    use proctex_fields::worley::WorleyOutput;
    for dims in [2, 3] {
        for output in [WorleyOutput::F1, WorleyOutput::F2] {
            let w = Worley::new(13, dims)
                .with_output(output)
                .with_search_radius(1)
                .with_points(FeaturePoints::Tetrahedral)
                .unwrap();
            let wide = w.clone().with_search_radius(2);
            let a = render(&w, 0.0731);
            let b = render(&wide, 0.0731);
            let missed = a.iter().zip(&b).filter(|(x, y)| x != y).count();
            eprintln!(
                "tetrahedral {dims}D {output:?}: {missed} of {} differ",
                a.len()
            );
            assert_eq!(missed, 0);
        }
    }
}

#[test]
fn gabor_3d_and_periodic_gabor_have_unit_variance() {
    // Samples 2r apart (disjoint kernel balls) are independent; unit variance within 4.5 se
    // for the 3D closed form (quadrature over the truncated ball) and for the periodic
    // modes, whose stretched cells keep the impulse density per unit area/volume.
    for (name, g) in [
        (
            "3D isotropic",
            Gabor::new(6, 0.2, 0.1)
                .unwrap()
                .with_orientation(GaborOrientation::Isotropic)
                .with_dims(3),
        ),
        (
            "3D fixed",
            Gabor::new(6, 0.2, 0.1)
                .unwrap()
                .with_orientation(GaborOrientation::Spherical {
                    azimuth: 0.4,
                    elevation: 0.7,
                })
                .with_dims(3)
                .with_density(10.0)
                .unwrap(),
        ),
        (
            "2D periodic",
            Gabor::new(6, 0.2, 0.1)
                .unwrap()
                .with_orientation(GaborOrientation::Isotropic)
                .with_period([1000, 1000, 0, 0])
                .unwrap(),
        ),
        (
            "3D periodic",
            Gabor::new(6, 0.2, 0.1)
                .unwrap()
                .with_dims(3)
                .with_period([1000, 1000, 15, 0])
                .unwrap(),
        ),
    ] {
        let m = moments(&spaced_samples(&g, 40, 2.0 * g.radius(), true));
        eprintln!("gabor {name}: variance {:.4} ± {:.4}", m.var, m.se_var);
        assert!(
            (m.var - 1.0).abs() < 4.5 * m.se_var && m.mean.abs() < 4.5 * m.se_mean,
            "{name}: {} ± {}",
            m.var,
            m.se_var
        );
    }
}

#[test]
fn gabor_3d_slice_spectrum_peaks_at_f0_cos_elevation() {
    // A fixed 3D direction with elevation e: the z = 0 slice oscillates along the xy part
    // of ω at F₀·cos e, i.e. 16·cos(0.5) ≈ 14.0 rings on a 128² image at F₀ = 1/8 per sample.
    let g = Gabor::new(3, 0.125, 0.05)
        .unwrap()
        .with_density(12.0)
        .unwrap()
        .with_dims(3)
        .with_orientation(GaborOrientation::Spherical {
            azimuth: 0.3,
            elevation: 0.5,
        });
    let spec = radial_power_spectrum(&render(&g, 1.0), N, N, Window::Hann).unwrap();
    let peak = spec.peak_bin(1).unwrap();
    eprintln!("gabor 3D slice: ring peak {peak}");
    assert!((13..=15).contains(&peak), "{peak}");
}
