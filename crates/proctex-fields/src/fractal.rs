//! Fractal sums of a noise: fBm, turbulence, ridged and hybrid multifractals, with drift.
//!
//! # Formula
//! With octave frequencies `fᵢ = lacunarityⁱ`, amplitudes `aᵢ = gainⁱ` (turbulence's
//! `aᵢ = A⁻ⁱ` is `gain = 1/A`; Musgrave's `fᵢ^−H` is `gain = lacunarity^−H`) and drift
//! vectors `dᵢ` (Musgrave in Ebert et al., *Texturing and Modeling*, ch. 16), and `nᵢ = Noise(fᵢ·p + dᵢ)`:
//!
//! ```text
//! fbm:         N = Σᵢ aᵢ·nᵢ
//! turbulence:  N = Σᵢ aᵢ·|nᵢ|
//! ridged:      sᵢ = (offset − |nᵢ|)² · wᵢ,   N = Σᵢ aᵢ·sᵢ,
//!              w₀ = 1,  wᵢ₊₁ = clamp(sᵢ · weight_gain, 0, 1)
//! hybrid:      σᵢ = aᵢ·(nᵢ + offset),  N = Σᵢ min(wᵢ, 1)·σᵢ,
//!              w₀ = 1,  wᵢ₊₁ = min(wᵢ, 1)·σᵢ
//! ```
//!
//! With `normalize` the amplitudes are divided by `Σ aᵢ`, so fBm keeps the source's range.
//! Sources: Perlin 1985 (turbulence); F. K. Musgrave in Ebert et al., *Texturing and
//! Modeling: A Procedural Approach*, ch. 16 ("Procedural fractal terrains": fBm, the
//! hybrid multifractal `HybridMultifractal()` and the ridged multifractal
//! `RidgedMultifractal()`, whose recurrences are the ones above; Musgrave's defaults are
//! `H = 1, offset = 1, gain = 2` for ridged and `H = 0.25, offset = 0.7` for hybrid, with
//! lacunarity 2 and no normalisation — [`FractalParams::ridged`] and
//! [`FractalParams::hybrid`]).
//!
//! # Range
//! fBm (normalised): the source's range. Turbulence (normalised): `[0, max|source|]`.
//! Ridged: `[0, Σᵢ aᵢ·(offset + B)²]` for a source bounded by `B` (with `|n| ≤ offset`,
//! `[0, offset²·Σ aᵢ]`). Hybrid: unbounded in general (products of octaves); for a source
//! in `[−1, 1]` and Musgrave's defaults it stays in about `[−0.5, 3]`.
//!
//! # Parameters
//! | name | meaning | default | range |
//! | --- | --- | --- | --- |
//! | `kind` | [`FractalKind`] | — | enum |
//! | `octaves` | number of octaves | — | `1..` (0 gives 0) |
//! | `lacunarity` | frequency ratio | `2` | `> 0` |
//! | `gain` | amplitude ratio | `0.5` (hybrid `2^−0.25`) | `≥ 0` |
//! | `offset` | ridged/hybrid offset (a field of [`FractalKind`]) | `1` (hybrid `0.7`) | finite |
//! | `weight_gain` | ridged weight gain (a field of [`FractalKind`]) | `2` | `≥ 0` |
//! | `drift` | per-octave offsets | [`default_drift`] | finite |
//! | `normalize` | divide by `Σ aᵢ` | `true` (ridged/hybrid `false`) | bool |
//!
//! [`FractalParams`] holds the octave schedule and is shared by the library type
//! [`Fractal`] and the graph evaluator, so both follow the same formula; [`FractalState`]
//! is the one place where octaves are combined, [`FractalGradState`] its analytic
//! gradient (chain rule through the weights).
//!
//! # Example
//! ```
//! use proctex_fields::{Field, fractal::{Fractal, FractalParams}, perlin::Perlin};
//! let f = Fractal::new(Perlin::new(1, 3), FractalParams::fbm(5));
//! let v = f.eval(0.25, 0.5, 0.0, 0.0);
//! assert!(v.is_finite());
//! let r = Fractal::new(Perlin::new(1, 3), FractalParams::ridged(4));
//! assert!(r.eval(0.25, 0.5, 0.0, 0.0) >= 0.0);
//! ```
//!
//! # In a graph
//! The `fractal` node (`proctex nodes fractal` lists every parameter):
//! ```toml
//! format = "proctex/1"
//! seed = 1
//!
//! [nodes.noise]
//! type = "fractal"
//! kind = "turbulence"
//! octaves = 4
//! source = { type = "perlin", frequency = 4 }
//!
//! [outputs.value]
//! node = "noise"
//! ```

