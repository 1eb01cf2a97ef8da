//! Footprints: graph materials on the receding ground of the preview scene, point-sampled
//! and filtered over each camera sample's footprint (ray differentials), with figures.
//!
//! ```text
//! cargo run -p proctex --release --example footprints
//! ```
//!
//! Writes `docs/img/footprints.png` (or into the folder given as the first argument) and
//! prints, per material, for one sample per pixel at 640 × 400:
//! - the high-frequency energy of the far rows (the 40 rows below the horizon): the power of
//!   each row's luminance in the upper half of its band (`W/4 ≤ k ≤ W/2` cycles per row),
//!   averaged over the rows — point-sampled, filtered, and an 8 × 8 supersampled reference;
//! - the RMS difference of the far rows from the reference;
//! - the share of the near rows (the bottom 40) whose pixels are bit-identical with and
//!   without footprints.

#[path = "common/font.rs"]
mod font;
#[path = "common/sheet.rs"]
mod sheet;

use proctex::material::{GraphMaterial, MaterialMapping};
use proctex::preview::{render_preview, PreviewObject, PreviewSettings};
use rustfft::{num_complex::Complex, FftPlanner};

const PANEL_W: usize = 200;
const PANEL_H: usize = 125;
const GAP: usize = 4;
const LABEL_H: usize = 18;
const MEASURE_W: usize = 640;
const MEASURE_H: usize = 400;
const FAR_ROWS: usize = 40;
const NEAR_ROWS: usize = 40;

const CHECKER: &str = r#"format = "proctex/1"
[nodes.c]
type = "checker_aa"
frequency = 8.0
[outputs.color]
node = "c"
"#;

fn material(name: &str, footprint: bool) -> GraphMaterial {
    let text = match name {
        "checker_aa" => CHECKER.to_string(),
        preset => proctex::presets::find(preset)
            .expect("an embedded preset")
            .text
            .to_string(),
    };
    let doc = proctex::parse(&text, None).expect("a valid document");
    let graph = proctex::Graph::compile(&doc).expect("it compiles");
    GraphMaterial::new(&graph)
        .expect("a material")
        .with_mapping(MaterialMapping::Uv)
        .with_footprint(footprint)
}

/// The unlit ground (the pixels show the material's colour), `spp` samples per pixel.
fn ground(name: &str, footprint: bool, width: usize, height: usize, spp: usize) -> Vec<f32> {
    let settings = PreviewSettings {
        width,
        height,
        spp,
        unlit: true,
        ..PreviewSettings::default()
    };
    let m = material(name, footprint);
    render_preview(&m, &PreviewObject::Ground, &settings, None)
        .expect("a preview")
        .rgb
}

fn luminance(rgb: &[f32]) -> Vec<f32> {
    rgb.chunks_exact(3)
        .map(|c| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2])
        .collect()
}

/// The first row below the horizon: the first whose pixels are all ground (not background).
fn horizon(rgb: &[f32], width: usize, background: &[f32]) -> usize {
    rgb.chunks_exact(width * 3)
        .position(|row| {
            row.chunks_exact(3)
                .zip(background.chunks_exact(3))
                .all(|(a, b)| a != b)
        })
        .unwrap_or(0)
}

/// Mean over `rows` of the power of each row (mean removed) in `W/4 ≤ k ≤ W/2`, as a
/// share of the variance (Parseval: `Σₖ |Xₖ|² / W² = mean of x²`).
fn high_band(lum: &[f32], width: usize, rows: std::ops::Range<usize>) -> f64 {
    let fft = FftPlanner::<f64>::new().plan_fft_forward(width);
    let mut total = 0.0;
    let n = rows.len();
    for r in rows {
        let row = &lum[r * width..(r + 1) * width];
        let mean = row.iter().map(|&v| f64::from(v)).sum::<f64>() / width as f64;
        let mut buf: Vec<Complex<f64>> = row
            .iter()
            .map(|&v| Complex::new(f64::from(v) - mean, 0.0))
            .collect();
        fft.process(&mut buf);
        // Bins k and W − k together carry a real row's power at |k| cycles.
        let power: f64 = (width / 4..width - width / 4 + 1)
            .map(|k| buf[k].norm_sqr())
            .sum();
        total += power / (width * width) as f64;
    }
    total / n as f64
}

