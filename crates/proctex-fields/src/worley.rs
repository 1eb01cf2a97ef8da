//! Worley (cellular, Voronoi) noise: distances to the nearest feature points.
//!
//! # Formula
//! A point process `{x_k}` scatters feature points through space; at a point `p`,
//!
//! ```text
//! F1(p) = min_k d(p, x_k),   F2(p) = second smallest d(p, x_k),
//! ```
//!
//! and the outputs are `F1`, `F2`, `F2 − F1` (cracks, cell borders) or the *cell value*,
//! a random number in `[0, 1)` attached to the nearest feature point (flat-shaded cells).
//! Distances use a [`Metric`]: Euclidean `‖d‖₂`, squared Euclidean, Manhattan `‖d‖₁`,
//! Chebyshev `‖d‖∞` or Minkowski `(Σ|dᵢ|ᵖ)^{1/p}`. Minima are taken in a compare space
//! (`‖d‖²`, `Σ|dᵢ|ᵖ`) and only the final F1/F2 are mapped back, so the Euclidean path takes
//! two square roots per sample, not one per candidate.
//!
//! Source: S. Worley, "A cellular texture basis function", SIGGRAPH 1996.
//!
//! # Feature points ([`FeaturePoints`])
//! - **Cubic** (default): one point per unit cell `c`, at `c + ½ + j·(u − ½)` with `u`
//!   uniform in the cell (from the multiplicative hash [`crate::hash::multiplicative`] of
//!   `c`, one multiply per cell: two axes from one 32-bit hash `h` — `h` and `rotl(h, 16)
//!   ⊕ h` read as signed fractions, whose top 16 bits are independent — and 3D's third axis
//!   from a second hash) and jitter `j ∈ [0, 1]`. `j = 1` is a uniform point per cell (a *jittered
//!   grid*: one point per cell, density 1, more regular than Poisson); `j = 0` is the
//!   square/cubic lattice of cell centres.
//! - **Tetrahedral**: the simplex-lattice cells. Space is skewed by `F = (√(D+1) − 1)/D`
//!   as in simplex noise; every skewed unit cube is cut into `D!` simplices (triangles, or the
//!   six Kuhn tetrahedra `s_{π0} ≥ s_{π1} ≥ s_{π2}`, one per axis permutation `π`). Each simplex
//!   holds one point: its centroid moved towards a uniform point of the simplex by `j`
//!   (a uniform point of the simplex is `D` sorted uniforms assigned along `π`). Points are
//!   unskewed with `G = (1 − 1/√(D+1))/D`. The skewed cube has volume `1/√(D+1)`, so the
//!   lattice holds `ρ = D!·√(D+1)` (2D: 3.46, 3D: 12) points per unit volume; the domain is
//!   divided by `ρ^{1/D}` before the lookup and the distances multiplied by it, so this mode
//!   also has density 1 (one point per unit cell, like the cubic mode).
//! - **Poisson** `{ mean }`: a Poisson number of points per cell (mean `λ`), uniform in the
//!   cell — a true Poisson process of density `λ`. For it `E[F1] = 1/(2√λ)` in 2D (Euclidean).
//!
//! # Neighbourhood and exactness
//! The search visits cells around `p` in a `(2r + 1)ᴰ` block (`r` = search radius: 1 gives
//! 3×3 / 3×3×3, 2 gives 5×5 / 5×5×5), always the 3ᴰ core first. A point outside the block
//! is at least `b = r + ½ − j/2` away along one axis (Poisson: `j = 1`), so both F1 and F2
//! are initialised to `b`: the result is `min(true value, b)`, exact whenever the true
//! value is at most `b`.
//! For the cubic mode the nearest in-block point is within `c = ½ + j/2` of `p` per axis,
//! so F1 is exact for every `p` when `‖(c, …, c)‖ ≤ b`; with `r = 1` that is
//! `j ≤ 4/(1 + D^{1/q}) − 1` for an `ℓ_q` metric: Euclidean 2D `j ≤ 0.657`, 3D `j ≤ 0.464`;
//! Manhattan 2D `j ≤ 1/3`, 3D `j = 0`; Chebyshev always. With `r = 2` (`j ≤ 6/(1+D^{1/q}) − 1`)
//! every Euclidean and 2D Manhattan jitter is exact. F2 is exact when
//! `‖(1 + j/2, c, …, c)‖ ≤ b` (a second in-block point is within `1 + j/2` on one axis):
//! 2D Euclidean `j ≤ 0.32` for `r = 1`, every `j` for `r = 2` (3D with `r = 2`: `j ≤ 0.96`).
//! [`Worley::exact`] evaluates these conditions.
//!
//! **Automatic search (the default).** Cubic cells with any metric but Minkowski use the
//! 5×5(×5) block adaptively: after the 3ᴰ core, a cell of the outer ring is visited only when
//! some lane's current F1 (F2 for the F2 outputs) exceeds a lower bound of the distance from
//! `p` to any point of that cell (per axis `(o + ½ − j/2) − f` for an offset `o > 0`,
//! `f − (o + ½ + j/2)` for `o < 0`, 0 for `o = 0`; one test for the whole ring first). The
//! bounds are computed with the same rounded operations as the distances, so a skipped cell
//! could not have changed any lane: the result equals the full `r = 2` block bit for bit
//! (tested), and at full jitter the ring is entered for about one 8-lane block in a
//! thousand. Minkowski (whose `powf` has no monotone rounding guarantee) keeps the fixed
//! blocks: automatic `r = 1` for F1 and cell values, 2 for F2 and F2 − F1. An explicit
//! [`Worley::with_search_radius`] always visits the whole fixed block; with `r = 1` at full
//! jitter F1 is clamped on about 1e-4 of 2D samples (2.6e-4 in 3D) and F2 on 3.5 %.
//!
//! The tetrahedral mode carries no proven bound and starts from
//! `+∞` (every simplex holds a point, so F1 and F2 are always finite); on 512² samples at
//! full jitter its F1 with `r = 1` equals the `r = 2` result everywhere, in 2D
//! and 3D. Poisson cells may be empty: there the clamp to `b` (a lower bound of the
//! true distance) applies with probability about `e^{−λπb²}` (2D).
//!
//! # Tiling
//! [`Worley::with_period`] makes the cubic and Poisson modes periodic with `P` cells per
//! axis: the cell index `c` is reduced to `c mod P` before it is hashed (so cells `c` and
//! `c + P` hold the same feature points), while offsets to the points are measured from the
//! unwrapped cell. The point set is then periodic and `W(x + P/frequency·eₐ) = W(x)` holds
//! bit for bit wherever `x·frequency` and `(x + P/frequency)·frequency` are exact (the
//! fractional offset and every distance are then computed from identical operands). The
//! tetrahedral mode refuses a period ([`crate::tiling::TilingError::Unsupported`]): its
//! skewed lattice is rescaled by the irrational `(D!·√(D+1))^{1/D}` for density 1, so it
//! has no axis-aligned integer periods.
//!
//! # Output range
//! Distances are in cell units (after `frequency`): `F1, F2 ∈ [0, b]`, `F2 − F1 ∈ [0, b]`
//! (squared Euclidean: `[0, b²]`); tetrahedral distances are finite, typically below 1.5;
//! cell values are in `[0, 1)`.
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `seed` | hash seed | — | any `u32` |
//! | `dims` | dimension | — | 2 or 3 (clamped) |
//! | `metric` | distance | [`Metric::Euclidean`] | Minkowski `p` clamped to [0.25, 32] |
//! | `output` | F1, F2, F2−F1, cell value | [`WorleyOutput::F1`] | enum |
//! | `points` | feature-point process | [`FeaturePoints::Cubic`] | Poisson mean in (0, 16] |
//! | `jitter` | displacement of points from the cell centre | 1 | [0, 1] (clamped) |
//! | `frequency` | domain scale (cells per unit) | 1 | finite, > 0 |
//! | `search_radius` | neighbourhood half-width `r` | automatic (adaptive 5×5(×5), see above) | 1..=2 (clamped) |
//! | `period` | cells per repetition per axis ([`crate::tiling::Period`]) | `[0; 4]` | 0 = not periodic; cubic and Poisson only |
//!
//! # Example
//! ```
//! use proctex_fields::{Field, worley::{Metric, Worley, WorleyOutput}};
//! let cells = Worley::new(3, 2).with_output(WorleyOutput::F2MinusF1).with_jitter(0.5);
//! let v = cells.eval(1.25, 0.5, 0.0, 0.0);
//! assert!((0.0..=1.5).contains(&v));
//! let f1 = Worley::new(3, 3).with_metric(Metric::Chebyshev).with_frequency(4.0);
//! assert!(f1.exact());
//! ```
//!
//! # In a graph
//! The `worley` node (`proctex nodes worley` lists every parameter):
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.noise]
//! type = "worley"
//! dimensions = 3
//! frequency = 6
//! points = "cubic"
//! output = "f2_minus_f1"
//! metric = "euclidean"
//! period = [6, 6, 0, 0]   # repeats every unit in x and y (6 cells at frequency 6)
//!
//! [outputs.value]
//! node = "noise"
//! ```

