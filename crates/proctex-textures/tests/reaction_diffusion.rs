//! Reaction-diffusion: boundedness, conservation, periodicity, pattern classes, anisotropy,
//! the enforced stability bound and thread-count invariance.

use proctex_fields::Field;
use proctex_textures::reaction_diffusion::{
    gray_scott_table, stable_step, Anisotropy, GrayScott, GrayScottPreset, Model, RdError,
    RdSampler, RdTable, Seeding, Simulation, Species, Turing,
};

// ---------------------------------------------------------------------------------------
// Analysis helpers.

/// One connected component of `plane > threshold` (4-connected, wrapping).
#[derive(Debug)]
struct Component {
    area: usize,
    /// Ratio of the principal second moments (≥ 1): 1 for a disc, large for a stripe.
    elongation: f64,
}

fn components(t: &RdTable, plane: &[f32], above: bool, threshold: f32) -> Vec<Component> {
    let (w, h) = (t.width, t.height);
    let inside = |i: usize| (plane[i] > threshold) == above;
    let mut seen = vec![false; w * h];
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if seen[start] || !inside(start) {
            continue;
        }
        seen[start] = true;
        // Unwrapped coordinates travel with each cell so the moments are right across seams.
        stack.push((start, (start % w) as i64, (start / w) as i64));
        let (mut n, mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0usize, 0.0, 0.0, 0.0, 0.0, 0.0);
        while let Some((_, x, y)) = stack.pop() {
            n += 1;
            let (xf, yf) = (x as f64, y as f64);
            sx += xf;
            sy += yf;
            sxx += xf * xf;
            syy += yf * yf;
            sxy += xf * yf;
            for (dx, dy) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                let (nx, ny) = (x + dx, y + dy);
                let j = ny.rem_euclid(h as i64) as usize * w + nx.rem_euclid(w as i64) as usize;
                if !seen[j] && inside(j) {
                    seen[j] = true;
                    stack.push((j, nx, ny));
                }
            }
        }
        let nf = n as f64;
        let (mx, my) = (sx / nf, sy / nf);
        let (cxx, cyy, cxy) = (sxx / nf - mx * mx, syy / nf - my * my, sxy / nf - mx * my);
        let tr = cxx + cyy;
        let disc = ((cxx - cyy) * (cxx - cyy) / 4.0 + cxy * cxy).sqrt();
        let (l1, l2) = (tr / 2.0 + disc, (tr / 2.0 - disc).max(1e-3));
        out.push(Component {
            area: n,
            elongation: l1 / l2,
        });
    }
    out
}

fn coverage(plane: &[f32], threshold: f32) -> f64 {
    plane.iter().filter(|&&v| v > threshold).count() as f64 / plane.len() as f64
}

/// Sums of squared wrapped central differences: (Σ gx², Σ gy²) — the diagonal of the
/// structure tensor summed over the table.
fn structure_tensor(t: &RdTable, plane: Species) -> (f64, f64) {
    let (mut jxx, mut jyy) = (0.0, 0.0);
    for y in 0..t.height as i64 {
        for x in 0..t.width as i64 {
            let gx = f64::from(t.wrapped(plane, x + 1, y) - t.wrapped(plane, x - 1, y));
            let gy = f64::from(t.wrapped(plane, x, y + 1) - t.wrapped(plane, x, y - 1));
            jxx += gx * gx;
            jyy += gy * gy;
        }
    }
    (jxx, jyy)
}

fn run_preset(p: GrayScottPreset, n: usize, steps: usize, seed: u64) -> RdTable {
    let mut sim =
        Simulation::gray_scott(n, n, GrayScott::preset(p), &Seeding::default(), seed).unwrap();
    sim.run(steps, &|_, _| {});
    sim.into_table()
}

fn summary(c: &[Component]) -> (usize, usize, f64) {
    let largest = c.iter().map(|c| c.area).max().unwrap_or(0);
    // Median elongation of the pieces of at least 5 cells (a 1- or 2-cell speck has no
    // meaningful shape, and one odd piece should not decide the class).
    let mut el: Vec<f64> = c
        .iter()
        .filter(|c| c.area >= 5)
        .map(|c| c.elongation)
        .collect();
    el.sort_by(f64::total_cmp);
    let median = if el.is_empty() { 0.0 } else { el[el.len() / 2] };
    (c.len(), largest, median)
}

