//! The simulation: a periodic grid of two species, seeded from a seed, stepped in
//! temporally blocked passes over bands of rows in parallel.

use proctex_fields::hash::{lattice, SplitMix};
use proctex_fields::perlin::Perlin;
use proctex_fields::Field;
use rayon::prelude::*;

use super::kernels::{BandJob, CellKernel, GsKernel, Planes, TuringKernel};
use super::{check, GrayScott, Model, RdError, RdTable, Turing, MAX_CELLS};

/// How the initial Gray-Scott state is seeded. The background is Pearson's `(u, v) = (1, 0)`;
/// seeded cells get `(1/2, 1/4)`; then every cell gets a uniform jitter of `±jitter`
/// (Pearson used ±1 %), clamped to `[0, 1]`. Everything derives from the seed, so the same
/// seed gives the same state.
#[derive(Clone, Debug, PartialEq)]
pub enum Seeding {
    /// `count` axis-aligned squares of side `size` at random positions (wrapping across the
    /// edges).
    Squares {
        /// Number of squares.
        count: usize,
        /// Side in cells.
        size: usize,
        /// Jitter amplitude.
        jitter: f32,
    },
    /// Cells where Perlin noise of the given frequency (cycles per cell) exceeds `threshold`.
    Noise {
        /// Noise frequency in cycles per cell.
        frequency: f32,
        /// Threshold on the noise value (about `[-1, 1]`).
        threshold: f32,
        /// Jitter amplitude.
        jitter: f32,
    },
}

impl Default for Seeding {
    /// Noise patches: frequency 1/16, threshold 0.25, jitter 0.01.
    fn default() -> Self {
        Seeding::Noise {
            frequency: 1.0 / 16.0,
            threshold: 0.25,
            jitter: 0.01,
        }
    }
}

/// A reaction-diffusion simulation on a periodic grid. Holds both time levels, so stepping
/// never allocates.
#[derive(Clone, Debug)]
pub struct Simulation {
    width: usize,
    height: usize,
    model: Model,
    u: Vec<f32>,
    v: Vec<f32>,
    nu: Vec<f32>,
    nv: Vec<f32>,
    /// Per-cell `β` for the Turing model (empty for Gray-Scott).
    beta: Vec<f32>,
    /// Ring buffers of the temporally blocked step, one per band.
    scratch: Vec<Vec<f32>>,
    steps: usize,
}

fn check_size(width: usize, height: usize) -> Result<usize, RdError> {
    let err = RdError::InvalidSize { width, height };
    if width < 3 || height < 3 {
        return Err(err);
    }
    match width.checked_mul(height) {
        Some(n) if n <= MAX_CELLS => Ok(n),
        _ => Err(err),
    }
}

fn jitter_value(seed: u32, x: usize, y: usize, species: u32) -> f32 {
    let h = lattice::<u32, 3>(seed, [x as u32, y as u32, species]);
    (h >> 8) as f32 * (2.0 / 16_777_216.0) - 1.0
}

impl Simulation {
    /// A simulation of `model` from explicit initial planes (row-major, `width · height` each).
    /// For the Turing model `β` is drawn per cell from `seed`.
    ///
    /// # Errors
    /// Invalid size, mismatched plane lengths, invalid parameters or an unstable step.
    pub fn from_state(
        width: usize,
        height: usize,
        model: Model,
        u: Vec<f32>,
        v: Vec<f32>,
        seed: u64,
    ) -> Result<Self, RdError> {
        let n = check_size(width, height)?;
        model.validate()?;
        for plane in [&u, &v] {
            if plane.len() != n {
                return Err(RdError::LengthMismatch {
                    expected: n,
                    found: plane.len(),
                });
            }
        }
        let beta = match model {
            Model::GrayScott(_) => Vec::new(),
            Model::Turing(t) => {
                let mut rng = SplitMix::new(seed ^ 0x7475_726b);
                (0..n)
                    .map(|_| t.beta + t.beta_spread * (2.0 * rng.next_f32() - 1.0))
                    .collect()
            }
        };
        Ok(Simulation {
            width,
            height,
            model,
            nu: vec![0.0; n],
            nv: vec![0.0; n],
            u,
            v,
            beta,
            scratch: Vec::new(),
            steps: 0,
        })
    }