use crate::field::{Kernel, KernelVisitor, LanesAt};
use crate::hash::{lattice, mix32, multiplicative_key, AXIS_PRIMES};
use crate::lane::{Mask, Real, Uint};
use crate::sparse_convolution::{
    check_range, for_each_impulse, impulse_word, stream, PoissonCdf, RangeError,
};
use crate::tiling::{Period, TilingError};

/// Distance metric between a point and a feature point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Metric {
    /// `√(Σ dᵢ²)`.
    Euclidean,
    /// `Σ dᵢ²` (cheapest; softer cell borders).
    SquaredEuclidean,
    /// `Σ |dᵢ|` (diamond cells).
    Manhattan,
    /// `max |dᵢ|` (square cells).
    Chebyshev,
    /// `(Σ |dᵢ|ᵖ)^{1/p}`; `p` is clamped to [0.25, 32].
    Minkowski(f32),
}

/// What a [`Worley`] field returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WorleyOutput {
    /// Distance to the nearest feature point.
    F1,
    /// Distance to the second nearest feature point.
    F2,
    /// `F2 − F1`: zero on the cell borders.
    F2MinusF1,
    /// A random value in `[0, 1)` of the nearest feature point.
    CellValue,
}

/// How feature points are scattered (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FeaturePoints {
    /// One jittered point per unit cube.
    Cubic,
    /// One jittered point per simplex of the skewed (simplex-noise) lattice.
    Tetrahedral,
    /// A Poisson number of uniform points per unit cube.
    Poisson {
        /// Mean points per cell (density `λ`), in (0, 16].
        mean: f32,
    },
}

// ---------------------------------------------------------------------------------------
// Metrics as zero-cost types, so each metric gets its own monomorphised loop.

trait MetricOp: Copy + Send + Sync {
    /// True when `cmp` is built from correctly rounded operations that are monotone in every
    /// `|dᵢ|` (so a lower bound of each `|dᵢ|` gives a lower bound of `cmp`): all but
    /// Minkowski, whose `powf` carries no such guarantee.
    const MONOTONE: bool = true;
    /// The compare-space value of the offset `d`.
    fn cmp<R: Real, const D: usize>(self, d: [R; D]) -> R;
    /// Compare space back to a distance.
    fn finish<R: Real>(self, c: R) -> R;
    /// A distance into compare space (scalar).
    fn cmp_of(self, dist: f32) -> f32;
    /// How a length scale `k` scales the output (`k`, or `k²` for the squared metric).
    fn out_scale(self, k: f32) -> f32 {
        k
    }
}