// ---------------------------------------------------------------------------------------
// Properties.

#[test]
fn every_preset_stays_in_the_unit_interval() {
    for p in GrayScottPreset::ALL {
        let t = run_preset(p, 64, 2000, 11);
        for (name, plane) in [("u", &t.u), ("v", &t.v)] {
            let bad = plane.iter().find(|&&x| !(0.0..=1.0).contains(&x));
            assert!(bad.is_none(), "{}: {name} left [0, 1]: {bad:?}", p.name());
        }
    }
}

#[test]
fn pure_diffusion_conserves_the_total() {
    // v = 0 and F = k = 0 switch every reaction term off: u only diffuses.
    let n = 64;
    let u: Vec<f32> = (0..n * n)
        .map(|i| ((i * 7919) % 1000) as f32 / 1000.0)
        .collect();
    let total0: f64 = u.iter().map(|&x| f64::from(x)).sum();
    let model = GrayScott {
        feed: 0.0,
        kill: 0.0,
        ..GrayScott::pearson(0.0, 0.0)
    };
    let mut sim =
        Simulation::from_state(n, n, Model::GrayScott(model), u, vec![0.0; n * n], 1).unwrap();
    sim.run(500, &|_, _| {});
    let total1: f64 = sim.u().iter().map(|&x| f64::from(x)).sum();
    // Rounding only: about n² cells × 500 steps × ε(f32) × |u| in the worst case, far less
    // in practice; a real leak (a wrong stencil weight) changes the total by whole percents.
    assert!(
        (total1 - total0).abs() / total0 < 1e-4,
        "{total0} -> {total1}"
    );
    assert!(sim.v().iter().all(|&v| v == 0.0));
    // And the field really diffused: its variance dropped.
    let var = |p: &[f32]| {
        let m = p.iter().map(|&x| f64::from(x)).sum::<f64>() / p.len() as f64;
        p.iter().map(|&x| (f64::from(x) - m).powi(2)).sum::<f64>() / p.len() as f64
    };
    assert!(var(sim.u()) < 0.01 * 0.083, "variance {}", var(sim.u()));
}

#[test]
fn gray_scott_without_feed_and_kill_conserves_u_plus_v() {
    // With F = k = 0 the reaction only moves mass from u to v (u + 2v -> 3v); diffusion
    // conserves each total, so Σ(u + v) is constant.
    let n = 64;
    let model = GrayScott::pearson(0.0, 0.0);
    let mut sim = Simulation::gray_scott(n, n, model, &Seeding::default(), 5).unwrap();
    let total = |s: &Simulation| -> f64 {
        s.u()
            .iter()
            .zip(s.v())
            .map(|(&a, &b)| f64::from(a) + f64::from(b))
            .sum()
    };
    let t0 = total(&sim);
    let v0: f64 = sim.v().iter().map(|&x| f64::from(x)).sum();
    sim.run(500, &|_, _| {});
    let v1: f64 = sim.v().iter().map(|&x| f64::from(x)).sum();
    assert!((total(&sim) - t0).abs() / t0 < 1e-4);
    assert!(v1 > v0 * 1.01, "the reaction ran: v {v0} -> {v1}");
}

