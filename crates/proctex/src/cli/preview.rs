//! `proctex preview`: a graph as the material of an object in the material-ball scene, or
//! a scene file whose materials are graphs.

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use proctex::material::{GraphMaterial, MaterialMapping, DEFAULT_BUMP};
use proctex::output::{check_size, check_target};
use proctex::presets;
use proctex::preview::{
    load_graph_scene, render_preview, render_scene_file, samples_per_axis, write_rgb,
    PreviewObject, PreviewSettings,
};
use proctex::tables::write::Depth;
use proctex_render::SurfaceShader;

use super::{input, parse_depth, parse_size, progress};
use super::{CliError, CliResult};

/// Arguments of `proctex preview`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The material: an embedded preset, a .toml/.json graph file, or - for stdin (not with
    /// --scene).
    #[arg(required_unless_present = "scene", conflicts_with = "scene")]
    graph: Option<String>,
    /// Render this scene file instead; its material names are graph presets or files
    /// (relative to the working folder or the scene's folder), else the built-ins matte,
    /// plastic, checker, noise.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// The image file to write (.png: sRGB; .exr: linear float).
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// The object: sphere, plane, ground (the floor itself, receding to the horizon), box,
    /// torus, or an .obj file (not with --scene).
    #[arg(long, default_value = "sphere", conflicts_with = "scene")]
    object: String,
    /// Image size, WxH (or N for a square); a scene file's [render] size wins.
    #[arg(long, default_value = "256x256", value_parser = parse_size)]
    size: (usize, usize),
    /// Samples per pixel, a square (1, 4, 9, …; 1 = the pixel centre).
    #[arg(long, default_value_t = 4)]
    spp: usize,
    /// Worker threads (default: all cores; the image does not depend on it).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// Where the graph is evaluated: solid (object-space hit point), uv, planar, spherical,
    /// cylindrical or triplanar.
    #[arg(long, default_value = "solid", value_parser = parse_mapping)]
    mapping: MaterialMapping,
    /// Bump strength: world units per unit of the graph's `height` output (0: no bump).
    #[arg(long, default_value_t = DEFAULT_BUMP, allow_negative_numbers = true)]
    bump: f64,
    /// The time coordinate at which the graph is evaluated.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    time: f32,
    /// Override the document seed.
    #[arg(long, value_parser = super::parse_seed)]
    seed: Option<u64>,
    /// No lights, white ambient: the pixels show the material colour unshaded.
    #[arg(long)]
    unlit: bool,
    /// Filter each camera sample over its footprint on the texture (from the ray
    /// differentials): fractal sums fade the octaves above its Nyquist limit, antialiased
    /// patterns widen their box. Default: point sampling.
    #[arg(long)]
    footprint: bool,
    /// PNG bits per channel: 8 or 16.
    #[arg(long, default_value_t = 8, value_parser = parse_depth)]
    depth: u8,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

fn parse_mapping(s: &str) -> Result<MaterialMapping, String> {
    s.parse()
}

impl Args {
    fn material(&self, arg: &str) -> CliResult<GraphMaterial> {
        let doc = input::load(arg, self.seed)?;
        let graph = input::compile_doc(&doc)?;
        Ok(GraphMaterial::new(&graph)
            .map_err(|e| CliError::input(format!("{arg}: {e}")))?
            .with_mapping(self.mapping)
            .with_bump(self.bump)
            .with_time(self.time)
            .with_footprint(self.footprint))
    }
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    if !args.bump.is_finite() {
        return Err(CliError::input(format!(
            "--bump must be finite, got {}",
            args.bump
        )));
    }
    if !args.time.is_finite() {
        return Err(CliError::input(format!(
            "--time must be finite, got {}",
            args.time
        )));
    }
    let depth = if args.depth == 16 {
        Depth::Sixteen
    } else {
        Depth::Eight
    };
    check_target(&args.out)?;
    samples_per_axis(args.spp)?;
    let settings = PreviewSettings {
        width: args.size.0,
        height: args.size.1,
        spp: args.spp,
        threads: args.threads.map(|t| t as usize),
        unlit: args.unlit,
        max_samples: super::preview_samples(),
    };
    let bar = progress::bar(args.quiet, "tiles");
    let report = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let image = if let Some(scene) = &args.scene {
        let folder = scene.parent().map(Path::to_path_buf).unwrap_or_default();
        let failure: RefCell<Option<CliError>> = RefCell::new(None);
        let lookup = |name: &str| -> Option<Arc<dyn SurfaceShader>> {
            let local = folder.join(name);
            let arg = if Path::new(name).is_file() || presets::find(name).is_some() {
                name.to_string()
            } else if local.is_file() {
                local.to_string_lossy().into_owned()
            } else {
                return None;
            };
            match args.material(&arg) {
                Ok(m) => Some(Arc::new(m)),
                Err(e) => {
                    failure
                        .borrow_mut()
                        .get_or_insert(e.context(&format!("material '{name}'")));
                    None
                }
            }
        };
        let file = load_graph_scene(scene, &lookup)
            .map_err(|e| failure.borrow_mut().take().unwrap_or_else(|| e.into()))?;
        let (w, h) = (
            file.width.unwrap_or(settings.width),
            file.height.unwrap_or(settings.height),
        );
        check_size(w, h, 3, depth)?;
        render_scene_file(&file, &settings, Some(&report))?
    } else {
        check_size(settings.width, settings.height, 3, depth)?;
        let object = PreviewObject::parse(&args.object)?;
        let graph = args.graph.as_deref().unwrap_or("-");
        let material = args.material(graph)?;
        render_preview(&material, &object, &settings, Some(&report))?
    };
    bar.finish_and_clear();
    write_rgb(&args.out, &image, depth).map_err(CliError::from)
}
