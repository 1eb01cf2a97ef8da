//! The AVX-512 level's lane types: sixteen lanes in one 512-bit register and masks in a
//! mask register (`__mmask16`), every operation one `core::arch` intrinsic (or a short fixed
//! sequence of them).
//!
//! They give the same bits as [`F32x16`](super::F32x16) lane for lane, by the same
//! arguments as the AVX2 level's types (`super::avx2`); the dispatch tests compare every
//! level with the portable one. A 16-entry table read ([`Real::lookup16`]) is one `vpermps`
//! from a register (the approach of FastNoise2's AVX-512 gradient selection), which is why
//! [`Real::TABLE16`] is set here.
//!
//! # Safety
//! The types are private to the crate, and the only code that creates or operates on their
//! values is `Kernel::run_avx512` (and what it inlines), which is entered only after
//! `dispatch::detected()` has found AVX-512 F, VL, BW and DQ, AVX2 and FMA on the CPU: that
//! is what makes every intrinsic call below sound (each `unsafe` block relies on it). The
//! lane arrays and the registers have the same size, and every bit pattern is valid for
//! both.

use core::arch::x86_64::*;
use core::ops::{Add, BitAnd, BitOr, BitXor, Div, Mul, Neg, Not, Shl, Shr, Sub};

use super::{Mask, Real, Uint};

/// Sixteen `f32` lanes in a 512-bit register.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub(crate) struct Avx512F32(__m512);

/// Sixteen `u32` lanes in a 512-bit register.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub(crate) struct Avx512U32(__m512i);

/// Sixteen lane masks, one bit per lane (a mask register).
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub(crate) struct Avx512M32(__mmask16);

register_lanes!(Avx512F32(__m512), [f32; 16]);
register_lanes!(Avx512U32(__m512i), [u32; 16]);

/// A float comparison as a mask, written lane by lane: LLVM turns the sixteen scalar
/// comparisons into one vector `fcmp`, which its optimiser can negate and combine with the
/// masks around it (`!(a < b)` one `vcmpnltps`); the comparison intrinsic is opaque to it.
#[inline(always)]
fn compare(mut f: impl FnMut(usize) -> bool) -> Avx512M32 {
    let mut r = [0u32; 16];
    lanes!(l < 16, r[l] = super::mask(f(l)));
    // SAFETY: AVX-512 DQ is present (module docs).
    Avx512M32(unsafe { _mm512_movepi32_mask(Avx512U32::from_array(r).0) })
}

binary_intrinsic!(Avx512F32, Add, add, _mm512_add_ps);
binary_intrinsic!(Avx512F32, Sub, sub, _mm512_sub_ps);
binary_intrinsic!(Avx512F32, Mul, mul, _mm512_mul_ps);
binary_intrinsic!(Avx512F32, Div, div, _mm512_div_ps);
binary_intrinsic!(Avx512U32, BitAnd, bitand, _mm512_and_si512);
binary_intrinsic!(Avx512U32, BitOr, bitor, _mm512_or_si512);
binary_intrinsic!(Avx512U32, BitXor, bitxor, _mm512_xor_si512);

impl BitAnd for Avx512M32 {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        Avx512M32(self.0 & o.0)
    }
}
impl BitOr for Avx512M32 {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        Avx512M32(self.0 | o.0)
    }
}
impl Not for Avx512M32 {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        Avx512M32(!self.0)
    }
}
impl Mask for Avx512M32 {
    #[inline(always)]
    fn any(self) -> bool {
        self.0 != 0
    }
}

impl Neg for Avx512F32 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // The sign bit flipped, which is what `-v` is for every `f32`, NaN included.
        // SAFETY: AVX-512 F is present (module docs).
        Avx512F32(unsafe {
            _mm512_castsi512_ps(_mm512_xor_si512(
                _mm512_castps_si512(self.0),
                _mm512_set1_epi32(i32::MIN),
            ))
        })
    }
}
// Shift counts as `u32 << s` computes them without overflow checks (`s mod 32`); the
// register form takes its count from a vector, and LLVM makes a constant count an
// immediate.
#[inline(always)]
fn shift_count(s: u32) -> __m128i {
    // SAFETY: SSE2 is part of the x86-64 baseline.
    unsafe { _mm_cvtsi32_si128((s & 31) as i32) }
}
impl Shl<u32> for Avx512U32 {
    type Output = Self;
    #[inline(always)]
    fn shl(self, s: u32) -> Self {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512U32(unsafe { _mm512_sll_epi32(self.0, shift_count(s)) })
    }
}
impl Shr<u32> for Avx512U32 {
    type Output = Self;
    #[inline(always)]
    fn shr(self, s: u32) -> Self {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512U32(unsafe { _mm512_srl_epi32(self.0, shift_count(s)) })
    }
}

