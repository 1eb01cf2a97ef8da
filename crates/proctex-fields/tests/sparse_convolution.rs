//! Sparse convolution noise: parameter errors, batch against point, seeds.

use proctex_fields::field::{Field, PointBuf};
use proctex_fields::sparse_convolution::*;

#[test]
fn rejects_impossible_density() {
    assert!(SparseConvolution::new(1, 2, 0.0).is_err());
    assert!(SparseConvolution::new(1, 2, f32::NAN).is_err());
    assert!(SparseConvolution::new(1, 2, 33.0).is_err());
    assert!(SparseConvolution::new(1, 2, 32.0).is_ok());
}

#[test]
fn batch_equals_point_and_seeds_differ() {
    let n = SparseConvolution::new(9, 3, 3.0).unwrap();
    let m = SparseConvolution::new(10, 3, 3.0).unwrap();
    let mut pts = PointBuf::default();
    for i in 0..37 {
        let f = i as f32;
        pts.push([f * 0.37 - 3.0, f * 0.11 + 0.5, -f * 0.23, 0.0]);
    }
    let mut out = vec![0.0; pts.len()];
    n.eval_block(pts.view(), &mut out);
    let mut differ = 0;
    for (i, o) in out.iter().enumerate() {
        let [x, y, z, t] = pts.view().get(i);
        assert_eq!(o.to_bits(), n.eval(x, y, z, t).to_bits());
        differ += usize::from(n.eval(x, y, z, t) != m.eval(x, y, z, t));
    }
    assert!(differ > 30);
}
