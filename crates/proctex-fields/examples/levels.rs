//! Times one kernel at every compiled instruction-set level over a 1024-wide grid, for
//! comparing levels (and for `valgrind --tool=callgrind` instruction counts of one level).
//!
//! `cargo run --release -p proctex-fields --example levels -- [KERNEL] [LEVEL] [ROWS]`
//! KERNEL: perlin2d, perlin3d (improved Perlin, hashed), perm2d, perm3d (improved Perlin,
//! seeded permutation), seed2d, seed3d (seed-form Perlin), simplex2d, simplex3d, fbm2d
//! (6 octaves of hashed improved Perlin), value2d, worley2d (F1, Euclidean); LEVEL: portable, avx2, avx512 or all (default all); ROWS default 256.

use std::time::Instant;

use proctex_fields::dispatch::Level;
use proctex_fields::fractal::{Fractal, FractalParams};
use proctex_fields::improved::ImprovedPerlin;
use proctex_fields::perlin::Perlin;
use proctex_fields::simplex::Simplex;
use proctex_fields::value::ValueNoise;
use proctex_fields::worley::Worley;
use proctex_fields::{run_kernel_at, Kernel, Points};

fn time<K: Kernel>(k: &K, dims: usize, level: Level, rows: usize) -> f64 {
    let n = 1024;
    let step = 0.01f32;
    let xs: Vec<f32> = (0..n).map(|i| i as f32 * step).collect();
    let mut ys = vec![0.0f32; n];
    let mut zs = vec![0.0f32; n];
    let zeros = vec![0.0f32; n];
    let mut out = vec![0.0f32; n];
    let mut sum = 0.0f32;
    let start = Instant::now();
    for r in 0..rows {
        ys.fill((r % 128) as f32 * step);
        if dims == 3 {
            zs.fill((r / 128) as f32 * step);
        }
        run_kernel_at(level, k, Points::new(&xs, &ys, &zs, &zeros), &mut out);
        sum += out[r % n];
    }
    let ns = start.elapsed().as_nanos() as f64 / (rows * n) as f64;
    std::hint::black_box(sum);
    ns
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let kernel = args.first().map_or("perlin2d", String::as_str);
    let level = args.get(1).map_or("all", String::as_str);
    let rows: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(256);
    let levels: Vec<Level> = Level::available()
        .into_iter()
        .filter(|l| level == "all" || format!("{l:?}").eq_ignore_ascii_case(level))
        .collect();
    for l in levels {
        let ns = match kernel {
            "perlin3d" => time(&ImprovedPerlin::hashed(1, 3), 3, l, rows),
            "perm2d" => time(&ImprovedPerlin::new(1, 2), 2, l, rows),
            "perm3d" => time(&ImprovedPerlin::new(1, 3), 3, l, rows),
            "seed2d" => time(&Perlin::new(1, 2), 2, l, rows),
            "seed3d" => time(&Perlin::new(1, 3), 3, l, rows),
            "simplex2d" => time(&Simplex::new(1, 2), 2, l, rows),
            "simplex3d" => time(&Simplex::new(1, 3), 3, l, rows),
            "value2d" => time(&ValueNoise::new(1, 2), 2, l, rows),
            "worley2d" => time(&Worley::new(1, 2), 2, l, rows),
            "fbm2d" => {
                let p = FractalParams {
                    normalize: false,
                    ..FractalParams::fbm(6)
                };
                time(&Fractal::new(ImprovedPerlin::hashed(1, 2), p), 2, l, rows)
            }
            _ => time(&ImprovedPerlin::hashed(1, 2), 2, l, rows),
        };
        println!("{kernel:<10} {l:<9?} {ns:7.2} ns/sample");
    }
}
