//! Comparison sheets of the noise kinds: each panel is rendered from a small graph document
//! (TOML), compiled with the graph API exactly as a user's file is, and labelled with the
//! built-in bitmap [`font`].
//!
//! Layout of a sheet of `cols × rows` panels of `size` pixels: a [`GAP`]-pixel dark margin
//! around and between panels and a [`CAPTION`]-pixel caption strip under each row, so the
//! sheet is `cols·size + (cols + 1)·GAP` wide and `rows·(size + CAPTION) + (rows + 1)·GAP`
//! high. Sheets are 8-bit grey PNGs: each panel is its output's display mapping (its
//! nominal range to black..white), as `proctex render` writes it.

use std::path::{Path, PathBuf};

use proctex_graph::render::to_display;
use proctex_tables::color_space::ColorSpace;
use proctex_tables::write::{write_image, Depth, RasterRef, WriteOptions};

use crate::font;
use crate::output::{self, render_output, RenderOptions};

/// Margin between panels, in pixels.
pub const GAP: usize = 4;
/// Height of the caption strip under each panel row, in pixels.
pub const CAPTION: usize = 11;

/// One labelled panel: a caption and the graph document that draws it.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// The caption (upper case is drawn; see [`font`] for the characters).
    pub caption: String,
    /// A complete graph document in TOML with one scalar output.
    pub graph: String,
}

/// A comparison sheet: panels laid out in rows of `cols`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sheet {
    /// The file name (`NAME.png`).
    pub name: &'static str,
    /// What the sheet compares.
    pub title: &'static str,
    /// Panels per row.
    pub cols: usize,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
}

impl Sheet {
    /// Rows of panels.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.cols.max(1))
    }
    /// Width and height of the sheet for panels of `size` pixels (see the module docs).
    #[must_use]
    pub fn dimensions(&self, size: usize) -> (usize, usize) {
        let (c, r) = (self.cols, self.rows());
        (
            c * size + (c + 1) * GAP,
            r * (size + CAPTION) + (r + 1) * GAP,
        )
    }
}

fn doc(seed: u64, node: &str) -> String {
    format!(
        "format = \"proctex/1\"\nseed = {seed}\n\n[nodes.n]\n{node}\n\n[outputs.v]\nnode = \"n\"\n"
    )
}

fn panel(caption: &str, node: &str) -> Panel {
    Panel {
        caption: caption.to_string(),
        graph: doc(7, node),
    }
}

