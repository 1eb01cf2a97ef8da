//! Near and far: a checker table on a receding ground plane, seen through the four table
//! filters side by side (nearest, bilinear, trilinear mip-map, EWA), and a magnification
//! sheet of a tiny image resampled with the four interpolation kernels.
//!
//! ```text
//! cargo run -p proctex --release --example near_far
//! ```
//!
//! Writes `docs/img/near_far.png` and `docs/img/magnify.png` (or into the folder given as
//! the first argument).

#[path = "common/font.rs"]
mod font;
#[path = "common/sheet.rs"]
mod sheet;

use proctex::resample::resample;
use proctex::tables::{Footprint, Interpolation, MipMap, Table, WrapMode};

const PANEL_W: usize = 240;
const PANEL_H: usize = 150;
const GAP: usize = 4;
const LABEL_H: usize = 18;

/// The checker: 64×64 texels, 8×8 squares, in two greys.
fn checker() -> Table {
    Table::from_texels(64, 64, 1, |i, j, t| {
        t[0] = if (i / 8 + j / 8) % 2 == 0 { 0.85 } else { 0.08 };
    })
    .expect("a valid shape")
}

/// The uv where the ray through panel pixel `(x, y)` (continuous, y down) meets the ground
/// plane, or `None` above the horizon. Camera 1 unit above the plane looking along −z, the
/// horizon 20 px below the panel top; one table covers 2×2 world units.
fn ground_uv(x: f32, y: f32) -> Option<[f32; 2]> {
    let focal = 150.0;
    let sx = (x - PANEL_W as f32 / 2.0) / focal;
    let sy = (20.0 - y) / focal;
    if sy >= -1e-4 {
        return None;
    }
    let t = 1.0 / -sy;
    let (wx, wz) = (t * sx, -t);
    Some([wx / 2.0, -wz / 2.0])
}

fn near_far(dir: &std::path::Path) {
    let mip = MipMap::new(checker(), WrapMode::REPEAT);
    let names = ["NEAREST", "BILINEAR", "TRILINEAR", "EWA"];
    let width = 4 * PANEL_W + 5 * GAP;
    let height = PANEL_H + LABEL_H + GAP;
    let mut img = vec![0.02f32; width * height];
    for (k, name) in names.iter().enumerate() {
        let x0 = GAP + k * (PANEL_W + GAP);
        let lx = x0 + (PANEL_W - font::text_width(name, 2)) / 2;
        font::draw_text(&mut img, width, lx, 2, 2, name, &[1.0]);
        for py in 0..PANEL_H {
            for px in 0..PANEL_W {
                let (x, y) = (px as f32 + 0.5, py as f32 + 0.5);
                let v = match ground_uv(x, y) {
                    None => 0.45,
                    Some([u, v]) => {
                        // The footprint: uv differences to the next pixel right and down.
                        let fp = match (ground_uv(x + 1.0, y), ground_uv(x, y + 1.0)) {
                            (Some(a), Some(b)) => Footprint {
                                dudx: a[0] - u,
                                dvdx: a[1] - v,
                                dudy: b[0] - u,
                                dvdy: b[1] - v,
                            },
                            _ => Footprint::isotropic(1.0),
                        };
                        match k {
                            0 => mip.nearest(0, u, v)[0],
                            1 => mip.bilinear(0, u, v)[0],
                            2 => mip.trilinear(u, v, fp)[0],
                            _ => mip.ewa(u, v, fp, 8.0)[0],
                        }
                    }
                };
                img[(LABEL_H + py) * width + x0 + px] = v;
            }
        }
    }
    sheet::write_sheet(dir, "near_far.png", width, height, 1, &img);
}

/// A tiny 8×8 colour sprite: a ring with a diagonal stripe, on blue.
fn sprite() -> Table {
    Table::from_texels(8, 8, 3, |i, j, t| {
        let (x, y) = (i as f32 - 3.5, j as f32 - 3.5);
        let r = (x * x + y * y).sqrt();
        let c = if (2.0..3.3).contains(&r) {
            [0.9, 0.55, 0.05]
        } else if i == j {
            [0.9, 0.9, 0.85]
        } else if r < 2.0 {
            [0.6, 0.05, 0.1]
        } else {
            [0.04, 0.12, 0.35]
        };
        t.copy_from_slice(&c);
    })
    .expect("a valid shape")
}

fn magnify(dir: &std::path::Path) {
    let src = sprite();
    let kinds = [
        ("NEAREST", Interpolation::Nearest),
        ("BILINEAR", Interpolation::Bilinear),
        ("CATMULL-ROM", Interpolation::CatmullRom),
        ("B-SPLINE", Interpolation::BSpline),
    ];
    let side = 160;
    let width = 4 * side + 5 * GAP;
    let height = side + LABEL_H + GAP;
    let mut img = vec![0.02f32; width * height * 3];
    for (k, (name, interp)) in kinds.iter().enumerate() {
        let big = resample(&src, side, side, *interp, WrapMode::CLAMP).expect("resample");
        let x0 = GAP + k * (side + GAP);
        let lx = x0 + (side - font::text_width(name, 2)) / 2;
        font::draw_text(&mut img, width, lx, 2, 2, name, &[1.0, 1.0, 1.0]);
        for y in 0..side {
            for x in 0..side {
                let o = ((LABEL_H + y) * width + x0 + x) * 3;
                img[o..o + 3].copy_from_slice(big.pixel(x, y));
            }
        }
    }
    sheet::write_sheet(dir, "magnify.png", width, height, 3, &img);
}

fn main() {
    let dir = sheet::out_dir();
    near_far(&dir);
    magnify(&dir);
}
