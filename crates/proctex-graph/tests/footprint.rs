//! Footprints: a zero footprint is point sampling (the same bits), a wider one removes
//! the detail above its Nyquist limit, transforms scale it, and renders with it are the
//! same for any tile split and thread count.

use proctex_fields::Points;
use proctex_graph::program::{Fade, Footprint, Program};
use proctex_graph::render::{pixel_footprint, render_with};
use proctex_graph::Graph;
use proctex_textures::render::RenderSpec;

fn program(body: &str) -> Program {
    let text = format!("format = \"proctex/1\"\nseed = 5\n{body}\n[outputs.out]\nnode = \"n\"\n");
    let doc = proctex_graph::load(&text, None).unwrap();
    let graph = Graph::compile(&doc).unwrap();
    graph.output(Some("out")).unwrap().program.clone()
}

/// `n` scattered points in [−4, 4)² (z = 0.25, t = 0).
fn points(n: usize) -> [Vec<f32>; 4] {
    let mut s = 0x1234_5678u32;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        (s >> 8) as f32 / (1u32 << 24) as f32 * 8.0 - 4.0
    };
    let x: Vec<f32> = (0..n).map(|_| next()).collect();
    let y: Vec<f32> = (0..n).map(|_| next()).collect();
    [x, y, vec![0.25; n], vec![0.0; n]]
}

fn eval(p: &Program, pts: &[Vec<f32>; 4], fp: Footprint<'_>) -> Vec<f32> {
    let mut out = vec![0.0; pts[0].len() * p.channels()];
    let view = Points::new(&pts[0], &pts[1], &pts[2], &pts[3]);
    p.eval_block_with(view, fp, &mut p.scratch(), &mut out);
    out
}

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

const FILTERING: &[&str] = &[
    "[nodes.n]\ntype = \"fractal\"\nsource = { type = \"perlin\", frequency = 3.0 }\noctaves = 7",
    "[nodes.n]\ntype = \"fractal\"\nkind = \"turbulence\"\nsource = { type = \"simplex\" }\noctaves = 5\nfrequency = 4.0",
    "[nodes.n]\ntype = \"fractal\"\nkind = \"ridged\"\nsource = { type = \"perlin\" }\noctaves = 6\nfrequency = 2.0",
    "[nodes.n]\ntype = \"fractal\"\nkind = \"hybrid\"\nsource = { type = \"value\", frequency = 2.0 }\noctaves = 6",
    "[nodes.n]\ntype = \"checker_aa\"\nfrequency = 8.0",
    "[nodes.n]\ntype = \"checker_aa\"\nfrequency = 8.0\nfootprint = 0.01",
    "[nodes.n]\ntype = \"stripes_aa\"\nfrequency = 5.0",
    "[nodes.n]\ntype = \"dots\"\nfrequency = 6.0",
    "[nodes.n]\ntype = \"bricks\"",
    "[nodes.n]\ntype = \"transform\"\nscale = 3.0\nrotate = [0.0, 0.0, 30.0]\nsource = { type = \"fractal\", source = { type = \"worley\" }, octaves = 4 }",
    "[nodes.n]\ntype = \"marble\"",
    STRATA,
];

/// A repeating ramp of twice the distance to a plane: bands 0.5 wide, the narrowest stop
/// interval 0.25 of the ramp (0.125 of the domain).
const STRATA: &str = "[nodes.d]\ntype = \"plane_distance\"\nnormal = [1.0, 0.0, 0.0]\n[nodes.n]\ntype = \"color_ramp\"\nrepeat = true\ninput = { type = \"scale_bias\", source = { ref = \"d\" }, scale = 2.0 }\nstops = [{ at = 0.0, color = [0.0, 0.0, 0.0] }, { at = 0.25, color = [1.0, 1.0, 1.0] }, { at = 1.0, color = [0.0, 0.0, 0.0] }]";

