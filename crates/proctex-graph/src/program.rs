//! The evaluator: a compiled graph is a straight-line program of block operations.
//!
//! Every node becomes one or more [`Op`]s that read and write *registers*: scalar slices of
//! [`BLOCK`] floats in a per-thread scratch buffer. Points are four registers (x, y, z, t);
//! a colour is three consecutive registers. Registers 0 to 3 are the block's input points
//! and register 4 ([`FOOTPRINT`]) their footprint widths, read in place from the caller's
//! slices (never copied into the scratch buffer).
//! Registers are assigned once (static single assignment), so every operation writes
//! registers numbered above all that it reads; that is what lets `Program::run` borrow
//! sources and destination without copying.
//!
//! The program runs node by node over a whole block — no per-sample dynamic dispatch, no
//! allocation in the loop — and each field op runs its lane kernel over the block.

use std::sync::Arc;

use proctex_fields::fractal::{FractalKind, FractalState, Octave, OctaveSum};
use proctex_fields::{Field, Points};
use proctex_textures::color_ramp::ColorRamp;

/// Points per block (the register length).
pub const BLOCK: usize = 256;

/// The register of the input points' footprint widths ([`Footprint`]).
pub const FOOTPRINT: u32 = 4;

/// The first register a compiled program may write (the registers below it are inputs).
pub const FIRST_FREE: u32 = 5;

static ZEROS: [f32; BLOCK] = [0.0; BLOCK];

/// The filter width of each evaluated point: the side of the box (in the input's units)
/// that one sample stands for — one pixel step for a render, the ray differentials for a
/// ray tracer. Nodes that filter (fractal sums, antialiased patterns) read it; with
/// [`Footprint::Zero`] every node is point-sampled, as [`Program::eval_block`] evaluates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Footprint<'a> {
    /// Point sampling.
    Zero,
    /// One width for every point (a flat render: the pixel step).
    Uniform(f32),
    /// A width per point (as long as the points).
    PerPoint(&'a [f32]),
}

/// The per-octave fade of a fractal sum under a footprint (pbrt-v4's antialiased `FBm`):
/// octave `i` with `cᵢ` cycles per footprint keeps the weight
/// `gᵢ = smoothstep(0.3, 0.7, log₂(0.5 / cᵢ))` — 1 up to `cᵢ = 2^-1.3`, 0 from
/// `cᵢ = 2^-0.7`, its Nyquist limit — and the rest of the octave is replaced by the
/// source's mean: `vᵢ → gᵢ·vᵢ + (1 − gᵢ)·m` (for turbulence and the ridged multifractal,
/// `|vᵢ|` and the mean of `|S|`). An octave with `gᵢ = 1` is used unchanged, so a zero
/// footprint gives the point-sampled bits. Pharr, Jakob and Humphreys, *Physically Based
/// Rendering* (3rd ed.), §10.6.3, the `FBm` and `Turbulence` that pbrt-v4 keeps.
#[derive(Clone, Debug, PartialEq)]
pub struct Fade {
    /// Per octave, its cycles per unit of footprint (`cᵢ = width · cycles[i]`).
    pub cycles: Vec<f32>,
    /// The value a faded octave tends to: the mean of the source (of `|S|` for turbulence
    /// and ridged), measured when the program is compiled.
    pub mean: f32,
}

impl Fade {
    /// `gᵢ` for `c` cycles per footprint.
    #[must_use]
    pub fn weight(c: f32) -> f32 {
        // log₂(0.5 / c) ≥ 0.7 ⇔ c ≤ 0.5 · 2^-0.7; ≤ 0.3 ⇔ c ≥ 0.5 · 2^-0.3.
        const FULL: f32 = 0.307_786_6;
        const NONE: f32 = 0.406_126_3;
        let c = c.abs();
        if c.is_nan() || c <= FULL {
            1.0
        } else if c >= NONE {
            0.0
        } else {
            let s = (((0.5 / c).log2() - 0.3) / 0.4).clamp(0.0, 1.0);
            s * s * (3.0 - 2.0 * s)
        }
    }
}

