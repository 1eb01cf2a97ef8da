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
