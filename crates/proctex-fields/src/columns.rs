//! Vectors across a few cells of a grid row.
//!
//! The lanes of a vector of neighbouring points mostly share one lattice cell, and the
//! table-driven noises then read their tables once and broadcast the entries. Along a row
//! of a grid whose cells hold fewer points than a vector has lanes (the high octaves of a
//! fractal sum, a fine lattice) the lanes share their cells on every axis but x and spread
//! over a few consecutive x cells, the *columns*. [`Columns`] finds such vectors; a kernel
//! then computes each column's corner entries once, on scalars, and each lane takes its own
//! column's ([`Columns::pick`]) — in place of the lane-wise table reads (a scalar load per
//! lane, table and corner). The entries are those the lane-wise path reads, so the bits are
//! the same.

use crate::lane::{Mask, Real, Uint};
use crate::tiling::Period;

/// Up to this many columns [`Columns::pick`] takes each lane's entries by selects (one per
/// column and entry); beyond it, where a 16-entry table read is one register permute
/// ([`Real::TABLE16`]), by table reads.
const SELECTS: u32 = 4;

/// The columns of a vector: its lanes share their cells on every axis but x, and their x
/// cells lie fewer than `LANES` (and 16) cells at or right of lane 0's.
pub(crate) struct Columns<R: Real, const D: usize> {
    /// Each lane's x cell minus lane 0's (`0..=last`).
    index: R::U,
    /// The largest column index of the lanes.
    last: u32,
    /// Lane 0's x cell.
    x0: u32,
    /// The shared cells `[lower, upper]` of the other axes (entry 0 unused).
    rest: [[u32; 2]; D],
}

impl<R: Real, const D: usize> Columns<R, D> {
    /// The columns of the cells `cell` (`[lower, upper]` per axis, lanes wrapped by the
    /// period), or `None` where the lanes do not lie so, there is one lane, or more than
    /// three axes (a cell of up to eight corners, what the callers' entries hold).
    #[inline(always)]
    pub(crate) fn of(cell: &[[R::U; 2]; D]) -> Option<Self> {
        if R::LANES == 1 || D > 3 {
            return None;
        }
        let mut rest = [[0u32; 2]; D];
        for a in 1..D {
            if !cell[a][0].is_uniform() {
                return None;
            }
            rest[a] = [cell[a][0].lane(0), cell[a][1].lane(0)];
        }
        let x0 = cell[0][0].lane(0);
        let index = cell[0][0].wsub(R::U::splat(x0));
        // 8 or 16: a power of two.
        let bound = R::LANES.min(16) as u32;
        if (!(index & R::U::splat(!(bound - 1))).eq(R::U::splat(0))).any() {
            return None;
        }
        let last = (0..R::LANES).fold(0, |m, i| m.max(index.lane(i)));
        Some(Columns {
            index,
            last,
            x0,
            rest,
        })
    }

    /// The cells `[lower, upper]` per axis of column `j`: a lane's x cells are
    /// `[wrap(c), wrap(c + 1)]`, and `wrap(c) + 1 ≡ c + 1` on the period.
    #[inline(always)]
    pub(crate) fn cells(&self, j: u32, period: &Period) -> [[u32; 2]; D] {
        let mut c = self.rest;
        let lower = self.x0.wrapping_add(j);
        c[0] = [lower, period.step(0, lower, 1)];
        c
    }

    /// Each lane's entries `entries(cells of its column)[k]`, the entries computed once per
    /// column ([`Columns::cells`]): by selects over a few columns, by 16-entry table reads
    /// over more where those are one register permute, else by selects too.
    #[inline(always)]
    pub(crate) fn pick<const N: usize>(
        &self,
        period: &Period,
        mut entries: impl FnMut([[u32; 2]; D]) -> [f32; N],
    ) -> [R; N] {
        if R::TABLE16 && self.last >= SELECTS {
            let mut table = [[0.0f32; 16]; N];
            for j in 0..=self.last {
                let e = entries(self.cells(j, period));
                for (t, e) in table.iter_mut().zip(e) {
                    t[j as usize] = e;
                }
            }
            let mut out = [R::zero(); N];
            for (o, t) in out.iter_mut().zip(&table) {
                *o = R::lookup16(t, self.index);
            }
            return out;
        }
        // Loops, not `array::map`: a library function is compiled without the level's
        // instruction set, and the lane operations it calls would stay calls.
        let mut out = [R::zero(); N];
        for (o, e) in out.iter_mut().zip(entries(self.cells(0, period))) {
            *o = R::splat(e);
        }
        for j in 1..=self.last {
            let here = self.index.eq(R::U::splat(j));
            let e = entries(self.cells(j, period));
            for (o, e) in out.iter_mut().zip(e) {
                *o = R::select(here, R::splat(e), *o);
            }
        }
        out
    }
}
