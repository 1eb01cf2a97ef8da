//! The camera's view of the pool: rays refracted through the surface onto the floor lit by
//! the light map, with Fresnel reflection of the sky and absorption in the water.

use proctex_textures::vector::{cross, dot, normalize_or_self, sub};
use rayon::prelude::*;

use super::{bad, refract, unit_hash, CausticsError, CausticsParams, LightMap, WaterSurface};
use crate::render::{with_threads, Image};

/// The view of the pool for [`render_caustics`].
#[derive(Clone, Debug, PartialEq)]
pub struct CausticsView {
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// `n` for `n²` stratified samples per pixel.
    pub samples_per_axis: usize,
    /// Camera height above the mean water level. Default 2.2.
    pub camera_height: f32,
    /// Horizontal offset of the camera from the tile centre along +z (a slight oblique
    /// view). Default 0.6.
    pub camera_offset: f32,
    /// Vertical field of view (degrees). Default 55.
    pub fov_deg: f32,
    /// Sun colour (linear RGB) multiplying the light map. Default `(0.8, 0.78, 0.72)`.
    pub sun: [f32; 3],
    /// Ambient light on the floor. Default `(0.12, 0.16, 0.2)`.
    pub ambient: [f32; 3],
    /// Sky colour seen in reflections. Default `(0.55, 0.7, 0.9)`.
    pub sky: [f32; 3],
    /// Absorption coefficient `σ` of the water per unit length. Default `(0.45, 0.12, 0.08)`.
    pub absorption: [f32; 3],
    /// Floor tiles per tile side. Default 8.
    pub floor_tiles: usize,
}

impl Default for CausticsView {
    fn default() -> Self {
        CausticsView {
            width: 512,
            height: 512,
            samples_per_axis: 2,
            camera_height: 2.2,
            camera_offset: 0.6,
            fov_deg: 55.0,
            sun: [0.8, 0.78, 0.72],
            ambient: [0.12, 0.16, 0.2],
            sky: [0.55, 0.7, 0.9],
            absorption: [0.45, 0.12, 0.08],
            floor_tiles: 8,
        }
    }
}

/// Floor albedo: square tiles with grout lines of 6% of a tile.
fn floor_albedo(x: f32, z: f32, l: f32, tiles: usize) -> [f32; 3] {
    let t = tiles.max(1) as f32 / l;
    let (u, v) = (x * t, z * t);
    let (fu, fv) = (u - u.floor(), v - v.floor());
    let grout = |f: f32| !(0.03..0.97).contains(&f);
    if grout(fu) || grout(fv) {
        [0.35, 0.38, 0.4]
    } else {
        // A faint per-tile shade from a hash of the tile.
        let (a, _) = unit_hash(3, u.floor() as i64 as usize, v.floor() as i64 as usize, 9);
        let k = 0.9 + 0.1 * a;
        [0.62 * k, 0.8 * k, 0.85 * k]
    }
}