impl Real for Avx512F32 {
    type U = Avx512U32;
    type M = Avx512M32;
    const LANES: usize = 16;
    real_by_lanes!(16);
    const TABLE16: bool = true;
    #[inline(always)]
    fn splat(v: f32) -> Self {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512F32(unsafe { _mm512_set1_ps(v) })
    }
    #[inline(always)]
    fn floor(self) -> Self {
        // `floor_native`: toward −∞ (`vrndscaleps`, scale 0), then `+0.0` (−0 becomes +0,
        // NaN passes).
        // SAFETY: AVX-512 F is present (module docs).
        unsafe {
            let r = _mm512_roundscale_ps::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(self.0);
            Avx512F32(_mm512_add_ps(r, _mm512_setzero_ps()))
        }
    }
    #[inline(always)]
    fn floor_to_u(self) -> Avx512U32 {
        // `floored_to_i32`: `max` then `min` in the lane form (NaN becomes −2³¹), then the
        // truncating conversion of an integer-valued float in range.
        // SAFETY: AVX-512 F is present (module docs).
        unsafe {
            let f = self.floor().0;
            let f = _mm512_max_ps(f, _mm512_set1_ps(-2_147_483_648.0));
            let f = _mm512_min_ps(f, _mm512_set1_ps(2_147_483_520.0));
            Avx512U32(_mm512_cvttps_epi32(f))
        }
    }
    #[inline(always)]
    fn to_bits(self) -> Avx512U32 {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512U32(unsafe { _mm512_castps_si512(self.0) })
    }
    #[inline(always)]
    fn from_bits(u: Avx512U32) -> Self {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512F32(unsafe { _mm512_castsi512_ps(u.0) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512F32(unsafe {
            _mm512_castsi512_ps(_mm512_and_si512(
                _mm512_castps_si512(self.0),
                _mm512_set1_epi32(i32::MAX),
            ))
        })
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        // `vminps a, b` is `if a < b { a } else { b }` (b where either is NaN).
        // SAFETY: AVX-512 F is present (module docs).
        Avx512F32(unsafe { _mm512_min_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // `vmaxps a, b` is `if a > b { a } else { b }`.
        // SAFETY: AVX-512 F is present (module docs).
        Avx512F32(unsafe { _mm512_max_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512F32(unsafe { _mm512_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn select(m: Avx512M32, a: Self, b: Self) -> Self {
        // The blend takes its second operand where the mask bit is set.
        // SAFETY: AVX-512 F is present (module docs).
        Avx512F32(unsafe { _mm512_mask_blend_ps(m.0, b.0, a.0) })
    }
    #[inline(always)]
    fn lookup16(table: &[f32; 16], idx: Avx512U32) -> Self {
        // SAFETY: AVX-512 F is present (module docs); the load reads the 16 floats of
        // `table`.
        unsafe {
            let t = _mm512_loadu_ps(table.as_ptr());
            Avx512F32(_mm512_permutexvar_ps(idx.0, t))
        }
    }
    #[inline(always)]
    fn load(s: &[f32]) -> Self {
        let s = &s[..16];
        // SAFETY: AVX-512 F is present (module docs); `s` holds sixteen floats.
        Avx512F32(unsafe { _mm512_loadu_ps(s.as_ptr()) })
    }
    #[inline(always)]
    fn store(self, s: &mut [f32]) {
        let s = &mut s[..16];
        // SAFETY: AVX-512 F is present (module docs); `s` has room for sixteen floats.
        unsafe { _mm512_storeu_ps(s.as_mut_ptr(), self.0) }
    }
}

impl Uint for Avx512U32 {
    type M = Avx512M32;
    type R = Avx512F32;
    uint_by_lanes!(16);
    #[inline(always)]
    fn splat(v: u32) -> Self {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512U32(unsafe { _mm512_set1_epi32(v as i32) })
    }
    #[inline(always)]
    fn wadd(self, o: Self) -> Self {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512U32(unsafe { _mm512_add_epi32(self.0, o.0) })
    }
    #[inline(always)]
    fn wsub(self, o: Self) -> Self {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512U32(unsafe { _mm512_sub_epi32(self.0, o.0) })
    }
    #[inline(always)]
    fn wmul(self, o: Self) -> Self {
        // The low 32 bits of each product: the wrapping product.
        // SAFETY: AVX-512 F is present (module docs).
        Avx512U32(unsafe { _mm512_mullo_epi32(self.0, o.0) })
    }
    #[inline(always)]
    fn rotl(self, s: u32) -> Self {
        // One `vprolvd` (`vprold` for a constant count); counts are taken mod 32, as
        // `rotate_left` takes them.
        // SAFETY: AVX-512 F is present (module docs).
        Avx512U32(unsafe { _mm512_rolv_epi32(self.0, _mm512_set1_epi32((s & 31) as i32)) })
    }
    #[inline(always)]
    fn to_real_signed(self) -> Avx512F32 {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512F32(unsafe { _mm512_cvtepi32_ps(self.0) })
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Avx512M32 {
        // SAFETY: AVX-512 F is present (module docs).
        Avx512M32(unsafe { _mm512_cmpeq_epi32_mask(self.0, o.0) })
    }
    #[inline(always)]
    fn select(m: Avx512M32, a: Self, b: Self) -> Self {
        // The blend takes its second operand where the mask bit is set.
        // SAFETY: AVX-512 F is present (module docs).
        Avx512U32(unsafe { _mm512_mask_blend_epi32(m.0, b.0, a.0) })
    }
}