/// The box filter of a colour ramp under a footprint. The ramp's input changes by about
/// `slope` per unit of footprint (its linear part: distances to planes and axes, scaled and
/// summed; noise is left to its own fade), so a footprint `w` spans `h = slope · w` of the
/// ramp. Up to `h = feature / 2` (two samples across the ramp's narrowest stop interval: its
/// Nyquist limit) the point value stands; from `h = feature` on the colour is the ramp's mean
/// over
/// `[v − h/2, v + h/2]` (one period at most for a repeating ramp), by the midpoint rule with
/// two samples per narrowest interval; in between the two are blended by a smoothstep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RampFilter {
    /// Change of the input per unit of footprint.
    pub slope: f32,
    /// The narrowest interval between stops.
    pub feature: f32,
    /// The period of a repeating ramp.
    pub period: Option<f32>,
}

impl RampFilter {
    /// The filter of `ramp` whose input has `slope`; `None` for a ramp of one colour.
    #[must_use]
    pub fn new(ramp: &ColorRamp, slope: f32) -> Option<Self> {
        let stops = ramp.stops();
        let (first, last) = (stops.first()?.0, stops.last()?.0);
        let feature = stops
            .windows(2)
            .map(|w| w[1].0 - w[0].0)
            .filter(|d| *d > 0.0)
            .fold(f32::INFINITY, f32::min);
        let period = (ramp.repeats() && last > first).then_some(last - first);
        (feature.is_finite() && slope.is_finite() && slope > 0.0).then_some(RampFilter {
            slope,
            feature,
            period,
        })
    }

    /// The filtered colour at input `v` for footprint `w`, given its point colour.
    fn apply(&self, ramp: &ColorRamp, v: f32, w: f32, point: [f32; 3]) -> [f32; 3] {
        let h = self.slope * w.abs();
        let lo = 0.5 * self.feature;
        if h.is_nan() || h <= lo || !v.is_finite() {
            return point;
        }
        let s = ((h - lo) / lo).clamp(0.0, 1.0);
        let t = s * s * (3.0 - 2.0 * s);
        let span = self.period.map_or(h, |p| h.min(p));
        let k = ((2.0 * span / self.feature).ceil() as usize).clamp(4, 64);
        let mut acc = [0.0f32; 3];
        for j in 0..k {
            let c = ramp.eval(v + span * ((j as f32 + 0.5) / k as f32 - 0.5));
            for ch in 0..3 {
                acc[ch] += c[ch];
            }
        }
        [0, 1, 2].map(|ch| point[ch] + t * (acc[ch] / k as f32 - point[ch]))
    }
}

/// A pattern averaged over a box whose side varies per point.
pub trait VaryingFilter: Send + Sync + std::fmt::Debug {
    /// Writes the mean of the pattern over the box of side `widths[i]` centred on point `i`.
    fn eval_widths(&self, p: Points<'_>, widths: &[f32], out: &mut [f32]);
}

/// A value register: `channels` consecutive scalar registers from `base`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ValReg {
    /// First scalar register.
    pub base: u32,
    /// 1 (scalar) or 3 (colour).
    pub channels: u8,
}

impl ValReg {
    /// Register of channel `c`, broadcasting a scalar to every channel.
    #[must_use]
    pub fn channel(self, c: usize) -> u32 {
        if self.channels == 1 {
            self.base
        } else {
            self.base + c as u32
        }
    }
}

/// A point register: four scalar registers (x, y, z, t) from `base`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PtReg(pub u32);

impl PtReg {
    /// The input points of the block.
    pub const INPUT: PtReg = PtReg(0);
}

/// Element-wise functions of one value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Unary {
    /// `|v|`.
    Abs,
    /// `min(max(v, lo), hi)`.
    Clamp(f32, f32),
    /// `v·scale + bias`.
    ScaleBias(f32, f32),
}

/// Element-wise functions of two values (a scalar operand broadcasts over a colour).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binary {
    /// `a + b`.
    Add,
    /// `a · b`.
    Mul,
    /// `a − b`.
    Sub,
    /// `min(a, b)`.
    Min,
    /// `max(a, b)`.
    Max,
}

/// A block operation with any number of scalar inputs and outputs: the seam through which
/// node types add evaluation steps the built-in ops do not cover.
pub trait BlockOp: Send + Sync + std::fmt::Debug {
    /// Computes `outputs` (each `n` long) from `inputs` (each `n` long).
    fn run(&self, inputs: &[&[f32]], outputs: &mut [&mut [f32]]);
}

/// A shared field (shown by its type-erased name in debug output).
#[derive(Clone)]
pub struct SharedField(pub Arc<dyn Field>);

impl std::fmt::Debug for SharedField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Field")
    }
}

