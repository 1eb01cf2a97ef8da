//! Previews of texture graphs on objects, scene files with graph materials, and the caustics
//! demo, written as image files — the library side of `proctex preview` and
//! `proctex caustics`.
//!
//! The preview scene is [`proctex_render::preview_scene`]'s material ball (camera, key and
//! fill lights, checkered ground) with the graph's [`GraphMaterial`] on one
//! [`PreviewObject`]. Sampling: `spp` samples per pixel, a square `n²` (stratified `n × n`,
//! jittered by a hash of the pixel and sample); `spp = 1` samples the pixel centre. With
//! `unlit`, the lights are removed and the ambient light is white, so every pixel shows the
//! material's colour at the hit unshaded (a check of the texture, not of the lighting).
//!
//! Images are written through `proctex_tables::write` (atomic: a failed run leaves no
//! file): PNG as 8- or 16-bit sRGB, EXR as linear 32-bit float.

use std::fmt;
use std::path::Path;
use std::sync::Arc;

use proctex_render::caustics::{caustics, CausticsError, CausticsParams, CausticsView, LightMap};
use proctex_render::obj::{load_obj, ObjError};
use proctex_render::scene_file::{builtin_material, load_scene, SceneError, SceneFile};
use proctex_render::{
    preview_scene, render, Image, Mesh, Object, ObjectKind, Phong, Progress, RenderError,
    RenderOptions, Scene, Shape, SurfaceShader, Transform, Vec3,
};
use proctex_tables::color_space::ColorSpace;
use proctex_tables::write::{write_image, Depth, RasterRef, WriteError, WriteOptions};

use crate::material::{GraphMaterial, MaterialError};

/// Why a preview, scene or caustics render failed.
#[derive(Debug)]
pub enum PreviewError {
    /// The object argument names no known object and no readable OBJ file.
    Object(String),
    /// The OBJ file is unreadable or invalid.
    Obj {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong with it.
        error: ObjError,
    },
    /// The graph cannot be a material.
    Material(MaterialError),
    /// The scene file is invalid.
    Scene(SceneError),
    /// The render was refused (size, threads).
    Render(RenderError),
    /// The caustics parameters were refused.
    Caustics(CausticsError),
    /// Samples per pixel is not a positive square.
    Samples(usize),
    /// The image would take more camera samples than the limit
    /// ([`PreviewSettings::max_samples`]).
    TooManySamples {
        /// Width × height × samples per pixel.
        samples: u64,
        /// The limit.
        limit: u64,
    },
    /// The image could not be written.
    Write(WriteError),
}

