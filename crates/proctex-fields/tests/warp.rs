//! Domain warping: exact displacements through probe kernels, zero strength, batch against
//! point.

use proctex_fields::field::{Field, Kernel, PointBuf};
use proctex_fields::lane::Real;
use proctex_fields::perlin::Perlin;
use proctex_fields::value::ValueNoise;
use proctex_fields::warp::*;

/// `x + 10·y + 100·z + 1000·t`: shows exactly where a point was moved.
#[derive(Clone, Copy, Debug)]
struct Probe;
impl Kernel for Probe {
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        p[0] + R::splat(10.0) * p[1] + R::splat(100.0) * p[2] + R::splat(1000.0) * p[3]
    }
}
/// A constant displacement.
#[derive(Clone, Copy, Debug)]
struct Constant(f32);
impl Kernel for Constant {
    fn eval_lanes<R: Real>(&self, _p: [R; 4]) -> R {
        R::splat(self.0)
    }
}

#[test]
fn constant_displacement_shifts_the_source() {
    let w = Warp::new(Probe, [Constant(1.0), Constant(2.0), Constant(4.0)], 0.5);
    assert_eq!(w.eval(0.0, 0.0, 0.0, 0.0), 0.5 + 10.0 + 200.0);
    let w2 = w.clone().with_dims(2);
    assert_eq!(w2.eval(0.0, 0.0, 0.0, 1.0), 0.5 + 10.0 + 1000.0);
    // Fractal: Σ s·gⁱ over 3 octaves = 0.5·(1 + 0.5 + 0.25) = 0.875 per unit displacement.
    let f =
        FractalWarp::new(Probe, [Constant(1.0), Constant(0.0), Constant(0.0)], 0.5).with_octaves(3);
    assert_eq!(f.eval(0.0, 0.0, 0.0, 0.0), 0.875);
}

#[test]
fn zero_strength_is_the_source_and_batch_equals_point() {
    let n = Perlin::new(3, 3);
    let v = ValueNoise::new(4, 3);
    let still = Warp::new(n.clone(), [v, v, v], 0.0);
    let moved = Warp::new(n.clone(), [v, v, v], 0.7);
    let frac = FractalWarp::new(n.clone(), [v, v, v], 0.7).with_octaves(5);
    let mut pts = PointBuf::default();
    for i in 0..23 {
        let f = i as f32;
        pts.push([f * 0.13, f * 0.29 - 1.0, f * 0.07, 0.5]);
    }
    let mut out = vec![0.0; 23];
    let mut moved_count = 0;
    for i in 0..23 {
        let [x, y, z, t] = pts.view().get(i);
        assert_eq!(
            still.eval(x, y, z, t).to_bits(),
            n.eval(x, y, z, t).to_bits()
        );
        moved_count += usize::from(moved.eval(x, y, z, t) != n.eval(x, y, z, t));
    }
    assert!(moved_count > 20);
    moved.eval_block(pts.view(), &mut out);
    for (i, o) in out.iter().enumerate() {
        let [x, y, z, t] = pts.view().get(i);
        assert_eq!(o.to_bits(), moved.eval(x, y, z, t).to_bits());
    }
    frac.eval_block(pts.view(), &mut out);
    for (i, o) in out.iter().enumerate() {
        let [x, y, z, t] = pts.view().get(i);
        assert_eq!(o.to_bits(), frac.eval(x, y, z, t).to_bits());
    }
}
