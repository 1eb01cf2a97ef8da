//! A simulation state read out as a periodic table, and that table as a field.

use proctex_fields::Field;
use proctex_tables::wrap::Wrap;

/// A finished (or in-progress) simulation state read out as a periodic table: row-major,
/// row `y` holds cells `y·width .. (y+1)·width`, row 0 at the low-`t` (bottom) edge of
/// [`RdTable::sample`] — the tables layer's texel `(i, j)` with `j` from the bottom; an
/// image written top row first shows row `height − 1` at its top. For Gray-Scott `u`, `v` are the two
/// concentrations; for the Turing system they are `a` and `b`.
#[derive(Clone, Debug, PartialEq)]
pub struct RdTable {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// First species, row-major.
    pub u: Vec<f32>,
    /// Second species, row-major.
    pub v: Vec<f32>,
}

/// One of the two species of an [`RdTable`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Species {
    /// The first species (`u`, or Turk's `a`).
    U,
    /// The second species (`v`, or Turk's `b`): the one that draws the spots and stripes.
    V,
}

impl RdTable {
    /// The plane of `species`.
    #[must_use]
    pub fn plane(&self, species: Species) -> &[f32] {
        match species {
            Species::U => &self.u,
            Species::V => &self.v,
        }
    }

    /// Value of `species` at cell `(x, y)`, wrapping both coordinates (the table is
    /// periodic). A table whose planes are shorter than `width · height` (built by hand)
    /// reads 0 outside them.
    #[must_use]
    pub fn wrapped(&self, species: Species, x: i64, y: i64) -> f32 {
        if self.width == 0 || self.height == 0 {
            return 0.0;
        }
        let xw = Wrap::Repeat.index(x, self.width);
        let yw = Wrap::Repeat.index(y, self.height);
        self.plane(species)
            .get(yw * self.width + xw)
            .copied()
            .unwrap_or(0.0)
    }

    /// One species as a one-channel [`proctex_tables::Table`], so the tables layer can
    /// mip-map, sample (use a repeat wrap mode: the table is periodic) or write it. Cell
    /// `(i, j)` becomes texel `(i, j)` — `j` counted from the bottom in both, so the
    /// [`sample`](Self::sample) coordinates `(s, t)` are the table's `(u, v)`.
    ///
    /// # Errors
    /// [`proctex_tables::TableError`] for an empty table.
    pub fn to_table(
        &self,
        species: Species,
    ) -> Result<proctex_tables::Table, proctex_tables::TableError> {
        proctex_tables::Table::from_texels(self.width, self.height, 1, |i, j, texel| {
            texel[0] = self.wrapped(species, i as i64, j as i64);
        })
    }

    /// Bilinear, periodic sample of `species` at texture coordinates `(s, t)`: the table
    /// covers `[0, 1)²` and repeats, cell `(i, j)` has its centre at
    /// `((i + ½)/width, (j + ½)/height)`, row 0 at the low `t` edge. Seamless because the
    /// interpolation wraps across the edges exactly as the simulation's Laplacian did.
    #[must_use]
    pub fn sample(&self, species: Species, s: f32, t: f32) -> f32 {
        if !(s.is_finite() && t.is_finite()) {
            return f32::NAN;
        }
        let x = f64::from(s) * self.width as f64 - 0.5;
        let y = f64::from(t) * self.height as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
        // Reduce first so huge coordinates stay exact in i64.
        let xi = x0.rem_euclid(self.width.max(1) as f64) as i64;
        let yi = y0.rem_euclid(self.height.max(1) as f64) as i64;
        let v = |dx: i64, dy: i64| self.wrapped(species, xi + dx, yi + dy);
        let top = v(0, 0) + (v(1, 0) - v(0, 0)) * fx;
        let bottom = v(0, 1) + (v(1, 1) - v(0, 1)) * fx;
        top + (bottom - top) * fy
    }
}

/// A finished table as a [`Field`]:
/// `f(x, y, z, t) = scale · table.sample(species, frequency · x, frequency · y)`, periodic
/// with period `1 / frequency` in x and y (z and t are ignored).
///
/// ```
/// use std::sync::Arc;
/// use proctex_fields::Field;
/// use proctex_textures::reaction_diffusion::{RdSampler, RdTable, Species};
/// let table = RdTable { width: 2, height: 2, u: vec![0.0; 4], v: vec![0.0, 1.0, 1.0, 0.0] };
/// let f = RdSampler { table: Arc::new(table), species: Species::V, scale: 1.0, frequency: 1.0 };
/// assert_eq!(f.eval(0.75, 0.25, 0.0, 0.0), 1.0); // the centre of cell (1, 0)
/// assert_eq!(f.eval(1.75, -0.75, 0.0, 0.0), 1.0); // the same point one period away
/// ```
#[derive(Clone, Debug)]
pub struct RdSampler {
    /// The table.
    pub table: std::sync::Arc<RdTable>,
    /// Which plane to read.
    pub species: Species,
    /// Factor applied to the value.
    pub scale: f32,
    /// Table repeats per unit length.
    pub frequency: f32,
}

impl Field for RdSampler {
    fn eval_block(&self, p: proctex_fields::Points<'_>, out: &mut [f32]) {
        for (i, o) in out.iter_mut().enumerate().take(p.len()) {
            let (s, t) = (self.frequency * p.x[i], self.frequency * p.y[i]);
            *o = self.scale * self.table.sample(self.species, s, t);
        }
    }
}