use crate::dispatch::Level;
use crate::field::{BlockAt, Kernel, KernelVisitor, Points};
use crate::gradient::GradientKernel;
use crate::lane::Real;

/// How the octaves are summed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FractalKind {
    /// Fractional Brownian motion: `Σ aᵢ·Noise`.
    Fbm,
    /// Turbulence: `Σ aᵢ·|Noise|`.
    Turbulence,
    /// Musgrave's ridged multifractal.
    Ridged {
        /// Ridge offset (Musgrave: 1).
        offset: f32,
        /// Gain of the weight fed to the next octave (Musgrave: 2).
        weight_gain: f32,
    },
    /// Musgrave's hybrid multifractal.
    HybridMulti {
        /// Offset added to every octave (Musgrave: 0.7).
        offset: f32,
    },
}

impl FractalKind {
    /// The ridged multifractal with Musgrave's constants (offset 1, weight gain 2).
    pub const RIDGED: FractalKind = FractalKind::Ridged {
        offset: 1.0,
        weight_gain: 2.0,
    };
    /// The hybrid multifractal with Musgrave's offset 0.7.
    pub const HYBRID: FractalKind = FractalKind::HybridMulti { offset: 0.7 };
}

/// The octave schedule of a fractal sum.
#[derive(Clone, Debug, PartialEq)]
pub struct FractalParams {
    /// Sum kind.
    pub kind: FractalKind,
    /// Number of octaves (≥ 1).
    pub octaves: usize,
    /// Frequency ratio between octaves.
    pub lacunarity: f32,
    /// Amplitude ratio between octaves.
    pub gain: f32,

    /// Drift vector per octave `[x, y, z, t]`; octaves beyond the list use
    /// [`default_drift`].
    pub drift: Vec<[f32; 4]>,
    /// Divide by the sum of the amplitudes.
    pub normalize: bool,
}

/// The default drift of octave `i`: `i · (0.5173, 0.3129, 0.7871, 0)`, an irrational-looking
/// offset so the lattices of successive octaves never line up (octave 0 is not moved).
#[must_use]
pub fn default_drift(i: usize) -> [f32; 4] {
    let k = i as f32;
    [0.5173 * k, 0.3129 * k, 0.7871 * k, 0.0]
}

/// One octave: its frequency, amplitude and drift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Octave {
    /// Frequency multiplier of the domain.
    pub frequency: f32,
    /// Amplitude weight (already divided by the amplitude sum when normalising).
    pub amplitude: f32,
    /// Offset added after scaling.
    pub drift: [f32; 4],
}

