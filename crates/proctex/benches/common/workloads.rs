//! The benchmark workloads, shared by `benches/peers.rs` (criterion) and
//! `examples/bench_table.rs` (the one-command table): the same grids and coordinates for
//! proctex and its peers, output written to an f32 buffer.
#![allow(dead_code, unreachable_pub, missing_docs)]

use proctex::fields::fractal::{Fractal, FractalParams};
use proctex::fields::improved::ImprovedPerlin;
use proctex::fields::perlin::Perlin;
use proctex::fields::simplex::Simplex;
use proctex::fields::worley::Worley;
use proctex::{Field, Points};

/// Fills an output buffer with one workload's values.
pub type Runner = Box<dyn FnMut(&mut [f32])>;

/// A named workload run by a named crate; `run` fills `out` (length `samples`).
pub struct Case {
    pub workload: &'static str,
    pub krate: &'static str,
    pub samples: usize,
    pub run: Runner,
}

/// Low-frequency step (about 100 samples per lattice cell) and the high-frequency step
/// where branchy implementations slow down.
pub const STEP: f32 = 0.01;
pub const STEP_HF: f32 = 0.17;

/// Evaluates a proctex field over an n×n grid at `step`, row by row.
fn grid2<F: Field + 'static>(f: F, n: usize, step: f32) -> Runner {
    let xs: Vec<f32> = (0..n).map(|i| i as f32 * step).collect();
    let zeros = vec![0.0f32; n];
    let mut ys = vec![0.0f32; n];
    Box::new(move |out: &mut [f32]| {
        for (j, row) in out.chunks_mut(n).enumerate() {
            ys.fill(j as f32 * step);
            f.eval_block(Points::new(&xs, &ys, &zeros, &zeros), row);
        }
    })
}

fn grid3<F: Field + 'static>(f: F, n: usize, step: f32) -> Runner {
    let xs: Vec<f32> = (0..n).map(|i| i as f32 * step).collect();
    let zeros = vec![0.0f32; n];
    let mut ys = vec![0.0f32; n];
    let mut zs = vec![0.0f32; n];
    Box::new(move |out: &mut [f32]| {
        for (r, row) in out.chunks_mut(n).enumerate() {
            ys.fill((r % n) as f32 * step);
            zs.fill((r / n) as f32 * step);
            f.eval_block(Points::new(&xs, &ys, &zs, &zeros), row);
        }
    })
}

fn noise_rs_2d<N: noise::NoiseFn<f64, 2> + 'static>(f: N, n: usize, step: f32) -> Runner {
    Box::new(move |out: &mut [f32]| {
        for (k, o) in out.iter_mut().enumerate() {
            let (i, j) = (k % n, k / n);
            *o = f.get([f64::from(i as f32 * step), f64::from(j as f32 * step)]) as f32;
        }
    })
}

fn noise_rs_3d<N: noise::NoiseFn<f64, 3> + 'static>(f: N, n: usize, step: f32) -> Runner {
    Box::new(move |out: &mut [f32]| {
        for (k, o) in out.iter_mut().enumerate() {
            let (i, j, l) = (k % n, (k / n) % n, k / (n * n));
            *o = f.get([
                f64::from(i as f32 * step),
                f64::from(j as f32 * step),
                f64::from(l as f32 * step),
            ]) as f32;
        }
    })
}

fn fnl(kind: fastnoise_lite::NoiseType, fractal: Option<u8>) -> fastnoise_lite::FastNoiseLite {
    let mut f = fastnoise_lite::FastNoiseLite::with_seed(1);
    f.set_noise_type(Some(kind));
    f.set_frequency(Some(1.0));
    if let Some(oct) = fractal {
        f.set_fractal_type(Some(fastnoise_lite::FractalType::FBm));
        f.set_fractal_octaves(Some(i32::from(oct)));
        f.set_fractal_lacunarity(Some(2.0));
        f.set_fractal_gain(Some(0.5));
    }
    f
}

fn fnl_2d(f: fastnoise_lite::FastNoiseLite, n: usize, step: f32) -> Runner {
    Box::new(move |out: &mut [f32]| {
        for (k, o) in out.iter_mut().enumerate() {
            *o = f.get_noise_2d((k % n) as f32 * step, (k / n) as f32 * step);
        }
    })
}

fn fnl_3d(f: fastnoise_lite::FastNoiseLite, n: usize, step: f32) -> Runner {
    Box::new(move |out: &mut [f32]| {
        for (k, o) in out.iter_mut().enumerate() {
            let (i, j, l) = (k % n, (k / n) % n, k / (n * n));
            *o = f.get_noise_3d(i as f32 * step, j as f32 * step, l as f32 * step);
        }
    })
}

