//! Crate-internal macros.

/// The entry points of a concrete kernel's `impl Kernel`, [`Kernel::eval_block_at`] and
/// [`Kernel::eval_point`], with the trait defaults' bodies: written in the `impl`, they are
/// non-generic functions, compiled once in this crate (every specialisation at every
/// level) instead of in every crate and test binary that calls them.
///
/// [`Kernel::eval_block_at`]: crate::field::Kernel::eval_block_at
/// [`Kernel::eval_point`]: crate::field::Kernel::eval_point
macro_rules! compiled_here {
    () => {
        #[inline(never)]
        fn eval_block_at(
            &self,
            level: $crate::dispatch::Level,
            p: $crate::field::Points<'_>,
            out: &mut [f32],
        ) {
            self.specialised($crate::field::BlockAt {
                level,
                points: p,
                out,
            });
        }
        #[inline(never)]
        fn eval_point(&self, p: [f32; 4]) -> f32 {
            $crate::field::point_through_block(self, p)
        }
    };
}

/// [`compiled_here!`] for the fractal sums of a concrete kernel: its
/// [`Kernel::octave_sum_at`] (compiled once in this crate) and
/// [`Kernel::compiled_octave_sum`], which the graph evaluator reaches through
/// [`Field::octave_sum_block`]. Without arguments the body is the fused loop over every
/// specialisation at every level ([`octave_sum_block`]); a kernel that fuses only some of
/// its configurations gives its own body as `|k, sum, level, p, out| …`.
///
/// [`Kernel::octave_sum_at`]: crate::field::Kernel::octave_sum_at
/// [`Kernel::compiled_octave_sum`]: crate::field::Kernel::compiled_octave_sum
/// [`Field::octave_sum_block`]: crate::field::Field::octave_sum_block
/// [`octave_sum_block`]: crate::fractal::octave_sum_block
macro_rules! octave_sum_compiled_here {
    () => {
        octave_sum_compiled_here!(|k, sum, level, p, out| {
            $crate::fractal::octave_sum_block(k, sum, level, p, out)
        });
    };
    (|$k:ident, $sum:ident, $level:ident, $p:ident, $out:ident| $body:block) => {
        #[inline(never)]
        fn octave_sum_at(
            &self,
            $sum: $crate::fractal::OctaveSum<'_>,
            $level: $crate::dispatch::Level,
            $p: $crate::field::Points<'_>,
            $out: &mut [f32],
        ) {
            let $k = self;
            $body
        }
        fn compiled_octave_sum(
            &self,
            sum: $crate::fractal::OctaveSum<'_>,
            p: $crate::field::Points<'_>,
            out: &mut [f32],
        ) -> bool {
            self.octave_sum_at(sum, $crate::dispatch::preferred(), p, out);
            true
        }
    };
}

/// [`compiled_here!`] for a concrete kernel's `impl GradientKernel`: its
/// [`GradientKernel::eval_grad`] and [`GradientKernel::eval_grad_block`].
///
/// [`GradientKernel::eval_grad`]: crate::gradient::GradientKernel::eval_grad
/// [`GradientKernel::eval_grad_block`]: crate::gradient::GradientKernel::eval_grad_block
macro_rules! gradient_compiled_here {
    () => {
        #[inline(never)]
        fn eval_grad(&self, p: [f32; 4]) -> (f32, [f32; 4]) {
            self.eval_grad_lanes(p)
        }
        #[inline(never)]
        fn eval_grad_block(
            &self,
            p: $crate::field::Points<'_>,
            value: &mut [f32],
            grad: [&mut [f32]; 4],
        ) {
            $crate::gradient::grad_block(self, p, value, grad);
        }
    };
}