/// The comparison sheets: noise kinds, interpolations, densities, turbulence, Worley.
#[must_use]
pub fn sheets() -> Vec<Sheet> {
    let kinds = vec![
        panel("WHITE", "type = \"white\"\ndimensions = 2\nfrequency = 32"),
        panel("VALUE", "type = \"value\"\ndimensions = 2\nfrequency = 8"),
        panel("PERLIN", "type = \"perlin\"\ndimensions = 2\nfrequency = 8"),
        panel(
            "SPARSE CONV",
            "type = \"sparse_convolution\"\ndimensions = 2\nfrequency = 8",
        ),
    ];
    let interp = [
        "nearest",
        "linear",
        "smoothstep",
        "quintic",
        "catmull_rom",
        "bspline",
    ]
    .iter()
    .map(|i| {
        panel(
            &i.replace('_', "-"),
            &format!("type = \"value\"\ndimensions = 2\nfrequency = 6\ninterpolation = \"{i}\""),
        )
    })
    .collect();
    let sparse = [2, 3, 6, 10]
        .iter()
        .map(|d| {
            panel(
                &format!("{d} PER CELL"),
                &format!(
                    "type = \"sparse_convolution\"\ndimensions = 2\nfrequency = 6\ndensity = {d}"
                ),
            )
        })
        .collect();
    let turbulence = [1, 2, 4]
        .iter()
        .map(|o| {
            panel(
                &format!("{o} OCTAVE{}", if *o == 1 { "" } else { "S" }),
                &format!(
                    "type = \"fractal\"\nkind = \"turbulence\"\noctaves = {o}\nsource = {{ type = \"perlin\", dimensions = 2, frequency = 4 }}"
                ),
            )
        })
        .collect();
    let cells = [2, 4, 16]
        .iter()
        .map(|f| {
            panel(
                &format!("{f} CELLS"),
                &format!("type = \"perlin\"\ndimensions = 2\nfrequency = {f}"),
            )
        })
        .collect();
    let mut worley = Vec::new();
    for points in ["cubic", "tetrahedral"] {
        for (out, cap) in [
            ("f1", "F1"),
            ("f2", "F2"),
            ("f2_minus_f1", "F2-F1"),
            ("cell", "CELL"),
        ] {
            // Both processes have one feature point per unit volume (the tetrahedral lattice
            // is rescaled to density 1), so the same frequency compares like with like.
            let (short, freq) = if points == "cubic" {
                ("CUB", 6)
            } else {
                ("TET", 6)
            };
            worley.push(panel(
                &format!("{cap} {short}"),
                &format!("type = \"worley\"\ndimensions = 3\nfrequency = {freq}\npoints = \"{points}\"\noutput = \"{out}\""),
            ));
        }
    }
    vec![
        Sheet {
            name: "noise_kinds",
            title: "white vs value vs Perlin vs sparse convolution",
            cols: 4,
            panels: kinds,
        },
        Sheet {
            name: "value_interpolation",
            title: "value noise under each interpolation",
            cols: 6,
            panels: interp,
        },
        Sheet {
            name: "sparse_density",
            title: "sparse convolution at 2, 3, 6 and 10 impulses per cell",
            cols: 4,
            panels: sparse,
        },
        Sheet {
            name: "turbulence",
            title: "turbulence with 1, 2 and 4 components",
            cols: 3,
            panels: turbulence,
        },
        Sheet {
            name: "cell_size",
            title: "Perlin noise at three cell sizes",
            cols: 3,
            panels: cells,
        },
        Sheet {
            name: "worley",
            title: "Worley F1, F2, F2−F1 and cell value on cubic and tetrahedral cells",
            cols: 4,
            panels: worley,
        },
    ]
}

/// Renders one panel's graph to display values in `[0, 1]`, `size × size`, grey.
///
/// # Errors
/// [`output::Error`] when the graph is invalid or the size is refused.
pub fn render_panel(panel: &Panel, size: usize) -> Result<Vec<f32>, output::Error> {
    let doc = proctex_graph::load(&panel.graph, Some(&panel.caption))?;
    let graph = proctex_graph::Graph::compile(&doc)?;
    let out = graph.output(None)?;
    let opts = RenderOptions {
        width: size,
        height: size,
        ..RenderOptions::default()
    };
    let raster = to_display(out, render_output(out, &opts, &|_, _| {})?);
    let (grey, _) = crate::analyze::luminance(&raster.data, raster.channels);
    Ok(grey)
}

/// Composes `sheet` at panel `size` into grey display values (row-major, see the module
/// docs for the layout).
///
/// # Errors
/// As [`render_panel`].
pub fn compose(sheet: &Sheet, size: usize) -> Result<Vec<f32>, output::Error> {
    output::check_size(size, size, 1, Depth::Eight)?;
    let (w, h) = sheet.dimensions(size);
    output::check_size(w, h, 1, Depth::Eight)?;
    let mut img = vec![0.12f32; w * h];
    for (i, p) in sheet.panels.iter().enumerate() {
        let (c, r) = (i % sheet.cols, i / sheet.cols);
        let x0 = GAP + c * (size + GAP);
        let y0 = GAP + r * (size + CAPTION + GAP);
        let px = render_panel(p, size)?;
        for y in 0..size {
            let row = &px[y * size..(y + 1) * size];
            let o = (y0 + y) * w + x0;
            for (d, s) in img[o..o + size].iter_mut().zip(row) {
                *d = s.clamp(0.0, 1.0);
            }
        }
        // Caption: centred under the panel, clipped to it.
        let tw = font::text_width(&p.caption, 1);
        let tx = x0 as i64 + (size as i64 - tw as i64) / 2;
        let ty = (y0 + size + 2) as i64;
        let mut strip = vec![0.12f32; size * CAPTION];
        font::draw_text_f32(
            &mut strip,
            size,
            CAPTION,
            1,
            (tx - x0 as i64, ty - (y0 + size) as i64),
            &p.caption,
            1,
            1.0,
        );
        for y in 0..CAPTION {
            let o = (y0 + size + y) * w + x0;
            img[o..o + size].copy_from_slice(&strip[y * size..(y + 1) * size]);
        }
    }
    Ok(img)
}

