//! The evaluator: a compiled graph is a straight-line program of block operations.
//!
//! Every node becomes one or more [`Op`]s that read and write *registers*: scalar slices of
//! [`BLOCK`] floats in a per-thread scratch buffer. Points are four registers (x, y, z, t);
//! a colour is three consecutive registers. Registers 0 to 3 are the block's input points,
//! read in place from the caller's slices (never copied into the scratch buffer).
//! Registers are assigned once (static single assignment), so every operation writes
//! registers numbered above all that it reads; that is what lets [`Program::run`] borrow
//! sources and destination without copying.
//!
//! The program runs node by node over a whole block — no per-sample dynamic dispatch, no
//! allocation in the loop — and each field op runs its lane kernel over the block.

use std::sync::Arc;

use proctex_fields::fractal::{FractalKind, FractalState, Octave};
use proctex_fields::{Field, Points};
use proctex_textures::color_ramp::ColorRamp;

/// Points per block (the register length).
pub const BLOCK: usize = 256;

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
        /// Destination scalar register.
        dst: u32,
    },
    /// A colour ramp.
    Ramp {
        /// Scalar input.
        src: u32,
        /// Colour destination.
        dst: ValReg,
        /// The ramp.
        ramp: Arc<ColorRamp>,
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

/// Per-thread scratch registers for [`Program::run`].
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
    area: &'a [f32],
}

impl<'a> Sources<'a> {
    fn reg(self, r: u32, n: usize) -> &'a [f32] {
        match r {
            0 => self.input.x,
            1 => self.input.y,
            2 => self.input.z,
            3 => self.input.t,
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

    /// Number of operations.
    #[must_use]
    pub fn len(&self) -> usize {
        self.ops.len()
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

    /// Evaluates a block of any length into `out`, `channels()` interleaved values per point.
    pub fn eval_block(&self, p: Points<'_>, scratch: &mut Scratch, out: &mut [f32]) {
        let c = self.channels();
        assert_eq!(
            out.len(),
            p.len() * c,
            "output length differs from points × channels"
        );
        if scratch.regs.len() < self.registers as usize * BLOCK {
            *scratch = self.scratch();
        }
        let mut start = 0;
        while start < p.len() {
            let n = (p.len() - start).min(BLOCK);
            let sub = Points::new(
                &p.x[start..start + n],
                &p.y[start..start + n],
                &p.z[start..start + n],
                &p.t[start..start + n],
            );
            self.run(sub, &mut scratch.regs);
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

    fn run(&self, p: Points<'_>, regs: &mut [f32]) {
        let n = p.len();
        for op in &self.ops {
            // Every op writes registers above all it reads (SSA order), so split there.
            let first_dst = match op {
                Op::Affine { dst, .. } | Op::ScaleShift { dst, .. } | Op::Displace { dst, .. } => {
                    dst.0
                }
                Op::Field { dst, .. } | Op::Fractal { dst, .. } | Op::Custom { dst, .. } => *dst,
                Op::Const { dst, .. }
                | Op::Map { dst, .. }
                | Op::Zip { dst, .. }
                | Op::Mix { dst, .. }
                | Op::Ramp { dst, .. } => dst.base,
            };
            let (area, dst) = regs.split_at_mut(first_dst as usize * BLOCK);
            let src = Sources { input: p, area };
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
                Op::Field { pts: q, field, .. } => {
                    field.0.eval_block(src.pts(*q, n), &mut dst[d(0)])
                }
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
                    values,
                    octaves,
                    kind,
                    ..
                } => {
                    let mut states = [FractalState::<f32>::new(); BLOCK];
                    for (r, oct) in values.iter().zip(octaves) {
                        let v = src.reg(*r, n);
                        for (st, &x) in states.iter_mut().zip(v) {
                            st.step(*kind, oct, x);
                        }
                    }
                    for (o, st) in dst[d(0)].iter_mut().zip(states) {
                        *o = st.finish();
                    }
                }
                Op::Ramp { src: a, ramp, .. } => {
                    let x = src.reg(*a, n);
                    let (r, rest) = dst.split_at_mut(BLOCK);
                    let (g, b) = rest.split_at_mut(BLOCK);
                    ramp.eval_block(x, [&mut r[..n], &mut g[..n], &mut b[..n]]);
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
}