/// Ray-traces the view of the pool: the camera looks down through the refracting surface at
/// the floor lit by `map`. Output: linear RGB, top row first (coverage 1 everywhere).
///
/// # Errors
/// [`CausticsError`] for a bad parameter or view size, or when the worker pool cannot start.
pub fn render_caustics(
    surface: &WaterSurface,
    map: &LightMap,
    p: &CausticsParams,
    view: &CausticsView,
) -> Result<Image, CausticsError> {
    p.validate()?;
    let (w, h) = (view.width, view.height);
    if w == 0 || h == 0 || w.saturating_mul(h) > 1 << 26 {
        return Err(bad("width", format!("image size {w} × {h} is not allowed")));
    }
    if !(1..=64).contains(&view.samples_per_axis) {
        return Err(bad(
            "samples_per_axis",
            format!("must lie in 1..=64, got {}", view.samples_per_axis),
        ));
    }
    let l = p.pool_size;
    let eta = 1.0 / p.ior;
    let r0 = (1.0 - p.ior) / (1.0 + p.ior);
    let f0 = r0 * r0;
    let eye = [0.5 * l, view.camera_height, 0.5 * l + view.camera_offset];
    let target = [0.5 * l, -p.depth, 0.5 * l];
    let fwd = normalize_or_self(sub(target, eye));
    let right =
        normalize_or_self(cross(fwd, [0.0, 1.0, 0.0]).map(|v| if v.is_nan() { 0.0 } else { v }));
    let right = if dot(right, right) > 0.0 {
        right
    } else {
        [1.0, 0.0, 0.0]
    };
    let up = cross(right, fwd);
    let tan = libm::tanf(view.fov_deg.to_radians() * 0.5);
    let aspect = w as f32 / h as f32;
    let n = view.samples_per_axis;
    let shade = |d: [f32; 3]| -> [f32; 3] {
        if d[1].is_nan() || d[1] >= 0.0 {
            return view.sky;
        }
        // Surface hit: s with eye_y + s d_y = h(x(s), z(s)), from the mean plane.
        let mut s = -eye[1] / d[1];
        for _ in 0..3 {
            let hh = surface.height(eye[0] + s * d[0], eye[2] + s * d[2]);
            s = (hh - eye[1]) / d[1];
        }
        let px = eye[0] + s * d[0];
        let pz = eye[2] + s * d[2];
        let [hh, hx, hz] = surface.sample(px, pz);
        let nn = normalize_or_self([-hx, 1.0, -hz]);
        let cos = (-dot(d, nn)).clamp(0.0, 1.0);
        // Schlick's (1 − cos)⁵ by products (x·x⁴), plain IEEE operations.
        let x = 1.0 - cos;
        let x2 = x * x;
        let fresnel = f0 + (1.0 - f0) * (x * (x2 * x2));
        let t = refract(d, nn, eta).filter(|t| t[1] < -1e-4).unwrap_or(d);
        let sd = (hh + p.depth) / -t[1];
        let fx = px + sd * t[0];
        let fz = pz + sd * t[2];
        let e = map.sample(fx, fz, l);
        let alb = floor_albedo(fx, fz, l, view.floor_tiles);
        // Path in water: down to the floor (the light's own path is inside the map).
        core::array::from_fn(|k| {
            let floor = alb[k] * (view.ambient[k] + view.sun[k] * e);
            let trans = libm::expf(-view.absorption[k] * sd);
            fresnel * view.sky[k] + (1.0 - fresnel) * trans * floor
        })
    };
    let work = || -> Vec<f32> {
        (0..h)
            .into_par_iter()
            .flat_map_iter(|y| {
                let mut row = Vec::with_capacity(3 * w);
                for x in 0..w {
                    let mut acc = [0.0f32; 3];
                    for sy in 0..n {
                        for sx in 0..n {
                            let (jx, jy) = if n == 1 {
                                (0.5, 0.5)
                            } else {
                                unit_hash(p.seed, x, y, (sy * n + sx) as u64 + 100)
                            };
                            let fxp = x as f32 + (sx as f32 + jx) / n as f32;
                            let fyp = y as f32 + (sy as f32 + jy) / n as f32;
                            let nx = (2.0 * fxp / w as f32 - 1.0) * tan * aspect;
                            let ny = (1.0 - 2.0 * fyp / h as f32) * tan;
                            let d = normalize_or_self(core::array::from_fn(|k| {
                                fwd[k] + nx * right[k] + ny * up[k]
                            }));
                            let c = shade(d);
                            for k in 0..3 {
                                acc[k] += c[k];
                            }
                        }
                    }
                    let inv = 1.0 / (n * n) as f32;
                    row.extend(acc.map(|v| v * inv));
                }
                row
            })
            .collect()
    };
    let rgb = with_threads(p.threads, work).map_err(CausticsError::ThreadPool)?;
    Ok(Image {
        width: w,
        height: h,
        rgb,
        coverage: vec![1.0; w * h],
    })
}