/// simdnoise's grid API (its fast path) fills its own buffer; it is copied into `out` so
/// every crate ends with the values in the same f32 buffer.
fn simd_2d(kind: &'static str, n: usize, step: f32) -> Runner {
    use simdnoise::NoiseBuilder;
    Box::new(move |out: &mut [f32]| {
        let v = match kind {
            "simplex" => {
                NoiseBuilder::gradient_2d(n, n)
                    .with_freq(step)
                    .with_seed(1)
                    .generate()
                    .0
            }
            "cellular" => {
                NoiseBuilder::cellular_2d(n, n)
                    .with_freq(step)
                    .with_seed(1)
                    .generate()
                    .0
            }
            _ => {
                NoiseBuilder::fbm_2d(n, n)
                    .with_freq(step)
                    .with_octaves(6)
                    .with_seed(1)
                    .generate()
                    .0
            }
        };
        out.copy_from_slice(&v);
    })
}

fn simd_3d(n: usize, step: f32) -> Runner {
    use simdnoise::NoiseBuilder;
    Box::new(move |out: &mut [f32]| {
        let v = NoiseBuilder::gradient_3d(n, n, n)
            .with_freq(step)
            .with_seed(1)
            .generate()
            .0;
        out.copy_from_slice(&v);
    })
}

fn marble(n: usize) -> Runner {
    let doc = proctex::presets::find("marble")
        .and_then(|p| p.document().ok())
        .expect("marble preset");
    let graph = proctex::Graph::compile(&doc).expect("marble compiles");
    Box::new(move |out: &mut [f32]| {
        let o = graph.output(None).expect("output");
        let opts = proctex::output::RenderOptions {
            width: n,
            height: n,
            threads: Some(1),
            ..Default::default()
        };
        let r = proctex::output::render_output(o, &opts, &|_, _| {}).expect("render");
        // One value per pixel in the shared buffer: the red channel.
        for (o, px) in out.iter_mut().zip(r.data.chunks(3)) {
            *o = px[0];
        }
    })
}

/// The parts of [`marble`] alone, over the same pixel centres: the stratum plane's distance,
/// six octaves of 3D turbulence of the seed-form Perlin noise at frequency 2.5, and the
/// seven-stop smooth repeating ramp of `3·distance + turbulence` (the preset's nodes, as
/// library calls, fused by hand). `marble2048` over this row is the evaluator's overhead.
fn marble_parts(n: usize) -> Runner {
    use proctex::fields::distance::PlaneDistance;
    use proctex::textures::color_ramp::{ColorRamp, RampInterpolation};
    let plane = PlaneDistance::new([1.0, 0.4, 0.0], [0.0; 3]);
    let turb = Fractal::new(
        Perlin::new(1, 3).with_frequency(2.5),
        FractalParams::turbulence(6),
    );
    let stops = [0.0, 0.38, 0.47, 0.5, 0.54, 0.7, 1.0]
        .iter()
        .enumerate()
        .map(|(k, &at)| (at, [0.9 - 0.1 * k as f32, 0.8, 0.7]))
        .collect();
    let ramp = ColorRamp::new(stops, RampInterpolation::Smooth, true).expect("ramp");
    let xs: Vec<f32> = (0..n).map(|i| (i as f32 + 0.5) / n as f32).collect();
    let zeros = vec![0.0f32; n];
    let mut ys = vec![0.0f32; n];
    let (mut d, mut t) = (vec![0.0f32; n], vec![0.0f32; n]);
    let (mut g, mut b) = (vec![0.0f32; n], vec![0.0f32; n]);
    Box::new(move |out: &mut [f32]| {
        for (j, row) in out.chunks_mut(n).enumerate() {
            ys.fill(1.0 - (j as f32 + 0.5) / n as f32);
            let p = Points::new(&xs, &ys, &zeros, &zeros);
            plane.eval_block(p, &mut d);
            turb.eval_block(p, &mut t);
            for (v, &tv) in d.iter_mut().zip(&t) {
                *v = *v * 3.0 + tv;
            }
            ramp.eval_block(&d, [row, &mut g, &mut b]);
        }
    })
}