#[test]
fn shifting_the_seed_by_a_wrap_shifts_the_result_exactly() {
    let (w, h) = (48, 40);
    let model = GrayScott::preset(GrayScottPreset::Stripes);
    let sim0 = Simulation::gray_scott(w, h, model, &Seeding::default(), 9).unwrap();
    let (dx, dy) = (17, 29);
    let shift = |p: &[f32]| -> Vec<f32> {
        (0..w * h)
            .map(|i| p[((i / w + h - dy % h) % h) * w + (i % w + w - dx % w) % w])
            .collect()
    };
    let mut a = sim0.clone();
    let mut b = Simulation::from_state(
        w,
        h,
        Model::GrayScott(model),
        shift(sim0.u()),
        shift(sim0.v()),
        9,
    )
    .unwrap();
    a.run(400, &|_, _| {});
    b.run(400, &|_, _| {});
    let expect = shift(a.v());
    assert!(expect
        .iter()
        .zip(b.v())
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_ne!(
        a.v(),
        b.v(),
        "the shift must matter (the pattern is not uniform)"
    );
}

#[test]
fn the_table_tiles_its_seams_are_like_the_interior() {
    let t = run_preset(GrayScottPreset::Labyrinth, 64, 1500, 2);
    let (w, h) = (t.width, t.height);
    let step = |x0: usize, x1: usize, y: usize| (t.v[y * w + x0] - t.v[y * w + x1]).abs();
    let seam = (0..h).map(|y| step(w - 1, 0, y)).fold(0.0f32, f32::max);
    let interior = (0..h).flat_map(|y| (0..w - 1).map(move |x| (x, y)));
    let inner = interior
        .map(|(x, y)| step(x, x + 1, y))
        .fold(0.0f32, f32::max);
    assert!(
        seam <= inner * 1.0001,
        "seam jump {seam} above interior max {inner}"
    );
    assert!(inner > 0.05, "a pattern formed");
}

#[test]
fn spots_preset_makes_many_round_separate_spots() {
    let t = run_preset(GrayScottPreset::Spots, 128, 5000, 3);
    let c = components(&t, &t.v, true, 0.2);
    let (count, largest, el) = summary(&c);
    let cover = coverage(&t.v, 0.2);
    assert!(count >= 40, "{count} spots");
    assert!(largest < 200, "largest spot {largest} cells");
    assert!(el < 1.5, "median elongation {el}");
    assert!((0.1..0.4).contains(&cover), "coverage {cover}");
}

#[test]
fn stripes_preset_makes_elongated_worms() {
    let t = run_preset(GrayScottPreset::Stripes, 128, 5000, 3);
    let c = components(&t, &t.v, true, 0.2);
    let (count, largest, el) = summary(&c);
    let cover = coverage(&t.v, 0.2);
    // Worms: long thin pieces (seeds 1–7 give a median elongation of 24–36 and 19–30 pieces
    // of at most ~450 cells), unlike the labyrinth's few large, folded pieces.
    assert!(
        el > 10.0,
        "median elongation {el} ({count} pieces, largest {largest})"
    );
    assert!(
        count < 40 && largest < 800,
        "{count} pieces, largest {largest}"
    );
    assert!((0.28..0.38).contains(&cover), "coverage {cover}");
}

#[test]
fn labyrinth_preset_makes_a_connected_maze() {
    let t = run_preset(GrayScottPreset::Labyrinth, 128, 5000, 3);
    let c = components(&t, &t.v, true, 0.2);
    let (count, largest, el) = summary(&c);
    let cover = coverage(&t.v, 0.2);
    // A maze: a few large folded pieces (seeds 1–7: 7–9 pieces, the largest 1600–3800
    // cells) covering more than the worms do.
    assert!(
        count <= 12 && largest >= 1200,
        "{count} pieces, largest {largest} (el {el})"
    );
    assert!((0.38..0.5).contains(&cover), "coverage {cover}");
}

#[test]
fn holes_preset_makes_round_holes_in_a_connected_plane() {
    let t = run_preset(GrayScottPreset::Holes, 128, 5000, 3);
    let cover = coverage(&t.v, 0.2);
    assert!(cover > 0.6, "coverage {cover}");
    let plane = components(&t, &t.v, true, 0.2);
    assert_eq!(plane.len(), 1, "the v-rich phase is one connected piece");
    let holes = components(&t, &t.v, false, 0.2);
    let (count, largest, el) = summary(&holes);
    assert!(count >= 40, "{count} holes");
    assert!(
        largest < 200 && el < 1.6,
        "largest hole {largest}, elongation {el}"
    );
}

#[test]
fn mitosis_preset_splits_a_few_seeds_into_many_spots() {
    let n = 128;
    let seeding = Seeding::Squares {
        count: 3,
        size: 8,
        jitter: 0.01,
    };
    let model = GrayScott::preset(GrayScottPreset::Mitosis);
    let mut sim = Simulation::gray_scott(n, n, model, &seeding, 4).unwrap();
    sim.run(1000, &|_, _| {});
    let early = components(&sim.table(), sim.v(), true, 0.2).len();
    sim.run(5000, &|_, _| {});
    let t = sim.into_table();
    let late = components(&t, &t.v, true, 0.2);
    let (count, _, el) = summary(&late);
    assert!(
        count >= 4 * early.max(1) && count >= 20,
        "{early} -> {count} spots"
    );
    assert!(el < 1.8, "the pieces are spots: elongation {el}");
}

#[test]
fn anisotropic_diffusion_aligns_stripes_with_the_fast_axis() {
    let n = 96;
    for (a, x_fast) in [
        (Anisotropy { x: 1.0, y: 0.3 }, true),
        (Anisotropy { x: 0.3, y: 1.0 }, false),
    ] {
        let model = GrayScott::preset(GrayScottPreset::Stripes).with_anisotropy(a);
        let mut sim = Simulation::gray_scott(n, n, model, &Seeding::default(), 8).unwrap();
        sim.run(4000, &|_, _| {});
        let t = sim.into_table();
        let (jxx, jyy) = structure_tensor(&t, Species::V);
        // Stripes parallel to x vary along y: the gradient energy sits in jyy.
        let ratio = if x_fast { jyy / jxx } else { jxx / jyy };
        assert!(ratio > 3.0, "{a:?}: jxx {jxx:.2}, jyy {jyy:.2}");
    }
    // The isotropic run has no such preference (seeds 1–7: ratios 0.58–1.29, against 8.7–25
    // for the anisotropic runs).
    let t = run_preset(GrayScottPreset::Stripes, n, 4000, 8);
    let (jxx, jyy) = structure_tensor(&t, Species::V);
    assert!(
        (1.0 / 3.0..3.0).contains(&(jxx / jyy)),
        "isotropic: jxx {jxx:.2}, jyy {jyy:.2}"
    );
}

#[test]
fn turing_system_forms_spots() {
    let n = 96;
    let mut sim = Simulation::turing(n, n, Turing::default(), 5).unwrap();
    sim.run(6000, &|_, _| {});
    let t = sim.into_table();
    assert!(t.u.iter().chain(&t.v).all(|x| x.is_finite() && *x >= 0.0));
    let mean = t.v.iter().sum::<f32>() / t.v.len() as f32;
    // Spots are the low-b islands.
    let spots = components(&t, &t.v, false, mean * 0.5);
    let (count, largest, el) = summary(&spots);
    assert!(count >= 30, "{count} spots");
    assert!(
        largest < 100 && el < 2.5,
        "largest {largest}, elongation {el}"
    );
}

#[test]
fn anisotropic_turing_spots_are_stretched() {
    let n = 96;
    let model = Turing::default().with_anisotropy(Anisotropy { x: 1.0, y: 0.25 });
    let mut sim = Simulation::turing(n, n, model, 5).unwrap();
    sim.run(6000, &|_, _| {});
    let t = sim.into_table();
    let (jxx, jyy) = structure_tensor(&t, Species::V);
    assert!(jyy > 2.0 * jxx, "jxx {jxx:.2}, jyy {jyy:.2}");
}

#[test]
fn a_step_above_the_bound_is_refused_with_the_bound_and_the_value() {
    let g = GrayScott::preset(GrayScottPreset::Spots);
    let bound = 1.0 / (4.0 * GrayScott::PEARSON_DU + g.feed);
    assert!((g.max_stable_dt() - bound).abs() < 1e-6);
    let bad = g.with_dt(1.2);
    let err = Simulation::gray_scott(32, 32, bad, &Seeding::default(), 1).unwrap_err();
    match err {
        RdError::UnstableStep {
            species,
            dt,
            bound: b,
        } => {
            assert_eq!(species, "u");
            assert_eq!(dt, 1.2);
            assert!((b - bound).abs() < 1e-6);
        }
        other => panic!("wrong error {other:?}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("1.2") && msg.contains(&format!("{bound}")),
        "{msg}"
    );
    // Exactly at the bound is accepted.
    assert!(g.with_dt(g.max_stable_dt()).validate().is_ok());
    // Anisotropy enters the bound: 1 / (2 D (αx + αy) + λ).
    let a = Anisotropy { x: 3.0, y: 1.0 };
    assert!(g.with_anisotropy(a).validate().is_err());
    assert!((stable_step(0.25, a, 0.0) - 0.5).abs() < 1e-7);
    // Turk's Da = 1/4 at dt = 1 sits on the reaction-free bound and is refused once the
    // reaction's decay is counted.
    let turk = Turing {
        da: 0.25,
        db: 0.0625,
        ..Turing::default()
    };
    assert!(matches!(
        turk.validate(),
        Err(RdError::UnstableStep { species: "a", .. })
    ));
}

#[test]
fn the_bound_is_where_pure_diffusion_stops_creating_extrema() {
    // The Nyquist checkerboard is the mode the bound is set by: at dt = 1/(4D) the step maps
    // it to its negation exactly, below it decays, so the maximum never grows.
    let n = 16;
    let board: Vec<f32> = (0..n * n)
        .map(|i| if (i % n + i / n) % 2 == 0 { 1.0 } else { 0.0 })
        .collect();
    let d = 0.2;
    let model = GrayScott {
        feed: 0.0,
        kill: 0.0,
        du: d,
        dv: d,
        dt: 1.0 / (4.0 * d),
        anisotropy: Anisotropy::ISOTROPIC,
    };
    let mut sim = Simulation::from_state(
        n,
        n,
        Model::GrayScott(model),
        board.clone(),
        vec![0.0; n * n],
        0,
    )
    .unwrap();
    sim.step();
    assert!(sim.u().iter().all(|&x| (0.0..=1.0).contains(&x)));
    let model = GrayScott {
        dt: 0.9 / (4.0 * d),
        ..model
    };
    let mut sim =
        Simulation::from_state(n, n, Model::GrayScott(model), board, vec![0.0; n * n], 0).unwrap();
    sim.run(60, &|_, _| {});
    let (lo, hi) = sim
        .u()
        .iter()
        .fold((1.0f32, 0.0f32), |a, &x| (a.0.min(x), a.1.max(x)));
    assert!(hi - lo < 1e-3 && lo >= 0.0 && hi <= 1.0, "{lo} {hi}");
}

#[test]
fn bad_sizes_and_parameters_are_errors() {
    let g = GrayScott::preset(GrayScottPreset::Spots);
    assert!(matches!(
        Simulation::gray_scott(2, 10, g, &Seeding::default(), 1),
        Err(RdError::InvalidSize {
            width: 2,
            height: 10
        })
    ));
    assert!(matches!(
        Simulation::gray_scott(1 << 20, 1 << 20, g, &Seeding::default(), 1),
        Err(RdError::InvalidSize { .. })
    ));
    let nan = GrayScott {
        feed: f32::NAN,
        ..g
    };
    assert!(matches!(
        nan.validate(),
        Err(RdError::InvalidParameter { name: "feed", .. })
    ));
    assert!(matches!(
        Simulation::from_state(4, 4, Model::GrayScott(g), vec![0.0; 15], vec![0.0; 16], 0),
        Err(RdError::LengthMismatch {
            expected: 16,
            found: 15
        })
    ));
}

#[test]
fn results_are_bit_identical_for_any_thread_count() {
    let n = 160; // large enough that the rows are split into bands
    let model = GrayScott::preset(GrayScottPreset::Labyrinth);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = Simulation::gray_scott(n, n, model, &Seeding::default(), 6).unwrap();
            sim.run(300, &|_, _| {});
            sim.into_table()
        })
    };
    let one = run(1);
    for threads in [2, 3, 5] {
        let t = run(threads);
        assert!(
            one.u
                .iter()
                .zip(&t.u)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{threads}"
        );
        assert!(
            one.v
                .iter()
                .zip(&t.v)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{threads}"
        );
    }
}

