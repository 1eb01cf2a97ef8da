//! Run-time choice of the instruction set a block kernel is compiled for.
//!
//! Kernels are written once over the lane trait [`Real`](crate::lane::Real). The batch driver
//! [`run_kernel`](crate::field::run_kernel) instantiates the same generic code three times
//! (the `Kernel::run_portable`, `run_avx2` and `run_avx512` loops): once for the baseline
//! target, once inside a `#[target_feature(enable = "avx2,fma")]` function and once inside an
//! AVX-512 one (`avx512f,avx512vl,avx512bw,avx512dq`). The baseline runs the eight-lane
//! array type [`F32x8`](crate::lane::F32x8), which the compiler vectorises for the target; the
//! AVX2 level runs a crate-private eight-lane type on 256-bit intrinsics and the AVX-512
//! level a sixteen-lane one on 512-bit intrinsics with mask registers (same bits as
//! [`F32x16`](crate::lane::F32x16)). The CPU is checked once
//! (`is_x86_feature_detected!`) and the best compiled level is used ([`preferred`]).
//!
//! Both levels perform the same IEEE-754 operations in the same order — Rust never fuses
//! `a * b + c` into an FMA on its own, and no kernel asks for one — so the results do not
//! depend on the level (tests compare every compiled level bit for bit).

use std::sync::atomic::{AtomicU8, Ordering};

/// An instruction-set level a kernel can run at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Level {
    /// The baseline target (SSE2 on x86-64, NEON on aarch64).
    Portable,
    /// x86-64 with AVX2 and FMA (FMA is enabled for the compiler's instruction choice
    /// only: Rust never contracts `a * b + c`, so no result changes).
    Avx2,
    /// x86-64 with AVX-512 (F, VL, BW, DQ) on top of AVX2 and FMA: the same code at sixteen
    /// lanes, with masked operations, full-width integer conversions and 512-bit gathers.
    Avx512,
}

impl Level {
    /// The levels compiled into this build that the running CPU supports, lowest first.
    #[must_use]
    pub fn available() -> Vec<Level> {
        let mut v = vec![Level::Portable];
        for l in [Level::Avx2, Level::Avx512] {
            if detected() >= l {
                v.push(l);
            }
        }
        v
    }
}

static DETECTED: AtomicU8 = AtomicU8::new(u8::MAX);

/// The best level the running CPU supports (detected once).
#[must_use]
pub fn detected() -> Level {
    match DETECTED.load(Ordering::Relaxed) {
        0 => Level::Portable,
        1 => Level::Avx2,
        2 => Level::Avx512,
        _ => {
            let l = detect();
            DETECTED.store(l as u8, Ordering::Relaxed);
            l
        }
    }
}

static PREFERRED: AtomicU8 = AtomicU8::new(u8::MAX);

/// The level [`run_kernel`](crate::field::run_kernel) uses by default: the best detected
/// level, lowered by the environment variable `PROCTEX_LEVEL` (`portable`, `avx2` or
/// `avx512`, read once) when it is set — for benchmarking one level against another.
///
/// At the AVX-512 level the kernels run sixteen lanes at a time (512-bit registers); that build is faster than the eight-lane AVX2 one on the
/// development machine (README, Speed). Every level gives the same bits, so this choice
/// never changes an output.
#[must_use]
pub fn preferred() -> Level {
    match PREFERRED.load(Ordering::Relaxed) {
        0 => Level::Portable,
        1 => Level::Avx2,
        2 => Level::Avx512,
        _ => {
            let asked = match std::env::var("PROCTEX_LEVEL").as_deref() {
                Ok("portable") => Level::Portable,
                Ok("avx2") => Level::Avx2,
                _ => Level::Avx512,
            };
            let l = detected().min(asked);
            PREFERRED.store(l as u8, Ordering::Relaxed);
            l
        }
    }
}

fn detect() -> Level {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        let avx2 = has!("avx2") && has!("fma");
        if avx2 && has!("avx512f") && has!("avx512vl") && has!("avx512bw") && has!("avx512dq") {
            return Level::Avx512;
        }
        if avx2 {
            return Level::Avx2;
        }
    }
    Level::Portable
}
