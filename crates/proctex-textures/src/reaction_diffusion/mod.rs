//! Reaction-diffusion simulations computed into seamless tables.
//!
//! Two reacting, diffusing morphogens on a periodic grid of unit spacing. The result is a
//! table that tiles by construction: the Laplacian wraps around both edges, so the last
//! column is the left neighbour of the first.
//!
//! # Models
//! **Gray-Scott** (Pearson 1993, "Complex patterns in a simple system", *Science* 261,
//! 189–192), with feed rate `F` and kill rate `k`:
//!
//! ```text
//! ∂u/∂t = Du ∇²u − u v² + F (1 − u)
//! ∂v/∂t = Dv ∇²v + u v² − (F + k) v
//! ```
//!
//! **Turing spots in Turk's form** (Turk 1991, "Generating textures on arbitrary surfaces
//! using reaction-diffusion", *SIGGRAPH '91*, Computer Graphics 25(4), 289–298; after
//! Turing 1952):
//!
//! ```text
//! ∂a/∂t = s (16 − a b)       + Da ∇²a
//! ∂b/∂t = s (a b − b − β)    + Db ∇²b,     β = 12 ± 0.1, drawn once per cell
//! ```
//!
//! with `b` (and `a`) kept non-negative, as Turk does. The homogeneous state is
//! `a = b = 4`; the random `β` breaks its symmetry.
//!
//! # Discretisation
//! Explicit (forward) Euler in time with step `dt`, the 5-point Laplacian in space:
//!
//! ```text
//! ∇²u(x, y) ≈ αx (u[x−1] + u[x+1] − 2u) + αy (u[y−1] + u[y+1] − 2u)
//! ```
//!
//! where `αx = αy = 1` for isotropic diffusion; [`Anisotropy`] scales the two axes apart,
//! which stretches spots and aligns stripes with the faster axis.
//!
//! # Stability bound (enforced)
//! For the linear part `∂u/∂t = D (αx ∂²/∂x² + αy ∂²/∂y²) u − λ u` (diffusion plus the
//! linear decay `λ` of the species), one Euler step writes the new value as a weighted sum
//! of the old neighbourhood:
//!
//! ```text
//! u' = (1 − dt (2 D (αx + αy) + λ)) u + dt D αx (u[x−1] + u[x+1]) + dt D αy (u[y−1] + u[y+1])
//! ```
//!
//! All weights are non-negative — so the step creates no new extrema, keeps concentrations
//! non-negative and is stable — exactly when
//!
//! ```text
//! dt ≤ 1 / (2 D (αx + αy) + λ)          (isotropic, λ = 0: dt ≤ 1 / (4 D))
//! ```
//!
//! The von Neumann analysis of pure diffusion gives the same bound: the Fourier mode
//! `e^{i(ξx + ηy)}` is amplified by `g = 1 − 4 dt D (αx sin²(ξ/2) + αy sin²(η/2))`, and the
//! worst mode `ξ = η = π` needs `g ≥ −1`, i.e. `dt ≤ 1 / (2 D (αx + αy))`; the positivity
//! condition above is stricter only by the decay term. The linear decay rates are `λu = F`
//! and `λv = F + k` for Gray-Scott; for Turk's system, linearised at its homogeneous state
//! `a = b = 4`, `λa = 4s` and `λb = s`. The nonlinear
//! terms (`u v²`, `s a b`) depend on the state and are not part of the enforced bound; for
//! Gray-Scott with `v ≤ 1` they add at most `1` to `u`'s decay, and the tests check that
//! `u`, `v` stay in `[0, 1]` for every preset. A step above the bound is refused with
//! [`RdError::UnstableStep`], which names the species, the bound and the value.
//!
//! # Units and presets
//! Pearson used `Du = 2·10⁻⁵`, `Dv = 10⁻⁵` on a 256 × 256 grid over a square of side 2.5
//! with `dt = 1`. On a grid of unit spacing the same run has `D' = D / h²` with
//! `h = 2.5 / 256`: `Du = 0.2097152`, `Dv = 0.1048576`, `dt = 1` (the 2:1 ratio kept), so a
//! preset makes features of the same size in cells as Pearson's pictures, whatever the
//! table size. The bound for `u` is then `1 / (4 · 0.2097 + F) ≈ 1.11`. The `(F, k)` values
//! of [`GrayScottPreset`] lie in the regions of Pearson's parameter map (his Fig. 3); see
//! each preset.
//!
//! # Speed
//! The grid is stored as two `f32` planes per species (double buffered; the small ring
//! buffers below are kept between steps, so stepping does not allocate). Rows are updated in
//! bands in parallel with rayon, [`STEPS_PER_PASS`] steps per pass (temporal blocking: each
//! band streams its rows through that many time levels held in three-row rings that stay in
//! L1, recomputing a few halo rows at its edges). Every cell of every level is computed by
//! the same expression from the same inputs whatever the band, the pass depth or the thread
//! count, so the result is bit-identical for any of them (tested). The interior of each row
//! is a plain loop over equal-length slices that the compiler vectorises; the two wrap
//! columns go through the same per-cell expression separately. On x86-64 the loop is also
//! compiled for the AVX2 and AVX-512 levels of [`proctex_fields::dispatch::Level`] and the
//! level is chosen at run time ([`proctex_fields::dispatch::preferred`], which
//! `PROCTEX_LEVEL` lowers); Rust never contracts `a * b + c` into a fused operation by
//! itself, so every level gives the same bits (tested).
//!
//! Measured on the project's 2-core machine (512², 100-step runs, release build, with other
//! jobs sharing the cores): about 1.0–1.1 billion cell updates per CPU-second on each core
//! (so about 2 billion per second on both when the machine is otherwise idle), and 1.3–1.5
//! on a 128² grid that stays in cache, against 0.06–0.08 per CPU-second for the plain numpy
//! version of the same step (`bench/rd_numpy.py`); see `benches/reaction_diffusion.rs` and
//! `examples/rd_throughput.rs`, which reports both the wall-clock and the per-CPU-second
//! rate.
//!
//! # Parts
//! [`model`]: the two reactions and their parameters; [`presets`]: Pearson's named
//! Gray-Scott sets; [`simulation`]: the grid, its seeding and the stepping; `kernels`: the
//! per-cell updates and the temporally blocked band loop, compiled per instruction-set
//! level; [`table`]: the finished state as a periodic table and a field.
//!
//! # Example
//! ```
//! use proctex_textures::reaction_diffusion::{GrayScott, GrayScottPreset, Seeding, Simulation};
//! let model = GrayScott::preset(GrayScottPreset::Spots);
//! let mut sim = Simulation::gray_scott(64, 64, model, &Seeding::default(), 7)?;
//! sim.run(200, &|_done, _total| {});
//! let table = sim.table();
//! assert_eq!(table.v.len(), 64 * 64);
//! assert!(table.v.iter().all(|&v| (0.0..=1.0).contains(&v)));
//! # Ok::<(), proctex_textures::reaction_diffusion::RdError>(())
//! ```