#[test]
fn fade_weights_follow_the_smoothstep_of_pbrt() {
    assert_eq!(Fade::weight(0.0), 1.0);
    assert_eq!(Fade::weight(0.3), 1.0);
    assert_eq!(Fade::weight(0.41), 0.0);
    assert_eq!(Fade::weight(1e9), 0.0);
    // log₂(0.5 / c) = 0.5: the middle of smoothstep(0.3, 0.7, ·).
    let mid = Fade::weight(0.5 * 2f32.powf(-0.5));
    assert!((mid - 0.5).abs() < 1e-5, "{mid}");
    let mut last = 1.0;
    for k in 0..200 {
        let g = Fade::weight(0.28 + 0.0007 * k as f32);
        assert!(
            g <= last && (0.0..=1.0).contains(&g),
            "not monotone at {k}: {g}"
        );
        last = g;
    }
}

#[test]
fn a_zero_footprint_gives_the_point_sampled_bits() {
    let pts = points(1000);
    let zeros = vec![0.0f32; 1000];
    for body in FILTERING {
        let p = program(body);
        let point = eval(&p, &pts, Footprint::Zero);
        let mut direct = vec![0.0; point.len()];
        let view = Points::new(&pts[0], &pts[1], &pts[2], &pts[3]);
        p.eval_block(view, &mut p.scratch(), &mut direct);
        assert_eq!(bits(&point), bits(&direct), "{body}");
        assert_eq!(
            bits(&point),
            bits(&eval(&p, &pts, Footprint::Uniform(0.0))),
            "{body}"
        );
        assert_eq!(
            bits(&point),
            bits(&eval(&p, &pts, Footprint::PerPoint(&zeros))),
            "{body}"
        );
    }
}

#[test]
fn a_footprint_within_the_nyquist_limit_of_every_octave_changes_no_fractal() {
    // The finest octave of 7 at frequency 3 has 3·2⁶ = 192 cycles per unit: a footprint of
    // 1/1024 gives 0.19 cycles, under the 0.31 where the fade starts.
    let p = program(FILTERING[0]);
    let pts = points(1000);
    let point = eval(&p, &pts, Footprint::Zero);
    assert_eq!(
        bits(&point),
        bits(&eval(&p, &pts, Footprint::Uniform(1.0 / 1024.0)))
    );
    // At 1/512 the finest octave (0.375 cycles) is faded and the values move.
    assert_ne!(
        bits(&point),
        bits(&eval(&p, &pts, Footprint::Uniform(1.0 / 512.0)))
    );
}

/// Mean squared difference of horizontal and vertical neighbours: the energy of the
/// highest frequencies of a `side × side` image.
fn roughness(v: &[f32], side: usize) -> f64 {
    let mut s = 0.0;
    for j in 0..side - 1 {
        for i in 0..side - 1 {
            let a = f64::from(v[j * side + i]);
            s += (a - f64::from(v[j * side + i + 1])).powi(2);
            s += (a - f64::from(v[(j + 1) * side + i])).powi(2);
        }
    }
    s / (2 * (side - 1) * (side - 1)) as f64
}

#[test]
fn a_wider_footprint_lowers_the_high_frequency_energy() {
    let side = 128;
    for body in [FILTERING[0], FILTERING[1], FILTERING[4]] {
        let p = program(body);
        // Off the pixel centres, so that checker edges fall inside pixel boxes.
        let mut pts: [Vec<f32>; 4] = Default::default();
        for j in 0..side {
            for i in 0..side {
                pts[0].push((i as f32 + 0.3) / side as f32);
                pts[1].push((j as f32 + 0.3) / side as f32);
                pts[2].push(0.0);
                pts[3].push(0.0);
            }
        }
        let energies: Vec<f64> = [0.0, 1.0, 4.0, 32.0]
            .iter()
            .map(|k| roughness(&eval(&p, &pts, Footprint::Uniform(k / side as f32)), side))
            .collect();
        for w in energies.windows(2) {
            assert!(w[1] < w[0], "{body}: {energies:?}");
        }
        // 32 pixels wide is past the Nyquist limit of every octave, and one whole period
        // of the checker: almost nothing is left.
        assert!(energies[3] < 0.01 * energies[0], "{body}: {energies:?}");
    }
}

