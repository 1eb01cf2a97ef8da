//! Caustics: sunlight refracted by an animated water surface, gathered on the pool floor
//! into a light map, then a ray-traced view through the surface (after Watt, "Light-water interaction using backward beam tracing", SIGGRAPH 1990, gathered forward into a light map).
//!
//! # Water surface
//! The pool is one `L × L` tile of a periodic ocean: the height field, the floor and the
//! light map all repeat with period `L` in x and z, so a ray that leaves the tile re-enters
//! on the other side and no light is lost at the edges. The height (y up, mean level 0) is
//!
//! ```text
//! h(x, z, t) = Σ_k a_k · sin(2π (m_k x + n_k z)/L − ω_k t + φ_k)          (travelling waves)
//!            + A · Σ_j N_j(T(x − v_j t, z))                                 (two drifting noises)
//! ```
//!
//! The waves have integer wave numbers `(m_k, n_k)` (so they tile) and the deep-water
//! dispersion `ω = √(g |k|)` with `|k| = 2π √(m² + n²)/L`, `g = 9.81` (J. Tessendorf,
//! "Simulating Ocean Water", SIGGRAPH course notes, 2001). Each noise `N_j` is fBm of the
//! seed-form 4D [`Perlin`](proctex_fields::perlin::Perlin) noise evaluated on the Clifford torus
//! `T(x, z) = ρ (cos 2πx/L, sin 2πx/L, cos 2πz/L, sin 2πz/L)`, `ρ = f L / 2π`: a flat
//! (isometric up to the factor `f`) embedding of the periodic tile, so the noise tiles
//! exactly with `f` lattice cells per unit length and keeps its statistics. The noise uses
//! the quintic weight (C2, Perlin 2002) rather than the 1985 cubic: caustics follow the
//! surface's *curvature*, and the cubic weight's second derivative jumps on every lattice
//! plane, which shows as straight bright lines in the light map. The two noises
//! (different seeds) drift with different velocities `v_j` along x and z, so the
//! pattern changes shape over time instead of only sliding. The height is tabulated on a
//! `G × G` periodic grid and read back as a bicubic B-spline with its exact gradient (see
//! [`WaterSurface`]).
//!
//! # Light rays
//! A distant light sends parallel rays of direction `d` (unit, `d_y < 0`). Ray `(i, j)` of an
//! `M × M` set crosses the mean plane at `p₀` (a regular grid, jittered in its stratum or
//! uniformly random, see [`RaySampling`]); its entry point on the surface solves
//! `x = p₀ + h(x)·d_xz/d_y` by one fixed-point step from `p₀` (exact for a vertical light;
//! the error is about `|d_xz/d_y|²·|∇h|·|h|`, far below a texel for the default waves). At the
//! entry point with unit normal `n ∝ (−∂h/∂x, 1, −∂h/∂z)`, `c₁ = −n·d`, `η = 1/1.33`, the
//! refracted direction is (vector form of Snell's law; A. Glassner, *An Introduction to Ray
//! Tracing*, 1989, §4.4; pbrt 4th ed., §9.3.2)
//!
//! ```text
//! t = η d + (η c₁ − √(1 − η² (1 − c₁²))) n
//! ```
//!
//! (no total internal reflection since `η < 1`). The ray meets the floor `y = −D` at
//! `p + s t`, `s = (h + D)/(−t_y)`. Every ray carries the same power and there is no Fresnel
//! term, so the flux entering the water is exactly the sum of the rays. (A ray that would
//! meet the surface from below — impossible for the default slopes — passes unrefracted,
//! so it is still counted.)
//!
//! # Light map
//! Each landing point is splatted bilinearly into an `R × R` periodic map with integer
//! weights: the fractional texel position is quantised to 16 bits, `w₁ = ⌊f·2¹⁶⌋`,
//! `w₀ = 2¹⁶ − w₁`, and the four products (which sum to exactly `2³²`) are added to `u64`
//! texels. Integer addition is associative, so the per-thread maps sum to the same bits in
//! any order and for any thread count, and the map's total is exactly `rays · 2³²`.
//! [`LightMap::irradiance`] divides by the flat-surface expectation `rays · 2³² / R²`, so a
//! flat surface gives 1 everywhere.
//!
//! # Final image
//! A pinhole camera above the pool looks down; each camera ray meets the water surface
//! (three fixed-point steps from the mean plane), splits by Schlick's Fresnel approximation
//! `F = F₀ + (1 − F₀)(1 − cos θ)⁵`, `F₀ = ((1 − 1.33)/(1 + 1.33))²` (C. Schlick, Computer
//! Graphics Forum 13(3), 1994) into a reflected sky colour and a refracted ray that lights the
//! floor texture by `ambient + sun · E(x, z)` (bilinear, periodic lookup of the light map) and
//! is attenuated by `exp(−σ · path length)` in the water (Beer–Lambert).
//!
//! ```
//! use proctex_render::caustics::{CausticsParams, WaterSurface, trace_light_map};
//! let mut p = CausticsParams::default();
//! p.map_size = 16;
//! p.rays_per_side = 64;
//! p.grid = 32;
//! let surface = WaterSurface::new(&p);
//! let map = trace_light_map(&surface, &p, None).unwrap();
//! assert_eq!(map.total_weight(), (64u128 * 64) << 32); // every ray lands in the map
//! ```

