//! Fourier-synthesis noise: normalisation, periodicity, seeds, errors and the sampler.

use proctex_fields::analysis::stats;
use proctex_fields::field::{Field, PointBuf};
use proctex_fields::fourier::*;

#[test]
fn normalised_real_periodic_and_seeded() {
    let s = FourierSynth::new(3, Spectrum::PowerLaw { beta: 1.0 });
    let a = s.image(32, 16).unwrap();
    let st = stats(&a.data).unwrap();
    assert!(
        st.mean.abs() < 1e-6 && (st.variance - 1.0).abs() < 1e-5,
        "{st:?}"
    );
    assert_eq!(a, s.image(32, 16).unwrap());
    let b = FourierSynth::new(4, Spectrum::PowerLaw { beta: 1.0 })
        .image(32, 16)
        .unwrap();
    assert!(a.data.iter().zip(&b.data).filter(|(x, y)| x != y).count() > 500);
    let v = s
        .with_amplitudes(Amplitudes::Rayleigh)
        .volume(8, 4, 16)
        .unwrap();
    let sv = stats(&v.data).unwrap();
    assert!(sv.mean.abs() < 1e-6 && (sv.variance - 1.0).abs() < 1e-5);
}

#[test]
fn rejects_bad_input() {
    let s = FourierSynth::new(0, Spectrum::PowerLaw { beta: 2.0 });
    assert!(s.image(30, 32).is_err());
    assert!(s.image(1, 32).is_err());
    assert!(s.volume(512, 2, 2).is_err());
    let bad = FourierSynth::new(0, Spectrum::PowerLaw { beta: f32::NAN });
    assert!(bad.image(8, 8).is_err());
    let empty = FourierSynth::new(
        0,
        Spectrum::BandPass {
            f0: 100.0,
            f1: 200.0,
        },
    );
    assert_eq!(empty.image(8, 8), Err(FourierError::EmptyBand));
}

#[test]
fn sampler_interpolates_wraps_and_batches() {
    let img = FourierSynth::new(2, Spectrum::PowerLaw { beta: 2.0 })
        .image(8, 8)
        .unwrap();
    let g = PeriodicGrid::from_image(&img, 4.0);
    // Texel centre (i + ½)·period/size reproduces the texel.
    let t = 4.0 / 8.0;
    assert_eq!(g.eval(2.5 * t, 5.5 * t, 0.0, 0.0), img.data[5 * 8 + 2]);
    let mut pts = PointBuf::default();
    for i in 0..19 {
        let f = i as f32;
        // Dyadic coordinates, so shifting by a period is exact.
        pts.push([f * 0.765_625 - 5.0, f * 0.312_5 + 1.0, 0.0, 0.0]);
    }
    let mut out = vec![0.0; 19];
    g.eval_block(pts.view(), &mut out);
    let s = stats(&img.data).unwrap();
    for (i, o) in out.iter().enumerate() {
        let [x, y, z, w] = pts.view().get(i);
        assert_eq!(o.to_bits(), g.eval(x, y, z, w).to_bits());
        assert_eq!(g.eval(x, y, z, w), g.eval(x + 4.0, y - 8.0, z, w));
        assert!(*o >= s.min - 1e-6 && *o <= s.max + 1e-6);
    }
}