/// Euclidean distance, or its square (`squared`): the same compare space, so one kernel
/// serves both; only [`MetricOp::finish`] (once per point) and the output scale differ.
#[derive(Clone, Copy)]
struct Euclid {
    squared: bool,
}
/// Manhattan `Σ|dᵢ|`, or Chebyshev `max |dᵢ|` (`max`): one kernel for both, the choice a
/// branch on a value fixed for the block.
#[derive(Clone, Copy)]
struct Taxicab {
    max: bool,
}
#[derive(Clone, Copy)]
struct Minkowski {
    p: f32,
    inv: f32,
}

#[inline(always)]
fn sum_sq<R: Real, const D: usize>(d: [R; D]) -> R {
    let mut s = d[0] * d[0];
    for v in d.iter().skip(1) {
        s = s + *v * *v;
    }
    s
}

impl MetricOp for Euclid {
    #[inline(always)]
    fn cmp<R: Real, const D: usize>(self, d: [R; D]) -> R {
        sum_sq(d)
    }
    #[inline(always)]
    fn finish<R: Real>(self, c: R) -> R {
        if self.squared {
            c
        } else {
            c.sqrt()
        }
    }
    fn cmp_of(self, dist: f32) -> f32 {
        dist * dist
    }
    fn out_scale(self, k: f32) -> f32 {
        if self.squared {
            k * k
        } else {
            k
        }
    }
}
impl MetricOp for Taxicab {
    #[inline(always)]
    fn cmp<R: Real, const D: usize>(self, d: [R; D]) -> R {
        let mut s = d[0].abs();
        if self.max {
            for v in d.iter().skip(1) {
                s = s.max(v.abs());
            }
        } else {
            for v in d.iter().skip(1) {
                s = s + v.abs();
            }
        }
        s
    }
    #[inline(always)]
    fn finish<R: Real>(self, c: R) -> R {
        c
    }
    fn cmp_of(self, dist: f32) -> f32 {
        dist
    }
}
impl MetricOp for Minkowski {
    const MONOTONE: bool = false;
    #[inline(always)]
    fn cmp<R: Real, const D: usize>(self, d: [R; D]) -> R {
        let mut s = d[0].abs().powf(self.p);
        for v in d.iter().skip(1) {
            s = s + v.abs().powf(self.p);
        }
        s
    }
    #[inline(always)]
    fn finish<R: Real>(self, c: R) -> R {
        c.powf(self.inv)
    }
    fn cmp_of(self, dist: f32) -> f32 {
        libm::powf(dist, self.p)
    }
}

/// Salt of the tetrahedral mode's cell hash.
const TETRA_SALT: u32 = 0x7e7a_5a17;
/// Salt of the Poisson mode's cell hash.
const POISSON_SALT: u32 = 0x0b0a_55c3;
/// Stream word of a Poisson impulse that names it (for cell values).
const ID_WORD: u32 = 7;

/// Scale of [`point_raw`]'s integers per axis (`u = raw·scale + centre`).
const RAW_SCALE: [f32; 3] = [
    1.0 / 4_294_967_296.0,
    1.0 / 4_294_967_296.0,
    1.0 / 16_777_216.0,
];
/// The smallest value [`point_raw`] gives per axis.
const RAW_MIN: [f32; 3] = [-2_147_483_648.0, -2_147_483_648.0, 0.0];
/// The largest value [`point_raw`] gives per axis (`2³¹ − 1` converts to `2³¹`).
const RAW_MAX: [f32; 3] = [2_147_483_648.0, 2_147_483_648.0, 16_777_215.0];
/// What centres the signed axes: `u = raw·scale + centre ∈ [0, 1]`.
const RAW_CENTRE: [f32; 3] = [0.5, 0.5, 0.0];

/// The values behind [`point_unit`], in as few instructions as possible (one conversion
/// for `u₀`; a rotation, an xor and a conversion for `u₁`: the cubic mode spends them once
/// per visited cell): `u₀ − ½ = h·2⁻³²` with `h` read as a signed integer (its top bits are
/// the well-mixed ones; the low ones move the point by less than 2⁻¹⁶ of a cell), `u₁ − ½`
/// the same of `rotl(h, 16) ⊕ h`, whose top 16 bits are the low 16 bits of `h` xor-ed with
/// the top 16 (the low bits of a multiplicative hash are weak alone; `(hₕ, hₗ) ↦ (hₕ, hₗ ⊕
/// hₕ)` is a bijection, so a uniform 32-bit hash still gives independent uniform `u₀, u₁`),
/// and `u₂·2²⁴` from the top 24 bits of a second hash. (`(h ⊕ h>>16) & 0xffff`, the same
/// bits unsigned, became two byte shuffles and an xor at the AVX-512 level, and `h << 16`
/// a second multiply.)
#[inline(always)]
fn point_raw<R: Real, const D: usize>(h: R::U) -> [R; D] {
    let mut u = [R::zero(); D];
    u[0] = h.to_real_signed();
    if D > 1 {
        u[1] = h.fold_halves().to_real_signed();
    }
    if D > 2 {
        u[2] = (mix32(h ^ R::U::splat(0x68e3_1da4)) >> 8).to_real_signed();
    }
    u
}

/// `D` uniforms in `[0, 1]` from one feature-point hash: [`point_raw`] times
/// [`RAW_SCALE`] plus [`RAW_CENTRE`].
#[inline(always)]
fn point_unit<R: Real, const D: usize>(h: R::U) -> [R; D] {
    let mut u = point_raw::<R, D>(h);
    axes!(
        a < D,
        u[a] = u[a] * R::splat(RAW_SCALE[a]) + R::splat(RAW_CENTRE[a])
    );
    u
}