//!
//! The pipeline's parts: [`surface`] (the tabulated water), [`light_map`] (the light rays
//! and their gathering), [`view`] (the camera's view of the pool).

use proctex_tables::wrap::Wrap;

use crate::render::{mix64, Image, Progress};

pub mod light_map;
pub mod surface;
pub mod view;

pub use light_map::{refract, trace_light_map, LightMap};
pub use surface::WaterSurface;
pub use view::{render_caustics, CausticsView};

/// How the light rays are placed on the mean water plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RaySampling {
    /// A regular `M × M` grid at the stratum centres.
    Grid,
    /// One ray per stratum, jittered inside it by a hash of `(seed, i, j)`.
    Jittered,
    /// Every ray uniform over the tile, independently (hash of `(seed, i, j)`): the
    /// plain Monte-Carlo estimator, whose error falls as `1/√N`.
    Random,
}

/// A travelling sine wave `a · sin(2π (m x + n z)/L − ω t + φ)`, `ω = √(g |k|)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wave {
    /// Wave number along x (cycles per tile).
    pub m: i32,
    /// Wave number along z (cycles per tile).
    pub n: i32,
    /// Amplitude.
    pub amplitude: f32,
    /// Phase at `t = 0` (radians).
    pub phase: f32,
}

/// Parameters of the water, the light and the light map.
#[derive(Clone, Debug, PartialEq)]
pub struct CausticsParams {
    /// Light map resolution `R` (`R × R` texels over the tile). Default 512.
    pub map_size: usize,
    /// `M`: `M²` light rays. Default 3435 (11 799 225 rays).
    pub rays_per_side: usize,
    /// Ray placement. Default [`RaySampling::Jittered`].
    pub sampling: RaySampling,
    /// Height grid resolution `G`. Default 512.
    pub grid: usize,
    /// Tile side `L` (world units). Default 2.
    pub pool_size: f32,
    /// Water depth `D` below the mean level. Default 1.
    pub depth: f32,
    /// Index of refraction of water. Default 1.33.
    pub ior: f32,
    /// Direction of travel of the sunlight (normalised when used; `y < 0`).
    /// Default `(0.15, −1, 0.1)`.
    pub light_dir: [f32; 3],
    /// Time (seconds) of the animated surface.
    pub time: f32,
    /// Seed of the noise and of the ray jitter.
    pub seed: u32,
    /// Noise amplitude `A`. Default 0.012.
    pub noise_amplitude: f32,
    /// Noise lattice cells per unit length `f`. Default 2.
    pub noise_frequency: f32,
    /// fBm octaves of each noise. Default 3.
    pub octaves: usize,
    /// Drift velocities `(vx, vz)` of the two noises (units per second).
    pub drift: [[f32; 2]; 2],
    /// The travelling waves.
    pub waves: Vec<Wave>,
    /// Worker threads (0 = rayon's global pool).
    pub threads: usize,
}

impl Default for CausticsParams {
    fn default() -> Self {
        CausticsParams {
            map_size: 512,
            rays_per_side: 3435,
            sampling: RaySampling::Jittered,
            grid: 512,
            pool_size: 2.0,
            depth: 1.0,
            ior: 1.33,
            light_dir: [0.15, -1.0, 0.1],
            time: 0.0,
            seed: 7,
            noise_amplitude: 0.012,
            noise_frequency: 2.0,
            octaves: 3,
            drift: [[0.12, 0.05], [-0.07, 0.1]],
            waves: vec![
                Wave {
                    m: 3,
                    n: 1,
                    amplitude: 0.004,
                    phase: 0.0,
                },
                Wave {
                    m: -1,
                    n: 4,
                    amplitude: 0.003,
                    phase: 1.3,
                },
                Wave {
                    m: 5,
                    n: -3,
                    amplitude: 0.0015,
                    phase: 2.1,
                },
            ],
            threads: 0,
        }
    }
}

