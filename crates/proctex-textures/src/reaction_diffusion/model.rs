//! The two reactions — Gray-Scott and Turk's form of Turing's system — their parameters,
//! their validation against the stability bound, and the axis scales of the diffusion.

use super::{check, check_step, stable_step, GrayScottPreset, RdError};

/// Axis scale factors of the diffusion: the Laplacian becomes `αx ∂²/∂x² + αy ∂²/∂y²`.
/// `(1, 1)` is isotropic; `αx > αy` spreads the morphogens faster along x, which stretches
/// spots along x and turns stripes parallel to x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anisotropy {
    /// Scale along x (columns).
    pub x: f32,
    /// Scale along y (rows).
    pub y: f32,
}

impl Default for Anisotropy {
    fn default() -> Self {
        Anisotropy { x: 1.0, y: 1.0 }
    }
}

impl Anisotropy {
    /// Isotropic diffusion.
    pub const ISOTROPIC: Anisotropy = Anisotropy { x: 1.0, y: 1.0 };

    fn validate(self) -> Result<(), RdError> {
        check("anisotropy.x", self.x, 0.0, 16.0)?;
        check("anisotropy.y", self.y, 0.0, 16.0)?;
        if self.x + self.y > 0.0 {
            Ok(())
        } else {
            Err(RdError::InvalidParameter {
                name: "anisotropy.x + anisotropy.y",
                value: 0.0,
                min: f32::MIN_POSITIVE,
                max: 32.0,
            })
        }
    }
}

/// Gray-Scott parameters (see the module documentation for the equations and the bound).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrayScott {
    /// Feed rate `F` (range `[0, 1]`).
    pub feed: f32,
    /// Kill rate `k` (range `[0, 1]`).
    pub kill: f32,
    /// Diffusion rate of `u` in cells² per unit time.
    pub du: f32,
    /// Diffusion rate of `v` in cells² per unit time.
    pub dv: f32,
    /// Time step.
    pub dt: f32,
    /// Axis scales of the diffusion.
    pub anisotropy: Anisotropy,
}

impl GrayScott {
    /// Pearson's `Du = 2·10⁻⁵` in grid units of his 256-cell, 2.5-wide square.
    pub const PEARSON_DU: f32 = 0.209_715_2;
    /// Pearson's `Dv = 10⁻⁵` in the same units.
    pub const PEARSON_DV: f32 = 0.104_857_6;

    /// Pearson's diffusion rates and `dt = 1` with the given feed and kill rates.
    #[must_use]
    pub fn pearson(feed: f32, kill: f32) -> Self {
        GrayScott {
            feed,
            kill,
            du: Self::PEARSON_DU,
            dv: Self::PEARSON_DV,
            dt: 1.0,
            anisotropy: Anisotropy::ISOTROPIC,
        }
    }

    /// A named parameter set.
    #[must_use]
    pub fn preset(p: GrayScottPreset) -> Self {
        let (f, k) = p.feed_kill();
        Self::pearson(f, k)
    }

    /// The same parameters with anisotropic diffusion.
    #[must_use]
    pub fn with_anisotropy(mut self, a: Anisotropy) -> Self {
        self.anisotropy = a;
        self
    }

    /// The same parameters with another time step.
    #[must_use]
    pub fn with_dt(mut self, dt: f32) -> Self {
        self.dt = dt;
        self
    }

    /// The largest stable time step: `min(1/(2Du(αx+αy) + F), 1/(2Dv(αx+αy) + F + k))`.
    #[must_use]
    pub fn max_stable_dt(&self) -> f32 {
        stable_step(self.du, self.anisotropy, self.feed).min(stable_step(
            self.dv,
            self.anisotropy,
            self.feed + self.kill,
        ))
    }

