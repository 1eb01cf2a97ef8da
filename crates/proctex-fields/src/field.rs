//! The batch evaluation contract: blocks of points in, a slice of values out.
//!
//! A [`Field`] evaluates a structure-of-arrays block of points — four slices `x`, `y`, `z`,
//! `t` of equal length — into an output slice. The per-point [`Field::eval`] is a
//! convenience built on the same code. Pure kernels implement [`Kernel`], a lane-generic
//! function of one point; [`run_kernel`] drives a kernel over a block eight lanes at a time
//! with [`F32x8`] (eight or sixteen lanes of the level's own register types at AVX2 and
//! AVX-512, the same bits), padding the tail so every
//! point goes through exactly the same code, and every kernel is a [`Field`] through a
//! blanket implementation.

use crate::dispatch::Level;
use crate::fractal::OctaveSum;
use crate::lane::{F32x8, Real};

/// A structure-of-arrays block of points. All four slices have the same length.
#[derive(Clone, Copy, Debug)]
pub struct Points<'a> {
    /// x coordinates.
    pub x: &'a [f32],
    /// y coordinates.
    pub y: &'a [f32],
    /// z coordinates.
    pub z: &'a [f32],
    /// Time coordinates.
    pub t: &'a [f32],
}

impl<'a> Points<'a> {
    /// A block from four slices of equal length.
    ///
    /// # Panics
    /// When the slices differ in length (a programming error, not user data).
    #[must_use]
    pub fn new(x: &'a [f32], y: &'a [f32], z: &'a [f32], t: &'a [f32]) -> Self {
        assert!(
            x.len() == y.len() && y.len() == z.len() && z.len() == t.len(),
            "point block slices differ in length"
        );
        Points { x, y, z, t }
    }
    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when the block holds no point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Point `i` as `[x, y, z, t]`.
    #[must_use]
    pub fn get(&self, i: usize) -> [f32; 4] {
        [self.x[i], self.y[i], self.z[i], self.t[i]]
    }
}

/// Owned storage for a block of points.
#[derive(Clone, Debug, Default)]
pub struct PointBuf {
    /// x coordinates.
    pub x: Vec<f32>,
    /// y coordinates.
    pub y: Vec<f32>,
    /// z coordinates.
    pub z: Vec<f32>,
    /// Time coordinates.
    pub t: Vec<f32>,
}

impl PointBuf {
    /// A block of `n` points at the origin.
    #[must_use]
    pub fn zeros(n: usize) -> Self {
        PointBuf {
            x: vec![0.0; n],
            y: vec![0.0; n],
            z: vec![0.0; n],
            t: vec![0.0; n],
        }
    }
    /// Borrowed view.
    #[must_use]
    pub fn view(&self) -> Points<'_> {
        Points::new(&self.x, &self.y, &self.z, &self.t)
    }
    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when empty.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Appends one point.
    pub fn push(&mut self, p: [f32; 4]) {
        self.x.push(p[0]);
        self.y.push(p[1]);
        self.z.push(p[2]);
        self.t.push(p[3]);
    }
}

/// A scalar function of space and time, evaluated in blocks.
pub trait Field: Send + Sync {
    /// Evaluates every point of `p` into `out` (`out.len() == p.len()`).
    fn eval_block(&self, p: Points<'_>, out: &mut [f32]);

    /// Value at one point (the convenience; same bits as the batch path).
    fn eval(&self, x: f32, y: f32, z: f32, t: f32) -> f32 {
        let mut out = [0.0];
        self.eval_block(Points::new(&[x], &[y], &[z], &[t]), &mut out);
        out[0]
    }

    /// The fractal sum `sum` of this field over a block into `out`, the same bits as
    /// [`Fractal`](crate::fractal::Fractal) of it — for a field that has one compiled (the
    /// lattice noises of this crate, [`Kernel::octave_sum_at`]); returns `false`, writing
    /// nothing, for any other. An empty block asks whether the field has one.
    fn octave_sum_block(&self, sum: OctaveSum<'_>, p: Points<'_>, out: &mut [f32]) -> bool {
        let _ = (sum, p, out);
        false
    }
}

/// A pure noise or pattern kernel: one generic function of a point, for any lane type.
pub trait Kernel: Send + Sync {
    /// Value at the point `p = [x, y, z, t]` (a kernel of lower dimension ignores the rest).
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R;

    /// Calls `v` with the kernel that evaluates this one's configuration: `self` by
    /// default; a kernel that is a family of configurations (Worley, simplex, improved
    /// Perlin) matches them here once and passes one small specialised kernel, and a
    /// wrapper (a fractal sum) passes itself rebuilt over its source's specialisation
    /// (see [`KernelVisitor`]).
    fn specialised<V: KernelVisitor>(&self, v: V) -> V::Output
    where
        Self: Sized,
    {
        v.visit(self)
    }