/// The axis permutations of the simplices of a skewed cube.
const PERMS_2: [[usize; 3]; 2] = [[0, 1, 2], [1, 0, 2]];
const PERMS_3: [[usize; 3]; 6] = [
    [0, 1, 2],
    [0, 2, 1],
    [1, 0, 2],
    [1, 2, 0],
    [2, 0, 1],
    [2, 1, 0],
];

/// Worley / cellular noise in 2D or 3D (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Worley {
    seed: u32,
    dims: usize,
    metric: Metric,
    output: WorleyOutput,
    points: FeaturePoints,
    jitter: f32,
    frequency: f32,
    /// Search radius chosen by the user (0: automatic, see [`Worley::search_radius`]).
    search: i32,
    cdf: Vec<f32>,
    period: Period,
}

impl Worley {
    /// F1 Euclidean noise on cubic cells with full jitter, frequency 1, automatic search
    /// radius;
    /// `dims` is clamped to 2..=3.
    #[must_use]
    pub fn new(seed: u32, dims: usize) -> Self {
        Worley {
            seed,
            dims: dims.clamp(2, 3),
            metric: Metric::Euclidean,
            output: WorleyOutput::F1,
            points: FeaturePoints::Cubic,
            jitter: 1.0,
            frequency: 1.0,
            search: 0,
            cdf: Vec::new(),
            period: Period::NONE,
        }
    }
    /// Sets the metric (a Minkowski exponent is clamped to [0.25, 32]; NaN becomes 2).
    #[must_use]
    pub fn with_metric(mut self, metric: Metric) -> Self {
        self.metric = match metric {
            Metric::Minkowski(p) if p.is_nan() => Metric::Minkowski(2.0),
            Metric::Minkowski(p) => Metric::Minkowski(p.clamp(0.25, 32.0)),
            m => m,
        };
        self
    }
    /// Sets the output.
    #[must_use]
    pub fn with_output(mut self, output: WorleyOutput) -> Self {
        self.output = output;
        self
    }
    /// Sets the jitter, clamped to [0, 1] (NaN becomes 1).
    #[must_use]
    pub fn with_jitter(mut self, jitter: f32) -> Self {
        self.jitter = if jitter.is_nan() {
            1.0
        } else {
            jitter.clamp(0.0, 1.0)
        };
        self
    }
    lattice_parameters!(frequency);
    /// Sets the search radius `r` (1 or 2, clamped): `(2r + 1)ᴰ` cells are visited. Without
    /// it the radius is automatic ([`Worley::search_radius`]).
    #[must_use]
    pub fn with_search_radius(mut self, r: u32) -> Self {
        self.search = r.clamp(1, 2) as i32;
        self
    }
    /// Sets the feature-point process (Poisson's automatic search radius is 2).
    ///
    /// # Errors
    /// [`RangeError`] when a Poisson mean is not in (0, 16].
    /// A periodic Worley field cannot switch to tetrahedral points: that is reported as the
    /// parameter `period` outside its valid range `[0, 0]` (see [`Worley::with_period`]).
    pub fn with_points(mut self, points: FeaturePoints) -> Result<Self, RangeError> {
        if points == FeaturePoints::Tetrahedral && self.period.is_periodic() {
            let p = self.period.0.iter().copied().max().unwrap_or(0);
            return Err(RangeError {
                name: "period",
                min: 0.0,
                max: 0.0,
                value: f64::from(p),
            });
        }
        if let FeaturePoints::Poisson { mean } = points {
            let mean = check_range("mean", mean, 0.0, 16.0, true)?;
            self.cdf = PoissonCdf::new(f64::from(mean)).cdf;
        } else {
            self.cdf = Vec::new();
        }
        self.points = points;
        Ok(self)
    }

    /// Makes the field periodic: `period[a]` cells along axis `a` (0 = not periodic; z is
    /// used in 3D only, t never). Cell indices are wrapped before hashing, so
    /// `W(x + P·eₐ/frequency) = W(x)` exactly (module docs, "Tiling").
    ///
    /// # Errors
    /// [`TilingError::Unsupported`] for tetrahedral feature points (their skewed, rescaled
    /// lattice has no axis-aligned integer periods).
    pub fn with_period(mut self, period: [u32; 4]) -> Result<Self, TilingError> {
        let p = Period(period);
        if p.is_periodic() && self.points == FeaturePoints::Tetrahedral {
            return Err(TilingError::Unsupported(
                "tetrahedral Worley cells are scaled by the irrational (D!·√(D+1))^(1/D) \
                 for density 1, so their lattice has no axis-aligned integer periods",
            ));
        }
        self.period = p;
        Ok(self)
    }

    /// The period per axis in cells (0 = not periodic).
    #[must_use]
    pub fn period(&self) -> [u32; 4] {
        self.period.0
    }

    /// The metric.
    #[must_use]
    pub fn metric(&self) -> Metric {
        self.metric
    }

    /// The output (F1, F2, F2 − F1 or the cell value).
    #[must_use]
    pub fn output(&self) -> WorleyOutput {
        self.output
    }

    /// The feature-point process.
    #[must_use]
    pub fn feature_points(&self) -> FeaturePoints {
        self.points
    }

