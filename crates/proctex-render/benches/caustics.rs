//! Caustics throughput: 11.8 million light rays traced through the water surface
//! and splatted into the 512 × 512 light map, and the surface tabulation on its own.
//!
//! `cargo bench -p proctex-render --bench caustics`

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use proctex_render::caustics::{trace_light_map, CausticsParams, WaterSurface};

fn light_map(c: &mut Criterion) {
    let p = CausticsParams::default(); // 3435² = 11 799 225 rays, 512² map, 512² grid
    let surface = WaterSurface::new(&p);
    let mut g = c.benchmark_group("caustics");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    g.bench_function("light_map_11.8M_rays_512", |b| {
        b.iter(|| trace_light_map(&surface, &p, None).unwrap().total_weight())
    });
    g.bench_function("surface_512", |b| b.iter(|| WaterSurface::new(&p).grid()));
    g.finish();
}

criterion_group!(benches, light_map);
criterion_main!(benches);