/// A fractal sum whose every octave is one lattice noise at its octave's points: the
/// noise's own fractal sum ([`Field::octave_sum_block`]: the octaves summed in registers,
/// one kernel call per block) gives the sum directly from the fractal's points. `ops` —
/// each octave's points and noise, as compiled — run only where the octave values
/// themselves are needed: under a footprint that fades an octave, and when the fades'
/// means are measured. Both paths give the same bits (the same octave points, the same
/// kernel, the same combination, lane by lane).
#[derive(Clone, Debug)]
pub struct FusedOctaves {
    /// The noise.
    pub field: SharedField,
    /// The fractal's points.
    pub pts: PtReg,
    /// The octave schedule with the fractal's base frequency folded in (octave `i`'s
    /// points are `frequency · p + drift`, exactly as its compiled `ScaleShift`).
    pub octaves: Vec<Octave>,
    /// The octaves' own operations.
    pub ops: Vec<Op>,
}

/// One operation of a program.
#[derive(Clone, Debug)]
pub enum Op {
    /// `dst = M·src + c` on the 4D point (`m` is row-major 4×5: four rows of
    /// `[mx, my, mz, mt, c]`).
    Affine {
        /// Source points.
        src: PtReg,
        /// Destination points.
        dst: PtReg,
        /// The matrix.
        m: [[f32; 5]; 4],
    },
    /// `dst = src·scale + shift` on every coordinate (a fractal octave's domain).
    ScaleShift {
        /// Source points.
        src: PtReg,
        /// Destination points.
        dst: PtReg,
        /// Scale.
        scale: f32,
        /// Shift per coordinate.
        shift: [f32; 4],
    },
    /// `dst = src + scale·(dx, dy, dz, dt)` (a domain warp; absent components are 0).
    Displace {
        /// Source points.
        src: PtReg,
        /// Displacement registers per coordinate.
        by: [Option<u32>; 4],
        /// Scale of the displacement.
        scale: f32,
        /// Destination points.
        dst: PtReg,
    },
    /// A field evaluated at points.
    Field {
        /// Points.
        pts: PtReg,
        /// Destination scalar register.
        dst: u32,
        /// The field.
        field: SharedField,
    },
    /// A constant.
    Const {
        /// Destination.
        dst: ValReg,
        /// Value per channel.
        value: [f32; 3],
    },
    /// An element-wise function of one value.
    Map {
        /// Source.
        src: ValReg,
        /// Destination.
        dst: ValReg,
        /// The function.
        f: Unary,
    },
    /// An element-wise function of two values.
    Zip {
        /// First operand.
        a: ValReg,
        /// Second operand.
        b: ValReg,
        /// Destination.
        dst: ValReg,
        /// The function.
        f: Binary,
    },
    /// `dst = a + (b − a)·t`.
    Mix {
        /// Value at t = 0.
        a: ValReg,
        /// Value at t = 1.
        b: ValReg,
        /// Blend factor (scalar).
        t: u32,
        /// Destination.
        dst: ValReg,
    },
    /// A fractal sum of octave values (one register per octave).
    Fractal {
        /// The octave values.
        values: Vec<u32>,
        /// The octave schedule.
        octaves: Vec<Octave>,
        /// How they combine.
        kind: FractalKind,
        /// The fade of its octaves under a footprint (`None`: never faded).
        fade: Option<Fade>,
        /// The sum as one fused kernel, when its source is a single lattice noise
        /// ([`FusedOctaves`]); the octave values are then computed only when needed.
        fused: Option<Box<FusedOctaves>>,
        /// Destination scalar register.
        dst: u32,
    },
    /// An antialiased pattern: `fixed` (the pattern at its own width `width`) under a zero
    /// footprint, else `varying` over boxes of side `hypot(width, scale · footprint)`
    /// (the two boxes convolved, matched in variance).
    Filtered {
        /// Points.
        pts: PtReg,
        /// Destination scalar register.
        dst: u32,
        /// The pattern at its fixed width.
        fixed: SharedField,
        /// The pattern at a width per point.
        varying: Arc<dyn VaryingFilter>,
        /// The pattern's own width.
        width: f32,
        /// Input footprint to width at `pts`.
        scale: f32,
    },
    /// A colour ramp.
    Ramp {
        /// Scalar input.
        src: u32,
        /// Colour destination.
        dst: ValReg,
        /// The ramp.
        ramp: Arc<ColorRamp>,
        /// Its filter under a footprint (`None`: point-sampled always; set when compiled
        /// from what is known of the input's slope).
        filter: Option<RampFilter>,
    },
    /// A custom block operation.
    Custom {
        /// Scalar input registers.
        inputs: Vec<u32>,
        /// First output register (outputs are consecutive).
        dst: u32,
        /// Number of outputs.
        outputs: u32,
        /// The operation.
        op: Arc<dyn BlockOp>,
    },
}

