//! The AVX2 level's lane types: eight lanes in one 256-bit register, every operation one
//! `core::arch` intrinsic (or a short fixed sequence of them).
//!
//! They give the same bits as [`F32x8`](super::F32x8) lane for lane — the same IEEE-754
//! operation per lane, and for the composite ones the instruction that computes the array
//! form's expression exactly (`vminps a, b` is `if a < b { a } else { b }`, `vroundps`
//! toward −∞ plus `+0.0` is [`super::floor_native`]); the dispatch tests compare every
//! level with the portable one. Written with intrinsics rather than as arrays for the build's
//! sake: an array operation is a loop in the IR that LLVM's loop passes must visit and unroll
//! in every kernel it is inlined into, an intrinsic is one vector instruction from the start.
//!
//! # Safety
//! The types are private to the crate, and the only code that creates or operates on their
//! values is `Kernel::run_avx2` (and what it inlines), which is entered only after
//! `dispatch::detected()` has found AVX2 and FMA on the CPU: that is what makes every
//! intrinsic call below sound (each `unsafe` block relies on it). The lane arrays and the
//! registers have the same size, and every bit pattern is valid for both.

use core::arch::x86_64::*;
use core::ops::{Add, BitAnd, BitOr, BitXor, Div, Mul, Neg, Not, Shl, Shr, Sub};

use super::{Mask, Real, Uint};

/// Eight `f32` lanes in a 256-bit register.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub(crate) struct Avx2F32(__m256);

/// Eight `u32` lanes in a 256-bit register.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub(crate) struct Avx2U32(__m256i);

/// Eight lane masks, each all ones or all zeros, in a 256-bit register.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub(crate) struct Avx2M32(__m256i);

register_lanes!(Avx2F32(__m256), [f32; 8]);
register_lanes!(Avx2U32(__m256i), [u32; 8]);

/// A float comparison as a mask, written lane by lane: LLVM turns the eight scalar
/// comparisons into one vector `fcmp`, which its optimiser can negate and combine with the
/// masks around it (`!(a < b)` one `vcmpnltps`); the comparison intrinsic is opaque to it.
#[inline(always)]
fn compare(mut f: impl FnMut(usize) -> bool) -> Avx2M32 {
    let mut r = [0u32; 8];
    lanes!(l < 8, r[l] = super::mask(f(l)));
    Avx2M32(Avx2U32::from_array(r).0)
}

binary_intrinsic!(Avx2F32, Add, add, _mm256_add_ps);
binary_intrinsic!(Avx2F32, Sub, sub, _mm256_sub_ps);
binary_intrinsic!(Avx2F32, Mul, mul, _mm256_mul_ps);
binary_intrinsic!(Avx2F32, Div, div, _mm256_div_ps);
binary_intrinsic!(Avx2U32, BitAnd, bitand, _mm256_and_si256);
binary_intrinsic!(Avx2U32, BitOr, bitor, _mm256_or_si256);
binary_intrinsic!(Avx2U32, BitXor, bitxor, _mm256_xor_si256);
binary_intrinsic!(Avx2M32, BitAnd, bitand, _mm256_and_si256);
binary_intrinsic!(Avx2M32, BitOr, bitor, _mm256_or_si256);

impl Neg for Avx2F32 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // The sign bit flipped, which is what `-v` is for every `f32`, NaN included.
        // SAFETY: AVX2 is present (module docs).
        Avx2F32(unsafe { _mm256_xor_ps(self.0, _mm256_set1_ps(-0.0)) })
    }
}
impl Not for Avx2M32 {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2M32(unsafe { _mm256_xor_si256(self.0, _mm256_set1_epi32(-1)) })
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
impl Shl<u32> for Avx2U32 {
    type Output = Self;
    #[inline(always)]
    fn shl(self, s: u32) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2U32(unsafe { _mm256_sll_epi32(self.0, shift_count(s)) })
    }
}
impl Shr<u32> for Avx2U32 {
    type Output = Self;
    #[inline(always)]
    fn shr(self, s: u32) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2U32(unsafe { _mm256_srl_epi32(self.0, shift_count(s)) })
    }
}