#[test]
fn seeding_is_deterministic_and_seed_sensitive() {
    let g = GrayScott::preset(GrayScottPreset::Spots);
    for seeding in [
        Seeding::default(),
        Seeding::Squares {
            count: 5,
            size: 6,
            jitter: 0.01,
        },
    ] {
        let a = Simulation::gray_scott(32, 32, g, &seeding, 1)
            .unwrap()
            .into_table();
        let b = Simulation::gray_scott(32, 32, g, &seeding, 1)
            .unwrap()
            .into_table();
        let c = Simulation::gray_scott(32, 32, g, &seeding, 2)
            .unwrap()
            .into_table();
        assert_eq!(a, b);
        assert_ne!(a.v, c.v);
        assert!(a.v.iter().any(|&v| v > 0.2), "something was seeded");
    }
}

#[test]
fn progress_reports_monotonically_up_to_the_total() {
    use std::cell::RefCell;
    let calls = RefCell::new(Vec::new());
    let g = GrayScott::preset(GrayScottPreset::Spots);
    let mut sim = Simulation::gray_scott(16, 16, g, &Seeding::default(), 1).unwrap();
    sim.run(250, &|done, total| calls.borrow_mut().push((done, total)));
    let calls = calls.into_inner();
    assert_eq!(calls.last(), Some(&(250, 250)));
    assert!(calls.windows(2).all(|w| w[0].0 < w[1].0));
    assert!(calls.len() >= 100 && calls.len() <= 260);
    assert_eq!(sim.steps(), 250);
}