    /// A Gray-Scott simulation seeded by `seeding` from `seed`.
    ///
    /// # Errors
    /// Invalid size, invalid parameters or an unstable step.
    pub fn gray_scott(
        width: usize,
        height: usize,
        model: GrayScott,
        seeding: &Seeding,
        seed: u64,
    ) -> Result<Self, RdError> {
        let n = check_size(width, height)?;
        model.validate()?;
        let mut mask = vec![false; n];
        let jitter = match *seeding {
            Seeding::Squares {
                count,
                size,
                jitter,
            } => {
                check("jitter", jitter, 0.0, 0.5)?;
                let mut rng = SplitMix::new(seed);
                let size = size.min(width).min(height);
                for _ in 0..count.min(n) {
                    let x0 = (rng.next_u64() % width as u64) as usize;
                    let y0 = (rng.next_u64() % height as u64) as usize;
                    for dy in 0..size {
                        for dx in 0..size {
                            mask[((y0 + dy) % height) * width + (x0 + dx) % width] = true;
                        }
                    }
                }
                jitter
            }
            Seeding::Noise {
                frequency,
                threshold,
                jitter,
            } => {
                check("jitter", jitter, 0.0, 0.5)?;
                check("frequency", frequency, 0.0, 1.0)?;
                check("threshold", threshold, -2.0, 2.0)?;
                let noise = Perlin::new((seed ^ (seed >> 32)) as u32, 2).with_frequency(frequency);
                for y in 0..height {
                    for x in 0..width {
                        mask[y * width + x] = noise.eval(x as f32, y as f32, 0.0, 0.0) > threshold;
                    }
                }
                jitter
            }
        };
        let s32 = (seed ^ (seed >> 32)) as u32 ^ 0x5eed;
        let mut u = vec![1.0; n];
        let mut v = vec![0.0; n];
        for y in 0..height {
            for x in 0..width {
                let i = y * width + x;
                let (u0, v0) = if mask[i] { (0.5, 0.25) } else { (1.0, 0.0) };
                u[i] = (u0 + jitter * jitter_value(s32, x, y, 0)).clamp(0.0, 1.0);
                v[i] = (v0 + jitter * jitter_value(s32, x, y, 1)).clamp(0.0, 1.0);
            }
        }
        Self::from_state(width, height, Model::GrayScott(model), u, v, seed)
    }

    /// Turk's Turing system from the homogeneous state `a = b = 4`, `β` drawn per cell from
    /// `seed`.
    ///
    /// # Errors
    /// Invalid size, invalid parameters or an unstable step.
    pub fn turing(width: usize, height: usize, model: Turing, seed: u64) -> Result<Self, RdError> {
        let n = check_size(width, height)?;
        Self::from_state(
            width,
            height,
            Model::Turing(model),
            vec![4.0; n],
            vec![4.0; n],
            seed,
        )
    }

    /// Grid width.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// Grid height.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// Steps taken so far.
    #[must_use]
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The model being integrated.
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Current first species (`u` or `a`), row-major.
    #[must_use]
    pub fn u(&self) -> &[f32] {
        &self.u
    }

    /// Current second species (`v` or `b`), row-major.
    #[must_use]
    pub fn v(&self) -> &[f32] {
        &self.v
    }

    /// A copy of the current state as a periodic table.
    #[must_use]
    pub fn table(&self) -> RdTable {
        RdTable {
            width: self.width,
            height: self.height,
            u: self.u.clone(),
            v: self.v.clone(),
        }
    }

    /// Consumes the simulation and returns its state as a periodic table.
    #[must_use]
    pub fn into_table(self) -> RdTable {
        RdTable {
            width: self.width,
            height: self.height,
            u: self.u,
            v: self.v,
        }
    }

    /// Advances `steps` time steps. `progress(done, total)` is called from the calling thread
    /// about a hundred times during the run, the last time with `done == total` (for a
    /// progress bar; not at all when `steps == 0`); the library itself never prints. The steps are taken [`STEPS_PER_PASS`] at a time (see
    /// [`Simulation::advance`]); the result is bit-identical to `steps` calls of
    /// [`Simulation::step`].
    pub fn run(&mut self, steps: usize, progress: &dyn Fn(usize, usize)) {
        let every = (steps / 100).max(1);
        let mut done = 0;
        let mut next_report = every.min(steps);
        while done < steps {
            let n = STEPS_PER_PASS
                .min(steps - done)
                .min(next_report - done)
                .max(1);
            self.advance(n);
            done += n;
            if done >= next_report || done == steps {
                progress(done, steps);
                next_report = (done + every).min(steps);
            }
        }
    }

    /// Advances one time step.
    pub fn step(&mut self) {
        self.advance(1);
    }