impl FractalParams {
    /// fBm with `octaves` octaves, lacunarity 2, gain 0.5, default drifts, normalised.
    #[must_use]
    pub fn fbm(octaves: usize) -> Self {
        FractalParams {
            kind: FractalKind::Fbm,
            octaves,
            lacunarity: 2.0,
            gain: 0.5,

            drift: Vec::new(),
            normalize: true,
        }
    }
    /// Turbulence with `octaves` octaves, lacunarity 2, gain 0.5, normalised.
    #[must_use]
    pub fn turbulence(octaves: usize) -> Self {
        FractalParams {
            kind: FractalKind::Turbulence,
            ..Self::fbm(octaves)
        }
    }
    /// Ridged multifractal with Musgrave's defaults: `H = 1` (gain 0.5), lacunarity 2,
    /// offset 1, weight gain 2, not normalised.
    #[must_use]
    pub fn ridged(octaves: usize) -> Self {
        FractalParams {
            kind: FractalKind::RIDGED,
            normalize: false,
            ..Self::fbm(octaves)
        }
    }
    /// Hybrid multifractal with Musgrave's defaults: `H = 0.25` (gain `2^−0.25`),
    /// lacunarity 2, offset 0.7, not normalised.
    #[must_use]
    pub fn hybrid(octaves: usize) -> Self {
        FractalParams {
            kind: FractalKind::HYBRID,
            gain: 0.840_896_4,
            normalize: false,
            ..Self::fbm(octaves)
        }
    }

    /// The octaves in order, amplitudes normalised when asked.
    #[must_use]
    pub fn schedule(&self) -> Vec<Octave> {
        let mut freq = 1.0f32;
        let mut amp = 1.0f32;
        let mut out = Vec::with_capacity(self.octaves);
        for i in 0..self.octaves {
            let drift = self
                .drift
                .get(i)
                .copied()
                .unwrap_or_else(|| default_drift(i));
            out.push(Octave {
                frequency: freq,
                amplitude: amp,

                drift,
            });
            freq *= self.lacunarity;
            amp *= self.gain;
        }
        if self.normalize {
            let total: f32 = out.iter().map(|o| o.amplitude).sum();
            if total > 0.0 {
                for o in &mut out {
                    o.amplitude /= total;
                }
            }
        }
        out
    }
}

/// The running sum of a fractal, one octave at a time.
///
/// Both [`Fractal`] and the graph evaluator feed octave values through
/// [`FractalState::step`], so the combination rule lives in one place.
#[derive(Clone, Copy, Debug)]
pub struct FractalState<R> {
    /// Sum so far.
    pub sum: R,
    /// Multifractal weight carried to the next octave (1 before the first).
    pub weight: R,
}

impl<R: Real> Default for FractalState<R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<R: Real> FractalState<R> {
    /// An empty sum.
    #[inline(always)]
    #[must_use]
    pub fn new() -> Self {
        FractalState {
            sum: R::zero(),
            weight: R::one(),
        }
    }
    /// Adds octave `o` whose noise value is `v`.
    #[inline(always)]
    pub fn step(&mut self, kind: FractalKind, o: &Octave, v: R) {
        let amp = R::splat(o.amplitude);
        match kind {
            FractalKind::Fbm => self.sum = self.sum + amp * v,
            FractalKind::Turbulence => self.sum = self.sum + amp * v.abs(),
            FractalKind::Ridged {
                offset,
                weight_gain,
            } => {
                let r = R::splat(offset) - v.abs();
                let s = r * r * self.weight;
                self.sum = self.sum + amp * s;
                self.weight = (s * R::splat(weight_gain)).clamp(0.0, 1.0);
            }
            FractalKind::HybridMulti { offset } => {
                let w = self.weight.min(R::one());
                let sig = amp * (v + R::splat(offset));
                self.sum = self.sum + w * sig;
                self.weight = w * sig;
            }
        }
    }
    /// The fractal value.
    #[inline(always)]
    #[must_use]
    pub fn finish(self) -> R {
        self.sum
    }
}

/// [`FractalState`] with the gradient of the sum (and of the weight) carried along.
#[derive(Clone, Copy, Debug)]
pub struct FractalGradState<R> {
    /// The value state (the same bits as without gradients).
    pub state: FractalState<R>,
    /// Gradient of the sum.
    pub dsum: [R; 4],
    /// Gradient of the weight.
    pub dweight: [R; 4],
}