#[test]
fn the_sampler_is_periodic_continuous_and_exact_at_cell_centres() {
    let t = gray_scott_table(
        40,
        24,
        GrayScott::preset(GrayScottPreset::Labyrinth),
        &Seeding::default(),
        1,
        800,
        &|_, _| {},
    )
    .unwrap();
    let (w, h) = (t.width as f32, t.height as f32);
    // Cell centres read the cells (up to the f32 rounding of the centre coordinate).
    for (i, j) in [(0usize, 0usize), (39, 23), (17, 5)] {
        let s = (i as f32 + 0.5) / w;
        let tt = (j as f32 + 0.5) / h;
        assert!((t.sample(Species::V, s, tt) - t.v[j * t.width + i]).abs() < 1e-6);
    }
    // One period away is the same value (up to the rounding of the shifted coordinate).
    for k in 0..50 {
        let (s, tt) = (k as f32 * 0.0193, k as f32 * 0.031);
        let a = t.sample(Species::V, s, tt);
        let b = t.sample(Species::V, s + 1.0, tt - 2.0);
        assert!((a - b).abs() < 1e-4, "{a} vs {b}");
    }
    // Continuous across the seam: the jump over the edge is as small as between neighbours.
    let eps = 1e-4;
    for k in 0..24 {
        let tt = (k as f32 + 0.3) / h;
        let across = (t.sample(Species::V, 1.0 - eps, tt) - t.sample(Species::V, eps, tt)).abs();
        assert!(across < 0.01, "seam jump {across}");
    }
    let f = RdSampler {
        table: std::sync::Arc::new(t.clone()),
        species: Species::U,
        scale: 2.0,
        frequency: 1.0,
    };
    assert_eq!(
        f.eval(0.3, 0.7, 0.0, 0.0),
        2.0 * t.sample(Species::U, 0.3, 0.7)
    );
    assert!(t.sample(Species::V, f32::NAN, 0.0).is_nan());
}