    /// The search radius in use: the one set by [`Worley::with_search_radius`], else
    /// automatic — 2 for the Poisson process, for the F2 outputs (F2 and F2 − F1: with
    /// full jitter and radius 1, about 3.5 % of 2D samples would be clamped) and for cubic
    /// cells with a metric other than Minkowski (visited adaptively, module docs), 1
    /// otherwise (Minkowski F1 and cell values).
    #[must_use]
    pub fn search_radius(&self) -> u32 {
        if self.search > 0 {
            return self.search as u32;
        }
        let f2 = matches!(self.output, WorleyOutput::F2 | WorleyOutput::F2MinusF1);
        let adaptive =
            self.points == FeaturePoints::Cubic && !matches!(self.metric, Metric::Minkowski(_));
        if f2 || adaptive || matches!(self.points, FeaturePoints::Poisson { .. }) {
            2
        } else {
            1
        }
    }

    /// The clamp distance `b = r + ½ − j/2` (Poisson: `j = 1`) in cell units.
    #[must_use]
    pub fn clamp_distance(&self) -> f32 {
        let j = if matches!(self.points, FeaturePoints::Poisson { .. }) {
            1.0
        } else {
            self.jitter
        };
        self.search_radius() as f32 + 0.5 - 0.5 * j
    }

    /// True when the sufficient condition of the module docs guarantees that the fixed
    /// neighbourhood gives the exact output at every point (cubic mode only; the
    /// tetrahedral and Poisson modes return false).
    #[must_use]
    pub fn exact(&self) -> bool {
        if self.points != FeaturePoints::Cubic {
            return false;
        }
        let c = 0.5 + 0.5 * f64::from(self.jitter);
        let b = f64::from(self.clamp_distance());
        let q = match self.metric {
            Metric::Euclidean | Metric::SquaredEuclidean => 2.0,
            Metric::Manhattan => 1.0,
            Metric::Chebyshev => f64::INFINITY,
            Metric::Minkowski(p) => f64::from(p),
        };
        let norm = |first: f64| {
            let mut v = vec![c; self.dims];
            v[0] = first;
            if q.is_infinite() {
                v.iter().fold(0.0f64, |a, &x| a.max(x))
            } else {
                libm::pow(v.iter().map(|&x| libm::pow(x, q)).sum::<f64>(), 1.0 / q)
            }
        };
        // Tolerance for rounding in the comparison (the conditions are non-strict).
        let tol = 1e-6;
        let f1_ok = norm(c) <= b + tol;
        match self.output {
            WorleyOutput::F1 | WorleyOutput::CellValue => f1_ok,
            WorleyOutput::F2 | WorleyOutput::F2MinusF1 => {
                f1_ok && norm(1.0 + 0.5 * f64::from(self.jitter)) <= b + tol
            }
        }
    }

    #[inline(always)]
    fn finish<R: Real, M: MetricOp>(&self, m: M, f1: R, f2: R, h1: R::U, k: f32) -> R {
        let s = R::splat(m.out_scale(k));
        match self.output {
            WorleyOutput::F1 => m.finish(f1) * s,
            WorleyOutput::F2 => m.finish(f2) * s,
            WorleyOutput::F2MinusF1 => (m.finish(f2) - m.finish(f1)) * s,
            WorleyOutput::CellValue => stream(h1, 0x51).unit_float(),
        }
    }

