//! sRGB transfer functions. Colours are linear in memory; sRGB appears only when an 8- or
//! 16-bit image is encoded or decoded.
//!
//! # Formula (IEC 61966-2-1)
//! ```text
//! encode: c ≤ 0.0031308 ? 12.92·c : 1.055·c^(1/2.4) − 0.055
//! decode: s ≤ 0.04045   ? s/12.92 : ((s + 0.055)/1.055)^2.4
//! ```

/// Linear `[0, 1]` to sRGB-encoded `[0, 1]` (input clamped; NaN maps to 0).
#[must_use]
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * libm::powf(c, 1.0 / 2.4) - 0.055
    }
}

/// The 8-bit sRGB code of a linear value: exactly `(linear_to_srgb(c) · 255 + 0.5)`
/// truncated (round to nearest; NaN and negatives give 0, values above 1 give 255), read
/// from a table instead of a `powf` per value.
///
/// The code is a non-decreasing step function of `c`, so it is the number of its 255 steps
/// at or below `c`: `thresholds[k − 1]`, the smallest `f32` whose code is `k`, is found once
/// by bisection over the bit patterns of `[0, 1]` (whose order is the order of the values).
/// A value first looks up the code at the start of its 1/4096-wide bucket and then moves
/// up past the thresholds inside the bucket (at most two: the curve's steepest slope,
/// 12.92 · 255 per unit, spaces the steps at least 1/3295 apart). This is the direct formula
/// wherever the direct formula is monotone: the tests compare the two around every step and
/// on a dense sweep, and an ignored test (12 s) on every `f32` of `[0, 1]`.
#[must_use]
pub fn linear_to_srgb8(c: f32) -> u8 {
    let t = srgb8_table();
    if c.is_nan() || c <= 0.0 {
        return 0;
    }
    if c >= 1.0 {
        return 255;
    }
    // `c · 4096` is exact (a power of two), so the bucket's start is at or below `c`. At
    // most two steps lie inside a bucket: two comparisons without branches (whose outcome
    // no predictor could guess); `thresholds[255]` is +∞, so 255 is never passed.
    let mut code = usize::from(t.bucket[(c * BUCKETS as f32) as usize]);
    code += usize::from(c >= t.thresholds[code]);
    code += usize::from(c >= t.thresholds[code]);
    code as u8
}

/// The direct 8-bit code (`linear_to_srgb8`'s definition; `linear_to_srgb` clamps and maps
/// NaN to 0).
fn srgb8_direct(c: f32) -> u8 {
    (linear_to_srgb(c) * 255.0 + 0.5) as u8
}

const BUCKETS: usize = 4096;

struct Srgb8Table {
    /// `thresholds[k]`: the smallest value whose code is `k + 1`; `thresholds[255]` = +∞.
    thresholds: [f32; 256],
    /// The code at the start of each bucket `[i/4096, (i+1)/4096)`.
    bucket: [u8; BUCKETS],
}

fn srgb8_table() -> &'static Srgb8Table {
    static TABLE: std::sync::OnceLock<Srgb8Table> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut thresholds = [f32::INFINITY; 256];
        for (k, t) in thresholds[..255].iter_mut().enumerate() {
            let code = k as u8 + 1;
            // Bisection over the bit patterns of [0, 1]: `lo` has a smaller code, `hi` not.
            let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if srgb8_direct(f32::from_bits(mid)) >= code {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            *t = f32::from_bits(hi);
        }
        let mut bucket = [0u8; BUCKETS];
        for (i, b) in bucket.iter_mut().enumerate() {
            let start = i as f32 / BUCKETS as f32;
            *b = thresholds.iter().filter(|&&t| t <= start).count() as u8;
        }
        Srgb8Table { thresholds, bucket }
    })
}

/// sRGB-encoded `[0, 1]` to linear `[0, 1]`.
#[must_use]
pub fn srgb_to_linear(s: f32) -> f32 {
    let s = if s.is_nan() { 0.0 } else { s.clamp(0.0, 1.0) };
    if s <= 0.040_45 {
        s / 12.92
    } else {
        libm::powf((s + 0.055) / 1.055, 2.4)
    }
}

/// How stored values relate to linear light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// Values are sRGB-encoded (colour images).
    Srgb,
    /// Values are linear (data: heights, masks, roughness).
    Linear,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every `f32` around each step (±4096 bit patterns), a dense sweep of [0, 1], and the
    /// special values give the direct formula's code.
    #[test]
    fn linear_to_srgb8_is_the_formula_exactly() {
        let t = srgb8_table();
        let mut checked = 0u64;
        for &th in &t.thresholds[..255] {
            let b = th.to_bits();
            for bits in b.saturating_sub(4096)..=b + 4096 {
                let c = f32::from_bits(bits);
                assert_eq!(linear_to_srgb8(c), srgb8_direct(c), "{c:e}");
                checked += 1;
            }
        }
        for i in 0..=1_000_000u32 {
            let c = i as f32 / 1_000_000.0;
            assert_eq!(linear_to_srgb8(c), srgb8_direct(c), "{c:e}");
        }
        for c in [
            f32::NAN,
            -0.0,
            -1.0,
            f32::MIN_POSITIVE,
            1e-45,
            1.0,
            1.5,
            f32::INFINITY,
        ] {
            assert_eq!(linear_to_srgb8(c), srgb8_direct(c), "{c:e}");
        }
        assert!(checked > 255 * 8192);
        // The steps are strictly increasing and at most two lie in one bucket.
        assert!(t.thresholds.windows(2).all(|w| w[0] < w[1]));
        assert!(t
            .thresholds
            .windows(3)
            .all(|w| w[2] - w[0] >= 1.0 / BUCKETS as f32));
    }

    /// Every `f32` of [0, 1] (2³⁰ values; about 12 s on one core): run with
    /// `cargo test --release -p proctex-tables -- --ignored every_f32`.
    #[test]
    #[ignore = "2^30 evaluations of powf"]
    fn linear_to_srgb8_equals_the_formula_on_every_f32_of_the_unit_interval() {
        for bits in 0..=1.0f32.to_bits() {
            let c = f32::from_bits(bits);
            assert_eq!(linear_to_srgb8(c), srgb8_direct(c), "{c:e}");
        }
    }

    #[test]
    fn round_trip_and_reference_points() {
        // 18% grey encodes to about 0.4613 (a standard reference value).
        assert!((linear_to_srgb(0.18) - 0.4613).abs() < 1e-3);
        assert_eq!(linear_to_srgb(0.0), 0.0);
        assert!((linear_to_srgb(1.0) - 1.0).abs() < 1e-6);
        for i in 0..=255 {
            let s = i as f32 / 255.0;
            assert!((linear_to_srgb(srgb_to_linear(s)) - s).abs() < 1e-5);
        }
    }
}