#[test]
fn the_sampler_frequency_scales_the_period() {
    let t = gray_scott_table(
        32,
        32,
        GrayScott::preset(GrayScottPreset::Spots),
        &Seeding::default(),
        4,
        600,
        &|_, _| {},
    )
    .unwrap();
    let t = std::sync::Arc::new(t);
    let f = RdSampler {
        table: t.clone(),
        species: Species::V,
        scale: 1.0,
        frequency: 4.0,
    };
    for k in 0..20 {
        let (x, y) = (k as f32 * 0.0123, k as f32 * 0.0071);
        assert!((f.eval(x, y, 0.0, 0.0) - f.eval(x + 0.25, y - 0.5, 0.0, 0.0)).abs() < 1e-4);
        assert_eq!(
            f.eval(x, y, 0.0, 0.0),
            t.sample(Species::V, 4.0 * x, 4.0 * y)
        );
    }
}

#[test]
fn hostile_parameters_are_errors_not_panics() {
    let g = GrayScott::preset(GrayScottPreset::Spots);
    let cases = [
        GrayScott { du: -1.0, ..g },
        GrayScott {
            dv: f32::INFINITY,
            ..g
        },
        GrayScott { dt: 0.0, ..g },
        GrayScott { dt: -1.0, ..g },
        GrayScott { kill: 2.0, ..g },
        g.with_anisotropy(Anisotropy {
            x: f32::NAN,
            y: 1.0,
        }),
        g.with_anisotropy(Anisotropy { x: 0.0, y: 0.0 }),
    ];
    for c in cases {
        assert!(
            Simulation::gray_scott(8, 8, c, &Seeding::default(), 1).is_err(),
            "{c:?}"
        );
    }
    let seedings = [
        Seeding::Squares {
            count: 1_000_000,
            size: 1_000_000,
            jitter: 0.01,
        },
        Seeding::Squares {
            count: 0,
            size: 0,
            jitter: 0.0,
        },
        Seeding::Noise {
            frequency: f32::NAN,
            threshold: 0.0,
            jitter: 0.01,
        },
        Seeding::Noise {
            frequency: 0.1,
            threshold: 0.0,
            jitter: 7.0,
        },
    ];
    for s in &seedings {
        // Either a clean error or a valid state; never a panic.
        if let Ok(mut sim) = Simulation::gray_scott(8, 8, g, s, 1) {
            sim.run(3, &|_, _| {});
            assert!(sim.v().iter().all(|v| v.is_finite()));
        }
    }
    let t = Turing {
        s: f32::NAN,
        ..Turing::default()
    };
    assert!(Simulation::turing(8, 8, t, 1).is_err());
    // Non-finite initial states run without panicking (and stay local to the bad cells'
    // neighbourhoods, which is the caller's business).
    let mut u = vec![1.0; 64];
    u[5] = f32::NAN;
    let mut sim = Simulation::from_state(8, 8, Model::GrayScott(g), u, vec![0.0; 64], 0).unwrap();
    sim.run(2, &|_, _| {});
}

