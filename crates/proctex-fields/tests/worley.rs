//! Worley (cellular) noise: batch against point, ranges, determinism, exactness of the
//! search, periodic cells and the uniformity of the feature points.

use proctex_fields::field::{Field, PointBuf};
use proctex_fields::worley::*;

/// Every metric.
const METRICS: [Metric; 5] = [
    Metric::Euclidean,
    Metric::SquaredEuclidean,
    Metric::Manhattan,
    Metric::Chebyshev,
    Metric::Minkowski(3.0),
];

/// Every output.
const OUTPUTS: [WorleyOutput; 4] = [
    WorleyOutput::F1,
    WorleyOutput::F2,
    WorleyOutput::F2MinusF1,
    WorleyOutput::CellValue,
];

fn points(n: usize) -> PointBuf {
    let mut b = PointBuf::default();
    for i in 0..n {
        let f = i as f32;
        b.push([
            f * 0.731 - 9.0,
            (f * 0.377).sin() * 7.0,
            f * 0.193 - 2.0,
            0.0,
        ]);
    }
    b
}

fn all_configs() -> Vec<Worley> {
    let mut v = Vec::new();
    for dims in [2, 3] {
        for metric in METRICS {
            for output in OUTPUTS {
                for pts in [
                    FeaturePoints::Cubic,
                    FeaturePoints::Tetrahedral,
                    FeaturePoints::Poisson { mean: 2.0 },
                ] {
                    v.push(
                        Worley::new(11, dims)
                            .with_metric(metric)
                            .with_output(output)
                            .with_jitter(0.8)
                            .with_points(pts)
                            .unwrap(),
                    );
                }
            }
        }
    }
    v
}

#[test]
fn batch_equals_point_for_every_config() {
    // 29 points: three full blocks of 8 and a tail of 5.
    let pts = points(29);
    let mut out = vec![0.0; 29];
    for w in all_configs() {
        w.eval_block(pts.view(), &mut out);
        for (i, o) in out.iter().enumerate() {
            let [x, y, z, t] = pts.view().get(i);
            let e = w.eval(x, y, z, t);
            assert_eq!(o.to_bits(), e.to_bits(), "{w:?} point {i}");
        }
    }
}

#[test]
fn outputs_stay_in_documented_range() {
    let pts = points(300);
    let mut out = vec![0.0; 300];
    for w in all_configs() {
        w.eval_block(pts.view(), &mut out);
        let b = w.clamp_distance();
        let hi = match (w.output(), w.feature_points(), w.metric()) {
            (WorleyOutput::CellValue, ..) => 1.0,
            (_, FeaturePoints::Tetrahedral, _) => 3.0,
            (_, _, Metric::SquaredEuclidean) => b * b,
            _ => b,
        };
        for &o in &out {
            assert!(o.is_finite() && o >= 0.0 && o <= hi, "{w:?}: {o} > {hi}");
            if w.output() == WorleyOutput::CellValue {
                assert!(o < 1.0);
            }
        }
    }
}

#[test]
fn deterministic_and_seed_sensitive() {
    let a = Worley::new(1, 2).with_output(WorleyOutput::CellValue);
    let b = Worley::new(2, 2).with_output(WorleyOutput::CellValue);
    let pts = points(64);
    let mut differ = 0;
    for i in 0..64 {
        let [x, y, z, t] = pts.view().get(i);
        assert_eq!(
            a.eval(x, y, z, t).to_bits(),
            a.clone().eval(x, y, z, t).to_bits()
        );
        differ += usize::from(a.eval(x, y, z, t) != b.eval(x, y, z, t));
    }
    assert!(differ > 60, "{differ}");
}