/// Every case, in table order. `scale` divides the grid sides (1 = the documented sizes).
pub fn cases(scale: usize) -> Vec<Case> {
    use fastnoise_lite::NoiseType as T;
    let n2 = 1024 / scale;
    let n3 = 128 / scale.min(8);
    let nm = 2048 / scale;
    let mut v = Vec::new();
    let mut add = |workload, krate, samples, run| {
        v.push(Case {
            workload,
            krate,
            samples,
            run,
        })
    };
    for (name, step) in [("perlin2d", STEP), ("perlin2d_hf", STEP_HF)] {
        // Improved Perlin (Perlin 2002: fixed gradients, quintic fade) with a hashed corner
        // index, as FastNoise Lite hashes its corners (noise-rs uses a permutation table);
        // the permutation form has its own rows (`perm_perlin*`) and the seed-form Perlin
        // (per-seed gradient/value tables, cubic weight) its `seedperlin*` rows.
        add(
            name,
            "proctex",
            n2 * n2,
            grid2(ImprovedPerlin::hashed(1, 2), n2, step),
        );
        add(
            name,
            "noise",
            n2 * n2,
            noise_rs_2d(noise::Perlin::new(1), n2, step),
        );
        add(
            name,
            "fastnoise-lite",
            n2 * n2,
            fnl_2d(fnl(T::Perlin, None), n2, step),
        );
    }
    add(
        "perlin3d",
        "proctex",
        n3 * n3 * n3,
        grid3(ImprovedPerlin::hashed(1, 3), n3, STEP * 4.0),
    );
    add(
        "perlin3d",
        "noise",
        n3 * n3 * n3,
        noise_rs_3d(noise::Perlin::new(1), n3, STEP * 4.0),
    );
    add(
        "perlin3d",
        "fastnoise-lite",
        n3 * n3 * n3,
        fnl_3d(fnl(T::Perlin, None), n3, STEP * 4.0),
    );
    add(
        "perm_perlin2d",
        "proctex",
        n2 * n2,
        grid2(ImprovedPerlin::new(1, 2), n2, STEP),
    );
    add(
        "perm_perlin3d",
        "proctex",
        n3 * n3 * n3,
        grid3(ImprovedPerlin::new(1, 3), n3, STEP * 4.0),
    );
    add(
        "seedperlin2d",
        "proctex",
        n2 * n2,
        grid2(Perlin::new(1, 2), n2, STEP),
    );
    add(
        "seedperlin3d",
        "proctex",
        n3 * n3 * n3,
        grid3(Perlin::new(1, 3), n3, STEP * 4.0),
    );
    add(
        "simplex2d",
        "proctex",
        n2 * n2,
        grid2(Simplex::new(1, 2), n2, STEP),
    );
    add(
        "simplex2d",
        "noise",
        n2 * n2,
        noise_rs_2d(noise::OpenSimplex::new(1), n2, STEP),
    );
    add(
        "simplex2d",
        "fastnoise-lite",
        n2 * n2,
        fnl_2d(fnl(T::OpenSimplex2, None), n2, STEP),
    );
    add(
        "simplex2d",
        "simdnoise",
        n2 * n2,
        simd_2d("simplex", n2, STEP),
    );
    add(
        "simplex3d",
        "proctex",
        n3 * n3 * n3,
        grid3(Simplex::new(1, 3), n3, STEP * 4.0),
    );
    add(
        "simplex3d",
        "fastnoise-lite",
        n3 * n3 * n3,
        fnl_3d(fnl(T::OpenSimplex2, None), n3, STEP * 4.0),
    );
    add(
        "simplex3d",
        "simdnoise",
        n3 * n3 * n3,
        simd_3d(n3, STEP * 4.0),
    );
    for (name, step) in [("worley2d", STEP * 4.0), ("worley2d_hf", STEP_HF)] {
        // F1 Euclidean, one fully jittered point per cell (the peers' defaults).
        add(name, "proctex", n2 * n2, grid2(Worley::new(1, 2), n2, step));
        add(
            name,
            "noise",
            n2 * n2,
            noise_rs_2d(noise::Worley::new(1), n2, step),
        );
        add(
            name,
            "fastnoise-lite",
            n2 * n2,
            fnl_2d(fnl(T::Cellular, None), n2, step),
        );
        add(name, "simdnoise", n2 * n2, simd_2d("cellular", n2, step));
    }
    for (name, step) in [("fbm2d", STEP), ("fbm2d_hf", STEP_HF)] {
        let fbm = Fractal::new(
            ImprovedPerlin::hashed(1, 2),
            FractalParams {
                normalize: false,
                ..FractalParams::fbm(6)
            },
        );
        add(name, "proctex", n2 * n2, grid2(fbm, n2, step));
        let nfbm = noise::Fbm::<noise::Perlin>::new(1);
        add(
            name,
            "noise",
            n2 * n2,
            noise_rs_2d(noise::MultiFractal::set_octaves(nfbm, 6), n2, step),
        );
        add(
            name,
            "fastnoise-lite",
            n2 * n2,
            fnl_2d(fnl(T::Perlin, Some(6)), n2, step),
        );
        add(name, "simdnoise", n2 * n2, simd_2d("fbm", n2, step));
    }
    add("marble2048", "proctex", nm * nm, marble(nm));
    add("marble_parts", "proctex", nm * nm, marble_parts(nm));
    v
}
