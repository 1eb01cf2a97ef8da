//! Properties of the seed-form Perlin noise, value noise and fractal sums.

use proctex_fields::fade::Fade;
use proctex_fields::fractal::{Fractal, FractalParams};
use proctex_fields::hash::SplitMix;
use proctex_fields::perlin::Perlin;
use proctex_fields::value::ValueNoise;
use proctex_fields::{Field, Kernel, Points};

fn random_points(n: usize, seed: u64, scale: f32) -> Vec<[f32; 4]> {
    let mut r = SplitMix::new(seed);
    (0..n)
        .map(|_| [0; 4].map(|_| r.range(-scale, scale)))
        .collect()
}

#[test]
fn seed_form_equals_lattice_value_at_lattice_points() {
    let n = Perlin::new(5, 3);
    for x in -3..4 {
        for y in -3..4 {
            for z in [-2, 0, 5] {
                let v = n.eval(x as f32, y as f32, z as f32, 0.0);
                assert_eq!(v, n.lattice_value([x, y, z]), "at ({x}, {y}, {z})");
            }
        }
    }
    // The lattice values are the table's d values, so they are spread over [-1, 1].
    let ds: Vec<f32> = (0..64).map(|i| n.lattice_value([i, 0, 0])).collect();
    assert!(ds.iter().any(|d| *d > 0.5) && ds.iter().any(|d| *d < -0.5));
}

#[test]
fn seed_form_is_bounded() {
    // Partition of unity: |N| <= max|d| + max|g·(x − xi)| <= 1 + sqrt(D).
    for dims in 1..=4 {
        let n = Perlin::new(9, dims);
        let bound = 1.0 + (dims as f32).sqrt();
        let mut max = 0.0f32;
        for p in random_points(20_000, dims as u64, 50.0) {
            let v = n.eval_point(p);
            assert!(v.is_finite() && v.abs() <= bound, "dims {dims}: {v}");
            max = max.max(v.abs());
        }
        // The documented practical range: well inside the bound, but not degenerate.
        assert!(max > 0.6 && max < 1.6, "dims {dims}: max |N| = {max}");
    }
}

#[test]
fn seed_form_is_lipschitz_continuous() {
    // ∇N = Σ ∇w_c K_c + Σ w_c g_c. Per axis Σ_c |∂w_c| <= 2·max s'(f) = 3 (s' = 6f(1−f) <= 1.5),
    // |K_c| <= 1 + √D and Σ w_c |g_c| = 1, so |∇N| <= 3·√D·(1 + √D) + 1 (≈ 15.2 for D = 3).
    let n = Perlin::new(2, 3);
    let d = 3.0f32;
    let lip = 3.0 * d.sqrt() * (1.0 + d.sqrt()) + 1.0;
    let h = 1e-3f32;
    let mut r = SplitMix::new(77);
    for p in random_points(5_000, 3, 20.0) {
        let dir = [r.range(-1.0, 1.0), r.range(-1.0, 1.0), r.range(-1.0, 1.0)];
        let len = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2])
            .sqrt()
            .max(1e-3);
        let q = [
            p[0] + h * dir[0] / len,
            p[1] + h * dir[1] / len,
            p[2] + h * dir[2] / len,
            0.0,
        ];
        let dv = (n.eval_point(p) - n.eval_point(q)).abs();
        // Allow for the rounding of p + h·dir (|p| <= 20: ulp ~ 2e-6 per coordinate).
        assert!(dv <= lip * (h + 1e-5) + 1e-5, "jump {dv} over {h}");
    }
}

#[test]
fn different_seeds_give_different_fields() {
    let pts = random_points(256, 4, 10.0);
    for dims in [2, 3] {
        let a = Perlin::new(1, dims);
        let b = Perlin::new(2, dims);
        let differ = pts
            .iter()
            .filter(|p| a.eval_point(**p) != b.eval_point(**p))
            .count();
        assert!(differ > 250, "dims {dims}: only {differ} of 256 differ");
        let va = ValueNoise::new(1, dims);
        let vb = ValueNoise::new(2, dims);
        let differ = pts
            .iter()
            .filter(|p| va.eval_point(**p) != vb.eval_point(**p))
            .count();
        assert!(differ > 250);
    }
}