impl fmt::Display for PreviewError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PreviewError::Object(m) => f.write_str(m),
            PreviewError::Obj { path, error } => match error {
                // I/O errors already name the file.
                ObjError::Syntax { line: 0, message } => f.write_str(message),
                e => write!(f, "{}: {e}", path.display()),
            },
            PreviewError::Material(e) => e.fmt(f),
            PreviewError::Scene(e) => e.fmt(f),
            PreviewError::Render(e) => e.fmt(f),
            PreviewError::Caustics(e) => e.fmt(f),
            PreviewError::Samples(n) => write!(
                f,
                "samples per pixel must be a positive square (1, 4, 9, 16, …), got {n}"
            ),
            PreviewError::TooManySamples { samples, limit } => write!(
                f,
                "the preview would trace {samples} camera samples (width × height × samples per \
                 pixel); the limit is {limit}"
            ),
            PreviewError::Write(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for PreviewError {}

impl From<WriteError> for PreviewError {
    fn from(e: WriteError) -> Self {
        PreviewError::Write(e)
    }
}

/// The object that carries the material in a preview.
#[derive(Clone, Debug)]
pub enum PreviewObject {
    /// The unit sphere at the origin (identity placement: object space is world space).
    Sphere,
    /// A 2 × 2 square card (object space: `x, z ∈ [−1, 1]`, `y = 0`, uv `((1 + x)/2,
    /// (1 − z)/2)`), turned 70° about x to face the camera.
    Plane,
    /// The ground itself: the scene's floor `y = −1` carries the material and no object
    /// stands on it, so the texture recedes to the horizon (object space: the floor scaled
    /// by 4, uv `(x/4, −z/4)` of the world point: one unit square of the texture per 4 × 4
    /// world units).
    Ground,
    /// The render crate's preview cube (edge 1.3, turned).
    Box,
    /// The render crate's preview torus.
    Torus,
    /// A mesh, scaled to fit the unit sphere and centred.
    Mesh(Arc<Mesh>),
}

impl PreviewObject {
    /// Parses `sphere`, `plane`, `ground`, `box`, `torus` or the path of an OBJ file
    /// (loaded).
    ///
    /// # Errors
    /// [`PreviewError::Obj`] for an unreadable or invalid OBJ file,
    /// [`PreviewError::Object`] for anything else.
    pub fn parse(arg: &str) -> Result<Self, PreviewError> {
        Ok(match arg {
            "sphere" => PreviewObject::Sphere,
            "plane" => PreviewObject::Plane,
            "ground" => PreviewObject::Ground,
            "box" => PreviewObject::Box,
            "torus" => PreviewObject::Torus,
            _ if arg.to_ascii_lowercase().ends_with(".obj") || Path::new(arg).is_file() => {
                let mesh = load_obj(Path::new(arg)).map_err(|error| PreviewError::Obj {
                    path: Path::new(arg).to_path_buf(),
                    error,
                })?;
                PreviewObject::Mesh(Arc::new(mesh))
            }
            _ => {
                return Err(PreviewError::Object(format!(
                    "unknown object '{arg}' (valid: sphere, plane, ground, box, torus, or an .obj file)"
                )))
            }
        })
    }
}

/// How to render a preview.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PreviewSettings {
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// Samples per pixel: a square `n²` (1 = the pixel centre).
    pub spp: usize,
    /// Worker threads (`None`: rayon's global pool, all cores).
    pub threads: Option<usize>,
    /// Remove the lights and light with white ambient: pixels show the material colour.
    pub unlit: bool,
    /// The most camera samples (width × height × samples per pixel) a render may trace,
    /// checked before any work: [`MAX_PREVIEW_SAMPLES`] by default.
    pub max_samples: u64,
}

/// The default limit of camera samples of one preview: 2²⁶ (a 4096² image at 4 samples per
/// pixel, or 1024² at 64), minutes of tracing on one core at the most.
pub const MAX_PREVIEW_SAMPLES: u64 = 1 << 26;

impl Default for PreviewSettings {
    fn default() -> Self {
        PreviewSettings {
            width: 256,
            height: 256,
            spp: 4,
            threads: None,
            unlit: false,
            max_samples: MAX_PREVIEW_SAMPLES,
        }
    }
}

/// `n` with `n² = spp`.
///
/// # Errors
/// [`PreviewError::Samples`] when `spp` is zero or not a square.
pub fn samples_per_axis(spp: usize) -> Result<usize, PreviewError> {
    let n = (spp as f64).sqrt().round() as usize;
    if spp == 0 || n.checked_mul(n) != Some(spp) {
        return Err(PreviewError::Samples(spp));
    }
    Ok(n)
}