    /// Cubic cells, one jittered point each, in the `(2·RAD + 1)ᴰ` block around `p`: first
    /// the 3ᴰ core, then (`RAD = 2`) the outer ring. With `ADAPT` a ring cell is only visited
    /// when some lane's current F1 (F2 with `TRACK`) exceeds a lower bound of the distance to
    /// any point of that cell; a skipped cell could not have changed any lane, so the result
    /// is bit-identical to visiting the whole block.
    #[inline(always)]
    fn cubic<
        R: Real,
        const D: usize,
        M: MetricOp,
        const TRACK: bool,
        const RAD: i32,
        const ADAPT: bool,
    >(
        &self,
        m: M,
        p: [R; D],
    ) -> R {
        const MAX_SIDE: usize = 5;
        let side = (2 * RAD + 1) as usize;
        let mut f = [R::zero(); D];
        // Per axis and offset o ∈ −RAD..=RAD: the key term `wrap(cell + o)·pₐ` (x: xor-ed
        // with the seed), whose sum over the axes is the key of `hash::multiplicative`.
        let mut hp = [[R::U::splat(0); MAX_SIDE]; D];
        let mut cell = [R::U::splat(0); D];
        // Axes written out (`axes!`: a loop over them can be vectorised across the axes).
        axes!(a < D, {
            cell[a] = p[a].floor_to_u();
            f[a] = p[a] - p[a].floor();
        });
        // The products for the offsets `lo..=hi`. Without a period `(c + o)·p = c·p + o·p`
        // (mod 2³²): one multiply per axis. The periodic test is one branch per block,
        // taken before the visits, so no lane value is live across the out-of-line
        // wrap (which would spill every register to the stack).
        macro_rules! products {
            ($lo:expr, $hi:expr) => {{
                let seed = R::U::splat(self.seed);
                if self.period.is_periodic() {
                    axes!(a < D, {
                        for o in $lo..=$hi {
                            let t = self
                                .period
                                .step(a, cell[a], o)
                                .wmul(R::U::splat(AXIS_PRIMES[a]));
                            hp[a][(o + RAD) as usize] = if a == 0 { t ^ seed } else { t };
                        }
                    });
                } else {
                    axes!(a < D, {
                        let base = cell[a].wmul(R::U::splat(AXIS_PRIMES[a]));
                        for o in $lo..=$hi {
                            let step = (o as u32).wrapping_mul(AXIS_PRIMES[a]);
                            let t = base.wadd(R::U::splat(step));
                            hp[a][(o + RAD) as usize] = if a == 0 { t ^ seed } else { t };
                        }
                    });
                }
            }};
        }
        // The 3ᴰ core first; the outer ring's products only when it is visited.
        products!(-1, 1);
        let jit = self.jitter;
        // Half the gap jitter leaves at each side of a cell: `½ − j/2`.
        let gap = 0.5 - 0.5 * jit;
        // The point of the cell at offset o is at o + ½ − ½j + j·uₐ (uₐ = rawₐ·scaleₐ +
        // centreₐ ∈ [0, 1]), so its offset from the sample is dₐ = jsₐ·rawₐ + relₐ[o]:
        // the raw value (`point_raw`) scaled by `j·2⁻³²` (3D's third axis `j·2⁻²⁴`; a
        // power-of-two scaling of `j`, exact) plus `(o + baseₐ) − fₐ`, with `baseₐ = ½ −
        // ½j + j·centreₐ`, shared by the cells of one offset.
        let mut js = [R::zero(); D];
        let mut rel = [[R::zero(); MAX_SIDE]; D];
        axes!(a < D, {
            js[a] = R::splat(jit * RAW_SCALE[a]);
            let base = gap + jit * RAW_CENTRE[a];
            for o in -RAD..=RAD {
                rel[a][(o + RAD) as usize] = R::splat(o as f32 + base) - f[a];
            }
        });
        // The clamp distance `RAD + ½ − j/2` ([`Worley::clamp_distance`]).
        let init = R::splat(m.cmp_of(RAD as f32 + gap));
        let mut f1 = init;
        let mut f2 = init;
        let mut h1 = R::U::splat(0);
        // One cell at the offset `off`: its point's compare-space distance and hash.
        macro_rules! visit {
            ($off:expr) => {{
                let off: [i32; D] = $off;
                let mut x = hp[0][(off[0] + RAD) as usize];
                axes!(a < D, {
                    if a > 0 {
                        x = x.wadd(hp[a][(off[a] + RAD) as usize]);
                    }
                });
                let h = multiplicative_key(x);
                let u = point_raw::<R, D>(h);
                let mut d = [R::zero(); D];
                axes!(a < D, d[a] = js[a] * u[a] + rel[a][(off[a] + RAD) as usize]);
                let dist = m.cmp(d);
                if TRACK {
                    f2 = f2.min(f1.max(dist));
                    h1 = R::U::select(dist.lt(f1), h, h1);
                }
                f1 = f1.min(dist);
            }};
        }
        let offsets = |idx: usize, s: usize, r: i32| {
            let mut off = [0i32; D];
            let mut rest = idx;
            for o in off.iter_mut() {
                *o = (rest % s) as i32 - r;
                rest /= s;
            }
            off
        };
        for idx in 0..3usize.pow(D as u32) {
            visit!(offsets(idx, 3, 1));
        }
        if RAD < 2 {
            return self.finish(m, f1, f2, h1, 1.0);
        }
        // Lower bounds of |dₐ| for a point of the cell at offset o, from the visit's own
        // rounded operations `dₐ = jsₐ·raw + relₐ[o]`, which are monotone in `raw ∈
        // [RAW_MIN, RAW_MAX]`: o > 0: dₐ ≥ its value at RAW_MIN; o < 0: dₐ ≤ its value at
        // RAW_MAX, so |dₐ| ≥ −that. The compare space is monotone in every |dₐ|.
        let mut low = [[R::zero(); MAX_SIDE]; D];
        if ADAPT {
            for a in 0..D {
                for (k, l) in low[a].iter_mut().enumerate().take(side) {
                    let o = k as i32 - RAD;
                    let r = rel[a][k];
                    *l = match o.cmp(&0) {
                        core::cmp::Ordering::Greater => {
                            (js[a] * R::splat(RAW_MIN[a]) + r).max(R::zero())
                        }
                        core::cmp::Ordering::Less => {
                            (-(js[a] * R::splat(RAW_MAX[a]) + r)).max(R::zero())
                        }
                        core::cmp::Ordering::Equal => R::zero(),
                    };
                }
            }
            // The whole ring at once: every ring cell has |o| = 2 on some axis.
            let mut near = low[0][0].min(low[0][side - 1]);
            for l in low.iter().skip(1) {
                near = near.min(l[0]).min(l[side - 1]);
            }
            let worst = if TRACK { f2 } else { f1 };
            if !m.cmp([near]).lt(worst).any() {
                return self.finish(m, f1, f2, h1, 1.0);
            }
        }
        products!(-RAD, -RAD);
        products!(RAD, RAD);
        for idx in 0..side.pow(D as u32) {
            let off = offsets(idx, side, RAD);
            if off.iter().all(|o| o.abs() <= 1) {
                continue;
            }
            if ADAPT {
                let mut lb = [R::zero(); D];
                for a in 0..D {
                    lb[a] = low[a][(off[a] + RAD) as usize];
                }
                let worst = if TRACK { f2 } else { f1 };
                if !m.cmp(lb).lt(worst).any() {
                    continue;
                }
            }
            visit!(off);
        }
        self.finish(m, f1, f2, h1, 1.0)
    }

    /// Poisson points per cubic cell.
    #[inline(always)]
    fn poisson<R: Real, const D: usize, M: MetricOp>(&self, m: M, p: [R; D]) -> R {
        let rad = self.search_radius() as i32;
        let init = R::splat(m.cmp_of(rad as f32));
        let inf = R::splat(f32::INFINITY);
        let mut f1 = init;
        let mut f2 = init;
        let mut h1 = R::U::splat(0);
        let seed = self.seed ^ POISSON_SALT;
        for_each_impulse(
            seed,
            &self.cdf,
            rad,
            &self.period,
            p,
            |active, delta, h, k| {
                let dist = R::select(active, m.cmp(delta), inf);
                f2 = f2.min(f1.max(dist));
                h1 = R::U::select(dist.lt(f1), impulse_word(h, k, ID_WORD), h1);
                f1 = f1.min(dist);
            },
        );
        self.finish(m, f1, f2, h1, 1.0)
    }

