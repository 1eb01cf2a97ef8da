//! What the register lane types of the AVX2 and AVX-512 levels (`super::avx2`,
//! `super::avx512`) share: the operations that go through their lanes as an array (lane
//! access, table reads by scalar loads, the per-lane library calls), `Default`, and the
//! binary operators that are one intrinsic each. Every intrinsic these expand to is called
//! under the safety argument of the module that invokes them (only the level's loop, entered
//! after its features were detected, creates the values).

/// The array view of a register type `$T` of `$n` lanes of `$e` (`to_array`, `from_array`)
/// and its `Default` (zeros written through memory: no instruction of the level needed).
macro_rules! register_lanes {
    ($T:ident($reg:ty), [$e:ty; $n:expr]) => {
        impl $T {
            /// The lanes as an array.
            #[inline(always)]
            fn to_array(self) -> [$e; $n] {
                // SAFETY: same size, every bit pattern valid for both.
                unsafe { core::mem::transmute::<$reg, [$e; $n]>(self.0) }
            }
            /// A value from its lanes.
            #[inline(always)]
            fn from_array(a: [$e; $n]) -> Self {
                // SAFETY: same size, every bit pattern valid for both.
                $T(unsafe { core::mem::transmute::<[$e; $n], $reg>(a) })
            }
        }
        impl Default for $T {
            #[inline(always)]
            fn default() -> Self {
                Self::from_array([<$e>::default(); $n])
            }
        }
    };
}

/// `Real` methods that go through the lanes (inside `impl Real for …`): `lane`, `from_fn`,
/// `lt` and `le` (through the invoking module's `compare`, which turns per-lane results
/// into the level's mask), `gather` (one scalar load per lane: on the AMD cores measured,
/// faster than `vgatherdps`) and `powf` (`libm` per lane).
macro_rules! real_by_lanes {
    ($n:expr) => {
        #[inline(always)]
        fn lt(self, o: Self) -> Self::M {
            let (a, b) = (self.to_array(), o.to_array());
            compare(|l| a[l] < b[l])
        }
        #[inline(always)]
        fn le(self, o: Self) -> Self::M {
            let (a, b) = (self.to_array(), o.to_array());
            compare(|l| a[l] <= b[l])
        }
        #[inline(always)]
        fn lane(self, i: usize) -> f32 {
            self.to_array()[i]
        }
        #[inline(always)]
        fn from_fn(f: impl FnMut(usize) -> f32) -> Self {
            Self::from_array(super::gen_array(f))
        }
        #[inline(always)]
        fn gather(table: &[f32], idx: Self::U) -> Self {
            assert!(table.len().is_power_of_two(), "gather table length");
            let m = table.len() - 1;
            let i = idx.to_array();
            let mut r = [0.0f32; $n];
            // SAFETY: `table.len()` is a power of two (asserted above), so `i & m < len`.
            lanes!(
                l < $n,
                r[l] = unsafe { *table.get_unchecked(i[l] as usize & m) }
            );
            Self::from_array(r)
        }
        #[inline(always)]
        fn powf(self, e: f32) -> Self {
            let a = self.to_array();
            Self::from_fn(|i| libm::powf(a[i], e))
        }
    };
}

/// `Uint` methods that go through the lanes (inside `impl Uint for …`): `lane`,
/// `gather_u` and `rem_euclid`.
macro_rules! uint_by_lanes {
    ($n:expr) => {
        #[inline(always)]
        fn lane(self, i: usize) -> u32 {
            self.to_array()[i]
        }
        #[inline(always)]
        fn gather_u(table: &[u32], idx: Self) -> Self {
            assert!(table.len().is_power_of_two(), "gather table length");
            let m = table.len() - 1;
            let i = idx.to_array();
            let mut r = [0u32; $n];
            // SAFETY: `table.len()` is a power of two (asserted above), so `i & m < len`.
            lanes!(
                l < $n,
                r[l] = unsafe { *table.get_unchecked(i[l] as usize & m) }
            );
            Self::from_array(r)
        }
        #[inline(always)]
        fn rem_euclid(self, m: u32) -> Self {
            let a = self.to_array();
            let mut r = [0u32; $n];
            lanes!(l < $n, r[l] = super::rem_scalar(a[l], m));
            Self::from_array(r)
        }
    };
}

/// A binary operator trait implemented by one intrinsic.
macro_rules! binary_intrinsic {
    ($ty:ident, $tr:ident, $f:ident, $intr:ident) => {
        impl $tr for $ty {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                // SAFETY: the level's features are present (the invoking module's docs).
                $ty(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}