/// A compiled output: a program and the register holding its value.
#[derive(Clone, Debug)]
pub struct Program {
    pub(crate) ops: Vec<Op>,
    pub(crate) registers: u32,
    pub(crate) result: ValReg,
}

/// Per-thread scratch registers for `Program::run`.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    regs: Vec<f32>,
}

fn reg(area: &[f32], r: u32, n: usize) -> &[f32] {
    let s = r as usize * BLOCK;
    &area[s..s + n]
}

/// The registers an operation reads: the block's input points (registers 0 to 3, read
/// where the caller holds them, never copied) and the scratch registers below the
/// operation's first destination.
#[derive(Clone, Copy)]
struct Sources<'a> {
    input: Points<'a>,
    widths: Option<&'a [f32]>,
    area: &'a [f32],
}

impl<'a> Sources<'a> {
    fn reg(self, r: u32, n: usize) -> &'a [f32] {
        match r {
            0 => self.input.x,
            1 => self.input.y,
            2 => self.input.z,
            3 => self.input.t,
            FOOTPRINT => self.widths.unwrap_or(&ZEROS[..n]),
            _ => reg(self.area, r, n),
        }
    }

    fn pts(self, p: PtReg, n: usize) -> Points<'a> {
        if p == PtReg::INPUT {
            return self.input;
        }
        Points::new(
            self.reg(p.0, n),
            self.reg(p.0 + 1, n),
            self.reg(p.0 + 2, n),
            self.reg(p.0 + 3, n),
        )
    }
}

impl Program {
    /// Output channels (1 or 3).
    #[must_use]
    pub fn channels(&self) -> usize {
        self.result.channels as usize
    }

    /// Number of operations, the octave operations of fused fractal sums included (what
    /// runs under a footprint that fades them, and what the cost estimate counts).
    #[must_use]
    pub fn len(&self) -> usize {
        fn count(ops: &[Op]) -> usize {
            ops.iter()
                .map(|op| match op {
                    Op::Fractal { fused: Some(f), .. } => 1 + count(&f.ops),
                    _ => 1,
                })
                .sum()
        }
        count(&self.ops)
    }

    /// True for a program with no operation.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// A fresh scratch buffer.
    #[must_use]
    pub fn scratch(&self) -> Scratch {
        Scratch {
            regs: vec![0.0; self.registers as usize * BLOCK],
        }
    }

    /// Evaluates a block of any length into `out`, `channels()` interleaved values per point,
    /// point-sampled ([`Footprint::Zero`]).
    pub fn eval_block(&self, p: Points<'_>, scratch: &mut Scratch, out: &mut [f32]) {
        self.eval_block_with(p, Footprint::Zero, scratch, out);
    }

    /// Evaluates a block of any length into `out`, `channels()` interleaved values per point,
    /// each point filtered over its footprint.
    ///
    /// # Panics
    /// When `out` is not `points × channels` long, or a per-point footprint is not as long
    /// as the points (programming errors).
    pub fn eval_block_with(
        &self,
        p: Points<'_>,
        footprint: Footprint<'_>,
        scratch: &mut Scratch,
        out: &mut [f32],
    ) {
        let c = self.channels();
        assert_eq!(
            out.len(),
            p.len() * c,
            "output length differs from points × channels"
        );
        if let Footprint::PerPoint(w) = footprint {
            assert_eq!(w.len(), p.len(), "footprint length differs from points");
        }
        if scratch.regs.len() < self.registers as usize * BLOCK {
            *scratch = self.scratch();
        }
        // Filled only for a uniform footprint (the point-sampled path writes nothing).
        let uniform = match footprint {
            Footprint::Uniform(w) => Some([w; BLOCK]),
            _ => None,
        };
        let mut start = 0;
        while start < p.len() {
            let n = (p.len() - start).min(BLOCK);
            let sub = Points::new(
                &p.x[start..start + n],
                &p.y[start..start + n],
                &p.z[start..start + n],
                &p.t[start..start + n],
            );
            let widths = match footprint {
                Footprint::Zero => None,
                Footprint::Uniform(_) => uniform.as_ref().map(|u| &u[..n]),
                Footprint::PerPoint(w) => Some(&w[start..start + n]),
            };
            self.run(sub, widths, &mut scratch.regs);
            let dst = &mut out[start * c..(start + n) * c];
            if c == 1 {
                dst.copy_from_slice(reg(&scratch.regs, self.result.base, n));
            } else {
                for ch in 0..c {
                    let r = reg(&scratch.regs, self.result.channel(ch), n);
                    for (px, v) in dst.chunks_exact_mut(c).zip(r) {
                        px[ch] = *v;
                    }
                }
            }
            start += n;
        }
    }