/// FNV-1a over the bits of both planes.
fn fingerprint(t: &RdTable) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for x in t.u.iter().chain(&t.v) {
        for b in x.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

#[test]
fn reference_fingerprint() {
    // A regression reference: the exact bits of a small run. If a deliberate change to the
    // scheme (the per-cell expression, the seeding) changes them, check the other tests and
    // the pictures first, then update the constant and say why in the commit; do not just
    // update it to pass. IEEE-754 f32 without FMA gives the same bits on every platform.
    let seeding = Seeding::Squares {
        count: 6,
        size: 5,
        jitter: 0.01,
    };
    let g = GrayScott::preset(GrayScottPreset::Mitosis);
    let t = gray_scott_table(32, 24, g, &seeding, 42, 250, &|_, _| {}).unwrap();
    assert_eq!(
        fingerprint(&t),
        // The seeding jitter comes from the lattice hash key `(seed ⊕ x·p₀) + y·p₁`; a change
        // of it changes this value, and the structural tests above are checked first.
        0xc549_a41d_0d41_47bc,
        "fingerprint changed: {:#x}",
        fingerprint(&t)
    );
}

#[test]
fn to_table_keeps_the_cells_and_the_uv_convention() {
    let t = gray_scott_table(
        12,
        8,
        GrayScott::preset(GrayScottPreset::Spots),
        &Seeding::default(),
        2,
        50,
        &|_, _| {},
    )
    .unwrap();
    let table = t.to_table(Species::V).unwrap();
    assert_eq!(
        (table.width(), table.height(), table.channels()),
        (12, 8, 1)
    );
    for j in 0..8 {
        for i in 0..12 {
            assert_eq!(table.texel(i, j)[0], t.v[j * 12 + i]);
        }
    }
    // The top image row (first in memory) is the last simulation row.
    assert_eq!(&table.data()[..12], &t.v[7 * 12..8 * 12]);
}