/// Why a caustics computation was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CausticsError {
    /// A parameter is out of range.
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The worker pool could not be created.
    ThreadPool(String),
}

impl core::fmt::Display for CausticsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CausticsError::BadParameter { name, message } => {
                write!(f, "caustics `{name}`: {message}")
            }
            CausticsError::ThreadPool(e) => write!(f, "cannot start worker threads: {e}"),
        }
    }
}

impl std::error::Error for CausticsError {}

pub(crate) fn bad(name: &'static str, message: impl Into<String>) -> CausticsError {
    CausticsError::BadParameter {
        name,
        message: message.into(),
    }
}

impl CausticsParams {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`CausticsError::BadParameter`] naming the first parameter out of range.
    pub fn validate(&self) -> Result<(), CausticsError> {
        if !(1..=8192).contains(&self.map_size) {
            return Err(bad(
                "map_size",
                format!("must lie in 1..=8192, got {}", self.map_size),
            ));
        }
        if !(1..=1 << 15).contains(&self.rays_per_side) {
            return Err(bad(
                "rays_per_side",
                format!(
                    "must lie in 1..=32768 (so no texel can overflow), got {}",
                    self.rays_per_side
                ),
            ));
        }
        if !(2..=8192).contains(&self.grid) {
            return Err(bad(
                "grid",
                format!("must lie in 2..=8192, got {}", self.grid),
            ));
        }
        let pos = |name, v: f32| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(name, format!("must be positive and finite, got {v}")))
            }
        };
        pos("pool_size", self.pool_size)?;
        pos("depth", self.depth)?;
        if !(self.ior.is_finite() && self.ior >= 1.0) {
            return Err(bad("ior", format!("must be ≥ 1, got {}", self.ior)));
        }
        let d = self.light_dir;
        if !(d.iter().all(|v| v.is_finite()) && d[1] < 0.0) {
            return Err(bad(
                "light_dir",
                "must be finite and point downwards (y < 0)",
            ));
        }
        if !self.time.is_finite()
            || !self.noise_amplitude.is_finite()
            || !self.noise_frequency.is_finite()
        {
            return Err(bad(
                "time",
                "time, noise_amplitude and noise_frequency must be finite",
            ));
        }
        if self.octaves > 16 {
            return Err(bad("octaves", format!("at most 16, got {}", self.octaves)));
        }
        Ok(())
    }

    pub(crate) fn unit_light(&self) -> [f32; 3] {
        let [x, y, z] = self.light_dir;
        let l = (x * x + y * y + z * z).sqrt();
        [x / l, y / l, z / l]
    }
}

/// Two numbers in `[0, 1)` from a hash of `(seed, i, j, k)`: one SplitMix64 finaliser of the
/// packed indices, keyed by a mix of the seed and the stream `k`.
#[inline(always)]
pub(crate) fn unit_hash(seed: u32, i: usize, j: usize, k: u64) -> (f32, f32) {
    let key = mix64(u64::from(seed) << 8 ^ k);
    let h = mix64(key ^ ((i as u64) << 32 | (j as u64 & 0xffff_ffff)));
    (
        (h >> 40) as f32 / 16_777_216.0,
        ((h >> 8) & 0xff_ffff) as f32 / 16_777_216.0,
    )
}

/// The cell of a periodic coordinate `u` (in cells) on `n` cells: the indices of the cell
/// and of its successor, each brought into `0..n` by [`Wrap::Repeat`], and the fraction
/// `u − ⌊u⌋` in `[0, 1]`. A non-finite `u` reads cell 0.
#[inline(always)]
pub(crate) fn periodic_cell(u: f32, n: usize) -> (usize, usize, f32) {
    let u = if u.is_finite() { u } else { 0.0 };
    let c = u.floor();
    let i = c as i64;
    (
        Wrap::Repeat.index(i, n),
        Wrap::Repeat.index(i + 1, n),
        (u - c).clamp(0.0, 1.0),
    )
}

/// The whole pipeline: surface at `p.time`, light map, final view.
///
/// # Errors
/// As [`trace_light_map`] and [`render_caustics`].
pub fn caustics(
    p: &CausticsParams,
    view: &CausticsView,
    progress: Option<Progress<'_>>,
) -> Result<(LightMap, Image), CausticsError> {
    p.validate()?;
    let surface = WaterSurface::new(p);
    let map = trace_light_map(&surface, p, progress)?;
    let img = render_caustics(&surface, &map, p, view)?;
    Ok((map, img))
}