    /// Sets the mean each fading fractal sum tends to ([`Fade::mean`]): the program is run,
    /// point-sampled, over one block of fixed points spread over `[0, 64)³` (the R₃
    /// low-discrepancy sequence, Roberts 2018), and each fractal's octave values (their
    /// absolute values for turbulence and ridged) are averaged over points and octaves.
    pub(crate) fn measure_fades(&mut self) {
        if !self
            .ops
            .iter()
            .any(|op| matches!(op, Op::Fractal { fade: Some(_), .. }))
        {
            return;
        }
        const A: [f64; 3] = [
            0.819_172_513_396_164_4,
            0.671_043_606_703_789_2,
            0.549_700_477_901_970_4,
        ];
        let coord = |k: usize, i: usize| (64.0 * ((0.5 + A[k] * i as f64) % 1.0)) as f32;
        let xs: Vec<f32> = (0..BLOCK).map(|i| coord(0, i)).collect();
        let ys: Vec<f32> = (0..BLOCK).map(|i| coord(1, i)).collect();
        let zs: Vec<f32> = (0..BLOCK).map(|i| coord(2, i)).collect();
        let ts = [0.0f32; BLOCK];
        let mut regs = vec![0.0; self.registers as usize * BLOCK];
        run_ops(
            &self.ops,
            Points::new(&xs, &ys, &zs, &ts),
            None,
            true,
            &mut regs,
        );
        for op in &mut self.ops {
            if let Op::Fractal {
                values,
                kind,
                fade: Some(fade),
                ..
            } = op
            {
                let absolute = matches!(kind, FractalKind::Turbulence | FractalKind::Ridged { .. });
                let (mut sum, mut count) = (0.0f64, 0u32);
                for r in values.iter() {
                    for &v in reg(&regs, *r, BLOCK) {
                        if v.is_finite() {
                            sum += f64::from(if absolute { v.abs() } else { v });
                            count += 1;
                        }
                    }
                }
                fade.mean = if count == 0 {
                    0.0
                } else {
                    (sum / f64::from(count)) as f32
                };
            }
        }
    }

    /// Values at one point.
    #[must_use]
    pub fn eval_point(&self, p: [f32; 4]) -> Vec<f32> {
        let mut out = vec![0.0; self.channels()];
        let mut s = self.scratch();
        self.eval_block(
            Points::new(&[p[0]], &[p[1]], &[p[2]], &[p[3]]),
            &mut s,
            &mut out,
        );
        out
    }

    fn run(&self, p: Points<'_>, widths: Option<&[f32]>, regs: &mut [f32]) {
        run_ops(&self.ops, p, widths, false, regs);
    }
}

/// True when a footprint of `widths` fades some octave of `fade` (an octave whose weight
/// [`Fade::weight`] is below 1 at some point): `|w|·|cᵢ| ≤ max|w| · max|cᵢ|`, and the
/// weight is 1 up to `FULL`, so one product decides the whole block.
fn fades(fade: Option<&Fade>, widths: Option<&[f32]>) -> bool {
    let (Some(f), Some(w)) = (fade, widths) else {
        return false;
    };
    let c = f.cycles.iter().fold(0.0f32, |m, c| m.max(c.abs()));
    let w = w.iter().fold(0.0f32, |m, w| m.max(w.abs()));
    Fade::weight(w * c) != 1.0
}