use core::fmt;

mod kernels;
pub mod model;
pub mod presets;
pub mod simulation;
pub mod table;

pub use model::{Anisotropy, GrayScott, Model, Turing};
pub use presets::GrayScottPreset;
pub use simulation::{gray_scott_table, turing_table, Seeding, Simulation, STEPS_PER_PASS};
pub use table::{RdSampler, RdTable, Species};

/// Largest number of cells a simulation accepts (2^28, i.e. 16384²).
pub const MAX_CELLS: usize = 1 << 28;

/// Why a simulation could not be set up.
#[derive(Clone, Debug, PartialEq)]
pub enum RdError {
    /// The time step exceeds the explicit-Euler stability bound
    /// `dt ≤ 1 / (2 D (αx + αy) + λ)` for one species (see the module documentation).
    UnstableStep {
        /// Which species limits the step (`"u"`, `"v"`, `"a"`, `"b"`).
        species: &'static str,
        /// The time step asked for.
        dt: f32,
        /// The largest stable time step for this species.
        bound: f32,
    },
    /// A parameter is outside its range or not finite.
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f32,
        /// Smallest accepted value.
        min: f32,
        /// Largest accepted value.
        max: f32,
    },
    /// The grid size is unusable: each side must be at least 3 cells and the total at most
    /// [`MAX_CELLS`].
    InvalidSize {
        /// Width asked for.
        width: usize,
        /// Height asked for.
        height: usize,
    },
    /// Initial planes whose length differs from `width · height`.
    LengthMismatch {
        /// Expected length.
        expected: usize,
        /// Length given.
        found: usize,
    },
}

impl fmt::Display for RdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RdError::UnstableStep { species, dt, bound } => write!(
                f,
                "time step dt = {dt} exceeds the explicit-Euler stability bound {bound} for \
                 species {species} (dt ≤ 1 / (2·D·(αx + αy) + λ), 5-point Laplacian, unit \
                 spacing)"
            ),
            RdError::InvalidParameter {
                name,
                value,
                min,
                max,
            } => {
                write!(f, "parameter {name} = {value} is outside [{min}, {max}]")
            }
            RdError::InvalidSize { width, height } => write!(
                f,
                "grid {width}×{height} is unusable: each side needs at least 3 cells and the \
                 total at most {MAX_CELLS}"
            ),
            RdError::LengthMismatch { expected, found } => {
                write!(f, "initial plane holds {found} values, expected {expected}")
            }
        }
    }
}

impl std::error::Error for RdError {}

pub(crate) fn check(name: &'static str, value: f32, min: f32, max: f32) -> Result<(), RdError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(RdError::InvalidParameter {
            name,
            value,
            min,
            max,
        })
    }
}

/// The explicit-Euler bound `1 / (2 D (αx + αy) + λ)` (infinite when nothing limits it).
#[must_use]
pub fn stable_step(diffusion: f32, anisotropy: Anisotropy, decay: f32) -> f32 {
    let rate = 2.0 * diffusion * (anisotropy.x + anisotropy.y) + decay;
    if rate > 0.0 {
        1.0 / rate
    } else {
        f32::INFINITY
    }
}

pub(crate) fn check_step(
    species: &'static str,
    dt: f32,
    diffusion: f32,
    a: Anisotropy,
    decay: f32,
) -> Result<(), RdError> {
    let bound = stable_step(diffusion, a, decay);
    if dt <= bound {
        Ok(())
    } else {
        Err(RdError::UnstableStep { species, dt, bound })
    }
}