impl<R: Real> Default for FractalGradState<R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<R: Real> FractalGradState<R> {
    /// An empty sum.
    #[inline(always)]
    #[must_use]
    pub fn new() -> Self {
        FractalGradState {
            state: FractalState::new(),
            dsum: [R::zero(); 4],
            dweight: [R::zero(); 4],
        }
    }
    /// Adds octave `o` with noise value `v` and its gradient `dv` (w.r.t. the input point).
    #[inline(always)]
    pub fn step(&mut self, kind: FractalKind, o: &Octave, v: R, dv: [R; 4]) {
        let amp = R::splat(o.amplitude);
        let sign = R::select(v.lt(R::zero()), -R::one(), R::one());
        let weight = self.state.weight;
        match kind {
            FractalKind::Fbm => {
                for a in 0..4 {
                    self.dsum[a] = self.dsum[a] + amp * dv[a];
                }
            }
            FractalKind::Turbulence => {
                for a in 0..4 {
                    self.dsum[a] = self.dsum[a] + amp * (sign * dv[a]);
                }
            }
            FractalKind::Ridged {
                offset,
                weight_gain,
            } => {
                let r = R::splat(offset) - v.abs();
                let s = r * r * weight;
                let ws = s * R::splat(weight_gain);
                let live = R::zero().lt(ws) & ws.lt(R::one());
                for a in 0..4 {
                    let ds = R::splat(-2.0) * r * sign * dv[a] * weight + r * r * self.dweight[a];
                    self.dsum[a] = self.dsum[a] + amp * ds;
                    self.dweight[a] = R::select(live, R::splat(weight_gain) * ds, R::zero());
                }
            }
            FractalKind::HybridMulti { offset } => {
                let below = weight.lt(R::one());
                let w = weight.min(R::one());
                let sig = amp * (v + R::splat(offset));
                for a in 0..4 {
                    let dw = R::select(below, self.dweight[a], R::zero());
                    let d = dw * sig + w * (amp * dv[a]);
                    self.dsum[a] = self.dsum[a] + d;
                    self.dweight[a] = d;
                }
            }
        }
        self.state.step(kind, o, v);
    }
    /// The fractal value and gradient.
    #[inline(always)]
    #[must_use]
    pub fn finish(self) -> (R, [R; 4]) {
        (self.state.finish(), self.dsum)
    }
}

/// A fractal sum over a lane kernel.
#[derive(Clone, Debug)]
pub struct Fractal<K> {
    source: K,
    kind: FractalKind,
    octaves: Vec<Octave>,
}

impl<K: Kernel> Fractal<K> {
    /// The sum of `source` under `params`.
    #[must_use]
    pub fn new(source: K, params: FractalParams) -> Self {
        Fractal {
            source,
            kind: params.kind,
            octaves: params.schedule(),
        }
    }
    /// The octave schedule.
    #[must_use]
    pub fn octaves(&self) -> &[Octave] {
        &self.octaves
    }
}

#[inline(always)]
fn octave_point<R: Real>(p: [R; 4], o: &Octave) -> [R; 4] {
    let f = R::splat(o.frequency);
    crate::lane::gen_array(|a| p[a] * f + R::splat(o.drift[a]))
}

/// The fractal sum of `source` over `octaves` at `p`.
#[inline(always)]
fn fractal_sum<R: Real, K: Kernel>(
    source: &K,
    kind: FractalKind,
    octaves: &[Octave],
    p: [R; 4],
) -> R {
    let mut state = FractalState::new();
    for o in octaves {
        state.step(kind, o, source.eval_lanes(octave_point(p, o)));
    }
    state.finish()
}