    /// Evaluates a block at `level` ([`run_kernel_at`] calls this): the specialised kernel
    /// ([`Kernel::specialised`]) driven over the block by [`run_lanes_at`].
    ///
    /// Every concrete kernel of this crate overrides this (and [`Kernel::eval_point`]) with
    /// the same body in its own `impl`, which makes it an ordinary, non-generic function:
    /// it is compiled once, in this crate, for every level, and a crate that calls it links
    /// to that copy. Left as the trait's default it would be a generic instance, compiled
    /// again — every specialisation at every level — in each crate and test binary that
    /// calls it (see `ARCHITECTURE.md`, "Where kernels are compiled").
    fn eval_block_at(&self, level: Level, p: Points<'_>, out: &mut [f32])
    where
        Self: Sized,
    {
        self.specialised(BlockAt {
            level,
            points: p,
            out,
        });
    }

    /// Value at one point: a block of one point ([`point_through_block`]), the same bits as
    /// any other block. Overridden like [`Kernel::eval_block_at`] so that it is compiled
    /// once, here.
    fn eval_point(&self, p: [f32; 4]) -> f32
    where
        Self: Sized,
    {
        point_through_block(self, p)
    }

    /// The fractal sum `sum` of this kernel over a block at `level`: what
    /// [`Fractal`](crate::fractal::Fractal)`<Self>` evaluates. The default is the fused loop
    /// (the kernel's specialisation picked once per block, the octaves summed in registers),
    /// a generic instance compiled where it is used; the lattice noises of this crate
    /// (seed-form and improved Perlin, simplex, value noise) override it like
    /// [`Kernel::eval_block_at`], so a fractal sum of one of them is compiled once, here —
    /// fused for their common configurations, octave by octave through their compiled
    /// block kernels for periodic and 4D simplex and periodic improved Perlin (same bits).
    fn octave_sum_at(&self, sum: OctaveSum<'_>, level: Level, p: Points<'_>, out: &mut [f32])
    where
        Self: Sized,
    {
        crate::fractal::octave_sum_block(self, sum, level, p, out);
    }

    /// [`Kernel::octave_sum_at`] at the preferred level where it is compiled in this crate
    /// (returns `true`); `false`, writing nothing, for any other kernel — what
    /// [`Field::octave_sum_block`] asks.
    fn compiled_octave_sum(&self, sum: OctaveSum<'_>, p: Points<'_>, out: &mut [f32]) -> bool
    where
        Self: Sized,
    {
        let _ = (sum, p, out);
        false
    }

    /// The block loop at the baseline level ([`run_lanes_at`] calls it).
    ///
    /// The three level loops are trait methods, not free functions, for the compiler's sake:
    /// an instance of a trait method is placed in the codegen unit of its `Self` type's
    /// module, so each kernel family's loops are optimised in a unit of their own — in
    /// parallel — instead of all in the one unit of this module.
    #[doc(hidden)]
    fn run_portable(&self, p: Points<'_>, out: &mut [f32])
    where
        Self: Sized,
    {
        run_lanes::<F32x8, Self>(self, p, out);
    }

    /// The block loop at the AVX2 level, on the crate-private eight-lane type with the
    /// native `floor` and the two-permute table read (see `lane::Avx2F32`); creating its
    /// values here, and only here, is what makes those sound.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[doc(hidden)]
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn run_avx2(&self, p: Points<'_>, out: &mut [f32])
    where
        Self: Sized,
    {
        run_lanes::<crate::lane::Avx2F32, Self>(self, p, out);
    }

    /// The block loop at the AVX-512 level, on the crate-private 16-lane type whose table
    /// reads are register permutes; creating its values here, and only here, is what makes
    /// those sound (see `lane::Avx512F32`).
    ///
    /// # Safety
    /// The CPU must support AVX-512 F, VL, BW and DQ, AVX2 and FMA.
    #[doc(hidden)]
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512bw,avx512dq")]
    unsafe fn run_avx512(&self, p: Points<'_>, out: &mut [f32])
    where
        Self: Sized,
    {
        run_lanes::<crate::lane::Avx512F32, Self>(self, p, out);
    }
}

/// Evaluates `k` over a block, 8 or 16 lanes at a time, at the preferred instruction-set level
/// of the running CPU ([`crate::dispatch::preferred`]). The tail is padded by repeating its last point,
/// so every point passes through the same lane code.
pub fn run_kernel<K: Kernel>(k: &K, p: Points<'_>, out: &mut [f32]) {
    run_kernel_at(crate::dispatch::preferred(), k, p, out);
}

/// [`run_kernel`] at a chosen level (a level the CPU lacks falls back to the best one below
/// it that the CPU has), through [`Kernel::eval_block_at`].
pub fn run_kernel_at<K: Kernel>(level: Level, k: &K, p: Points<'_>, out: &mut [f32]) {
    k.eval_block_at(level, p, out);
}

/// The lane driver: [`Kernel::eval_lanes`] over the block at `level`, 8 or 16 lanes at a
/// time inside a `#[target_feature]` function (the kernel is inlined into it, so it is
/// compiled for that level).
pub fn run_lanes_at<K: Kernel>(level: Level, k: &K, p: Points<'_>, out: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    {
        let best = crate::dispatch::detected();
        if level >= Level::Avx512 && best >= Level::Avx512 {
            // SAFETY: the CPU supports every feature `run_avx512` enables (AVX-512 F, VL,
            // BW, DQ, AVX2, FMA): `detected()` returned `Avx512` only after checking each.
            unsafe { k.run_avx512(p, out) };
            return;
        }
        if level >= Level::Avx2 && best >= Level::Avx2 {
            // SAFETY: the CPU supports AVX2 and FMA (checked by `detected()`).
            unsafe { k.run_avx2(p, out) };
            return;
        }
    }
    let _ = level;
    k.run_portable(p, out);
}

/// Runs `k` over the block with lane type `L`; the tail is padded by repeating its last point.
///
/// The kernel is inlined here once: the tail goes through the same loop body as the whole
/// vectors (its lanes loaded from a padded copy), so every specialisation is compiled once
/// per level rather than twice.
#[inline(always)]
fn run_lanes<L: Real, K: Kernel>(k: &K, p: Points<'_>, out: &mut [f32]) {
    let n = p.len();
    let w = L::LANES;
    assert_eq!(out.len(), n, "output length differs from the point count");
    // Slices of the one length `n`, so that the full-vector test below is also the bounds
    // check of every load and store.
    let (x, y, z, t) = (&p.x[..n], &p.y[..n], &p.z[..n], &p.t[..n]);
    let mut i = 0;
    while i < n {
        // An empty `asm` block (`black_box(())`: no instruction, no operand) so that LLVM's
        // loop vectoriser leaves this loop alone: the body is already one vector per
        // operation, and the vectoriser otherwise sometimes "vectorises" the loop over
        // blocks as well — four blocks at a time in 128-bit registers, with gathers and
        // scatters through stack copies of the lanes (see `axes!` for the same effect on
        // the kernels' own loops).
        core::hint::black_box(());
        let full = i + w <= n;
        let lanes = if full {
            [
                L::load(&x[i..i + w]),
                L::load(&y[i..i + w]),
                L::load(&z[i..i + w]),
                L::load(&t[i..i + w]),
            ]
        } else {
            let rest = n - i;
            let pad = |s: &[f32]| L::from_fn(|l| s[i + l.min(rest - 1)]);
            [pad(x), pad(y), pad(z), pad(t)]
        };
        let v = k.eval_lanes(lanes);
        if full {
            v.store(&mut out[i..i + w]);
        } else {
            for (l, o) in out[i..].iter_mut().enumerate() {
                *o = v.lane(l);
            }
        }
        i += w;
    }
}

/// The value at one point through the block path at the preferred level: one vector whose
/// lanes all hold the point (at the AVX2 and AVX-512 levels as cheap as one scalar lane),
/// so no kernel needs a separate one-lane build.
pub fn point_through_block<K: Kernel>(k: &K, p: [f32; 4]) -> f32 {
    let mut out = [0.0];
    k.eval_block_at(
        crate::dispatch::preferred(),
        Points::new(&[p[0]], &[p[1]], &[p[2]], &[p[3]]),
        &mut out,
    );
    out[0]
}

/// A callback generic over the kernel type, for a field that is a family of specialised
/// kernels: such a field matches its configuration (metric, output, dimension…) once per
/// block and hands the one [`Kernel`] it selected to the visitor, so the lane loop holds
/// no per-vector branch on the configuration and every specialisation is a separate,
/// small function — each is inlined into the target-feature loop of [`run_kernel_at`]
/// (a single kernel holding every configuration would be too large for the compiler to
/// inline, and would then run as baseline code at every level).
pub trait KernelVisitor {
    /// What the visit returns.
    type Output;
    /// Runs on the selected kernel.
    fn visit<K: Kernel>(self, k: &K) -> Self::Output;
}

/// [`KernelVisitor`] that evaluates a block at a level ([`run_lanes_at`]).
pub struct BlockAt<'a, 'b> {
    /// The instruction-set level.
    pub level: Level,
    /// The points.
    pub points: Points<'a>,
    /// The output, one value per point.
    pub out: &'b mut [f32],
}

impl KernelVisitor for BlockAt<'_, '_> {
    type Output = ();
    fn visit<K: Kernel>(self, k: &K) {
        run_lanes_at(self.level, k, self.points, self.out);
    }
}

/// [`KernelVisitor`] that evaluates [`Kernel::eval_lanes`] at one lane value.
pub struct LanesAt<R>(pub [R; 4]);

impl<R: Real> KernelVisitor for LanesAt<R> {
    type Output = R;
    #[inline(always)]
    fn visit<K: Kernel>(self, k: &K) -> R {
        k.eval_lanes(self.0)
    }
}

impl<K: Kernel> Field for K {
    fn eval_block(&self, p: Points<'_>, out: &mut [f32]) {
        run_kernel(self, p, out);
    }
    fn eval(&self, x: f32, y: f32, z: f32, t: f32) -> f32 {
        self.eval_point([x, y, z, t])
    }
    fn octave_sum_block(&self, sum: OctaveSum<'_>, p: Points<'_>, out: &mut [f32]) -> bool {
        self.compiled_octave_sum(sum, p, out)
    }
}
