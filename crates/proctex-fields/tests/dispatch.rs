//! Every compiled instruction-set level gives the same bits as the portable path, and a point
//! evaluated alone (`eval_point`, a block of one point) the same bits as in a block of
//! many, for every kernel of this crate. A point alone fills every lane, so it takes the
//! kernels' one-cell path (the permutation and gradient tables read once and broadcast);
//! the scattered points of the block take the lane-wise table reads, and the rows of a grid
//! the per-column reads.

use proctex_fields::dispatch::Level;
use proctex_fields::distance::{AxisDistance, PlaneDistance};
use proctex_fields::fade::Fade;
use proctex_fields::fractal::{Fractal, FractalParams};
use proctex_fields::gradient::GradientKernel;
use proctex_fields::hash::SplitMix;
use proctex_fields::improved::{ImprovedPerlin, REFERENCE_PERMUTATION};
use proctex_fields::pattern::{Checker, StripeProfile, Stripes};
use proctex_fields::perlin::Perlin;
use proctex_fields::simplex::Simplex;
use proctex_fields::value::ValueNoise;
use proctex_fields::{run_kernel_at, Kernel, Points};

/// Random points in [-100, 100)⁴, plus special values (NaN, ±∞, huge, −0, exact integers,
/// 2²³ ± ½) so the branch-free floor and the clamps are compared on their edge cases too.
fn check<K: Kernel>(name: &str, k: &K) {
    let mut r = SplitMix::new(42);
    let n = 1021; // not a multiple of the lane width
    let special = [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        -0.0,
        0.0,
        3e9,
        -3e9,
        8_388_607.5,
        -8_388_608.5,
        -7.0,
        12.0,
    ];
    let cols: Vec<Vec<f32>> = (0..4)
        .map(|_| {
            (0..n)
                .map(|_| {
                    if r.next_f32() < 0.05 {
                        special[(r.next_u64() % special.len() as u64) as usize]
                    } else {
                        r.range(-100.0, 100.0)
                    }
                })
                .collect()
        })
        .collect();
    same_bits_everywhere(name, k, [&cols[0], &cols[1], &cols[2], &cols[3]]);
}

/// Each point alone (`eval_point`) and every level's block give the bits of the portable
/// level's block over the points `cols`; returns those.
fn same_bits_everywhere<K: Kernel>(name: &str, k: &K, cols: [&[f32]; 4]) -> Vec<f32> {
    let n = cols[0].len();
    let p = Points::new(cols[0], cols[1], cols[2], cols[3]);
    let mut reference = vec![0.0; n];
    run_kernel_at(Level::Portable, k, p, &mut reference);
    for i in 0..n {
        let scalar = k.eval_point([cols[0][i], cols[1][i], cols[2][i], cols[3][i]]);
        assert_eq!(
            scalar.to_bits(),
            reference[i].to_bits(),
            "{name}: one point alone vs in a block at {i}"
        );
    }
    for level in Level::available() {
        let mut out = vec![0.0; n];
        run_kernel_at(level, k, p, &mut out);
        let same = out
            .iter()
            .zip(&reference)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same, "{name}: level {level:?} differs from portable");
    }
    reference
}

#[test]
fn all_levels_agree_bit_for_bit() {
    for dims in 1..=4 {
        check("perlin", &Perlin::new(1, dims));
        check(
            "perlin quintic",
            &Perlin::new(1, dims).with_fade(Fade::Quintic),
        );
        check("improved seeded", &ImprovedPerlin::new(5, dims));
        check("improved reference", &ImprovedPerlin::reference(dims));
        check("improved hashed", &ImprovedPerlin::hashed(5, dims));
        check(
            "improved hashed periodic",
            &ImprovedPerlin::hashed(5, dims)
                .with_frequency(2.5)
                .with_period([3, 5, 7, 2]),
        );
        check("simplex", &Simplex::new(6, dims.max(2)).with_frequency(1.7));
        check(
            "value",
            &ValueNoise::new(2, dims)
                .with_fade(Fade::Quintic)
                .with_frequency(3.0),
        );
    }
    check(
        "fbm",
        &Fractal::new(Perlin::new(3, 3), FractalParams::fbm(6)),
    );
    check(
        "fbm hashed",
        &Fractal::new(ImprovedPerlin::hashed(3, 2), FractalParams::fbm(6)),
    );
    check(
        "turbulence",
        &Fractal::new(ValueNoise::new(3, 2), FractalParams::turbulence(4)),
    );
    check(
        "checker",
        &Checker {
            frequency: 3.0,
            dims: 3,
        },
    );
    check(
        "stripes",
        &Stripes {
            frequency: 2.0,
            axis: 1,
            duty: 0.3,
            profile: StripeProfile::Triangle,
        },
    );
    check(
        "plane",
        &PlaneDistance::new([1.0, 2.0, 3.0], [0.5, 0.0, 0.0]),
    );
    check("axis", &AxisDistance::new([0.0, 1.0, 1.0], [0.5, 0.5, 0.0]));
}