#[test]
fn exactness_condition_holds_when_claimed() {
    // Where `exact()` holds, the 3×3 result must equal the 5×5 one bit for bit (the
    // 5×5 block is a superset; its extra cells may not hold a nearer point).
    let pts = points(2000);
    let mut claimed = 0;
    for dims in [2, 3] {
        for metric in [Metric::Euclidean, Metric::Manhattan, Metric::Chebyshev] {
            for output in [WorleyOutput::F1, WorleyOutput::F2] {
                for jitter in [0.0, 0.3, 0.46, 0.65, 1.0] {
                    let w = Worley::new(5, dims)
                        .with_search_radius(1)
                        .with_metric(metric)
                        .with_output(output)
                        .with_jitter(jitter);
                    if !w.exact() {
                        continue;
                    }
                    claimed += 1;
                    let wide = w.clone().with_search_radius(2);
                    for i in 0..pts.len() {
                        let [x, y, z, t] = pts.view().get(i);
                        assert_eq!(w.eval(x, y, z, t), wide.eval(x, y, z, t), "{w:?}");
                    }
                }
            }
        }
    }
    // Chebyshev is always exact for F1; Euclidean 2D up to 0.657 etc.: many claims.
    assert!(claimed >= 12, "{claimed}");
    // Full jitter, radius 1, Euclidean: not exact; the adaptive default (radius 2) is.
    assert!(!Worley::new(0, 2).with_search_radius(1).exact());
    assert!(Worley::new(0, 2).exact());
    assert_eq!(Worley::new(0, 2).search_radius(), 2);
    assert_eq!(
        Worley::new(0, 2)
            .with_metric(Metric::Minkowski(3.0))
            .search_radius(),
        1
    );
    assert_eq!(
        Worley::new(0, 2)
            .with_output(WorleyOutput::F2)
            .search_radius(),
        2
    );
    assert!(Worley::new(0, 2).with_search_radius(2).exact());
}

#[test]
fn rejects_bad_poisson_mean() {
    assert!(Worley::new(0, 2)
        .with_points(FeaturePoints::Poisson { mean: 0.0 })
        .is_err());
    assert!(Worley::new(0, 2)
        .with_points(FeaturePoints::Poisson { mean: 17.0 })
        .is_err());
}
/// Dyadic points in about [−24, 24)³ (multiples of 1/64), so shifts by small whole
/// numbers and scalings by powers of two stay exact.
fn dyadic(n: usize, seed: u64) -> PointBuf {
    let mut r = proctex_fields::hash::SplitMix::new(seed);
    let mut b = PointBuf::default();
    for _ in 0..n {
        let mut c = || ((r.next_u64() % 3072) as f32 - 1536.0) / 64.0;
        b.push([c(), c(), c(), 0.0]);
    }
    b
}

#[test]
fn adaptive_search_equals_the_full_block_bit_for_bit() {
    // The default skips ring cells that cannot hold a nearer point; it must agree with
    // visiting the whole 5×5(×5) block, for every monotone metric, output and jitter,
    // through both the scalar and the eight-lane path.
    let pts = points(203);
    let mut a = vec![0.0; pts.len()];
    let mut b = vec![0.0; pts.len()];
    let mut ring_needed = 0;
    for dims in [2, 3] {
        for metric in [
            Metric::Euclidean,
            Metric::SquaredEuclidean,
            Metric::Manhattan,
            Metric::Chebyshev,
        ] {
            for output in OUTPUTS {
                for jitter in [0.0, 0.5, 1.0] {
                    let w = Worley::new(21, dims)
                        .with_metric(metric)
                        .with_output(output)
                        .with_jitter(jitter)
                        .with_frequency(1.7);
                    let full = w.clone().with_search_radius(2);
                    let core = w.clone().with_search_radius(1);
                    w.eval_block(pts.view(), &mut a);
                    full.eval_block(pts.view(), &mut b);
                    for i in 0..pts.len() {
                        let [x, y, z, t] = pts.view().get(i);
                        assert_eq!(a[i].to_bits(), b[i].to_bits(), "{w:?} at {i}");
                        assert_eq!(a[i].to_bits(), w.eval(x, y, z, t).to_bits());
                        ring_needed += usize::from(core.eval(x, y, z, t) != a[i]);
                    }
                }
            }
        }
    }
    // The ring matters somewhere (else this test could not fail).
    assert!(ring_needed > 0);
}