impl<K: Kernel> Kernel for Fractal<K> {
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        fractal_sum(&self.source, self.kind, &self.octaves, p)
    }
    /// The source's [`Kernel::octave_sum_at`]: compiled in this crate for its lattice
    /// noises, so a `Fractal` of one of them costs no new instance where it is used.
    fn eval_block_at(&self, level: Level, p: Points<'_>, out: &mut [f32]) {
        self.source.octave_sum_at(
            OctaveSum {
                kind: self.kind,
                octaves: &self.octaves,
            },
            level,
            p,
            out,
        );
    }
    /// The sum rebuilt over the source's specialised kernel ([`Kernel::specialised`]), so a
    /// fractal of a kernel family runs that family's small per-configuration loop.
    fn specialised<V: KernelVisitor>(&self, v: V) -> V::Output {
        self.source.specialised(Over {
            kind: self.kind,
            octaves: &self.octaves,
            v,
        })
    }
}

/// A fractal sum to evaluate over a kernel: how the octaves combine and their schedule
/// (each octave's point is `frequency · p + drift`). [`Fractal`] holds one; the graph
/// evaluator builds one for a `fractal` node whose source is a single lattice noise.
#[derive(Clone, Copy, Debug)]
pub struct OctaveSum<'a> {
    /// How the octaves combine.
    pub kind: FractalKind,
    /// The octave schedule.
    pub octaves: &'a [Octave],
}

/// [`Kernel::octave_sum_at`]'s body: the kernel's specialisation picked once, its octaves
/// summed in registers, over the block at `level`.
pub(crate) fn octave_sum_block<K: Kernel>(
    k: &K,
    sum: OctaveSum<'_>,
    level: Level,
    p: Points<'_>,
    out: &mut [f32],
) {
    k.specialised(Over::block(sum, level, p, out));
}

/// A fractal sum computed octave by octave: each octave's points (`frequency · p + drift`,
/// as in the fused loop), the source's own compiled block evaluation at the visitor's
/// level, and the octaves combined per point ([`FractalState`]) — the same operations in
/// the same order as the fused loop, so the same bits, for one pass over memory per
/// octave. For the configurations whose fused loop is not worth its compile time.
pub(crate) fn octave_by_octave<K: Kernel>(k: &K, sum: Over<'_, BlockAt<'_, '_>>) {
    const CHUNK: usize = 256;
    let Over { kind, octaves, v } = sum;
    let BlockAt { level, points, out } = v;
    let n = points.len();
    let axes = [points.x, points.y, points.z, points.t];
    let mut q = [[0.0f32; CHUNK]; 4];
    let mut value = [0.0f32; CHUNK];
    let mut start = 0;
    while start < n {
        let m = (n - start).min(CHUNK);
        let mut states = [FractalState::<f32>::new(); CHUNK];
        for o in octaves {
            octave_points(o, axes, start, &mut q, m);
            let [x, y, z, t] = &q;
            k.eval_block_at(
                level,
                Points::new(&x[..m], &y[..m], &z[..m], &t[..m]),
                &mut value[..m],
            );
            for (st, &v) in states.iter_mut().zip(&value[..m]) {
                st.step(kind, o, v);
            }
        }
        for (o, st) in out[start..start + m].iter_mut().zip(states) {
            *o = st.finish();
        }
        start += m;
    }
}

/// Octave `o`'s points of the `m` points from `start` of `axes` into `q`, as
/// [`octave_point`] computes them.
fn octave_points<const N: usize>(
    o: &Octave,
    axes: [&[f32]; 4],
    start: usize,
    q: &mut [[f32; N]; 4],
    m: usize,
) {
    for (a, qa) in q.iter_mut().enumerate() {
        for (d, &s) in qa[..m].iter_mut().zip(&axes[a][start..start + m]) {
            *d = s * o.frequency + o.drift[a];
        }
    }
}

/// Visitor that wraps the kernel it is given in a fractal sum and passes that on to `v`.
pub(crate) struct Over<'a, V> {
    kind: FractalKind,
    octaves: &'a [Octave],
    v: V,
}

impl<'a, 'p, 'o> Over<'a, BlockAt<'p, 'o>> {
    /// Evaluates the sum over a block at `level`.
    pub(crate) fn block(
        sum: OctaveSum<'a>,
        level: Level,
        points: Points<'p>,
        out: &'o mut [f32],
    ) -> Self {
        Over {
            kind: sum.kind,
            octaves: sum.octaves,
            v: BlockAt { level, points, out },
        }
    }
}