    /// One jittered point per simplex of the skewed lattice.
    #[inline(always)]
    fn tetra<R: Real, const D: usize, M: MetricOp>(&self, m: M, p: [R; D]) -> R {
        let n = D as f32;
        let root = (n + 1.0).sqrt();
        let skew = (root - 1.0) / n;
        let unskew = (1.0 - 1.0 / root) / n;
        let perms: &[[usize; 3]] = if D == 2 { &PERMS_2 } else { &PERMS_3 };
        let density = perms.len() as f32 * root;
        // The simplices hold `density` points per unit volume of `q`; `q = p / scale` makes
        // one unit of `p` hold `density / scale^D = 1` point, and distances in `q` are
        // multiplied by `scale` back into `p` units.
        let scale = libm::powf(density, 1.0 / n);
        let inv_scale = 1.0 / scale;
        let mut q = p;
        for v in q.iter_mut() {
            *v = *v * R::splat(inv_scale);
        }
        let mut sum = q[0];
        for v in q.iter().skip(1) {
            sum = sum + *v;
        }
        let mut cell = [R::U::splat(0); D];
        let mut f = [R::zero(); D];
        axes!(a < D, {
            let s = q[a] + sum * R::splat(skew);
            cell[a] = s.floor_to_u();
            f[a] = s - s.floor();
        });
        let jit = self.jitter;
        let j = R::splat(jit);
        let inf = R::splat(f32::INFINITY);
        let (mut f1, mut f2) = (inf, inf);
        let mut h1 = R::U::splat(0);
        let rad = self.search_radius() as i32;
        let side = (2 * rad + 1) as usize;
        let seed = self.seed ^ TETRA_SALT;
        for idx in 0..side.pow(D as u32) {
            let mut off = [0i32; D];
            let mut rest = idx;
            for o in off.iter_mut() {
                *o = (rest % side) as i32 - rad;
                rest /= side;
            }
            let mut c = cell;
            for a in 0..D {
                c[a] = c[a].wadd(R::U::splat(off[a] as u32));
            }
            let hc = lattice(seed, c);
            for (pi, perm) in perms.iter().enumerate() {
                let h = stream(hc, pi as u32);
                let mut u = point_unit::<R, D>(h);
                // Sort descending (a compare-exchange network).
                let cx = |u: &mut [R; D], a: usize, b: usize| {
                    let (x, y) = (u[a], u[b]);
                    u[a] = x.max(y);
                    u[b] = x.min(y);
                };
                cx(&mut u, 0, 1);
                if D > 2 {
                    cx(&mut u, 1, 2);
                    cx(&mut u, 0, 1);
                }
                let mut s = [R::zero(); D];
                for k in 0..D {
                    // Centroid of the simplex along its k-th sorted axis: (D − k)/(D + 1).
                    let cen = (n - k as f32) / (n + 1.0);
                    let axis = perm[k];
                    s[axis] = (R::splat(off[axis] as f32 + cen * (1.0 - jit)) + j * u[k]) - f[axis];
                }
                let mut t = s[0];
                for v in s.iter().skip(1) {
                    t = t + *v;
                }
                let t = t * R::splat(unskew);
                let mut d = [R::zero(); D];
                for a in 0..D {
                    d[a] = s[a] - t;
                }
                let dist = m.cmp(d);
                f2 = f2.min(f1.max(dist));
                h1 = R::U::select(dist.lt(f1), h, h1);
                f1 = f1.min(dist);
            }
        }
        self.finish(m, f1, f2, h1, scale)
    }

    /// Calls `v` with the kernel specialised for this configuration: dimension, metric,
    /// point process and, for cubic cells, output tracking, search radius and adaptivity
    /// (see [`KernelVisitor`]).
    fn by_dims<V: KernelVisitor>(&self, v: V) -> V::Output {
        if self.dims == 2 {
            self.by_metric::<V, 2>(v)
        } else {
            self.by_metric::<V, 3>(v)
        }
    }

    fn by_metric<V: KernelVisitor, const D: usize>(&self, v: V) -> V::Output {
        match self.metric {
            Metric::Euclidean => self.by_points::<V, D, _>(Euclid { squared: false }, v),
            Metric::SquaredEuclidean => self.by_points::<V, D, _>(Euclid { squared: true }, v),
            Metric::Manhattan => self.by_points::<V, D, _>(Taxicab { max: false }, v),
            Metric::Chebyshev => self.by_points::<V, D, _>(Taxicab { max: true }, v),
            Metric::Minkowski(e) => self.by_points::<V, D, _>(Minkowski { p: e, inv: 1.0 / e }, v),
        }
    }

    fn by_points<V: KernelVisitor, const D: usize, M: MetricOp>(&self, m: M, v: V) -> V::Output {
        let track = self.output != WorleyOutput::F1;
        let adapt = M::MONOTONE && self.search == 0;
        match (self.points, track, self.search_radius(), adapt) {
            (FeaturePoints::Cubic, false, 1, _) => v.visit(&near::Cubic::<M, D, false>(self, m)),
            (FeaturePoints::Cubic, true, 1, _) => v.visit(&near::Cubic::<M, D, true>(self, m)),
            (FeaturePoints::Cubic, false, _, true) => {
                v.visit(&adaptive::Cubic::<M, D, false>(self, m))
            }
            (FeaturePoints::Cubic, true, _, true) => {
                v.visit(&adaptive::Cubic::<M, D, true>(self, m))
            }
            (FeaturePoints::Cubic, false, _, _) => v.visit(&full::Cubic::<M, D, false>(self, m)),
            (FeaturePoints::Cubic, true, _, _) => v.visit(&full::Cubic::<M, D, true>(self, m)),
            (FeaturePoints::Tetrahedral, ..) => v.visit(&tetra::Tetra::<M, D>(self, m)),
            (FeaturePoints::Poisson { .. }, ..) => v.visit(&poisson::Poisson::<M, D>(self, m)),
        }
    }