impl Mask for Avx2M32 {
    #[inline(always)]
    fn any(self) -> bool {
        // SAFETY: AVX2 is present (module docs).
        unsafe { _mm256_testz_si256(self.0, self.0) == 0 }
    }
}

impl Real for Avx2F32 {
    type U = Avx2U32;
    type M = Avx2M32;
    const LANES: usize = 8;
    real_by_lanes!(8);
    #[inline(always)]
    fn splat(v: f32) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2F32(unsafe { _mm256_set1_ps(v) })
    }
    #[inline(always)]
    fn floor(self) -> Self {
        // `floor_native`: toward −∞, then `+0.0` (−0 becomes +0, NaN passes).
        // SAFETY: AVX2 is present (module docs).
        unsafe {
            let r = _mm256_round_ps::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(self.0);
            Avx2F32(_mm256_add_ps(r, _mm256_setzero_ps()))
        }
    }
    #[inline(always)]
    fn floor_to_u(self) -> Avx2U32 {
        // `floored_to_i32`: `max` then `min` in the lane form (NaN becomes −2³¹), then the
        // truncating conversion of an integer-valued float in range.
        // SAFETY: AVX2 is present (module docs).
        unsafe {
            let f = self.floor().0;
            let f = _mm256_max_ps(f, _mm256_set1_ps(-2_147_483_648.0));
            let f = _mm256_min_ps(f, _mm256_set1_ps(2_147_483_520.0));
            Avx2U32(_mm256_cvttps_epi32(f))
        }
    }
    #[inline(always)]
    fn to_bits(self) -> Avx2U32 {
        // SAFETY: AVX2 is present (module docs).
        Avx2U32(unsafe { _mm256_castps_si256(self.0) })
    }
    #[inline(always)]
    fn from_bits(u: Avx2U32) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2F32(unsafe { _mm256_castsi256_ps(u.0) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2F32(unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0) })
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        // `vminps a, b` is `if a < b { a } else { b }` (b where either is NaN).
        // SAFETY: AVX2 is present (module docs).
        Avx2F32(unsafe { _mm256_min_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // `vmaxps a, b` is `if a > b { a } else { b }`.
        // SAFETY: AVX2 is present (module docs).
        Avx2F32(unsafe { _mm256_max_ps(self.0, o.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2F32(unsafe { _mm256_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn select(m: Avx2M32, a: Self, b: Self) -> Self {
        // The blend reads each mask lane's sign bit; a mask lane is all ones or all zeros.
        // SAFETY: AVX2 is present (module docs).
        Avx2F32(unsafe { _mm256_blendv_ps(b.0, a.0, _mm256_castsi256_ps(m.0)) })
    }
    #[inline(always)]
    fn lookup16(table: &[f32; 16], idx: Avx2U32) -> Self {
        // Two 8-entry register permutes (`vpermps` reads the low three index bits) and a
        // blend on bit 3: FastNoise2's way of reading a 16-entry table at AVX2.
        // SAFETY: AVX2 is present (module docs); the two loads read `table[0..8]` and
        // `table[8..16]`, inside the array.
        unsafe {
            let lo = _mm256_loadu_ps(table.as_ptr());
            let hi = _mm256_loadu_ps(table.as_ptr().add(8));
            let a = _mm256_permutevar8x32_ps(lo, idx.0);
            let b = _mm256_permutevar8x32_ps(hi, idx.0);
            // Bit 3 of the index moved to the sign bit, which is what the blend reads.
            let upper = _mm256_castsi256_ps(_mm256_slli_epi32::<28>(idx.0));
            Avx2F32(_mm256_blendv_ps(a, b, upper))
        }
    }
    #[inline(always)]
    fn load(s: &[f32]) -> Self {
        let s = &s[..8];
        // SAFETY: AVX2 is present (module docs); `s` holds eight floats.
        Avx2F32(unsafe { _mm256_loadu_ps(s.as_ptr()) })
    }
    #[inline(always)]
    fn store(self, s: &mut [f32]) {
        let s = &mut s[..8];
        // SAFETY: AVX2 is present (module docs); `s` has room for eight floats.
        unsafe { _mm256_storeu_ps(s.as_mut_ptr(), self.0) }
    }
}

impl Uint for Avx2U32 {
    type M = Avx2M32;
    type R = Avx2F32;
    uint_by_lanes!(8);
    #[inline(always)]
    fn splat(v: u32) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2U32(unsafe { _mm256_set1_epi32(v as i32) })
    }
    #[inline(always)]
    fn wadd(self, o: Self) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2U32(unsafe { _mm256_add_epi32(self.0, o.0) })
    }
    #[inline(always)]
    fn wsub(self, o: Self) -> Self {
        // SAFETY: AVX2 is present (module docs).
        Avx2U32(unsafe { _mm256_sub_epi32(self.0, o.0) })
    }
    #[inline(always)]
    fn wmul(self, o: Self) -> Self {
        // The low 32 bits of each product: the wrapping product.
        // SAFETY: AVX2 is present (module docs).
        Avx2U32(unsafe { _mm256_mullo_epi32(self.0, o.0) })
    }
    #[inline(always)]
    fn rotl(self, s: u32) -> Self {
        let s = s & 31;
        if s.is_multiple_of(8) {
            // A whole number of bytes: one `vpshufb`. Byte `j` of each lane takes the
            // lane's byte `(j − s/8) mod 4`. (As shifts, LLVM would fold the left shift
            // of a hash product into a second multiply.)
            let k = (s / 8) as i32;
            let from = |j: i32| (j + 4 - k) & 3;
            let lane = from(0) | from(1) << 8 | from(2) << 16 | from(3) << 24;
            // SAFETY: AVX2 is present (module docs).
            return unsafe {
                let offsets = _mm256_setr_epi32(
                    0,
                    0x0404_0404,
                    0x0808_0808,
                    0x0c0c_0c0c,
                    0,
                    0x0404_0404,
                    0x0808_0808,
                    0x0c0c_0c0c,
                );
                let control = _mm256_add_epi8(_mm256_set1_epi32(lane), offsets);
                Avx2U32(_mm256_shuffle_epi8(self.0, control))
            };
        }
        // `(v << s) | (v >> (32 − s))`.
        // SAFETY: AVX2 is present (module docs).
        unsafe {
            let l = _mm256_sll_epi32(self.0, _mm_cvtsi32_si128(s as i32));
            let r = _mm256_srl_epi32(self.0, _mm_cvtsi32_si128((32 - s) as i32));
            Avx2U32(_mm256_or_si256(l, r))
        }
    }
    #[inline(always)]
    fn to_real_signed(self) -> Avx2F32 {
        // SAFETY: AVX2 is present (module docs).
        Avx2F32(unsafe { _mm256_cvtepi32_ps(self.0) })
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Avx2M32 {
        // SAFETY: AVX2 is present (module docs).
        Avx2M32(unsafe { _mm256_cmpeq_epi32(self.0, o.0) })
    }
    #[inline(always)]
    fn select(m: Avx2M32, a: Self, b: Self) -> Self {
        // The float blend on the mask's sign bits (a mask lane is all ones or all zeros),
        // as LLVM compiled the array form's integer selects (not the byte blend).
        // SAFETY: AVX2 is present (module docs).
        Avx2U32(unsafe {
            _mm256_castps_si256(_mm256_blendv_ps(
                _mm256_castsi256_ps(b.0),
                _mm256_castsi256_ps(a.0),
                _mm256_castsi256_ps(m.0),
            ))
        })
    }
}
