//! Gabor noise: parameter errors, batch against point, determinism and seeds.

use proctex_fields::field::{Field, PointBuf};
use proctex_fields::gabor::*;

#[test]
fn rejects_impossible_parameters() {
    assert!(Gabor::new(0, -1.0, 0.1).is_err());
    assert!(Gabor::new(0, 0.1, 0.0).is_err());
    assert!(Gabor::new(0, 0.1, f32::INFINITY).is_err());
    assert!(Gabor::new(0, 0.1, 0.1).unwrap().with_density(0.0).is_err());
}

#[test]
fn batch_equals_point_deterministic_seeds_differ() {
    let a = Gabor::new(4, 0.2, 0.08).unwrap();
    let b = Gabor::new(5, 0.2, 0.08).unwrap();
    let iso = a
        .clone()
        .with_orientation(GaborOrientation::Isotropic)
        .with_phase(0.7);
    let mut pts = PointBuf::default();
    for i in 0..21 {
        let f = i as f32;
        pts.push([f * 1.37 - 8.0, f * 0.71, 0.0, 0.0]);
    }
    let mut differ = 0;
    for g in [&a, &iso] {
        let mut out = vec![0.0; pts.len()];
        g.eval_block(pts.view(), &mut out);
        for (i, o) in out.iter().enumerate() {
            let [x, y, z, t] = pts.view().get(i);
            assert_eq!(o.to_bits(), g.eval(x, y, z, t).to_bits());
            assert_eq!(o.to_bits(), g.clone().eval(x, y, z, t).to_bits());
            differ += usize::from(*o != b.eval(x, y, z, t));
        }
    }
    assert!(differ > 40);
}