impl<V: KernelVisitor> KernelVisitor for Over<'_, V> {
    type Output = V::Output;
    #[inline(always)]
    fn visit<K: Kernel>(self, k: &K) -> V::Output {
        self.v.visit(&SumOf {
            source: k,
            kind: self.kind,
            octaves: self.octaves,
        })
    }
}

/// A fractal sum over a borrowed (specialised) source.
struct SumOf<'a, K> {
    source: &'a K,
    kind: FractalKind,
    octaves: &'a [Octave],
}

impl<K: Kernel> Kernel for SumOf<'_, K> {
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, p: [R; 4]) -> R {
        fractal_sum(self.source, self.kind, self.octaves, p)
    }
}

/// The gradient of a sum is computed octave by octave through the source's own
/// [`GradientKernel::eval_grad`] and [`GradientKernel::eval_grad_block`] (compiled in this
/// crate for its kernels), the octaves combined per point: the same operations, in the
/// same order, as [`GradientKernel::eval_grad_lanes`] over the octaves, so the same bits,
/// without compiling the source's gradient again inside a loop of octaves where it is used.
impl<K: GradientKernel> GradientKernel for Fractal<K> {
    fn eval_grad(&self, p: [f32; 4]) -> (f32, [f32; 4]) {
        let mut state = FractalGradState::<f32>::new();
        for o in &self.octaves {
            let (v, g) = self.source.eval_grad(octave_point(p, o));
            state.step(self.kind, o, v, g.map(|d| d * o.frequency));
        }
        state.finish()
    }
    fn eval_grad_block(&self, p: Points<'_>, value: &mut [f32], grad: [&mut [f32]; 4]) {
        const CHUNK: usize = 256;
        let n = p.len();
        assert!(
            value.len() == n && grad.iter().all(|g| g.len() == n),
            "output length"
        );
        let axes = [p.x, p.y, p.z, p.t];
        let [gx, gy, gz, gt] = grad;
        let mut q = [[0.0f32; CHUNK]; 4];
        let (mut v, mut g) = ([0.0f32; CHUNK], [[0.0f32; CHUNK]; 4]);
        let mut start = 0;
        while start < n {
            let m = (n - start).min(CHUNK);
            let mut states = [FractalGradState::<f32>::new(); CHUNK];
            for o in &self.octaves {
                octave_points(o, axes, start, &mut q, m);
                let [x, y, z, t] = &q;
                let [g0, g1, g2, g3] = &mut g;
                self.source.eval_grad_block(
                    Points::new(&x[..m], &y[..m], &z[..m], &t[..m]),
                    &mut v[..m],
                    [&mut g0[..m], &mut g1[..m], &mut g2[..m], &mut g3[..m]],
                );
                for (i, st) in states[..m].iter_mut().enumerate() {
                    let d = [g[0][i], g[1][i], g[2][i], g[3][i]].map(|d| d * o.frequency);
                    st.step(self.kind, o, v[i], d);
                }
            }
            for (i, st) in states[..m].iter().enumerate() {
                let (s, d) = st.finish();
                value[start + i] = s;
                for (out, d) in [&mut *gx, &mut *gy, &mut *gz, &mut *gt].into_iter().zip(d) {
                    out[start + i] = d;
                }
            }
            start += m;
        }
    }
    #[inline(always)]
    fn eval_grad_lanes<R: Real>(&self, p: [R; 4]) -> (R, [R; 4]) {
        let mut state = FractalGradState::new();
        for o in &self.octaves {
            let (v, g) = self.source.eval_grad_lanes(octave_point(p, o));
            let f = R::splat(o.frequency);
            state.step(self.kind, o, v, crate::lane::map_array(g, |d| d * f));
        }
        state.finish()
    }
}