fn assert_batch_equals_points(f: &dyn Field, pts: &[[f32; 4]]) {
    let cols: Vec<Vec<f32>> = (0..4).map(|a| pts.iter().map(|p| p[a]).collect()).collect();
    let mut out = vec![0.0; pts.len()];
    f.eval_block(
        Points::new(&cols[0], &cols[1], &cols[2], &cols[3]),
        &mut out,
    );
    for (i, p) in pts.iter().enumerate() {
        assert_eq!(
            out[i].to_bits(),
            f.eval(p[0], p[1], p[2], p[3]).to_bits(),
            "point {i}"
        );
    }
}

#[test]
fn batch_equals_per_point_bit_for_bit() {
    // 203 points: 25 full lanes of 8 and a tail of 3.
    let pts = random_points(203, 8, 30.0);
    for dims in 1..=4 {
        assert_batch_equals_points(&Perlin::new(3, dims), &pts);
        assert_batch_equals_points(&Perlin::new(3, dims).with_fade(Fade::Quintic), &pts);
        for fade in [Fade::Nearest, Fade::Linear, Fade::Cubic, Fade::Quintic] {
            assert_batch_equals_points(&ValueNoise::new(3, dims).with_fade(fade), &pts);
        }
    }
    assert_batch_equals_points(
        &Fractal::new(Perlin::new(1, 3), FractalParams::turbulence(4)),
        &pts,
    );
}

#[test]
fn value_noise_hits_lattice_values_and_stays_in_range() {
    let n = ValueNoise::new(4, 2);
    let at = |x: f32, y: f32| n.eval(x, y, 0.0, 0.0);
    // Between two lattice points along x, linear interpolation is exactly the midpoint.
    let lin = ValueNoise::new(4, 2).with_fade(Fade::Linear);
    let mid = lin.eval(2.5, 3.0, 0.0, 0.0);
    let ends = (lin.eval(2.0, 3.0, 0.0, 0.0) + lin.eval(3.0, 3.0, 0.0, 0.0)) / 2.0;
    assert!((mid - ends).abs() < 1e-6);
    // Every fade reproduces the lattice value at lattice points.
    for fade in [Fade::Nearest, Fade::Linear, Fade::Quintic] {
        let m = ValueNoise::new(4, 2).with_fade(fade);
        assert_eq!(m.eval(7.0, -2.0, 0.0, 0.0), at(7.0, -2.0));
    }
    for p in random_points(10_000, 5, 40.0) {
        assert!(n.eval_point(p).abs() <= 1.0);
    }
}

#[test]
fn fbm_drift_vectors_shift_octaves_as_specified() {
    // N(p) = Σ aᵢ·Noise(fᵢ·p + dᵢ) with the drifts given; computed by hand here.
    let noise = Perlin::new(12, 3);
    let drift = vec![
        [0.25, -1.5, 3.0, 0.0],
        [10.0, 20.0, -30.0, 0.0],
        [0.0, 0.0, 7.5, 0.0],
    ];
    let params = FractalParams {
        drift: drift.clone(),
        normalize: false,
        ..FractalParams::fbm(3)
    };
    let f = Fractal::new(noise.clone(), params);
    for p in random_points(100, 6, 5.0) {
        let mut expected = 0.0f32;
        let (mut freq, mut amp) = (1.0f32, 1.0f32);
        for d in &drift {
            let q: [f32; 4] = core::array::from_fn(|a| p[a] * freq + d[a]);
            expected += amp * noise.eval_point(q);
            freq *= 2.0;
            amp *= 0.5;
        }
        assert_eq!(f.eval_point(p), expected);
    }
    // Moving an octave's drift changes the sum by exactly that octave's difference.
    let mut moved = drift.clone();
    moved[1] = [0.0; 4];
    let g = Fractal::new(
        noise.clone(),
        FractalParams {
            drift: moved,
            normalize: false,
            ..FractalParams::fbm(3)
        },
    );
    let p = [0.3f32, 0.7, 0.1, 0.0];
    let diff = f.eval_point(p) - g.eval_point(p);
    let q1 = p.map(|v| v * 2.0);
    let q1d: [f32; 4] = core::array::from_fn(|a| q1[a] + drift[1][a]);
    let expected = 0.5 * (noise.eval_point(q1d) - noise.eval_point(q1));
    assert!((diff - expected).abs() < 1e-5, "{diff} vs {expected}");
}

#[test]
fn normalized_fractal_keeps_the_sources_range() {
    let f = Fractal::new(Perlin::new(1, 2), FractalParams::turbulence(6));
    for p in random_points(5_000, 9, 10.0) {
        let v = f.eval_point(p);
        assert!((0.0..=1.0 + 2f32.sqrt()).contains(&v));
    }
}
