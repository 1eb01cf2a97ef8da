//! The ray tracer: camera rays with differentials, Phong shading with hard shadows, bump
//! mapping, stratified supersampling, tiles in parallel.
//!
//! # Sampling
//! Each pixel takes `n²` samples, one per cell of an `n × n` grid of strata, jittered inside
//! its cell by a hash of `(seed, pixel x, pixel y, sample index)` (the SplitMix64 finaliser,
//! G. Steele, D. Lea, C. Flood, "Fast splittable pseudorandom number generators", OOPSLA
//! 2014). No random generator carries state between pixels, so the image does not depend
//! on the tile order or the thread count. With `jitter = false` the samples sit at the
//! stratum centres (for `n = 1`, at the pixel centre).
//!
//! # Footprint
//! The differential rays hit the tangent plane `n·p = n·p_hit` at `p_x`, `p_y`; then
//! `∂p/∂x = p_x − p`, `∂p/∂y = p_y − p`, and `(∂u/∂x, ∂v/∂x)` is the least-squares solution
//! of `∂p/∂x = ∂u/∂x · ∂p/∂u + ∂v/∂x · ∂p/∂v` (pbrt 4th ed., §10.1.1).
//!
//! # Bump mapping
//! A shader with a height field `B` ([`crate::SurfaceShader::height`]) displaces the surface
//! to `P' = P + B·n` (Blinn, "Simulation of wrinkled surfaces", SIGGRAPH 1978): the renderer
//! builds the hit's world-space [`TextureEvalContext`] and calls the texture layer's
//! [`bump`] (central differences over half the pixel footprint, or the field's own
//! gradient; pbrt-v4 §10.5.3). The field itself is read at the object-space point of each
//! shifted world point. The tangents are those of the shading frame (projected on the plane
//! of the shading normal, as pbrt does), so bumped meshes keep their smooth vertex normals.
//! Only the shading normal changes: the geometry, hence the silhouette and the shadows, stay
//! those of `P`, and a height with zero gradient leaves the image bit for bit unchanged.
//!
//! ```
//! use std::sync::Arc;
//! use proctex_render::*;
//! let mut scene = Scene::new(Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0), 40.0));
//! scene.objects.push(Object::new(Shape::Sphere { radius: 1.0 }, Transform::IDENTITY, Arc::new(Phong::new(Vec3::ONE, 1.0, 0.0, 1.0))));
//! scene.lights.push(Light::Directional { direction: Vec3::new(0.0, 0.0, 1.0), radiance: Vec3::ONE });
//! let img = render(&scene, &RenderOptions::new(16, 16), None).unwrap();
//! assert!(img.pixel(8, 8)[0] > 0.9);   // the sphere faces the light head-on
//! assert_eq!(img.coverage[0], 0.0);    // a corner sees the background
//! ```

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use proctex_textures::bump::{bump, HeightField};
use proctex_textures::context::TextureEvalContext;

use crate::camera::CameraRay;
use crate::math::{Ray, Transform, Vec3};
use crate::scene::{Light, Scene, SceneHit};
use crate::shading::{ShadingContext, SurfaceSample};

/// Tile edge in pixels (the unit of parallel work and of progress reports).
pub const TILE: usize = 16;

/// A progress callback: `(tiles done, tiles in all)`; called from worker threads.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// How to render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderOptions {
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
    /// `n`: samples per pixel are `n²` (stratified `n × n`).
    pub samples_per_axis: usize,
    /// Jitter each sample inside its stratum (deterministic hash); off = stratum centres.
    pub jitter: bool,
    /// Worker threads; 0 uses rayon's global pool.
    pub threads: usize,
    /// Seed of the jitter hash.
    pub seed: u64,
}