    /// Advances `n` time steps in one pass over the grid (temporal blocking): each band of
    /// rows streams its rows through `n` levels held in small ring buffers (three rows per
    /// level), recomputing `n − 1` halo rows at each band edge, so the grid is read and
    /// written once per `n` steps instead of once per step. Every cell of every level is
    /// computed by the same expression from the same inputs as [`Simulation::step`] would,
    /// so the bits do not depend on `n`, on the bands or on the thread count.
    pub fn advance(&mut self, n: usize) {
        if n == 0 {
            return;
        }
        match self.model {
            Model::GrayScott(g) => {
                let k = GsKernel::new(&g);
                self.advance_with(&k, n);
            }
            Model::Turing(t) => {
                let k = TuringKernel::new(&t);
                self.advance_with(&k, n);
            }
        }
        core::mem::swap(&mut self.u, &mut self.nu);
        core::mem::swap(&mut self.v, &mut self.nv);
        self.steps += n;
    }

    fn advance_with<K: CellKernel>(&mut self, k: &K, levels: usize) {
        let (w, h) = (self.width, self.height);
        // Bands of rows; a cell's value never depends on the band it falls in.
        let threads = rayon::current_num_threads().max(1);
        let band_rows = if w * h < 1 << 14 {
            h
        } else {
            h.div_ceil(threads * 4).max(8).min(h)
        };
        let bands = h.div_ceil(band_rows);
        // Scratch rings: (levels − 1) levels × 2 species × 3 rows per band, kept between
        // calls so stepping does not allocate once the sizes settle.
        let ring_len = (levels - 1) * 2 * 3 * w;
        if self.scratch.len() != bands {
            self.scratch.resize_with(bands, Vec::new);
        }
        for sc in &mut self.scratch {
            if sc.len() < ring_len {
                sc.resize(ring_len, 0.0);
            }
        }
        let src = Planes {
            u: &self.u,
            v: &self.v,
            aux: &self.beta,
            w,
            h,
        };
        let chunk = band_rows * w;
        self.nu
            .par_chunks_mut(chunk)
            .zip(self.nv.par_chunks_mut(chunk))
            .zip(self.scratch.par_iter_mut())
            .enumerate()
            .for_each(|(band, ((ou, ov), ring))| {
                let job = BandJob {
                    src: &src,
                    y0: band * band_rows,
                    levels,
                };
                job.dispatch(k, &mut ring[..ring_len], ou, ov);
            });
    }
}

/// Steps per pass of [`Simulation::run`] (temporal blocking depth): the rings of the three
/// intermediate levels of a 512-wide grid take 36 KiB, inside a core's L1 data cache.
pub const STEPS_PER_PASS: usize = 4;

/// Runs Gray-Scott `model` for `steps` steps on a `width × height` periodic grid seeded by
/// `seeding` from `seed`, and returns the final state as a seamless table (the one-call form
/// of [`Simulation::gray_scott`] and [`Simulation::run`]).
///
/// # Errors
/// As [`Simulation::gray_scott`].
pub fn gray_scott_table(
    width: usize,
    height: usize,
    model: GrayScott,
    seeding: &Seeding,
    seed: u64,
    steps: usize,
    progress: &dyn Fn(usize, usize),
) -> Result<RdTable, RdError> {
    let mut sim = Simulation::gray_scott(width, height, model, seeding, seed)?;
    sim.run(steps, progress);
    Ok(sim.into_table())
}

/// Runs Turk's Turing system for `steps` steps (see [`Simulation::turing`]) and returns the
/// final state as a seamless table.
///
/// # Errors
/// As [`Simulation::turing`].
pub fn turing_table(
    width: usize,
    height: usize,
    model: Turing,
    seed: u64,
    steps: usize,
    progress: &dyn Fn(usize, usize),
) -> Result<RdTable, RdError> {
    let mut sim = Simulation::turing(width, height, model, seed)?;
    sim.run(steps, progress);
    Ok(sim.into_table())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reaction_diffusion::GrayScottPreset;

    fn bits(p: &[f32]) -> Vec<u32> {
        p.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn blocked_passes_equal_single_steps_bit_for_bit() {
        // 131 × 140 has bands (≥ 2^14 cells) whose halos cross the wrap.
        for model in [
            Model::GrayScott(GrayScott::preset(GrayScottPreset::Labyrinth)),
            Model::Turing(Turing::default()),
        ] {
            let base = match model {
                Model::GrayScott(g) => {
                    Simulation::gray_scott(131, 140, g, &Seeding::default(), 3).unwrap()
                }
                Model::Turing(t) => Simulation::turing(131, 140, t, 3).unwrap(),
            };
            let mut single = base.clone();
            for _ in 0..12 {
                single.step();
            }
            for n in [2, 3, 4, 5] {
                let mut blocked = base.clone();
                let mut left = 12;
                while left > 0 {
                    let m = n.min(left);
                    blocked.advance(m);
                    left -= m;
                }
                assert_eq!(bits(single.u()), bits(blocked.u()), "{model:?} n = {n}");
                assert_eq!(bits(single.v()), bits(blocked.v()), "{model:?} n = {n}");
            }
        }
    }
}
