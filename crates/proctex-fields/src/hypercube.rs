//! The 4D gradient set of the gradient noises: the 32 midpoints of the edges of the
//! hypercube `[−1, 1]⁴`, vectors with one zero component and three `±1`.
//!
//! # Formula
//! Gradient `j ∈ 0..32` has its zero on axis `z = j >> 3`; the other three components, in
//! axis order, are `±1` with the signs from bits 0, 1, 2 of `j` (set = `−1`); `|g|² = 3`
//! for every `j`. The 4D extension of Perlin's cube-edge set (K. Perlin, "Improving
//! noise", SIGGRAPH 2002), as tabulated for 4D simplex noise by S. Gustavson, "Simplex
//! noise demystified" (2005); proctex's 4D simplex and 4D improved Perlin noise use it.
//!
//! The kernels read it by selects, not from a table: a 32-entry table read is a gather at
//! every level, and LLVM splits each gather into one scalar load and insert per lane.
//! The table `GRAD4` (in test builds) is the reference the selects are tested against.

use crate::lane::{Real, Uint};

/// The gradients per component, `GRAD4[a][j]`.
#[cfg(test)]
const GRAD4: [[f32; 32]; 4] = {
    let mut g = [[0.0; 32]; 4];
    let mut j = 0;
    while j < 32 {
        let zero = j >> 3;
        let mut bit = 0;
        let mut a = 0;
        while a < 4 {
            if a != zero {
                g[a][j] = if (j >> bit) & 1 == 0 { 1.0 } else { -1.0 };
                bit += 1;
            }
            a += 1;
        }
        j += 1;
    }
    g
};

/// The masks `z = 0`, `z ≤ 1` and `z = 3` of the zero axis `z = j >> 3` (`j < 32`).
#[inline(always)]
fn zero_axis<U: Uint>(j: U) -> [U::M; 3] {
    let zero = U::splat(0);
    [
        (j & U::splat(24)).eq(zero),
        (j & U::splat(16)).eq(zero),
        (j & U::splat(24)).eq(U::splat(24)),
    ]
}

/// `GRAD4[a][j]` by selects: 0 on axis `z`; on axis `a ≠ z` the sign bit is `a` below the
/// zero and `a − 1` above it. `j < 32`.
#[inline(always)]
#[must_use]
pub(crate) fn grad4_component<R: Real>(j: R::U, a: usize) -> R {
    let [z0, z01, z3] = zero_axis(j);
    let one = R::one();
    match a {
        0 => R::select(z0, R::zero(), one.negated_where(j, 1)),
        1 => R::select(
            z0,
            one.negated_where(j, 1),
            R::select(z01, R::zero(), one.negated_where(j, 2)),
        ),
        2 => R::select(
            z01,
            one.negated_where(j, 2),
            R::select(z3, one.negated_where(j, 4), R::zero()),
        ),
        _ => R::select(z3, R::zero(), one.negated_where(j, 4)),
    }
}

/// `GRAD4[·][j] · d` without forming the gradient: the three non-zero terms, in axis
/// order, are `±d₁` or `±d₀` (zero on x or not), `±d₂` or `±d₁` (zero on x/y or not), `±d₃`
/// or `±d₂` (zero on t or not), signed by bits 0, 1, 2. `j < 32`.
///
/// Summed as `((0 + t₀) + t₁) + t₂`, the same bits as the component form
/// `(((0 + g₀d₀) + g₁d₁) + g₂d₂) + g₃d₃` with `gₐ ∈ {0, ±1}` and finite `d`: a partial sum
/// that starts from `+0` is never `−0` (a sum is `−0` only when both terms are), so the
/// `±0` product of the zero component changes nothing, and `±1·dₐ` is `±dₐ` exactly.
#[inline(always)]
#[must_use]
pub(crate) fn grad_dot4<R: Real>(j: R::U, d: [R; 4]) -> R {
    let [z0, z01, z3] = zero_axis(j);
    let t0 = R::select(z0, d[1], d[0]).negated_where(j, 1);
    let t1 = R::select(z01, d[2], d[1]).negated_where(j, 2);
    let t2 = R::select(z3, d[2], d[3]).negated_where(j, 4);
    ((R::zero() + t0) + t1) + t2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_gradient_has_one_zero_and_length_squared_three() {
        for j in 0..32 {
            let g = [GRAD4[0][j], GRAD4[1][j], GRAD4[2][j], GRAD4[3][j]];
            assert_eq!(g[j >> 3], 0.0, "gradient {j}");
            assert_eq!(g.iter().map(|c| c * c).sum::<f32>(), 3.0, "gradient {j}");
        }
    }

    #[test]
    fn selects_equal_the_table() {
        let ds = [0.0f32, -0.0, 0.25, -0.375, 1.0, -0.7];
        for j in 0..32u32 {
            let g = [0, 1, 2, 3].map(|a| GRAD4[a][j as usize]);
            for (a, &ga) in g.iter().enumerate() {
                assert_eq!(
                    grad4_component::<f32>(j, a).to_bits(),
                    ga.to_bits(),
                    "gradient {j}, axis {a}"
                );
            }
            for &d0 in &ds {
                for &d1 in &ds {
                    for &d2 in &ds {
                        for &d3 in &ds {
                            let d = [d0, d1, d2, d3];
                            let reference =
                                (((0.0 + g[0] * d0) + g[1] * d1) + g[2] * d2) + g[3] * d3;
                            assert_eq!(
                                grad_dot4::<f32>(j, d).to_bits(),
                                reference.to_bits(),
                                "gradient {j}, d = {d:?}"
                            );
                        }
                    }
                }
            }
        }
    }
}