    /// The first `D` coordinates of `p`, scaled by the frequency.
    #[inline(always)]
    fn scaled<R: Real, const D: usize>(&self, p: [R; 4]) -> [R; D] {
        let s = R::splat(self.frequency);
        let mut q = [R::zero(); D];
        axes!(a < D, q[a] = p[a] * s);
        q
    }
}

/// The kernel types of the specialisations, in modules of their own for the compiler's
/// sake: an instance of a trait method is compiled in the codegen unit of its `Self` type's
/// module ([`Kernel::run_portable`]), so the cubic kernels of each search (radius 1,
/// adaptive, full radius 2), the tetrahedral and the Poisson kernels are optimised in five
/// units, in parallel, rather than all 48 specialisations × 3 levels in one.
macro_rules! cubic_kernels {
    ($(#[$doc:meta])* $module:ident, radius $rad:literal, adaptive $adapt:literal) => {
        $(#[$doc])*
        mod $module {
            use super::*;

            /// The cubic-cell kernel of one metric, dimension and output tracking
            /// ([`Worley::cubic`]).
            pub(super) struct Cubic<'a, M, const D: usize, const TRACK: bool>(
                pub(super) &'a Worley,
                pub(super) M,
            );

            impl<M: MetricOp, const D: usize, const TRACK: bool> Kernel for Cubic<'_, M, D, TRACK> {
                #[inline(always)]
                fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
                    self.0
                        .cubic::<R, D, M, TRACK, $rad, $adapt>(self.1, self.0.scaled(p))
                }
            }
        }
    };
}

cubic_kernels!(
    /// Cubic cells searched within radius 1 (the jitter allows it).
    near, radius 1, adaptive false
);
cubic_kernels!(
    /// Cubic cells searched within radius 2, skipping the cells that cannot hold a nearer
    /// point.
    adaptive, radius 2, adaptive true
);
cubic_kernels!(
    /// Cubic cells searched within radius 2, every cell.
    full, radius 2, adaptive false
);

/// The tetrahedral-cell kernel, in a module of its own (see `cubic_kernels!`).
mod tetra {
    use super::*;

    /// The tetrahedral-cell kernel of one metric and dimension ([`Worley::tetra`]).
    pub(super) struct Tetra<'a, M, const D: usize>(pub(super) &'a Worley, pub(super) M);

    impl<M: MetricOp, const D: usize> Kernel for Tetra<'_, M, D> {
        #[inline(always)]
        fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
            self.0.tetra::<R, D, M>(self.1, self.0.scaled(p))
        }
    }
}

/// The Poisson-cell kernel, in a module of its own (see `cubic_kernels!`).
mod poisson {
    use super::*;

    /// The Poisson-cell kernel of one metric and dimension ([`Worley::poisson`]).
    pub(super) struct Poisson<'a, M, const D: usize>(pub(super) &'a Worley, pub(super) M);

    impl<M: MetricOp, const D: usize> Kernel for Poisson<'_, M, D> {
        #[inline(always)]
        fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
            self.0.poisson::<R, D, M>(self.1, self.0.scaled(p))
        }
    }
}

impl Kernel for Worley {
    compiled_here!();
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        self.by_dims(LanesAt(p))
    }
    fn specialised<V: KernelVisitor>(&self, v: V) -> V::Output {
        self.by_dims(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::chi2_uniform as chi2;
    use crate::hash::multiplicative;

    #[test]
    fn cubic_feature_points_are_uniform_and_independent_between_neighbours() {
        // The cubic mode's point of cell c is `point_unit` of the multiplicative hash of its
        // key (as `cubic` builds it). Over 256² cells, with u quantised to 2¹⁶ levels and
        // binned by the top 4 bits of the level and again by its bits 4–7 (the low bits of
        // a multiplicative hash alone fail this: χ² > 2000 for the pair (u₁ of c, u₁ of
        // c + y)): the joint (u₀, u₁) of a cell and the pairs (u₀ of c, u₀ of c + x), (u₁ of
        // c, u₁ of c + y), (u₀ of c, u₁ of c + x + y), (u₁ of c, u₀ of c + y), (u₁ of c, u₁
        // of c + x) are uniform over 256 bins (χ², 255 dof: mean 255, sd ≈ 22.6; bound
        // 390 ≈ 6 sd).
        for seed in [0u32, 1, 7, 99, 12345, 0x8000_0005] {
            for shift in [12, 4] {
                let unit = |x: i32, y: i32| {
                    let u = point_unit::<f32, 2>(multiplicative(seed, [x as u32, y as u32]));
                    u.map(|v| (((v * 65_536.0) as usize).min(65_535) >> shift) & 15)
                };
                let mut bins = [[0u32; 256]; 6];
                for y in -128..128 {
                    for x in -128..128 {
                        let u = unit(x, y);
                        let pairs = [
                            (u[0], u[1]),
                            (u[0], unit(x + 1, y)[0]),
                            (u[1], unit(x, y + 1)[1]),
                            (u[0], unit(x + 1, y + 1)[1]),
                            (u[1], unit(x, y + 1)[0]),
                            (u[1], unit(x + 1, y)[1]),
                        ];
                        for (b, (p, q)) in bins.iter_mut().zip(pairs) {
                            b[p * 16 + q] += 1;
                        }
                    }
                }
                for (k, b) in bins.iter().enumerate() {
                    let c = chi2(b);
                    assert!(
                        c < 390.0,
                        "seed {seed}, bits >> {shift}, statistic {k}: χ² {c}"
                    );
                }
            }
        }
    }
}