/// Runs `ops` over the block. With `octaves`, every fused fractal sum computes its octave
/// values too and combines them (what [`Program::measure_fades`] reads).
fn run_ops(ops: &[Op], p: Points<'_>, widths: Option<&[f32]>, octaves: bool, regs: &mut [f32]) {
    let n = p.len();
    for op in ops {
        // A fused fractal sum whose octave values are needed computes them first.
        let by_octaves = match op {
            Op::Fractal {
                fused: Some(f),
                fade,
                ..
            } => {
                let needed = octaves || fades(fade.as_ref(), widths);
                if needed {
                    run_ops(&f.ops, p, widths, octaves, regs);
                }
                needed
            }
            _ => true,
        };
        // Every op writes registers above all it reads (SSA order), so split there.
        let first_dst = match op {
            Op::Affine { dst, .. } | Op::ScaleShift { dst, .. } | Op::Displace { dst, .. } => dst.0,
            Op::Field { dst, .. }
            | Op::Fractal { dst, .. }
            | Op::Filtered { dst, .. }
            | Op::Custom { dst, .. } => *dst,
            Op::Const { dst, .. }
            | Op::Map { dst, .. }
            | Op::Zip { dst, .. }
            | Op::Mix { dst, .. }
            | Op::Ramp { dst, .. } => dst.base,
        };
        let (area, dst) = regs.split_at_mut(first_dst as usize * BLOCK);
        let src = Sources {
            input: p,
            widths,
            area,
        };
        let d = |k: usize| k * BLOCK..k * BLOCK + n;
        match op {
            Op::Affine { src: s, m, .. } => {
                let q = src.pts(*s, n);
                for (row, mr) in m.iter().enumerate() {
                    let o = &mut dst[d(row)];
                    for i in 0..n {
                        o[i] = mr[0] * q.x[i]
                            + mr[1] * q.y[i]
                            + mr[2] * q.z[i]
                            + mr[3] * q.t[i]
                            + mr[4];
                    }
                }
            }
            Op::ScaleShift {
                src: s,
                scale,
                shift,
                ..
            } => {
                let q = src.pts(*s, n);
                for (a, c) in [q.x, q.y, q.z, q.t].into_iter().enumerate() {
                    let o = &mut dst[d(a)];
                    for i in 0..n {
                        o[i] = c[i] * *scale + shift[a];
                    }
                }
            }
            Op::Displace {
                src: s, by, scale, ..
            } => {
                let q = src.pts(*s, n);
                for (a, c) in [q.x, q.y, q.z, q.t].into_iter().enumerate() {
                    let o = &mut dst[d(a)];
                    match by[a] {
                        Some(r) => {
                            let b = src.reg(r, n);
                            for i in 0..n {
                                o[i] = c[i] + *scale * b[i];
                            }
                        }
                        None => o.copy_from_slice(c),
                    }
                }
            }
            Op::Field { pts: q, field, .. } => field.0.eval_block(src.pts(*q, n), &mut dst[d(0)]),
            Op::Filtered {
                pts: q,
                fixed,
                varying,
                width,
                scale,
                ..
            } => match widths {
                None => fixed.0.eval_block(src.pts(*q, n), &mut dst[d(0)]),
                Some(w) => {
                    let mut box_side = [0.0f32; BLOCK];
                    for (b, &w) in box_side.iter_mut().zip(w) {
                        *b = width.hypot(scale * w);
                    }
                    varying.eval_widths(src.pts(*q, n), &box_side[..n], &mut dst[d(0)]);
                }
            },
            Op::Const { dst: v, value } => {
                for ch in 0..v.channels as usize {
                    dst[d(ch)].fill(value[ch]);
                }
            }
            Op::Map { src: a, dst: v, f } => {
                for ch in 0..v.channels as usize {
                    let x = src.reg(a.channel(ch), n);
                    let o = &mut dst[d(ch)];
                    for i in 0..n {
                        o[i] = match *f {
                            Unary::Abs => x[i].abs(),
                            Unary::Clamp(lo, hi) => x[i].max(lo).min(hi),
                            Unary::ScaleBias(s, b) => x[i] * s + b,
                        };
                    }
                }
            }
            Op::Zip { a, b, dst: v, f } => {
                for ch in 0..v.channels as usize {
                    let x = src.reg(a.channel(ch), n);
                    let y = src.reg(b.channel(ch), n);
                    let o = &mut dst[d(ch)];
                    for i in 0..n {
                        o[i] = match f {
                            Binary::Add => x[i] + y[i],
                            Binary::Mul => x[i] * y[i],
                            Binary::Sub => x[i] - y[i],
                            Binary::Min => x[i].min(y[i]),
                            Binary::Max => x[i].max(y[i]),
                        };
                    }
                }
            }
            Op::Mix { a, b, t, dst: v } => {
                let t = src.reg(*t, n);
                for ch in 0..v.channels as usize {
                    let x = src.reg(a.channel(ch), n);
                    let y = src.reg(b.channel(ch), n);
                    let o = &mut dst[d(ch)];
                    for i in 0..n {
                        o[i] = x[i] + (y[i] - x[i]) * t[i];
                    }
                }
            }
            Op::Fractal {
                fused: Some(f),
                kind,
                ..
            } if !by_octaves => {
                let sum = OctaveSum {
                    kind: *kind,
                    octaves: &f.octaves,
                };
                let done = f
                    .field
                    .0
                    .octave_sum_block(sum, src.pts(f.pts, n), &mut dst[d(0)]);
                debug_assert!(done, "a fused fractal's field has its octave sum");
            }
            Op::Fractal {
                values,
                octaves,
                kind,
                fade,
                ..
            } => {
                let mut states = [FractalState::<f32>::new(); BLOCK];
                let fade = fade.as_ref().zip(widths);
                let absolute = matches!(kind, FractalKind::Turbulence | FractalKind::Ridged { .. });
                for (i, (r, oct)) in values.iter().zip(octaves).enumerate() {
                    let v = src.reg(*r, n);
                    match fade {
                        None => {
                            for (st, &x) in states.iter_mut().zip(v) {
                                st.step(*kind, oct, x);
                            }
                        }
                        Some((f, w)) => {
                            let cycles = f.cycles.get(i).copied().unwrap_or(0.0);
                            for ((st, &x), &w) in states.iter_mut().zip(v).zip(w) {
                                let g = Fade::weight(w * cycles);
                                let x = if g == 1.0 {
                                    x
                                } else {
                                    let x = if absolute { x.abs() } else { x };
                                    g * x + (1.0 - g) * f.mean
                                };
                                st.step(*kind, oct, x);
                            }
                        }
                    }
                }
                for (o, st) in dst[d(0)].iter_mut().zip(states) {
                    *o = st.finish();
                }
            }
            Op::Ramp {
                src: a,
                ramp,
                filter,
                ..
            } => {
                let x = src.reg(*a, n);
                let (r, rest) = dst.split_at_mut(BLOCK);
                let (g, b) = rest.split_at_mut(BLOCK);
                ramp.eval_block(x, [&mut r[..n], &mut g[..n], &mut b[..n]]);
                if let (Some(f), Some(w)) = (filter, widths) {
                    for i in 0..n {
                        let c = f.apply(ramp, x[i], w[i], [r[i], g[i], b[i]]);
                        (r[i], g[i], b[i]) = (c[0], c[1], c[2]);
                    }
                }
            }
            Op::Custom {
                inputs,
                outputs,
                op,
                ..
            } => {
                let ins: Vec<&[f32]> = inputs.iter().map(|r| src.reg(*r, n)).collect();
                let mut outs: Vec<&mut [f32]> = dst
                    .chunks_mut(BLOCK)
                    .take(*outputs as usize)
                    .map(|c| &mut c[..n])
                    .collect();
                op.run(&ins, &mut outs);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{parse, CompileOptions, Graph};

    fn graph(node: &str, options: &CompileOptions) -> Graph {
        let text = format!(
            "format = \"proctex/1\"\nseed = 3\n[nodes.n]\n{node}\n[outputs.out]\nnode = \"n\"\n"
        );
        Graph::compile_with(&parse(&text, None).expect("parses"), options).expect("compiles")
    }

    fn fused_count(p: &Program) -> usize {
        p.ops
            .iter()
            .filter(|op| matches!(op, Op::Fractal { fused: Some(_), .. }))
            .count()
    }

    /// The points of one block: a spread over several cells and octaves, negative
    /// coordinates, points far out, and non-finite ones.
    fn block() -> [Vec<f32>; 4] {
        let mut c: [Vec<f32>; 4] = Default::default();
        let mut h = 0x9e37_79b9_u32;
        for i in 0..BLOCK - 5 {
            for (a, v) in c.iter_mut().enumerate() {
                h = h
                    .wrapping_mul(0x2c1b_3c6d)
                    .wrapping_add(0x297a_2d39 + a as u32);
                let u = (h >> 8) as f32 / (1u32 << 24) as f32;
                v.push((u - 0.5) * if i % 7 == 0 { 2.0e4 } else { 9.0 });
            }
        }
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1.0e30, -0.0] {
            for v in &mut c {
                v.push(x);
            }
        }
        c
    }

    /// The result register's bits, the fused sums computed from their octave values
    /// (`octaves`) or by their fused kernels.
    fn result_bits(p: &Program, octaves: bool, widths: Option<&[f32]>) -> Vec<u32> {
        let [x, y, z, t] = block();
        let mut regs = vec![0.0; p.registers as usize * BLOCK];
        run_ops(
            &p.ops,
            Points::new(&x, &y, &z, &t),
            widths,
            octaves,
            &mut regs,
        );
        (0..p.channels())
            .flat_map(|c| reg(&regs, p.result.channel(c), x.len()).to_vec())
            .map(f32::to_bits)
            .collect()
    }

    #[test]
    fn fused_fractal_sums_equal_their_octaves_bit_for_bit() {
        let sources = [
            "{ type = \"perlin\", frequency = 2.5 }",
            "{ type = \"perlin\", variant = \"improved\", dimensions = 2 }",
            "{ type = \"perlin\", variant = \"improved\", permutation = \"reference\" }",
            "{ type = \"simplex\", dimensions = 2, frequency = 0.7 }",
            "{ type = \"simplex\", dimensions = 4 }",
            "{ type = \"value\", interpolation = \"catmull_rom\" }",
        ];
        let plain = CompileOptions::default();
        let mut checked = 0;
        for source in sources {
            for kind in ["fbm", "turbulence", "ridged", "hybrid"] {
                for extra in ["", "frequency = 1.7\nlacunarity = 2.3\ngain = 0.6\n"] {
                    let node = format!(
                        "type = \"fractal\"\nkind = \"{kind}\"\noctaves = 5\n{extra}source = {source}"
                    );
                    let g = graph(&node, &plain);
                    let p = &g.output(None).unwrap().program;
                    assert_eq!(fused_count(p), 1, "{node}: the sum is fused");
                    assert_eq!(
                        result_bits(p, false, None),
                        result_bits(p, true, None),
                        "{node}"
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 48);
        // The marble material's turbulence too.
        let g = graph("type = \"marble\"", &plain);
        let p = &g.output(None).unwrap().program;
        assert_eq!(fused_count(p), 1);
        assert_eq!(result_bits(p, false, None), result_bits(p, true, None));
    }

    #[test]
    fn fractal_sums_that_cannot_fuse_keep_their_octaves() {
        let plain = CompileOptions::default();
        // A source of more than one lattice noise, and one with no octave sum of its own.
        for source in [
            "{ type = \"add\", a = { type = \"perlin\" }, b = 0.5 }",
            "{ type = \"worley\" }",
        ] {
            let g = graph(
                &format!("type = \"fractal\"\noctaves = 4\nsource = {source}"),
                &plain,
            );
            assert_eq!(fused_count(&g.output(None).unwrap().program), 0, "{source}");
        }
        // A tileable compile fits each octave's period to its points.
        let tile = CompileOptions {
            tileable: true,
            ..CompileOptions::default()
        };
        let g = graph(
            "type = \"fractal\"\noctaves = 4\nsource = { type = \"perlin\", frequency = 4 }",
            &tile,
        );
        assert_eq!(fused_count(&g.output(None).unwrap().program), 0);
    }

    #[test]
    fn a_footprint_that_fades_an_octave_takes_the_octave_values() {
        let g = graph(
            "type = \"fractal\"\nkind = \"turbulence\"\noctaves = 6\nsource = { type = \"perlin\", frequency = 4 }",
            &CompileOptions::default(),
        );
        let p = &g.output(None).unwrap().program;
        assert_eq!(fused_count(p), 1);
        let point = result_bits(p, false, None);
        // The finest octave has 4·2⁵ = 128 cycles per unit: a footprint of 1/1024 keeps
        // every octave (0.125 cycles per footprint, weight 1), one of 1/256 fades it.
        let keep = [1.0 / 1024.0; BLOCK];
        assert_eq!(result_bits(p, false, Some(&keep)), point);
        let fade = [1.0 / 256.0; BLOCK];
        let faded = result_bits(p, false, Some(&fade));
        assert_eq!(faded, result_bits(p, true, Some(&fade)));
        assert_ne!(faded, point);
    }
}