    /// Checks every range and the stability bound.
    ///
    /// # Errors
    /// [`RdError::InvalidParameter`] for a value out of range, [`RdError::UnstableStep`] when
    /// `dt` exceeds the bound.
    pub fn validate(&self) -> Result<(), RdError> {
        check("feed", self.feed, 0.0, 1.0)?;
        check("kill", self.kill, 0.0, 1.0)?;
        check("du", self.du, 0.0, 1e6)?;
        check("dv", self.dv, 0.0, 1e6)?;
        check("dt", self.dt, f32::MIN_POSITIVE, 1e6)?;
        self.anisotropy.validate()?;
        check_step("u", self.dt, self.du, self.anisotropy, self.feed)?;
        check_step(
            "v",
            self.dt,
            self.dv,
            self.anisotropy,
            self.feed + self.kill,
        )
    }
}

/// Parameters of Turk's (1991) form of Turing's two-morphogen system (see the module
/// documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turing {
    /// Reaction rate `s`: smaller values give larger spots.
    pub s: f32,
    /// Diffusion rate of `a`.
    pub da: f32,
    /// Diffusion rate of `b`.
    pub db: f32,
    /// Mean of the per-cell `β` (Turk: 12).
    pub beta: f32,
    /// Half-width of the uniform random spread of `β` (Turk: 0.1).
    pub beta_spread: f32,
    /// Time step (Turk's discrete form is `dt = 1`).
    pub dt: f32,
    /// Axis scales of the diffusion.
    pub anisotropy: Anisotropy,
}

impl Default for Turing {
    /// Turk's spot system at half his diffusion rates: `Da = 1/8`, `Db = 1/32` (his 4:1
    /// ratio), `s = 1/64`, `β = 12 ± 0.1`, `dt = 1`. Turk's own `Da = 1/4` is the
    /// reaction-free bound `1/(4 Da)` exactly; with the reaction's decay `4s` of `a` counted it
    /// is refused (and, run anyway, it diverges).
    fn default() -> Self {
        Turing {
            s: 1.0 / 64.0,
            da: 0.125,
            db: 0.031_25,
            beta: 12.0,
            beta_spread: 0.1,
            dt: 1.0,
            anisotropy: Anisotropy::ISOTROPIC,
        }
    }
}

impl Turing {
    /// The same parameters with anisotropic diffusion.
    #[must_use]
    pub fn with_anisotropy(mut self, a: Anisotropy) -> Self {
        self.anisotropy = a;
        self
    }

    /// The largest stable time step: `min(1/(2Da(αx+αy) + 4s), 1/(2Db(αx+αy) + s))`, with
    /// the decay rates of the reaction linearised at the homogeneous state `a = b = 4`
    /// (`∂/∂a s(16 − ab) = −s b = −4s`; `b`'s own decay is `−s b`).
    #[must_use]
    pub fn max_stable_dt(&self) -> f32 {
        stable_step(self.da, self.anisotropy, 4.0 * self.s).min(stable_step(
            self.db,
            self.anisotropy,
            self.s,
        ))
    }

    /// Checks every range and the stability bound.
    ///
    /// # Errors
    /// [`RdError::InvalidParameter`] for a value out of range, [`RdError::UnstableStep`] when
    /// `dt` exceeds the bound.
    pub fn validate(&self) -> Result<(), RdError> {
        check("s", self.s, 0.0, 10.0)?;
        check("da", self.da, 0.0, 1e6)?;
        check("db", self.db, 0.0, 1e6)?;
        check("beta", self.beta, 0.0, 1e3)?;
        check("beta_spread", self.beta_spread, 0.0, 1e3)?;
        check("dt", self.dt, f32::MIN_POSITIVE, 1e6)?;
        self.anisotropy.validate()?;
        check_step("a", self.dt, self.da, self.anisotropy, 4.0 * self.s)?;
        check_step("b", self.dt, self.db, self.anisotropy, self.s)
    }
}

/// Which reaction the simulation integrates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Model {
    /// Gray-Scott.
    GrayScott(GrayScott),
    /// Turing spots in Turk's form.
    Turing(Turing),
}

impl Model {
    /// Checks the parameters and the stability bound.
    ///
    /// # Errors
    /// See [`GrayScott::validate`] and [`Turing::validate`].
    pub fn validate(&self) -> Result<(), RdError> {
        match self {
            Model::GrayScott(g) => g.validate(),
            Model::Turing(t) => t.validate(),
        }
    }
}