/// Dispatches a kernel's `eval_d::<R, D, GRAD>` on its runtime dimension (1..=4) and scales
/// the lattice-space gradient to input space.
macro_rules! dispatch_dims {
    ($self:ident, $method:ident, $R:ty, $GRAD:expr, $q:expr, $fr:expr) => {{
        let q = $q;
        match $self.dims {
            1 => {
                let (v, g) = $self.$method::<$R, 1, $GRAD>([q[0]]);
                (v, $crate::gradient::scale_grad(g, $fr))
            }
            2 => {
                let (v, g) = $self.$method::<$R, 2, $GRAD>([q[0], q[1]]);
                (v, $crate::gradient::scale_grad(g, $fr))
            }
            3 => {
                let (v, g) = $self.$method::<$R, 3, $GRAD>([q[0], q[1], q[2]]);
                (v, $crate::gradient::scale_grad(g, $fr))
            }
            _ => {
                let (v, g) = $self.$method::<$R, 4, $GRAD>(q);
                (v, $crate::gradient::scale_grad(g, $fr))
            }
        }
    }};
}

/// `for $a in 0..$n { $body }` for `$n ≤ 4` (the axes of a point) written out, without a
/// loop: each copy of the body sees `$a` as a constant.
///
/// A kernel's loop over its axes works on whole lane arrays (sixteen floats per value at
/// the AVX-512 level), which can make its body too large for LLVM to unroll; its loop
/// vectoriser then vectorises the loop *across the axes* — several axes at a time in
/// 128-bit registers, with the per-axis lane arrays left in stack memory and moved by
/// gathers and scatters — several times slower than the one vector instruction per
/// lane-array operation of the unrolled code (seen with `perf` for 3D improved Perlin once
/// `floor` became a rounding instruction). Written out, there is no loop to vectorise.
macro_rules! axes {
    ($a:ident < $n:expr, $body:expr) => {{
        const { assert!($n <= 4, "axes!: at most four axes") };
        written_out!($a < $n, [0 1 2 3], $body)
    }};
}

/// One copy of `$body` per listed index below `$n`, with `$a` bound to it: [`axes!`] for the
/// axes of a point, and the corners of a lattice cell or simplex, where a rolled loop
/// converted the corner index to float and rebuilt its masks at run time (simplex) or read
/// each corner's key terms from the stack by a run-time index (Perlin).
macro_rules! written_out {
    ($a:ident < $n:expr, [$($i:literal)*], $body:expr) => {{
        $(
            if $i < $n {
                // A copy for an index past `$n` is dead code; its constant indices into
                // arrays of `$n` elements (or `$n − 1 − index`) would trip the lints.
                #[allow(unconditional_panic, arithmetic_overflow)]
                {
                    let $a: usize = $i;
                    $body;
                }
            }
        )*
    }};
}

/// The lattice parameters' builders and accessors, written once for every noise type that
/// has them, inside its inherent `impl` (fields `frequency: f32`, `period: Period`,
/// `dims: usize`): `frequency` gives `with_frequency` (the lattice spacing becomes
/// `1 / frequency`), `period` gives `with_period` (`period[a]` cells along axis `a`,
/// 0 = not periodic) and the `period` accessor, `dims` the `dims` accessor.
macro_rules! lattice_parameters {
    (frequency) => {
        /// Scales the domain: the lattice spacing becomes `1 / frequency`.
        #[must_use]
        pub fn with_frequency(mut self, frequency: f32) -> Self {
            self.frequency = frequency;
            self
        }
    };
    (period) => {
        /// Makes the noise periodic: `period[a]` lattice cells along axis `a` (0 = not
        /// periodic); it repeats every `period[a] / frequency` units.
        #[must_use]
        pub fn with_period(mut self, period: [u32; 4]) -> Self {
            self.period = $crate::tiling::Period(period);
            self
        }
        /// The period per axis in cells (0 = not periodic).
        #[must_use]
        pub fn period(&self) -> [u32; 4] {
            self.period.0
        }
    };
    (dims) => {
        /// Number of dimensions.
        #[must_use]
        pub fn dims(&self) -> usize {
            self.dims
        }
    };
    ($($what:ident),+) => {
        $(lattice_parameters!($what);)+
    };
}
