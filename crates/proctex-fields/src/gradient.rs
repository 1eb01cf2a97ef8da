//! Analytic gradients of noise fields.
//!
//! A [`GradientKernel`] returns the value of a kernel together with its gradient
//! `(∂N/∂x, ∂N/∂y, ∂N/∂z, ∂N/∂t)` with respect to the *input* point (the noise's frequency
//! is included by the chain rule). The value is the same computation as
//! [`Kernel::eval_lanes`] and gives the same bits; the gradient is exact calculus on the
//! piecewise polynomial the kernel evaluates (zero on the axes a kernel of lower
//! dimension ignores). Bump mapping and normal maps (Blinn 1978) use it instead of finite
//! differences.
//!
//! # Example
//! ```
//! use proctex_fields::{Field, gradient::GradientKernel, perlin::Perlin};
//! let n = Perlin::new(5, 2);
//! let (v, g) = n.eval_grad([0.3, 0.6, 0.0, 0.0]);
//! assert_eq!(v, n.eval(0.3, 0.6, 0.0, 0.0));
//! assert_eq!(g[2], 0.0);
//! ```

use crate::field::{Kernel, Points};
use crate::lane::{F32x8, Real, WIDTH};

/// A kernel with an analytic gradient.
pub trait GradientKernel: Kernel {
    /// Value (same bits as [`Kernel::eval_lanes`]) and gradient at `p = [x, y, z, t]`.
    fn eval_grad_lanes<R: Real>(&self, p: [R; 4]) -> (R, [R; 4]);

    /// Value and gradient at one point. (Like [`Kernel::eval_point`], the concrete kernels
    /// of this crate override this and [`GradientKernel::eval_grad_block`] with the same
    /// bodies so that they are compiled once, here.)
    fn eval_grad(&self, p: [f32; 4]) -> (f32, [f32; 4]) {
        self.eval_grad_lanes(p)
    }

    /// Value and gradient over a block: `value[i]` and `grad[a][i]` for point `i`.
    ///
    /// # Panics
    /// When an output slice's length differs from the point count (a programming error).
    fn eval_grad_block(&self, p: Points<'_>, value: &mut [f32], grad: [&mut [f32]; 4])
    where
        Self: Sized,
    {
        grad_block(self, p, value, grad);
    }
}

/// [`GradientKernel::eval_grad_block`]'s body: eight lanes at a time, the tail padded by
/// repeating its last point.
pub(crate) fn grad_block<K: GradientKernel>(
    k: &K,
    p: Points<'_>,
    value: &mut [f32],
    grad: [&mut [f32]; 4],
) {
    let n = p.len();
    assert!(
        value.len() == n && grad.iter().all(|g| g.len() == n),
        "output length"
    );
    let [gx, gy, gz, gt] = grad;
    let mut i = 0;
    while i < n {
        let rest = (n - i).min(WIDTH);
        let pad = |s: &[f32]| F32x8::from_fn(|l| s[i + l.min(rest - 1)]);
        let (v, g) = k.eval_grad_lanes([pad(p.x), pad(p.y), pad(p.z), pad(p.t)]);
        value[i..i + rest].copy_from_slice(&v.0[..rest]);
        for (out, ga) in [&mut *gx, &mut *gy, &mut *gz, &mut *gt].into_iter().zip(g) {
            out[i..i + rest].copy_from_slice(&ga.0[..rest]);
        }
        i += rest;
    }
}

/// Scales a gradient computed in lattice space back to input space (`∂/∂p = f · ∂/∂q`).
#[inline(always)]
pub(crate) fn scale_grad<R: Real, const D: usize>(g: [R; D], frequency: f32) -> [R; 4] {
    let f = R::splat(frequency);
    let mut out = [R::zero(); 4];
    for a in 0..D {
        out[a] = g[a] * f;
    }
    out
}
