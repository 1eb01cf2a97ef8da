//! Conformance suite for the lattice noise family: Perlin 1985/2002, Lewis 1989, Worley 1996, Lagae et al. 2009.
//!
//! One generic harness ([`check_case`]) runs every noise kind through the same properties:
//! determinism, seed sensitivity, documented output range, batch == per-point bits,
//! block-split invariance, mean and variance against theory, and values at lattice points.
//! Further tests: Perlin's improved noise against an independent f64 evaluation of the
//! published reference algorithm, exact periodicity of the tileable modes, analytic
//! gradients against central differences, and the multifractal recurrences.
//!
//! # Theory for the moments
//! Write a lattice noise as `N(x) = Σ_c W_c(f) · K_c` with separable weights
//! `W_c = Π_a w_{k_a}(f_a)` and corner terms `K_c` that are independent, zero-mean random
//! variables for distinct lattice points (hash or permutation lookups). For a point whose
//! fractional offsets `f_a` are uniform on `[0, 1)` and independent:
//!
//! - value noise (`K_c = v_c`, `Var v = 1/3`): `Var N = (1/3) · cᴰ`, `c = ∫₀¹ Σ_k w_k(f)² df`
//!   (e.g. linear: `c = 2/3`, so `(1/3)(2/3)ᴰ`);
//! - gradient noise (`K_c = d_c + g_c·o_c`, `o_c` the offset to the corner, `E[g gᵀ] = M`
//!   diagonal): `Var N = σ_d² Aᴰ + tr(M) · B · Aᴰ⁻¹`, with `A = ∫₀¹ Σ_k w_k² df` and
//!   `B = ∫₀¹ Σ_k w_k² o_k² df` (the mixed terms vanish because `Σ_k w_k² o_k` integrates to
//!   zero by the symmetry `f → 1 − f`). The seed form has `σ_d² = 1/3` and unit gradients
//!   (`tr M = 1`); the improved form `σ_d = 0` and `tr M` of its gradient table;
//! - simplex noise: each vertex `v` contributes `S·φ(x − v)·(g·(x − v))` with
//!   `φ(d) = (r² − |d|²)₊⁴`; averaging over a uniform point, a lattice of density `ρ`
//!   gives `Var N = S² · (tr M / D) · ρ · ∫_{ℝᴰ} (r² − |y|²)₊⁸ |y|² dy`, with
//!   `ρ = √(D+1)` (the unskew matrix `I − G·11ᵀ` has determinant `1/√(D+1)`);
//! - white noise: the uniform law, mean 0 and variance 1/3.
//!
//! Samples are `n = 20000` random points in a box much larger than a cell. For tables of
//! period 256 some points share lattice corners modulo the period, which correlates them;
//! the standard errors use `n_eff = n/2` to allow for it. The variance tolerance uses the
//! sample fourth moment: `SE(s²) = √((m₄ − m₂²)/n_eff)`; tolerances are 5 standard errors.

use proctex_fields::fade::Fade;
use proctex_fields::fractal::{Fractal, FractalKind, FractalParams, FractalState, Octave};
use proctex_fields::gabor::{Gabor, GaborOrientation};
use proctex_fields::gradient::GradientKernel;
use proctex_fields::hash::SplitMix;
use proctex_fields::improved::{ImprovedPerlin, REFERENCE_PERMUTATION};
use proctex_fields::perlin::Perlin;
use proctex_fields::simplex::{Simplex, SIMPLEX_SCALE};
use proctex_fields::sparse_convolution::SparseConvolution;
use proctex_fields::value::{ValueInterp, ValueNoise};
use proctex_fields::white::{WhiteNoise, WhiteScheme};
use proctex_fields::worley::{FeaturePoints, Worley, WorleyOutput};
use proctex_fields::{Field, PointBuf};

// ---------------------------------------------------------------------------------------
// Theory (f64, written independently of the library).

/// Rising two-point weight `s(f)` of each fade.
fn fade64(fade: Fade, f: f64) -> f64 {
    match fade {
        Fade::Nearest => {
            if f < 0.5 {
                0.0
            } else {
                1.0
            }
        }
        Fade::Linear => f,
        Fade::Cubic => 3.0 * f * f - 2.0 * f * f * f,
        Fade::Quintic => 10.0 * f.powi(3) - 15.0 * f.powi(4) + 6.0 * f.powi(5),
    }
}