/// Renders every sheet into `dir` as `NAME.png` (atomic writes) and returns the paths
/// written, in order.
///
/// # Errors
/// [`output::Error`]; sheets written before the failure stay.
pub fn write_gallery(dir: &Path, size: usize) -> Result<Vec<PathBuf>, output::Error> {
    let mut written = Vec::new();
    for sheet in sheets() {
        let img = compose(&sheet, size)?;
        let (w, h) = sheet.dimensions(size);
        let path = dir.join(format!("{}.png", sheet.name));
        write_image(
            &path,
            RasterRef {
                width: w,
                height: h,
                channels: 1,
                data: &img,
            },
            WriteOptions {
                depth: Depth::Eight,
                space: ColorSpace::Linear,
            },
        )?;
        written.push(path);
    }
    Ok(written)
}

/// Renders every node type's example document ([`proctex_graph::example::document`]) at
/// `size` × `size` into `dir/TYPE.png`: the pictures of `docs/nodes.md`. The `image` node's
/// example reads its `texture.png` from a temporary folder, where the `marble` preset is
/// rendered first at 64 × 64. Returns the number of pictures written.
///
/// # Errors
/// [`output::Error`] when a folder or file cannot be written or an example does not compile.
pub fn write_node_pictures(dir: &Path, size: usize) -> Result<usize, output::Error> {
    use proctex_graph::{example, registry, CompileOptions, FileAccess, Graph};
    let io = |path: &Path, source| {
        output::Error::Write(proctex_tables::write::WriteError::Io {
            path: path.to_path_buf(),
            source,
        })
    };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let assets = std::env::temp_dir().join(format!("proctex-node-pictures-{}", std::process::id()));
    std::fs::create_dir_all(&assets).map_err(|e| io(&assets, e))?;
    let result = (|| {
        let render = |doc: &proctex_graph::Document, side: usize| {
            let opts = CompileOptions {
                files: FileAccess::Under(assets.clone()),
                ..CompileOptions::default()
            };
            let graph = Graph::compile_with(doc, &opts)?;
            let raster = render_output(
                graph.output(None)?,
                &RenderOptions {
                    width: side,
                    height: side,
                    ..RenderOptions::default()
                },
                &|_, _| {},
            )?;
            Ok::<_, output::Error>((graph, raster))
        };
        let marble =
            proctex_graph::parse(crate::presets::find("marble").map_or("", |p| p.text), None)?;
        let (graph, raster) = render(&marble, 64)?;
        output::write_output(
            &assets.join(example::EXAMPLE_IMAGE),
            graph.output(None)?,
            raster,
            Depth::Eight,
        )?;
        let mut n = 0;
        for spec in registry::all() {
            let doc = proctex_graph::parse(&example::document(spec), Some(spec.name))?;
            let (graph, raster) = render(&doc, size)?;
            let path = dir.join(format!("{}.png", spec.name));
            output::write_output(&path, graph.output(None)?, raster, Depth::Eight)?;
            n += 1;
        }
        Ok(n)
    })();
    let _ = std::fs::remove_dir_all(&assets);
    result
}