fn rms(a: &[f32], b: &[f32]) -> f64 {
    let s: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (f64::from(*x) - f64::from(*y)).powi(2))
        .sum();
    (s / a.len() as f64).sqrt()
}

fn measure(name: &str) {
    let (w, h) = (MEASURE_W, MEASURE_H);
    let point = ground(name, false, w, h, 1);
    let filtered = ground(name, true, w, h, 1);
    let reference = ground(name, false, w, h, 64);
    // The background colour of the preview scene, seen in the top-left pixel.
    let top = horizon(&point, w, &point[..w * 3]);
    let far = top..top + FAR_ROWS;
    let near = h - NEAR_ROWS..h;
    let (lp, lf, lr) = (
        luminance(&point),
        luminance(&filtered),
        luminance(&reference),
    );
    let (ep, ef, er) = (
        high_band(&lp, w, far.clone()),
        high_band(&lf, w, far.clone()),
        high_band(&lr, w, far.clone()),
    );
    let span = far.start * w..far.end * w;
    let same = point[near.start * w * 3..]
        .chunks_exact(3)
        .zip(filtered[near.start * w * 3..].chunks_exact(3))
        .filter(|(a, b)| a.iter().zip(*b).all(|(x, y)| x.to_bits() == y.to_bits()))
        .count();
    let ratio = if ef > 0.0 {
        format!("{:.0}×", ep / ef)
    } else {
        "all removed".to_string()
    };
    println!(
        "| {name} | {ep:.2e} | {ef:.2e} | {er:.2e} | {ratio} | {:.4} | {:.4} | {:.1} % |",
        rms(&lp[span.clone()], &lr[span.clone()]),
        rms(&lf[span.clone()], &lr[span]),
        100.0 * same as f64 / (NEAR_ROWS * w) as f64,
    );
}

fn sheet(dir: &std::path::Path, names: &[&str]) {
    let rows = ["POINT", "FILTERED"];
    let width = names.len() * PANEL_W + (names.len() + 1) * GAP;
    let height = rows.len() * (PANEL_H + LABEL_H + GAP) + GAP;
    let mut img = vec![0.02f32; width * height * 3];
    for (k, name) in names.iter().enumerate() {
        for (r, label) in rows.iter().enumerate() {
            let rgb = ground(name, r == 1, PANEL_W, PANEL_H, 1);
            let x0 = GAP + k * (PANEL_W + GAP);
            let y0 = GAP + r * (PANEL_H + LABEL_H + GAP);
            let short = name.split('_').next().unwrap_or(name);
            let text = format!("{} {label}", short.to_ascii_uppercase());
            let lx = x0 + (PANEL_W - font::text_width(&text, 2).min(PANEL_W)) / 2;
            font::draw_text(&mut img, width, lx, y0, 2, &text, &[1.0, 1.0, 1.0]);
            for y in 0..PANEL_H {
                let src = &rgb[y * PANEL_W * 3..(y + 1) * PANEL_W * 3];
                let at = ((y0 + LABEL_H + y) * width + x0) * 3;
                img[at..at + PANEL_W * 3].copy_from_slice(src);
            }
        }
    }
    sheet::write_sheet(dir, "footprints.png", width, height, 3, &img);
}

fn main() {
    let dir = sheet::out_dir();
    let names = ["checker_aa", "marble", "clouds"];
    sheet(&dir, &names);
    println!(
        "| material | far-row high band, point | footprint | 8×8 reference | point / footprint \
         | far RMS to reference, point | footprint | near pixels identical |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for name in names {
        measure(name);
    }
}