/// Perlin's reference algorithm written out plainly (every corner hashed through the whole
/// permutation chain, gradients from the `grad` table of `ImprovedNoise.java`), in the same
/// f32 operation order as the kernel: the shared-prefix hash chain, the precomposed 2D/1D
/// tables and the table-free gradient selection must give the same bits.
#[allow(clippy::needless_range_loop, clippy::assign_op_pattern)] // the reference's own form
fn improved_table_form(p: [f32; 3], dims: usize) -> f32 {
    let perm = |i: i32| i32::from(REFERENCE_PERMUTATION[(i & 255) as usize]);
    let grad = |h: i32, o: [f32; 3]| -> f32 {
        let h = h & 15;
        let mut g = [0.0f32; 3];
        let u = if h < 8 { 0 } else { 1 };
        let v = if h < 4 {
            1
        } else if h == 12 || h == 14 {
            0
        } else {
            2
        };
        g[u] = if h & 1 == 0 { 1.0 } else { -1.0 };
        g[v] = if h & 2 == 0 { 1.0 } else { -1.0 };
        let mut s = 0.0f32;
        for a in 0..dims {
            s = s + g[a] * o[a];
        }
        s
    };
    let fade = |t: f32| t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
    let cell: [i32; 3] = core::array::from_fn(|a| p[a].floor() as i32);
    let f: [f32; 3] = core::array::from_fn(|a| p[a] - p[a].floor());
    let mut val = [0.0f32; 8];
    for (corner, v) in val.iter_mut().enumerate().take(1 << dims) {
        let mut h = 0;
        for a in 0..3 {
            let c = if a < dims {
                cell[a] + (corner >> a & 1) as i32
            } else {
                0
            };
            h = perm(h + c);
        }
        let o: [f32; 3] = core::array::from_fn(|a| {
            if a < dims && corner >> a & 1 == 1 {
                f[a] - 1.0
            } else {
                f[a]
            }
        });
        *v = grad(h, o);
    }
    let mut n = 1 << dims;
    for a in 0..dims {
        n >>= 1;
        let u = fade(f[a]);
        for j in 0..n {
            val[j] = val[2 * j] + u * (val[2 * j + 1] - val[2 * j]);
        }
    }
    val[0]
}

#[test]
fn improved_reference_matches_table_form_bit_for_bit() {
    let mut r = SplitMix::new(7);
    for dims in 2..=3 {
        let k = ImprovedPerlin::reference(dims);
        for _ in 0..20_000 {
            let p = [
                r.range(-300.0, 300.0),
                r.range(-300.0, 300.0),
                r.range(-300.0, 300.0),
            ];
            let q = if dims == 2 { [p[0], p[1], 0.0] } else { p };
            let v = k.eval_point([p[0], p[1], if dims == 2 { 0.0 } else { p[2] }, 0.0]);
            assert_eq!(
                v.to_bits(),
                improved_table_form(q, dims).to_bits(),
                "{dims}D at {p:?}"
            );
        }
    }
}

/// Rows of a grid: the lanes of a vector share their y, z and t cells and spread over a few
/// x cells (the table-driven forms read such vectors' entries per column), from a fraction
/// of a cell per vector to more than sixteen cells (the lane-wise reads again), crossing
/// zero and the period. Every level's block, the gradient block, and each point alone (a
/// vector of one cell) give the same bits.
fn check_rows<K: GradientKernel>(name: &str, k: &K) {
    let n = 203;
    for step in [0.01f32, 0.13, 0.3, 0.51, 0.97, 1.0, 1.7] {
        for (row, x0) in [(-0.4f32, -3.3f32), (7.25, 0.0), (-2.0, 101.6)] {
            let xs: Vec<f32> = (0..n).map(|i| x0 + i as f32 * step).collect();
            let ys = vec![row; n];
            let zs = vec![row * 0.5 + 0.3; n];
            let ts = vec![1.6f32; n];
            let name = format!("{name} step {step}");
            let reference = same_bits_everywhere(&name, k, [&xs, &ys, &zs, &ts]);
            let p = Points::new(&xs, &ys, &zs, &ts);
            let mut val = vec![0.0; n];
            let mut g: [Vec<f32>; 4] = core::array::from_fn(|_| vec![0.0; n]);
            let [g0, g1, g2, g3] = &mut g;
            k.eval_grad_block(
                p,
                &mut val,
                [&mut g0[..], &mut g1[..], &mut g2[..], &mut g3[..]],
            );
            for i in 0..n {
                let (v, gi) = k.eval_grad([xs[i], ys[i], zs[i], ts[i]]);
                assert_eq!(
                    v.to_bits(),
                    reference[i].to_bits(),
                    "{name}: gradient value"
                );
                for a in 0..4 {
                    assert_eq!(
                        gi[a].to_bits(),
                        g[a][i].to_bits(),
                        "{name}: gradient {a} at {i}"
                    );
                }
            }
        }
    }
}

#[test]
fn grid_rows_across_cells_agree_bit_for_bit() {
    for dims in 1..=4 {
        let name = |s: &str| format!("{s} {dims}D");
        check_rows(&name("improved seeded"), &ImprovedPerlin::new(5, dims));
        check_rows(
            &name("improved reference"),
            &ImprovedPerlin::reference(dims),
        );
        check_rows(
            &name("improved periodic"),
            &ImprovedPerlin::new(9, dims)
                .with_frequency(1.5)
                .with_period([5, 3, 4, 2]),
        );
        check_rows(&name("perlin"), &Perlin::new(4, dims));
        check_rows(
            &name("perlin periodic"),
            &Perlin::new(4, dims)
                .with_frequency(2.5)
                .with_period([7, 3, 4, 2]),
        );
    }
    check_rows(
        "fbm improved seeded",
        &Fractal::new(ImprovedPerlin::new(3, 2), FractalParams::fbm(6)),
    );
    check_rows(
        "fbm perlin",
        &Fractal::new(Perlin::new(3, 3), FractalParams::fbm(5)),
    );
}