#[test]
fn periodic_cells_repeat_bit_for_bit() {
    let pts = dyadic(300, 7);
    let period = [3u32, 5, 4, 0];
    let mut base = vec![0.0; pts.len()];
    let mut moved = vec![0.0; pts.len()];
    for dims in [2, 3] {
        for metric in METRICS
            .into_iter()
            .filter(|m| *m != Metric::SquaredEuclidean)
        {
            for output in OUTPUTS {
                for pts_kind in [FeaturePoints::Cubic, FeaturePoints::Poisson { mean: 2.0 }] {
                    for freq in [1.0f32, 2.0, 0.5] {
                        let w = Worley::new(3, dims)
                            .with_metric(metric)
                            .with_output(output)
                            .with_frequency(freq)
                            .with_points(pts_kind)
                            .unwrap()
                            .with_period(period)
                            .unwrap();
                        w.eval_block(pts.view(), &mut base);
                        for axis in 0..dims {
                            let mut shifted = PointBuf::default();
                            for i in 0..pts.len() {
                                let mut q = pts.view().get(i);
                                // Two periods along `axis`, backwards on odd points.
                                let k = if i % 2 == 0 { 2.0 } else { -1.0 };
                                q[axis] += k * period[axis] as f32 / freq;
                                shifted.push(q);
                            }
                            w.eval_block(shifted.view(), &mut moved);
                            for i in 0..pts.len() {
                                assert_eq!(
                                    base[i].to_bits(),
                                    moved[i].to_bits(),
                                    "{w:?} axis {axis} point {i}"
                                );
                                let [x, y, z, t] = shifted.view().get(i);
                                assert_eq!(moved[i].to_bits(), w.eval(x, y, z, t).to_bits());
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn periodic_cells_are_not_trivially_periodic() {
    // A shift by one cell (not a period) changes the field; inside one period the
    // periodic field equals the plain one wherever no wrapped cell is in reach.
    let w = Worley::new(3, 2).with_period([8, 8, 0, 0]).unwrap();
    let plain = Worley::new(3, 2);
    let pts = dyadic(400, 9);
    let mut differ = 0;
    let mut same_inside = 0;
    for i in 0..pts.len() {
        let [x, y, _, _] = pts.view().get(i);
        let (x, y) = (x.rem_euclid(8.0), y.rem_euclid(8.0));
        differ += usize::from(w.eval(x, y, 0.0, 0.0) != w.eval(x + 1.0, y, 0.0, 0.0));
        if (2.0..6.0).contains(&x) && (2.0..6.0).contains(&y) {
            assert_eq!(w.eval(x, y, 0.0, 0.0), plain.eval(x, y, 0.0, 0.0));
            same_inside += 1;
        }
    }
    assert!(differ > 350 && same_inside > 50, "{differ} {same_inside}");
}

#[test]
fn tetrahedral_cells_refuse_a_period() {
    let t = Worley::new(1, 3)
        .with_points(FeaturePoints::Tetrahedral)
        .unwrap();
    let e = t.with_period([3, 3, 3, 0]).unwrap_err();
    assert!(e.to_string().contains("tetrahedral"), "{e}");
    let p = Worley::new(1, 3).with_period([4, 0, 0, 0]).unwrap();
    let e = p.with_points(FeaturePoints::Tetrahedral).unwrap_err();
    assert_eq!(e.name, "period");
}

#[test]
fn tetrahedral_points_have_density_one() {
    // Distinct cell values seen in a region of volume 64 count the feature points whose
    // cells reach into it: about 64 plus a boundary layer for density 1 (the cubic mode
    // gives the same count), ρ² = 12 (2D) or 144 (3D) times more with the old scaling.
    for (dims, side, steps) in [(2usize, 8.0f32, 128usize), (3, 4.0, 32)] {
        for pts in [FeaturePoints::Cubic, FeaturePoints::Tetrahedral] {
            let w = Worley::new(17, dims)
                .with_output(WorleyOutput::CellValue)
                .with_points(pts)
                .unwrap();
            let mut seen = std::collections::HashSet::new();
            let h = side / steps as f32;
            let zs = if dims == 3 { steps } else { 1 };
            for k in 0..zs {
                for j in 0..steps {
                    for i in 0..steps {
                        let p = |n: usize| (n as f32 + 0.5) * h + 0.1;
                        seen.insert(w.eval(p(i), p(j), p(k), 0.0).to_bits());
                    }
                }
            }
            let n = seen.len();
            assert!((50..=200).contains(&n), "{pts:?} {dims}D: {n} cells");
        }
    }
}