#[test]
fn a_footprint_wider_than_every_octave_leaves_the_sources_mean() {
    let p = program(FILTERING[0]);
    let pts = points(500);
    let v = eval(&p, &pts, Footprint::Uniform(100.0));
    assert!(
        v.iter().all(|x| x.to_bits() == v[0].to_bits()),
        "not constant"
    );
    // Perlin noise has mean 0; the measured mean of one block is within a few hundredths.
    assert!(v[0].abs() < 0.05, "{}", v[0]);
}

#[test]
fn a_box_over_a_whole_checker_period_is_grey() {
    let p = program(FILTERING[4]);
    let pts = points(500);
    for v in eval(&p, &pts, Footprint::Uniform(2.0 / 8.0)) {
        assert!((v - 0.5).abs() < 1e-5, "{v}");
    }
}

#[test]
fn a_transform_scales_the_footprint() {
    let fine = program(FILTERING[4]);
    let scaled = program(
        "[nodes.n]\ntype = \"transform\"\nscale = 4.0\nsource = { type = \"checker_aa\", frequency = 2.0 }",
    );
    let pts = points(500);
    let a = eval(&fine, &pts, Footprint::Uniform(0.05));
    let b = eval(&scaled, &pts, Footprint::Uniform(0.05));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-3, "{x} vs {y}");
    }
    assert!(a.iter().any(|x| *x > 0.01 && *x < 0.99), "no filtered edge");
}

#[test]
fn filtered_renders_do_not_depend_on_tiles_or_threads() {
    let text = format!(
        "format = \"proctex/1\"\nseed = 5\n{}\n[outputs.out]\nnode = \"n\"\n",
        FILTERING[1]
    );
    let graph = Graph::compile(&proctex_graph::load(&text, None).unwrap()).unwrap();
    let out = graph.output(None).unwrap();
    let spec = |tile| RenderSpec {
        tile,
        window: [-1.0, 0.0, 3.0, 2.0],
        ..RenderSpec::new(96, 48, 1)
    };
    assert_eq!(pixel_footprint(&spec(16)), 4.0 / 96.0);
    let run = |threads: usize, tile: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| render_with(out, &spec(tile), true, &|_, _| {}).data)
    };
    let one = run(1, 16);
    assert_eq!(bits(&one), bits(&run(2, 64)));
    assert_ne!(
        bits(&one),
        bits(&render_with(out, &spec(16), false, &|_, _| {}).data),
        "the footprint of a 4/96 pixel fades this fractal's finest octaves"
    );
}

#[test]
fn a_ramp_of_a_distance_is_point_sampled_to_its_nyquist_limit_and_averaged_past_it() {
    let p = program(STRATA);
    let pts = points(400);
    let point = eval(&p, &pts, Footprint::Zero);
    // The input changes by 2 per unit: a footprint of 0.06 spans 0.12 of the ramp, under
    // half its narrowest interval (0.125): the point colours stand.
    assert_eq!(
        bits(&point),
        bits(&eval(&p, &pts, Footprint::Uniform(0.06)))
    );
    assert_ne!(bits(&point), bits(&eval(&p, &pts, Footprint::Uniform(0.2))));
    // Past one period (h = 2 · 1 ≥ 1) every point gets the ramp's mean over a period: the
    // triangle 0 → 1 → 0 averages 1/2. The midpoint rule (8 cells of 1/8) is exact on the
    // linear pieces; each of the two cells holding a kink (slope jump 4 + 4/3) errs by at
    // most jump · (1/8)² / 8 of its weight 1/8, so |error| ≤ 2.6e-3.
    for c in eval(&p, &pts, Footprint::Uniform(1.0)) {
        assert!((c - 0.5).abs() < 2.6e-3, "{c}");
    }
}
