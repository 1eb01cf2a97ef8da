//! `proctex bake`.

use std::path::PathBuf;

use proctex::bake::{bake_document, BakeOptions, HeightFormat, DEFAULT_STRENGTH};
use proctex::gltf::PreviewMesh;
use proctex::textures::normal_map::NormalMapConvention;

use super::CliResult;
use super::{input, progress};

/// The normal-map convention, as spelled on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum NormalArg {
    /// Green up (+Y): Blender, Unity, Godot.
    Opengl,
    /// Green down (−Y): Unreal, 3ds Max.
    Directx,
}

/// The height map's format, as spelled on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum HeightArg {
    /// height.png, 16-bit linear.
    Png,
    /// height.exr, 32-bit float, raw values.
    Exr,
}

/// The glTF preview mesh, as spelled on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum MeshArg {
    /// A UV sphere.
    Sphere,
    /// A square plane facing +Y.
    Plane,
}

/// Arguments of `proctex bake`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// An embedded preset (see `proctex presets`), a .toml/.json file, or - for stdin.
    graph: String,
    /// The folder to write the maps into (created when missing).
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// Side of every map in pixels: N or NxN (square).
    #[arg(long, default_value = "512", value_parser = super::parse_square::<1, 65536>)]
    size: u32,
    /// Bake a tileable set: periodic lattice noise over the unit square (nodes that cannot
    /// tile are reported) and a normal map that wraps around the edges.
    #[arg(long)]
    tileable: bool,
    /// Override the document seed.
    #[arg(long, value_parser = super::parse_seed)]
    seed: Option<u64>,
    /// Normal-map convention.
    #[arg(long, value_enum, default_value = "opengl")]
    normal: NormalArg,
    /// Normal-map strength: the height range in tile widths.
    #[arg(long, default_value_t = DEFAULT_STRENGTH, allow_negative_numbers = true)]
    strength: f32,
    /// The height map's format.
    #[arg(long, value_enum, default_value = "png")]
    height_format: HeightArg,
    /// Also write ambient occlusion computed from the height field (occlusion.png, the R
    /// channel of orm.png).
    #[arg(long)]
    ao: bool,
    /// Also write orm.png: R occlusion, G roughness, B metallic (implied by --gltf, --glb,
    /// --ktx2).
    #[arg(long)]
    orm: bool,
    /// Also write a glTF 2.0 asset: material.gltf + material.bin, a metallic-roughness
    /// material using the maps on a preview mesh.
    #[arg(long)]
    gltf: bool,
    /// Also write material.glb: the glTF asset in one binary file, images embedded.
    #[arg(long)]
    glb: bool,
    /// Also write KTX 2.0 textures (RGBA8, full mip chain) of the maps the material uses.
    #[arg(long)]
    ktx2: bool,
    /// The glTF preview mesh.
    #[arg(long, value_enum, default_value = "sphere")]
    mesh: MeshArg,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// Filter every map's pixels over their footprint (the texel): fractal sums fade the
    /// octaves finer than a texel, so a small bake does not alias. Default: point sampling.
    #[arg(long)]
    footprint: bool,
    /// No progress bar and no list of the files written.
    #[arg(short, long)]
    quiet: bool,
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    let doc = input::load(&args.graph, args.seed)?;
    let opts = BakeOptions {
        size: args.size as usize,
        tileable: args.tileable,
        normal: match args.normal {
            NormalArg::Opengl => NormalMapConvention::OpenGl,
            NormalArg::Directx => NormalMapConvention::DirectX,
        },
        strength: args.strength,
        threads: args.threads.map(|t| t as usize),
        height_format: match args.height_format {
            HeightArg::Png => HeightFormat::Png16,
            HeightArg::Exr => HeightFormat::Exr,
        },
        budget: super::budget(),
        ao: args.ao,
        orm: args.orm,
        gltf: args.gltf,
        glb: args.glb,
        ktx2: args.ktx2,
        mesh: match args.mesh {
            MeshArg::Sphere => PreviewMesh::Sphere,
            MeshArg::Plane => PreviewMesh::Plane,
        },
        footprint: args.footprint,
    };
    let bar = progress::bar(args.quiet, "tiles");
    let report = bake_document(&doc, &args.out, &opts, &|map, done, total| {
        bar.set_message(map.to_string());
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    if !args.quiet {
        for f in &report.written {
            println!("wrote {} ({})", f.path.display(), f.source);
        }
        for (name, why) in &report.skipped {
            println!("skipped {name}: {why}");
        }
    }
    Ok(())
}