/// Per-axis weights and corner offsets `(w_k, o_k)` of an interpolation at offset `f`.
fn axis_weights(interp: ValueInterp, f: f64) -> Vec<(f64, f64)> {
    match interp.fade() {
        Some(fade) => {
            let s = fade64(fade, f);
            vec![(1.0 - s, f), (s, f - 1.0)]
        }
        None => {
            let (a, b, c, d) = if interp == ValueInterp::CatmullRom {
                // Catmull-Rom as the cardinal spline with tension 1/2.
                let t = f;
                (
                    0.5 * (-t * t * t + 2.0 * t * t - t),
                    0.5 * (3.0 * t * t * t - 5.0 * t * t + 2.0),
                    0.5 * (-3.0 * t * t * t + 4.0 * t * t + t),
                    0.5 * (t * t * t - t * t),
                )
            } else {
                // Uniform cubic B-spline basis.
                let t = f;
                let u = 1.0 - t;
                (
                    u * u * u / 6.0,
                    (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0,
                    (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
                    t * t * t / 6.0,
                )
            };
            vec![(a, f + 1.0), (b, f), (c, f - 1.0), (d, f - 2.0)]
        }
    }
}

/// `∫₀¹ g(f) df` by the midpoint rule (the integrands are polynomials or piecewise so).
fn integrate(g: impl Fn(f64) -> f64) -> f64 {
    let n = 20_000;
    (0..n).map(|i| g((i as f64 + 0.5) / n as f64)).sum::<f64>() / n as f64
}

/// `A = ∫ Σ w_k²` and `B = ∫ Σ w_k² o_k²` of an interpolation.
fn a_b(interp: ValueInterp) -> (f64, f64) {
    let a = integrate(|f| axis_weights(interp, f).iter().map(|(w, _)| w * w).sum());
    let b = integrate(|f| {
        axis_weights(interp, f)
            .iter()
            .map(|(w, o)| w * w * o * o)
            .sum()
    });
    (a, b)
}

fn value_variance(interp: ValueInterp, d: usize) -> f64 {
    (1.0 / 3.0) * a_b(interp).0.powi(d as i32)
}

fn gradient_variance(interp: ValueInterp, d: usize, var_d: f64, tr_m: f64) -> f64 {
    let (a, b) = a_b(interp);
    var_d * a.powi(d as i32) + tr_m * b * a.powi(d as i32 - 1)
}

/// Perlin's reference `grad(hash, x, y, z)`, re-derived from the 2002 paper's code listing.
fn ref_grad(hash: u8, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

/// Perlin's improved noise, the published reference algorithm, in f64.
fn ref_noise(x: f64, y: f64, z: f64) -> f64 {
    let p = |i: i64| i64::from(REFERENCE_PERMUTATION[(i & 255) as usize]);
    let (fx, fy, fz) = (x.floor(), y.floor(), z.floor());
    let (xi, yi, zi) = ((fx as i64) & 255, (fy as i64) & 255, (fz as i64) & 255);
    let (x, y, z) = (x - fx, y - fy, z - fz);
    let fade = |t: f64| t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
    let lerp = |t: f64, a: f64, b: f64| a + t * (b - a);
    let (u, v, w) = (fade(x), fade(y), fade(z));
    let a = p(xi) + yi;
    let aa = p(a) + zi;
    let ab = p(a + 1) + zi;
    let b = p(xi + 1) + yi;
    let ba = p(b) + zi;
    let bb = p(b + 1) + zi;
    let g = |h: i64, x, y, z| ref_grad(p(h) as u8, x, y, z);
    lerp(
        w,
        lerp(
            v,
            lerp(u, g(aa, x, y, z), g(ba, x - 1.0, y, z)),
            lerp(u, g(ab, x, y - 1.0, z), g(bb, x - 1.0, y - 1.0, z)),
        ),
        lerp(
            v,
            lerp(u, g(aa + 1, x, y, z - 1.0), g(ba + 1, x - 1.0, y, z - 1.0)),
            lerp(
                u,
                g(ab + 1, x, y - 1.0, z - 1.0),
                g(bb + 1, x - 1.0, y - 1.0, z - 1.0),
            ),
        ),
    )
}

/// `tr M` over the first `d` components of the improved-noise gradient set.
fn improved_trace(d: usize) -> f64 {
    if d == 4 {
        return 3.0; // 32 vectors, three unit components each
    }
    let mut tr = 0.0;
    for h in 0..16u8 {
        // The gradient of corner term h is the vector of partials of ref_grad.
        let g = [
            ref_grad(h, 1.0, 0.0, 0.0),
            ref_grad(h, 0.0, 1.0, 0.0),
            ref_grad(h, 0.0, 0.0, 1.0),
        ];
        tr += g[..d].iter().map(|c| c * c).sum::<f64>() / 16.0;
    }
    tr
}

fn simplex_variance(d: usize) -> f64 {
    let r2 = 0.5f64;
    let r0 = r2.sqrt();
    let sphere = match d {
        2 => 2.0 * std::f64::consts::PI,
        3 => 4.0 * std::f64::consts::PI,
        _ => 2.0 * std::f64::consts::PI.powi(2),
    };
    let radial = r0
        * integrate(|u| {
            let r = u * r0;
            (r2 - r * r).powi(8) * r * r * r.powi(d as i32 - 1)
        });
    let tr_m = [1.5, 2.0, 3.0][d - 2];
    let s = f64::from(SIMPLEX_SCALE[d - 2]);
    s * s * (tr_m / d as f64) * ((d + 1) as f64).sqrt() * sphere * radial
}

/// Variance of 3D simplex noise on the plane z = 0 (the periodic 2D mode). With independent
/// corner gradients (E[g gᵀ] = (2/3)·I for the 12 edges), E[N(x)²] = S²·(2/3)·Σ_v φ(|x − v|)
/// over all lattice vertices v, φ(d) = (½ − d²)₊⁸·d². The vertices' z-coordinates
/// n_z − Σn/6 take the values m/6; each level is a translate of one 2D lattice of areal
/// density (2 per unit volume)/(6 levels per unit) = 1/3. Averaged over the plane:
/// S²·(2/3)·(1/3)·Σ_m ∫_ℝ² φ(√(ρ² + (m/6)²)) dρ — the step-1/6 Riemann sum of the volume
/// average, not the volume average itself.
fn simplex_slice_variance() -> f64 {
    let r2 = 0.5f64;
    let s = f64::from(SIMPLEX_SCALE[1]);
    let mut sum = 0.0;
    for m in -4i32..=4 {
        let z = f64::from(m) / 6.0;
        if z * z >= r2 {
            continue;
        }
        let rho_max = (r2 - z * z).sqrt();
        sum += rho_max
            * integrate(|u| {
                let rho = u * rho_max;
                let d2 = rho * rho + z * z;
                (r2 - d2).powi(8) * d2 * 2.0 * std::f64::consts::PI * rho
            });
    }
    s * s * (2.0 / 3.0) * (1.0 / 3.0) * sum
}

// ---------------------------------------------------------------------------------------
// The generic harness.

type Make = Box<dyn Fn(u32) -> Box<dyn Field>>;
type LatticeCheck = Box<dyn Fn(u32, &dyn Field, [i32; 4]) -> f32>;

struct Case {
    name: String,
    make: Make,
    dims: usize,
    /// Documented bounds.
    range: (f32, f32),
    /// Theoretical mean and variance.
    moments: Option<(f64, f64)>,
    /// Expected value at integer lattice points.
    lattice: Option<LatticeCheck>,
    /// Whether the seed changes the output.
    seeded: bool,
}

fn case(
    name: &str,
    dims: usize,
    range: (f32, f32),
    make: impl Fn(u32) -> Box<dyn Field> + 'static,
) -> Case {
    Case {
        name: name.into(),
        make: Box::new(make),
        dims,
        range,
        moments: None,
        lattice: None,
        seeded: true,
    }
}

impl Case {
    fn moments(mut self, mean: f64, var: f64) -> Self {
        self.moments = Some((mean, var));
        self
    }
    fn lattice(mut self, f: impl Fn(u32, &dyn Field, [i32; 4]) -> f32 + 'static) -> Self {
        self.lattice = Some(Box::new(f));
        self
    }
    fn unseeded(mut self) -> Self {
        self.seeded = false;
        self
    }
}

fn random_points(n: usize, dims: usize, half: f32, seed: u64) -> PointBuf {
    let mut rng = SplitMix::new(seed);
    let mut p = PointBuf::default();
    for _ in 0..n {
        let mut q = [0.0f32; 4];
        for (a, v) in q.iter_mut().enumerate() {
            // Unused axes get values too: a kernel must ignore them.
            *v = if a < dims {
                rng.range(-half, half)
            } else {
                rng.range(-3.0, 3.0)
            };
        }
        p.push(q);
    }
    p
}

fn eval_all(f: &dyn Field, p: &PointBuf) -> Vec<f32> {
    let mut out = vec![0.0; p.len()];
    f.eval_block(p.view(), &mut out);
    out
}

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn check_case(c: &Case) {
    let name = &c.name;
    let pts = random_points(347, c.dims, 20.0, 11);
    let n1 = (c.make)(1);
    let a = eval_all(n1.as_ref(), &pts);

    // Deterministic: a second instance from the same seed gives the same bits.
    assert_eq!(
        bits(&a),
        bits(&eval_all((c.make)(1).as_ref(), &pts)),
        "{name}: not deterministic"
    );

    // Different seeds differ (at almost every point).
    if c.seeded {
        let b = eval_all((c.make)(2).as_ref(), &pts);
        let same = a.iter().zip(&b).filter(|(x, y)| x == y).count();
        assert!(
            same < pts.len() / 20,
            "{name}: seeds 1 and 2 agree at {same} points"
        );
    }

    // Batch equals per-point, bit for bit (347 = 43·8 + 3: a padded tail).
    for (i, &v) in a.iter().enumerate() {
        let [x, y, z, t] = pts.view().get(i);
        assert_eq!(
            v.to_bits(),
            n1.eval(x, y, z, t).to_bits(),
            "{name}: batch != point at {i}"
        );
    }

    // Block-split invariance.
    for block in [1usize, 3, 8, 13, 64] {
        let mut out = vec![0.0; pts.len()];
        let v = pts.view();
        let mut i = 0;
        while i < pts.len() {
            let j = (i + block).min(pts.len());
            let sub = proctex_fields::Points::new(&v.x[i..j], &v.y[i..j], &v.z[i..j], &v.t[i..j]);
            n1.eval_block(sub, &mut out[i..j]);
            i = j;
        }
        assert_eq!(bits(&a), bits(&out), "{name}: blocks of {block} differ");
    }

    // Moments over many points (this also covers the documented range on a large sample).
    let big = random_points(20_000, c.dims, 500.0, 12);
    let vals = eval_all(n1.as_ref(), &big);
    let (lo, hi) = c.range;
    for (i, &v) in vals.iter().chain(&a).enumerate() {
        assert!(
            v.is_finite() && v >= lo && v <= hi,
            "{name}: value {v} at {i} outside [{lo}, {hi}]"
        );
    }
    let spread = vals.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    assert!(
        spread > 0.25 * hi.abs().max(lo.abs()).min(1.0),
        "{name}: output nearly constant ({spread})"
    );
    if let Some((mu, var)) = c.moments {
        let n = vals.len() as f64;
        let n_eff = n / 2.0;
        let mean = vals.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
        let m2 = vals
            .iter()
            .map(|&v| (f64::from(v) - mean).powi(2))
            .sum::<f64>()
            / n;
        let m4 = vals
            .iter()
            .map(|&v| (f64::from(v) - mean).powi(4))
            .sum::<f64>()
            / n;
        let se_mean = (var / n_eff).sqrt();
        let se_var = ((m4 - m2 * m2) / n_eff).sqrt();
        assert!(
            (mean - mu).abs() < 5.0 * se_mean,
            "{name}: mean {mean} vs {mu} (se {se_mean})"
        );
        assert!(
            (m2 - var).abs() < 5.0 * se_var,
            "{name}: variance {m2} vs {var} (se {se_var})"
        );
    }

    // Odd inputs never panic and give finite values (the kernels clamp cell offsets).
    let odd = [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        1e30,
        -1e30,
        3e9,
        -0.0,
        0.5,
    ];
    for (i, &x) in odd.iter().enumerate() {
        let y = odd[(i + 3) % odd.len()];
        let v = n1.eval(x, y, odd[(i + 5) % odd.len()], y);
        assert!(v.is_finite(), "{name}: {v} at odd input ({x}, {y}, ..)");
    }

    // Values at lattice points.
    if let Some(expect) = &c.lattice {
        let mut rng = SplitMix::new(13);
        for _ in 0..200 {
            let mut q = [0i32; 4];
            for v in q.iter_mut().take(c.dims) {
                *v = (rng.next_u64() % 2001) as i32 - 1000;
            }
            let got = n1.eval(q[0] as f32, q[1] as f32, q[2] as f32, q[3] as f32);
            let want = expect(1, n1.as_ref(), q);
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "{name}: at lattice point {q:?}: {got} vs {want}"
            );
        }
    }
}

fn all_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for d in 1..=4usize {
        for scheme in [WhiteScheme::Table, WhiteScheme::Hash] {
            let mut c = case(
                &format!("white {scheme:?} {d}D"),
                d,
                (-1.0, 1.0),
                move |s| Box::new(WhiteNoise::new(s, d).with_scheme(scheme)),
            );
            if d >= 2 {
                c = c.moments(0.0, 1.0 / 3.0);
            }
            // Constant over a cell: the value at a lattice point is the cell value.
            c = c.lattice(move |s, _, q| WhiteNoise::new(s, d).with_scheme(scheme).cell_value(q));
            cases.push(c);
        }
        for interp in [
            ValueInterp::Nearest,
            ValueInterp::Linear,
            ValueInterp::Cubic,
            ValueInterp::Quintic,
            ValueInterp::CatmullRom,
            ValueInterp::BSpline,
        ] {
            let n = ValueNoise::new(0, d).with_interp(interp);
            let mut c = case(
                &format!("value {interp:?} {d}D"),
                d,
                n.output_range(),
                move |s| Box::new(ValueNoise::new(s, d).with_interp(interp)),
            );
            if d >= 2 {
                c = c.moments(0.0, value_variance(interp, d));
            }
            if interp != ValueInterp::BSpline {
                // Interpolating kernels reproduce the lattice values.
                c = c.lattice(move |s, _, q| {
                    ValueNoise::new(s, d).with_interp(interp).lattice_value(q)
                });
            }
            cases.push(c);
        }
        for fade in [Fade::Cubic, Fade::Quintic] {
            let n = Perlin::new(0, d);
            let mut c = case(
                &format!("perlin seed {fade:?} {d}D"),
                d,
                n.output_range(),
                move |s| Box::new(Perlin::new(s, d).with_fade(fade)),
            );
            if d >= 2 {
                c = c.moments(0.0, gradient_variance(fade_interp(fade), d, 1.0 / 3.0, 1.0));
            }
            c = c.lattice(move |s, _, q| Perlin::new(s, d).with_fade(fade).lattice_value(q));
            cases.push(c);
        }
        let n = ImprovedPerlin::new(0, d);
        let mut c = case(
            &format!("improved seeded {d}D"),
            d,
            n.output_range(),
            move |s| Box::new(ImprovedPerlin::new(s, d)),
        );
        let mut r = case(
            &format!("improved reference {d}D"),
            d,
            n.output_range(),
            move |_| Box::new(ImprovedPerlin::reference(d)),
        )
        .unseeded();
        // The hashed form: the same gradient set except in 2D, whose 8 directions have
        // the slice's mean squared length (tr M) and hence its variance.
        let mut h = case(
            &format!("improved hashed {d}D"),
            d,
            n.output_range(),
            move |s| Box::new(ImprovedPerlin::hashed(s, d)),
        );
        if d >= 2 {
            let var = gradient_variance(ValueInterp::Quintic, d, 0.0, improved_trace(d));
            c = c.moments(0.0, var);
            r = r.moments(0.0, var);
            h = h.moments(0.0, var);
        }
        cases.push(c.lattice(|_, _, _| 0.0));
        cases.push(r.lattice(|_, _, _| 0.0));
        cases.push(h.lattice(|_, _, _| 0.0));
        if d >= 2 {
            let n = Simplex::new(0, d);
            cases.push(
                case(&format!("simplex {d}D"), d, n.output_range(), move |s| {
                    Box::new(Simplex::new(s, d))
                })
                .moments(0.0, simplex_variance(d)),
            );
        }
        // Periods large enough (48³, 192² cells) that one period holds a fair sample of
        // the ensemble: the moments are then those of the whole field.
        if d == 3 {
            let n = Simplex::new(0, 3).with_period([48, 48, 48, 0]).unwrap();
            cases.push(
                case("simplex 3D periodic", 3, n.output_range(), move |s| {
                    Box::new(Simplex::new(s, 3).with_period([48, 48, 48, 0]).unwrap())
                })
                .moments(0.0, simplex_variance(3)),
            );
        }
        if d == 2 {
            // The periodic 2D mode is the z = 0 slice of periodic 3D simplex.
            let n = Simplex::new(0, 2).with_period([192, 192, 0, 0]).unwrap();
            cases.push(
                case("simplex 2D periodic", 2, n.output_range(), move |s| {
                    Box::new(Simplex::new(s, 2).with_period([192, 192, 0, 0]).unwrap())
                })
                .moments(0.0, simplex_slice_variance()),
            );
        }
    }
    // Fractal sums: the structural properties (the octaves are not independent, so no
    // closed-form variance is asserted) and the bounds derived from the source bound `b`.
    for params in [
        FractalParams::fbm(4),
        FractalParams::turbulence(4),
        FractalParams::ridged(4),
        FractalParams::hybrid(4),
    ] {
        let perlin_b = Perlin::new(0, 3).output_range().1;
        let simplex_b = Simplex::new(0, 2).output_range().1;
        for (src, b) in [("perlin 3D", perlin_b), ("simplex 2D", simplex_b)] {
            let range = fractal_bounds(&params, b);
            let p = params.clone();
            let c = case(
                &format!("fractal {:?} {src}", params.kind),
                3,
                range,
                move |s| {
                    if src == "perlin 3D" {
                        Box::new(Fractal::new(Perlin::new(s, 3), p.clone()))
                    } else {
                        Box::new(Fractal::new(Simplex::new(s, 2), p.clone()))
                    }
                },
            );
            cases.push(c);
        }
    }
    cases
}

/// Provable output bounds of a fractal sum over a source with `|n| ≤ b`.
fn fractal_bounds(params: &FractalParams, b: f32) -> (f32, f32) {
    let amps: Vec<f32> = params.schedule().iter().map(|o| o.amplitude).collect();
    let total: f32 = amps.iter().sum();
    match params.kind {
        FractalKind::Fbm => (-b * total, b * total),
        FractalKind::Turbulence => (0.0, b * total),
        // r = offset − |n| ∈ [offset − b, offset] and the weight lies in [0, 1].
        FractalKind::Ridged { offset: off, .. } => (0.0, total * (off + b) * (off + b)),
        // |σᵢ| ≤ aᵢ(b + offset) =: Mᵢ and |min(w, 1)| ≤ |w|, so |wᵢ| ≤ Π_{j<i} Mⱼ.
        FractalKind::HybridMulti { offset: off } => {
            let (mut w, mut sum) = (1.0f32, 0.0f32);
            for a in amps {
                let m = a * (b + off);
                sum += w * m;
                w *= m.max(1.0);
            }
            (-sum, sum)
        }
    }
}

fn fade_interp(f: Fade) -> ValueInterp {
    f.into()
}

#[test]
fn every_noise_kind_conforms() {
    let cases = all_cases();
    assert!(cases.len() > 50);
    for c in &cases {
        check_case(c);
    }
}

#[test]
fn variance_theory_distinguishes_interpolations() {
    // The closed forms the harness relies on (so a wrong kernel cannot hide in tolerance).
    assert!((a_b(ValueInterp::Linear).0 - 2.0 / 3.0).abs() < 1e-9);
    assert!((a_b(ValueInterp::Cubic).0 - 26.0 / 35.0).abs() < 1e-9);
    assert!((a_b(ValueInterp::Nearest).0 - 1.0).abs() < 1e-9);
    assert!((improved_trace(3) - 2.0).abs() < 1e-12);
    let v: Vec<f64> = [
        ValueInterp::Linear,
        ValueInterp::Cubic,
        ValueInterp::BSpline,
    ]
    .iter()
    .map(|&i| value_variance(i, 2))
    .collect();
    assert!(
        (v[0] - v[1]).abs() > 0.1 * v[0] && (v[1] - v[2]).abs() > 0.1 * v[1],
        "{v:?}"
    );
}

// ---------------------------------------------------------------------------------------
// Improved Perlin against the reference.

#[test]
#[allow(clippy::approx_constant)] // 3.14 is the reference's sample point, not π
fn improved_reproduces_reference_noise() {
    // A value quoted for the reference implementation: noise(3.14, 42, 7).
    assert!((ref_noise(3.14, 42.0, 7.0) - 0.136_919_958_784_000_12).abs() < 1e-12);
    let n3 = ImprovedPerlin::reference(3);
    let n2 = ImprovedPerlin::reference(2);
    let n1 = ImprovedPerlin::reference(1);
    let n4 = ImprovedPerlin::reference(4);
    let mut rng = SplitMix::new(5);
    let mut worst = 0.0f64;
    for i in 0..4000 {
        let half = if i < 2000 { 4.0 } else { 600.0 };
        let [x, y, z] = [0; 3].map(|_| rng.range(-half, half));
        let (xd, yd, zd) = (f64::from(x), f64::from(y), f64::from(z));
        let e3 = (f64::from(n3.eval(x, y, z, 0.0)) - ref_noise(xd, yd, zd)).abs();
        let e2 = (f64::from(n2.eval(x, y, 0.0, 0.0)) - ref_noise(xd, yd, 0.0)).abs();
        // 4D at w = 0 is a different function (a fourth hash level), but it must still
        // vanish on the lattice and stay within its bound.
        assert!(n4.eval(x, y, z, 0.0).abs() <= 3.0);
        worst = worst.max(e3).max(e2);
        // 1D has its own gradient set but the same zeros.
        assert_eq!(n1.eval(x.floor(), 0.0, 0.0, 0.0), 0.0);
    }
    assert!(
        worst < 1e-6,
        "largest deviation from the reference: {worst}"
    );
    // Integer points are zeros.
    for q in [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [-7.0, 255.0, 256.0]] {
        assert_eq!(n3.eval(q[0], q[1], q[2], 0.0), 0.0);
        assert_eq!(
            ref_noise(f64::from(q[0]), f64::from(q[1]), f64::from(q[2])),
            0.0
        );
    }
    // Seeded permutations differ from the reference one.
    let s = ImprovedPerlin::new(1, 3);
    assert_ne!(s.eval(3.14, 42.0, 7.0, 0.0), n3.eval(3.14, 42.0, 7.0, 0.0));
}

#[test]
fn simplex_vanishes_at_vertices() {
    for d in 2..=4usize {
        let n = Simplex::new(3, d);
        let g = (1.0 - 1.0 / ((d + 1) as f64).sqrt()) / d as f64;
        let mut rng = SplitMix::new(d as u64);
        assert_eq!(n.eval(0.0, 0.0, 0.0, 0.0), 0.0);
        for _ in 0..200 {
            let i: Vec<f64> = (0..d)
                .map(|_| ((rng.next_u64() % 201) as f64) - 100.0)
                .collect();
            let s: f64 = i.iter().sum::<f64>() * g;
            let mut p = [0.0f32; 4];
            for a in 0..d {
                p[a] = (i[a] - s) as f32;
            }
            // The point is the vertex up to f32 rounding (~1e-5 at |x| ~ 100): |N| ≲ S·r⁸…
            let v = n.eval(p[0], p[1], p[2], p[3]);
            assert!(v.abs() < 2e-3, "{d}D at {p:?}: {v}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Tileable modes.

fn check_periodic<K: Field>(name: &str, k: &K, dims: usize, period: [u32; 4], frequency: f32) {
    let mut rng = SplitMix::new(21);
    let mut moved = 0;
    for _ in 0..300 {
        // Multiples of 1/64 in [-40, 40]: x, x ± P/f and x + 1 are all exact in f32.
        let mut p = [0.0f32; 4];
        for v in p.iter_mut().take(dims) {
            *v = ((rng.next_u64() % 5121) as f32 - 2560.0) / 64.0;
        }
        let base = k.eval(p[0], p[1], p[2], p[3]);
        let mut all = p;
        for a in 0..dims {
            let step = period[a] as f32 / frequency;
            for m in [-2.0f32, 1.0, 3.0] {
                let mut q = p;
                q[a] += m * step;
                let v = k.eval(q[0], q[1], q[2], q[3]);
                assert_eq!(
                    v.to_bits(),
                    base.to_bits(),
                    "{name}: axis {a}, shift {m}·{step} at {p:?}"
                );
            }
            all[a] += step;
            // A shift by one cell is not a period: the check above can fail.
            let mut q = p;
            q[a] += 1.0 / frequency;
            if k.eval(q[0], q[1], q[2], q[3]) != base {
                moved += 1;
            }
        }
        assert_eq!(
            k.eval(all[0], all[1], all[2], all[3]).to_bits(),
            base.to_bits(),
            "{name}: all axes"
        );
    }
    assert!(
        moved > 250 * dims,
        "{name}: one-cell shifts left the value unchanged too often"
    );
}

#[test]
fn tileable_modes_are_exactly_periodic() {
    let period = [3, 5, 7, 2];
    for d in 1..=4usize {
        for f in [1.0f32, 2.0, 0.5] {
            for scheme in [WhiteScheme::Table, WhiteScheme::Hash] {
                let k = WhiteNoise::new(4, d)
                    .with_scheme(scheme)
                    .with_frequency(f)
                    .with_period(period);
                check_periodic(&format!("white {scheme:?} {d}D f{f}"), &k, d, period, f);
            }
            for interp in [
                ValueInterp::Linear,
                ValueInterp::Quintic,
                ValueInterp::CatmullRom,
                ValueInterp::BSpline,
            ] {
                let k = ValueNoise::new(4, d)
                    .with_interp(interp)
                    .with_frequency(f)
                    .with_period(period);
                check_periodic(&format!("value {interp:?} {d}D f{f}"), &k, d, period, f);
            }
            let k = Perlin::new(4, d).with_frequency(f).with_period(period);
            check_periodic(&format!("perlin {d}D f{f}"), &k, d, period, f);
            let k = ImprovedPerlin::new(4, d)
                .with_frequency(f)
                .with_period(period);
            check_periodic(&format!("improved {d}D f{f}"), &k, d, period, f);
        }
    }
    // Fractal sums over periodic sources with integer octave frequencies tile too: bit-exact
    // without drift, to rounding with the default drifts.
    let src = ValueNoise::new(4, 2).with_period([4, 8, 0, 0]);
    let exact = Fractal::new(
        src,
        FractalParams {
            drift: vec![[0.0; 4]; 5],
            ..FractalParams::fbm(5)
        },
    );
    check_periodic("fbm over tiled value", &exact, 2, [4, 8, 0, 0], 1.0);
    let drifted = Fractal::new(
        Perlin::new(4, 2).with_period([4, 8, 0, 0]),
        FractalParams::ridged(5),
    );
    let mut rng = SplitMix::new(3);
    for _ in 0..200 {
        let [x, y] = [0; 2].map(|_| rng.range(-10.0, 10.0));
        let d = drifted.eval(x, y, 0.0, 0.0) - drifted.eval(x + 4.0, y - 8.0, 0.0, 0.0);
        assert!(d.abs() < 1e-4, "ridged over tiled perlin: {d}");
    }
    // Simplex: 3D with multiples of 3, 2D as the z = 0 slice of periodic 3D.
    for f in [1.0f32, 2.0, 0.5] {
        let k = Simplex::new(4, 3)
            .with_frequency(f)
            .with_period([3, 6, 9, 0])
            .unwrap();
        check_periodic(&format!("simplex 3D f{f}"), &k, 3, [3, 6, 9, 0], f);
        let k = Simplex::new(4, 2)
            .with_frequency(f)
            .with_period([6, 3, 0, 0])
            .unwrap();
        check_periodic(&format!("simplex 2D f{f}"), &k, 2, [6, 3, 0, 0], f);
    }
    // Periods that are not multiples of 3, along t or in 4D are refused with a reason.
    let e = Simplex::new(1, 3).with_period([4, 0, 0, 0]).unwrap_err();
    assert!(e.to_string().contains("multiple of 3"), "{e}");
    assert!(Simplex::new(1, 2).with_period([3, 5, 0, 0]).is_err());
    let e = Simplex::new(1, 4).with_period([3, 3, 3, 3]).unwrap_err();
    assert!(e.to_string().contains("irrational"), "{e}");
    assert!(Simplex::new(1, 3).with_period([3, 3, 3, 3]).is_err());
    // Cellular and sparse-convolution noises (periods in cells) and Gabor (in units).
    let period = [3, 5, 4, 0];
    for d in [2usize, 3] {
        for f in [1.0f32, 2.0, 0.5] {
            for pts in [FeaturePoints::Cubic, FeaturePoints::Poisson { mean: 1.5 }] {
                let k = Worley::new(4, d)
                    .with_output(WorleyOutput::F2MinusF1)
                    .with_frequency(f)
                    .with_points(pts)
                    .unwrap()
                    .with_period(period)
                    .unwrap();
                check_periodic(&format!("worley {pts:?} {d}D f{f}"), &k, d, period, f);
            }
            let k = SparseConvolution::new(4, d, 3.0)
                .unwrap()
                .with_frequency(f)
                .with_period(period);
            check_periodic(&format!("sparse convolution {d}D f{f}"), &k, d, period, f);
        }
        let g = Gabor::new(4, 3.0, 2.0)
            .unwrap()
            .with_orientation(GaborOrientation::Isotropic)
            .with_dims(d)
            .with_period([2, 4, 4, 0])
            .unwrap();
        check_periodic(&format!("gabor {d}D"), &g, d, [2, 4, 4, 0], 1.0);
    }
    // The reference permutation keeps its inherent period 256 without a period set.
    let r = ImprovedPerlin::reference(3);
    assert_eq!(
        r.eval(0.375, 0.5, 0.75, 0.0).to_bits(),
        r.eval(256.375, 0.5, -255.25, 0.0).to_bits()
    );
}

// ---------------------------------------------------------------------------------------
// Analytic gradients.

/// Central differences at random points; returns the fraction of (point, axis) checks
/// that miss. A handful can sit on a kink (cell boundaries of C0 kernels, |n| = 0 or a
/// clamp in the multifractals), so a small fraction is allowed; a wrong gradient misses
/// almost everywhere.
fn gradient_misses<K: GradientKernel>(name: &str, k: &K, dims: usize) -> f64 {
    let pts = random_points(300, dims, 8.0, 31);
    // Small enough that few points straddle a kink, large enough that f32 rounding of the
    // values (~6e-8) stays far below the tolerance after dividing by 2h.
    let h = 2.5e-4f32;
    let mut miss = 0;
    let mut total = 0;
    for i in 0..pts.len() {
        let p = pts.view().get(i);
        let (v, g) = k.eval_grad(p);
        assert_eq!(
            v.to_bits(),
            k.eval_point(p).to_bits(),
            "{name}: value bits differ"
        );
        for a in 0..4 {
            let (mut lo, mut hi) = (p, p);
            lo[a] -= h;
            hi[a] += h;
            let fd = (f64::from(k.eval_point(hi)) - f64::from(k.eval_point(lo)))
                / (f64::from(hi[a]) - f64::from(lo[a]));
            if a >= dims {
                assert_eq!(g[a], 0.0, "{name}: unused axis {a} has a gradient");
                continue;
            }
            total += 1;
            let err = (fd - f64::from(g[a])).abs();
            if err > 1e-2 * (1.0 + f64::from(g[a]).abs()) {
                miss += 1;
            }
        }
    }
    // The batch gradient path agrees with the per-point one.
    let mut val = vec![0.0; pts.len()];
    let mut gs = vec![vec![0.0; pts.len()]; 4];
    {
        let [g0, g1, g2, g3] = &mut gs[..] else {
            unreachable!()
        };
        k.eval_grad_block(pts.view(), &mut val, [g0, g1, g2, g3]);
    }
    for i in (0..pts.len()).step_by(7) {
        let (v, g) = k.eval_grad(pts.view().get(i));
        assert_eq!(
            v.to_bits(),
            val[i].to_bits(),
            "{name}: batch gradient value"
        );
        for a in 0..4 {
            assert_eq!(
                g[a].to_bits(),
                gs[a][i].to_bits(),
                "{name}: batch gradient {a}"
            );
        }
    }
    miss as f64 / total as f64
}

#[test]
fn analytic_gradients_match_central_differences() {
    let mut report = Vec::new();
    for d in 1..=4usize {
        for interp in [
            ValueInterp::Linear,
            ValueInterp::Cubic,
            ValueInterp::Quintic,
            ValueInterp::CatmullRom,
            ValueInterp::BSpline,
        ] {
            let k = ValueNoise::new(2, d)
                .with_interp(interp)
                .with_frequency(1.5);
            report.push((
                format!("value {interp:?} {d}D"),
                gradient_misses("value", &k, d),
            ));
        }
        for fade in [Fade::Cubic, Fade::Quintic] {
            let k = Perlin::new(2, d).with_fade(fade).with_frequency(1.5);
            report.push((
                format!("perlin {fade:?} {d}D"),
                gradient_misses("perlin", &k, d),
            ));
        }
        let k = ImprovedPerlin::new(2, d)
            .with_frequency(1.5)
            .with_period([3, 0, 5, 0]);
        report.push((format!("improved {d}D"), gradient_misses("improved", &k, d)));
        let k = ImprovedPerlin::hashed(2, d).with_frequency(1.5);
        report.push((
            format!("improved hashed {d}D"),
            gradient_misses("improved hashed", &k, d),
        ));
        if d >= 2 {
            let k = Simplex::new(2, d).with_frequency(1.5);
            report.push((format!("simplex {d}D"), gradient_misses("simplex", &k, d)));
        }
        if d == 2 || d == 3 {
            // The periodic cases (each its own gradient block loop).
            let k = Simplex::new(2, d)
                .with_frequency(1.5)
                .with_period([6, 9, if d == 3 { 3 } else { 0 }, 0])
                .expect("periods are multiples of 3");
            report.push((
                format!("periodic simplex {d}D"),
                gradient_misses("periodic simplex", &k, d),
            ));
        }
    }
    for params in [
        FractalParams::fbm(3),
        FractalParams::turbulence(3),
        FractalParams::ridged(3),
        FractalParams::hybrid(3),
    ] {
        let kind = params.kind;
        let k = Fractal::new(Perlin::new(3, 3).with_fade(Fade::Quintic), params.clone());
        report.push((
            format!("fractal {kind:?} perlin"),
            gradient_misses("fractal", &k, 3),
        ));
        let k = Fractal::new(Simplex::new(3, 2), params);
        report.push((
            format!("fractal {kind:?} simplex"),
            gradient_misses("fractal", &k, 2),
        ));
    }
    for (name, m) in &report {
        assert!(
            *m <= 0.01,
            "{name}: {:.1}% of gradient checks missed",
            100.0 * m
        );
    }
}

// ---------------------------------------------------------------------------------------
// Fractal recurrences.

#[test]
fn multifractal_states_follow_musgraves_recurrences() {
    let values = [0.3f32, -0.7, 0.05, 0.9, -0.2];
    for params in [
        FractalParams::ridged(5),
        FractalParams::hybrid(5),
        FractalParams::fbm(5),
        FractalParams::turbulence(5),
    ] {
        let octaves: Vec<Octave> = params.schedule();
        let mut st = FractalState::<f32>::new();
        for (o, &v) in octaves.iter().zip(&values) {
            st.step(params.kind, o, v);
        }
        // Independent f64 evaluation of the published loops.
        let h_amp = |i: usize| f64::from(params.gain).powi(i as i32);
        let total: f64 = (0..5).map(h_amp).sum();
        let amp = |i: usize| {
            if params.normalize {
                h_amp(i) / total
            } else {
                h_amp(i)
            }
        };
        let v = |i: usize| f64::from(values[i]);
        let want = match params.kind {
            FractalKind::Fbm => (0..5).map(|i| amp(i) * v(i)).sum::<f64>(),
            FractalKind::Turbulence => (0..5).map(|i| amp(i) * v(i).abs()).sum::<f64>(),
            FractalKind::Ridged {
                offset,
                weight_gain,
            } => {
                let off = f64::from(offset);
                let mut signal = (off - v(0).abs()).powi(2);
                let mut result = signal;
                for i in 1..5 {
                    let weight = (signal * f64::from(weight_gain)).clamp(0.0, 1.0);
                    signal = (off - v(i).abs()).powi(2) * weight;
                    result += signal * amp(i);
                }
                result
            }
            FractalKind::HybridMulti { offset } => {
                let off = f64::from(offset);
                let mut result = (v(0) + off) * amp(0);
                let mut weight = result;
                for i in 1..5 {
                    if weight > 1.0 {
                        weight = 1.0;
                    }
                    let signal = (v(i) + off) * amp(i);
                    result += weight * signal;
                    weight *= signal;
                }
                result
            }
        };
        assert!(
            (f64::from(st.finish()) - want).abs() < 1e-5,
            "{:?}: {} vs {want}",
            params.kind,
            st.finish()
        );
    }
}