impl RenderOptions {
    /// `width × height`, one sample per pixel at the pixel centre, the global pool.
    #[must_use]
    pub fn new(width: usize, height: usize) -> Self {
        RenderOptions {
            width,
            height,
            samples_per_axis: 1,
            jitter: false,
            threads: 0,
            seed: 0,
        }
    }
    /// The same options with `n × n` jittered samples per pixel.
    #[must_use]
    pub fn with_samples(mut self, n: usize) -> Self {
        self.samples_per_axis = n;
        self.jitter = true;
        self
    }
    /// The same options with `threads` worker threads.
    #[must_use]
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads;
        self
    }
}

/// A rendered image: linear RGB `f32`, `width × height × 3`, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Interleaved linear RGB, row-major, top row first.
    pub rgb: Vec<f32>,
    /// Per pixel, the fraction of samples that hit an object (alpha), same order.
    pub coverage: Vec<f32>,
}

impl Image {
    /// The colour of pixel `(x, y)` (`y = 0` is the top row).
    ///
    /// # Panics
    /// When `(x, y)` lies outside the image.
    #[must_use]
    pub fn pixel(&self, x: usize, y: usize) -> [f32; 3] {
        let i = 3 * (y * self.width + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

/// Why rendering failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RenderError {
    /// Width, height or samples per axis is zero, or the image is too large to allocate.
    BadSize {
        /// What is wrong.
        message: String,
    },
    /// The worker pool could not be created.
    ThreadPool(String),
}

impl core::fmt::Display for RenderError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RenderError::BadSize { message } => write!(f, "bad render size: {message}"),
            RenderError::ThreadPool(e) => write!(f, "cannot start worker threads: {e}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// Runs `work` on rayon's global pool (`threads == 0`) or on a pool of its own with
/// `threads` workers; the error is the pool's, when it cannot start.
pub(crate) fn with_threads<T: Send>(
    threads: usize,
    work: impl FnOnce() -> T + Send,
) -> Result<T, String> {
    if threads == 0 {
        return Ok(work());
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map(|pool| pool.install(work))
        .map_err(|e| e.to_string())
}

/// SplitMix64's finaliser: a bijective 64-bit mix (Steele, Lea, Flood 2014).
#[must_use]
#[inline(always)]
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Two uniform numbers in `[0, 1)` from a hash of the pixel and sample.
fn jitter2(seed: u64, x: usize, y: usize, s: usize) -> (f64, f64) {
    let h = mix64(
        seed ^ mix64((x as u64) ^ mix64((y as u64) ^ mix64(s as u64 ^ 0x9e37_79b9_7f4a_7c15))),
    );
    let a = (h >> 40) as f64 / (1u64 << 24) as f64;
    let b = ((h >> 16) & 0xff_ffff) as f64 / (1u64 << 24) as f64;
    (a, b)
}

fn solve_uv(dpdu: Vec3, dpdv: Vec3, dp: Vec3) -> (f64, f64) {
    let a00 = dpdu.dot(dpdu);
    let a01 = dpdu.dot(dpdv);
    let a11 = dpdv.dot(dpdv);
    let det = a00 * a11 - a01 * a01;
    if det.is_nan() || det.abs() <= 1e-300 {
        return (0.0, 0.0);
    }
    let b0 = dpdu.dot(dp);
    let b1 = dpdv.dot(dp);
    let du = (a11 * b0 - a01 * b1) / det;
    let dv = (a00 * b1 - a01 * b0) / det;
    if du.is_finite() && dv.is_finite() {
        (du, dv)
    } else {
        (0.0, 0.0)
    }
}

/// Builds the shading context for a hit of `cr.ray`, with its footprint from the
/// differential rays.
pub(crate) fn make_hit(scene: &Scene, cr: &CameraRay, h: &SceneHit) -> ShadingContext {
    let obj = &scene.objects[h.object];
    let tr = obj.transform();
    let l = &h.local;
    // The shape's own (possibly reprojected) hit point, mapped to world space.
    let p = tr.point(l.p);
    let mut n = tr.normal(l.n).normalize();
    let mut ns = tr.normal(l.ns).normalize();
    let wo = (-cr.ray.dir).normalize();
    if n.dot(wo) < 0.0 {
        n = -n;
    }
    if ns.dot(n) < 0.0 {
        ns = -ns;
    }
    let dpdu = tr.vector(l.dpdu);
    let dpdv = tr.vector(l.dpdv);
    let plane_hit = |r: &Ray| -> Vec3 {
        let den = n.dot(r.dir);
        let t = (n.dot(p) - n.dot(r.origin)) / den;
        if den != 0.0 && t.is_finite() {
            r.at(t) - p
        } else {
            Vec3::ZERO
        }
    };
    let dpdx = plane_hit(&cr.rx);
    let dpdy = plane_hit(&cr.ry);
    let (dudx, dvdx) = solve_uv(dpdu, dpdv, dpdx);
    let (dudy, dvdy) = solve_uv(dpdu, dpdv, dpdy);
    ShadingContext {
        texture: TextureEvalContext {
            p: l.p.to_f32(),
            dpdx: tr.inv_vector(dpdx).to_f32(),
            dpdy: tr.inv_vector(dpdy).to_f32(),
            n: tr.inv_vector(ns).to_f32(),
            uv: [l.uv[0] as f32, l.uv[1] as f32],
            dudx: dudx as f32,
            dudy: dudy as f32,
            dvdx: dvdx as f32,
            dvdy: dvdy as f32,
            dpdu: l.dpdu.to_f32(),
            dpdv: l.dpdv.to_f32(),
            dndu: [0.0; 3],
            dndv: [0.0; 3],
            time: 0.0,
        },
        p_world: p,
        n_geometric: n,
        n_shading: ns,
        wo,
        dpdu,
        dpdv,
        dpdx,
        dpdy,
        object: h.object,
    }
}

/// A shader's height field read through world space: the bump shifts the world point, the
/// field is evaluated at the object-space point under it (with the hit's object-space
/// footprint).
struct WorldHeight<'a> {
    field: &'a dyn HeightField,
    object: &'a TextureEvalContext,
    transform: &'a Transform,
}

impl HeightField for WorldHeight<'_> {
    fn height(&self, w: &TextureEvalContext) -> f32 {
        let mut c = *self.object;
        c.p = self.transform.inv_point(Vec3::from_f32(w.p)).to_f32();
        c.uv = w.uv;
        self.field.height(&c)
    }
}

/// The shading normal after the sample's normal or the shader's height is applied.
pub(crate) fn bumped_normal(scene: &Scene, ctx: &ShadingContext, s: &SurfaceSample) -> Vec3 {
    let n = ctx.n_shading;
    if let Some(pn) = s.normal {
        let mut m = pn.normalize();
        if !m.is_finite() || m.dot(m) <= 0.0 {
            return n;
        }
        if m.dot(ctx.n_geometric) < 0.0 {
            m = -m;
        }
        return m;
    }
    let object = &scene.objects[ctx.object];
    let Some(field) = object.material().height() else {
        return n;
    };
    let t = &ctx.texture;
    // The shading frame (pbrt's): the tangents projected on the plane of the shading
    // normal, so that on a mesh with vertex normals the bumped normal stays smooth.
    let along = |d: Vec3| d - n * d.dot(n);
    let world = TextureEvalContext {
        p: ctx.p_world.to_f32(),
        n: n.to_f32(),
        dpdu: along(ctx.dpdu).to_f32(),
        dpdv: along(ctx.dpdv).to_f32(),
        dpdx: ctx.dpdx.to_f32(),
        dpdy: ctx.dpdy.to_f32(),
        ..*t
    };
    let height = WorldHeight {
        field,
        object: t,
        transform: object.transform(),
    };
    let b = bump(&height, &world);
    if b.height_gradient == [0.0, 0.0] {
        // The tangents are not tilted: the normal is the shading normal, bit for bit.
        return n;
    }
    let m = Vec3::from_f32(b.n).normalize();
    if m.is_finite() && m.dot(m) > 0.0 {
        m
    } else {
        n
    }
}

/// Phong shading with hard shadows at a hit.
pub(crate) fn shade_hit(scene: &Scene, ctx: &ShadingContext) -> Vec3 {
    let shader = scene.objects[ctx.object].material();
    let s = shader.shade(ctx);
    let n = bumped_normal(scene, ctx, &s);
    let v = ctx.wo;
    let p = ctx.p_world;
    let ng = ctx.n_geometric;
    let eps = 1e-4 * (1.0 + p.max_abs());
    let mut c = scene.ambient.mul_elem(s.colour);
    for light in &scene.lights {
        let (l, dist, lc) = match *light {
            Light::Point {
                position,
                intensity,
            } => {
                let d = position - p;
                let dist = d.length();
                if dist.is_nan() || dist <= 0.0 {
                    continue;
                }
                (d / dist, dist, intensity / (dist * dist))
            }
            Light::Directional {
                direction,
                radiance,
            } => (direction.normalize(), f64::INFINITY, radiance),
        };
        let ndl = n.dot(l);
        let diffuse = s.kd * ndl.max(0.0);
        let r = l.reflect_about(n);
        let spec = if s.ks != 0.0 && ndl > 0.0 {
            s.ks * libm::pow(r.dot(v).max(0.0), s.h)
        } else {
            0.0
        };
        if diffuse <= 0.0 && spec <= 0.0 {
            continue;
        }
        // Shadow ray, offset off the surface on the light's side.
        let side = if ng.dot(l) >= 0.0 { 1.0 } else { -1.0 };
        let origin = p + ng * (side * eps);
        let t_max = if dist.is_finite() {
            dist * (1.0 - 1e-9)
        } else {
            f64::INFINITY
        };
        if scene.occluded(&Ray::new(origin, l), t_max) {
            continue;
        }
        c += lc.mul_elem(s.colour * diffuse + Vec3::splat(spec));
    }
    c
}

/// Radiance along one camera ray and whether it hit an object.
pub(crate) fn trace(scene: &Scene, cr: &CameraRay) -> (Vec3, bool) {
    match scene.intersect(&cr.ray, f64::INFINITY) {
        None => (scene.background, false),
        Some(h) => {
            let hit = make_hit(scene, cr, &h);
            (shade_hit(scene, &hit), true)
        }
    }
}

fn render_tile(scene: &Scene, o: &RenderOptions, tx: usize, ty: usize) -> Vec<(Vec3, f64)> {
    let n = o.samples_per_axis;
    let inv_n = 1.0 / n as f64;
    let x0 = tx * TILE;
    let y0 = ty * TILE;
    let x1 = (x0 + TILE).min(o.width);
    let y1 = (y0 + TILE).min(o.height);
    let mut out = Vec::with_capacity((x1 - x0) * (y1 - y0));
    for y in y0..y1 {
        for x in x0..x1 {
            let mut sum = Vec3::ZERO;
            let mut hits = 0usize;
            for sy in 0..n {
                for sx in 0..n {
                    let (jx, jy) = if o.jitter {
                        jitter2(o.seed, x, y, sy * n + sx)
                    } else {
                        (0.5, 0.5)
                    };
                    let fx = x as f64 + (sx as f64 + jx) * inv_n;
                    let fy = y as f64 + (sy as f64 + jy) * inv_n;
                    let cr = scene.camera.ray(fx, fy, o.width, o.height, inv_n);
                    let (c, hit) = trace(scene, &cr);
                    sum += c;
                    hits += usize::from(hit);
                }
            }
            let k = (n * n) as f64;
            out.push((sum / k, hits as f64 / k));
        }
    }
    out
}

/// Renders `scene` under `opts`; `progress` (if any) is told `(tiles done, tiles)` after
/// every tile, from the worker threads.
///
/// # Errors
/// [`RenderError::BadSize`] for a zero or oversized image or zero samples;
/// [`RenderError::ThreadPool`] when `opts.threads > 0` and the pool cannot start.
pub fn render(
    scene: &Scene,
    opts: &RenderOptions,
    progress: Option<Progress<'_>>,
) -> Result<Image, RenderError> {
    let (w, h) = (opts.width, opts.height);
    if w == 0 || h == 0 || opts.samples_per_axis == 0 {
        return Err(RenderError::BadSize {
            message: format!(
                "width {w}, height {h} and samples per axis {} must all be positive",
                opts.samples_per_axis
            ),
        });
    }
    let px = w.checked_mul(h).filter(|&p| p <= (1 << 28));
    let Some(px) = px else {
        return Err(RenderError::BadSize {
            message: format!("{w} × {h} is too many pixels"),
        });
    };
    if opts.samples_per_axis > 1024 {
        return Err(RenderError::BadSize {
            message: format!(
                "{} samples per axis is too many (max 1024)",
                opts.samples_per_axis
            ),
        });
    }
    let tiles_x = w.div_ceil(TILE);
    let tiles_y = h.div_ceil(TILE);
    let total = tiles_x * tiles_y;
    let done = AtomicUsize::new(0);
    let work = || -> Vec<Vec<(Vec3, f64)>> {
        (0..total)
            .into_par_iter()
            .map(|t| {
                let tile = render_tile(scene, opts, t % tiles_x, t / tiles_x);
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(cb) = progress {
                    cb(d, total);
                }
                tile
            })
            .collect()
    };
    let tiles = with_threads(opts.threads, work).map_err(RenderError::ThreadPool)?;
    let mut rgb = vec![0.0f32; 3 * px];
    let mut coverage = vec![0.0f32; px];
    for (t, tile) in tiles.iter().enumerate() {
        let x0 = (t % tiles_x) * TILE;
        let y0 = (t / tiles_x) * TILE;
        let tw = (x0 + TILE).min(w) - x0;
        for (k, (c, a)) in tile.iter().enumerate() {
            let (x, y) = (x0 + k % tw, y0 + k / tw);
            let i = y * w + x;
            rgb[3 * i] = c.x as f32;
            rgb[3 * i + 1] = c.y as f32;
            rgb[3 * i + 2] = c.z as f32;
            coverage[i] = *a as f32;
        }
    }
    Ok(Image {
        width: w,
        height: h,
        rgb,
        coverage,
    })
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::camera::Camera;
    use crate::math::Transform;
    use crate::scene::Object;
    use crate::shading::{Phong, SurfaceShader};
    use crate::shape::Shape;

    /// A white matte surface with the height `B = slope·x` (object space).
    struct Ramp(f32);
    impl SurfaceShader for Ramp {
        fn shade(&self, _: &ShadingContext) -> SurfaceSample {
            SurfaceSample::new(Vec3::ONE, 1.0, 0.0, 1.0)
        }
        fn height(&self) -> Option<&dyn HeightField> {
            Some(self)
        }
    }
    impl HeightField for Ramp {
        fn height(&self, ctx: &TextureEvalContext) -> f32 {
            self.0 * ctx.p[0]
        }
    }

    fn scene_with(shape: Shape, m: Arc<dyn SurfaceShader>) -> Scene {
        let cam = Camera::look_at(
            Vec3::new(0.3, 2.0, 3.0),
            Vec3::ZERO,
            Vec3::new(0.0, 1.0, 0.0),
            40.0,
        );
        let mut s = Scene::new(cam);
        s.objects.push(Object::new(shape, Transform::IDENTITY, m));
        s
    }

    /// The footprint agrees with the hit of the neighbouring pixel's ray.
    #[test]
    fn differentials_match_neighbouring_hits() {
        let m: Arc<dyn SurfaceShader> = Arc::new(Phong::new(Vec3::ONE, 1.0, 0.0, 1.0));
        for shape in [Shape::Plane, Shape::Sphere { radius: 1.0 }] {
            let s = scene_with(shape, m.clone());
            let (w, h) = (256, 256);
            let (x, y) = (130.0, 120.0);
            let cr = s.camera.ray(x, y, w, h, 1.0);
            let hit = make_hit(&s, &cr, &s.intersect(&cr.ray, f64::INFINITY).unwrap());
            let nx = s.camera.ray(x + 1.0, y, w, h, 1.0);
            let hx = make_hit(&s, &nx, &s.intersect(&nx.ray, f64::INFINITY).unwrap());
            let step = (hx.p_world - hit.p_world).length();
            assert!((hx.p_world - hit.p_world - hit.dpdx).length() < 0.05 * step);
            let du = hx.texture.uv[0] - hit.texture.uv[0];
            let dv = hx.texture.uv[1] - hit.texture.uv[1];
            let scale = du.abs().max(dv.abs());
            assert!(
                (du - hit.texture.dudx).abs() < 0.05 * scale,
                "{du} vs {}",
                hit.texture.dudx
            );
            assert!(
                (dv - hit.texture.dvdx).abs() < 0.05 * scale,
                "{dv} vs {}",
                hit.texture.dvdx
            );
        }
    }

    /// `B = a·x` on the plane `y = 0` tilts the normal to `(−a, 1, 0)/√(1 + a²)`, and on
    /// a plane scaled by 4 the height stays in world units: `B = a·x_world = 4a·x_object`.
    #[test]
    fn bump_of_a_ramp_is_the_analytic_normal() {
        let a = 0.7;
        let expect = Vec3::new(-a, 1.0, 0.0).normalize();
        for (scale, slope) in [(1.0, a), (4.0, 4.0 * a)] {
            let mut s = scene_with(Shape::Plane, Arc::new(Ramp(slope as f32)));
            let m = s.objects[0].material().clone();
            let tr = Transform::scale(Vec3::splat(scale)).unwrap();
            s.objects[0] = Object::new(Shape::Plane, tr, m);
            let cr = s.camera.ray(100.0, 150.0, 256, 256, 1.0);
            let hit = make_hit(&s, &cr, &s.intersect(&cr.ray, f64::INFINITY).unwrap());
            let sample = s.objects[0].material().shade(&hit);
            let n = bumped_normal(&s, &hit, &sample);
            assert!((n - expect).length() < 1e-4, "scale {scale}: {n:?}");
        }
    }

    /// On a coarse mesh with vertex normals a faint bump tilts the interpolated shading
    /// normal, not the facet's: the bump works in the shading frame.
    #[test]
    fn bump_on_a_mesh_keeps_the_smooth_shading_normal() {
        let torus = Shape::Mesh(Arc::new(crate::mesh::Mesh::torus(0.7, 0.3, 12, 8)));
        let s = scene_with(torus, Arc::new(Ramp(1e-5)));
        let mut checked = 0;
        for (x, y) in [
            (120.0, 100.0),
            (140.0, 150.0),
            (90.0, 130.0),
            (170.0, 120.0),
        ] {
            let cr = s.camera.ray(x, y, 256, 256, 1.0);
            let Some(h) = s.intersect(&cr.ray, f64::INFINITY) else {
                continue;
            };
            let hit = make_hit(&s, &cr, &h);
            let facet_gap = (hit.n_shading - hit.n_geometric).length();
            if facet_gap < 1e-2 {
                continue;
            }
            let sample = s.objects[0].material().shade(&hit);
            let n = bumped_normal(&s, &hit, &sample);
            assert!(
                (n - hit.n_shading).length() < 1e-3,
                "bumped {n:?}, shading {:?}",
                hit.n_shading
            );
            assert!((n - hit.n_geometric).length() > 0.5 * facet_gap);
            checked += 1;
        }
        assert!(
            checked >= 2,
            "too few hits where the normals differ: {checked}"
        );
    }

    #[test]
    fn jitter_is_uniform_and_in_range() {
        let mut sum = 0.0;
        for s in 0..4096 {
            let (a, b) = jitter2(1, 3, 4, s);
            assert!((0.0..1.0).contains(&a) && (0.0..1.0).contains(&b));
            sum += a + b;
        }
        assert!((sum / 8192.0 - 0.5).abs() < 0.02);
    }
}