/// The unit card of [`PreviewObject::Plane`].
fn card() -> Mesh {
    let positions = vec![
        Vec3::new(-1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(-1.0, 0.0, 1.0),
    ];
    let uvs = positions
        .iter()
        .map(|p| [(1.0 + p.x) * 0.5, (1.0 - p.z) * 0.5])
        .collect();
    // Counter-clockwise seen from +y, so the geometric normal is +y.
    let tris = vec![[0, 3, 2], [0, 2, 1]];
    match Mesh::new(positions, Vec::new(), uvs, tris) {
        Ok(m) => m,
        // Four finite points and in-range indices cannot fail; a torus rather than a panic.
        Err(_) => Mesh::torus(0.75, 0.3, 8, 4),
    }
}

/// The preview scene for `material` on `object` (see the [module docs](self)).
#[must_use]
pub fn graph_preview_scene(material: &GraphMaterial, object: &PreviewObject, unlit: bool) -> Scene {
    graph_preview_scene_turned(material, object, unlit, 0.0, 0.0)
}

/// [`graph_preview_scene`] with the object (and its texture with it) turned by `yaw`
/// degrees about the vertical axis, then `pitch` degrees about the horizontal one: what an
/// orbiting camera sees, under the same lights.
#[must_use]
pub fn graph_preview_scene_turned(
    material: &GraphMaterial,
    object: &PreviewObject,
    unlit: bool,
    yaw: f64,
    pitch: f64,
) -> Scene {
    let placeholder: Arc<dyn SurfaceShader> = Arc::new(Phong::new(Vec3::ONE, 1.0, 0.0, 1.0));
    let kind = match object {
        PreviewObject::Sphere | PreviewObject::Plane | PreviewObject::Ground => ObjectKind::Sphere,
        PreviewObject::Box => ObjectKind::Cube,
        PreviewObject::Torus => ObjectKind::Torus,
        PreviewObject::Mesh(m) => ObjectKind::Mesh(m.clone()),
    };
    let mut scene = preview_scene(placeholder, &kind);
    let (shape, placement) = match object {
        PreviewObject::Plane => (
            Shape::Mesh(Arc::new(card())),
            Transform::rotate_axis(0, 70.0),
        ),
        PreviewObject::Ground => {
            // The floor takes the material's place; the ball goes.
            scene.objects.truncate(1);
            (
                Shape::Plane,
                Transform::translate(Vec3::new(0.0, -1.0, 0.0))
                    .then_after(&Transform::scale(Vec3::splat(4.0)).unwrap_or(Transform::IDENTITY)),
            )
        }
        _ => (
            scene.objects[0].shape().clone(),
            *scene.objects[0].transform(),
        ),
    };
    let turn = Transform::rotate_axis(0, pitch).then_after(&Transform::rotate_axis(1, yaw));
    let placement = turn.then_after(&placement);
    let m: Arc<dyn SurfaceShader> = Arc::new(material.clone());
    scene.objects[0] = Object::new(shape, placement, m);
    if unlit {
        scene.lights.clear();
        scene.ambient = Vec3::ONE;
    }
    scene
}

/// Refuses a render of `width × height` pixels at `n²` samples per pixel over `limit`.
fn check_samples(width: usize, height: usize, n: usize, limit: u64) -> Result<(), PreviewError> {
    let samples = (width as u128) * (height as u128) * (n as u128) * (n as u128);
    if samples > u128::from(limit) {
        return Err(PreviewError::TooManySamples {
            samples: u64::try_from(samples).unwrap_or(u64::MAX),
            limit,
        });
    }
    Ok(())
}

/// Render options for `settings`.
fn render_options(settings: &PreviewSettings) -> Result<RenderOptions, PreviewError> {
    let n = samples_per_axis(settings.spp)?;
    check_samples(settings.width, settings.height, n, settings.max_samples)?;
    let mut ro = RenderOptions::new(settings.width, settings.height);
    if n > 1 {
        ro = ro.with_samples(n);
    }
    ro.threads = settings.threads.unwrap_or(0);
    Ok(ro)
}

/// Renders the preview of `material` on `object`.
///
/// # Errors
/// [`PreviewError::Samples`], [`PreviewError::TooManySamples`] or [`PreviewError::Render`].
pub fn render_preview(
    material: &GraphMaterial,
    object: &PreviewObject,
    settings: &PreviewSettings,
    progress: Option<Progress<'_>>,
) -> Result<Image, PreviewError> {
    render_preview_turned(material, object, settings, 0.0, 0.0, progress)
}

/// [`render_preview`] of [`graph_preview_scene_turned`].
///
/// # Errors
/// As [`render_preview`].
pub fn render_preview_turned(
    material: &GraphMaterial,
    object: &PreviewObject,
    settings: &PreviewSettings,
    yaw: f64,
    pitch: f64,
    progress: Option<Progress<'_>>,
) -> Result<Image, PreviewError> {
    let scene = graph_preview_scene_turned(material, object, settings.unlit, yaw, pitch);
    render(&scene, &render_options(settings)?, progress).map_err(PreviewError::Render)
}

/// Loads a scene file whose material names are resolved by `materials` first, then among
/// the render crate's built-ins (`matte`, `plastic`, `checker`, `noise`).
///
/// # Errors
/// [`PreviewError::Scene`].
pub fn load_graph_scene(
    path: &Path,
    materials: &dyn Fn(&str) -> Option<Arc<dyn SurfaceShader>>,
) -> Result<SceneFile, PreviewError> {
    let lookup = |name: &str| materials(name).or_else(|| builtin_material(name));
    load_scene(path, &lookup).map_err(PreviewError::Scene)
}

/// Renders a loaded scene file; `settings` size and samples apply where the file's
/// `[render]` table does not set them (`samples` there is per axis).
///
/// # Errors
/// [`PreviewError::Samples`], [`PreviewError::TooManySamples`] or [`PreviewError::Render`].
pub fn render_scene_file(
    file: &SceneFile,
    settings: &PreviewSettings,
    progress: Option<Progress<'_>>,
) -> Result<Image, PreviewError> {
    let mut ro = render_options(settings)?;
    ro.width = file.width.unwrap_or(ro.width);
    ro.height = file.height.unwrap_or(ro.height);
    if let Some(n) = file.samples_per_axis {
        ro = if n > 1 {
            ro.with_samples(n)
        } else {
            RenderOptions {
                samples_per_axis: n,
                jitter: false,
                ..ro
            }
        };
    }
    check_samples(
        ro.width,
        ro.height,
        ro.samples_per_axis.max(1),
        settings.max_samples,
    )?;
    let mut scene = file.scene.clone();
    if settings.unlit {
        scene.lights.clear();
        scene.ambient = Vec3::ONE;
    }
    render(&scene, &ro, progress).map_err(PreviewError::Render)
}

/// Writes a linear-RGB image: PNG as sRGB (8 or 16 bits), EXR as linear float (by the
/// extension), atomically.
///
/// # Errors
/// [`PreviewError::Write`].
pub fn write_rgb(path: &Path, image: &Image, depth: Depth) -> Result<(), PreviewError> {
    let r = RasterRef {
        width: image.width,
        height: image.height,
        channels: 3,
        data: &image.rgb,
    };
    write_image(
        path,
        r,
        WriteOptions {
            depth,
            space: ColorSpace::Srgb,
        },
    )?;
    Ok(())
}

/// Writes a caustics light map's relative irradiance (1 = a flat surface) as a one-channel
/// image: row `j` is `z = (j + ½)·L/R`, column `i` is `x = (i + ½)·L/R`. EXR gets the raw
/// values; PNG the values clamped to [0, 1] linearly.
///
/// # Errors
/// [`PreviewError::Write`].
pub fn write_light_map(path: &Path, map: &LightMap) -> Result<(), PreviewError> {
    let r = RasterRef {
        width: map.size(),
        height: map.size(),
        channels: 1,
        data: map.irradiance(),
    };
    write_image(
        path,
        r,
        WriteOptions {
            depth: Depth::Sixteen,
            space: ColorSpace::Linear,
        },
    )?;
    Ok(())
}

/// Runs the caustics pipeline (surface, light map, final view).
///
/// # Errors
/// [`PreviewError::Caustics`].
pub fn render_caustics(
    params: &CausticsParams,
    view: &CausticsView,
    progress: Option<Progress<'_>>,
) -> Result<(LightMap, Image), PreviewError> {
    caustics(params, view, progress).map_err(PreviewError::Caustics)
}
