//! The engine hand-off of `proctex bake`: glTF 2.0 assets checked by the Khronos glTF
//! Validator, the packed ORM map against the separate maps, KTX 2.0 files read back with an
//! independent reader and compared with the project's mip pyramid, and material roles.
//!
//! The validator runs under Node.js from `tools/gltf-validator` (install it once with
//! `npm ci --prefix tools/gltf-validator`; `.ci/run` does).

mod common;
use common::{assert_clean_failure, decode, files_in, proctex, stderr};

use std::path::{Path, PathBuf};
use std::process::Command;

use proctex::tables::color_space::ColorSpace;
use proctex::tables::load::{load_table, LoadOptions};
use proctex::tables::write::quantize;
use proctex::tables::{MipMap, WrapMode};

fn bake(args: &[&str]) {
    let mut all = vec!["bake"];
    all.extend_from_slice(args);
    all.push("--quiet");
    let o = proctex(&all);
    assert!(o.status.success(), "{}", stderr(&o));
}

fn validator() -> PathBuf {
    let tool = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/gltf-validator");
    assert!(
        tool.join("node_modules/gltf-validator").is_dir(),
        "the Khronos glTF Validator is not installed: run `npm ci --prefix tools/gltf-validator` \
         (Node.js and npm are needed)"
    );
    tool.join("validate.mjs")
}

/// The validator's report of `file`.
fn validate(file: &Path) -> serde_json::Value {
    let o = Command::new("node")
        .arg(validator())
        .arg(file)
        .output()
        .expect("run node (Node.js is needed for the glTF Validator)");
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).expect("the validator prints JSON")
}

fn assert_clean_report(file: &Path, textures: usize) {
    let r = validate(file);
    let issues = &r["issues"];
    assert_eq!(
        (issues["numErrors"].as_u64(), issues["numWarnings"].as_u64()),
        (Some(0), Some(0)),
        "{}: {:#}",
        file.display(),
        issues["messages"]
    );
    assert_eq!(issues["numInfos"], 0, "{:#}", issues["messages"]);
    assert_eq!(r["info"]["materialCount"], 1);
    assert_eq!(r["info"]["hasTextures"], true);
    let images = r["info"]["resources"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["mimeType"] == "image/png")
        .count();
    assert_eq!(images, textures, "{}", file.display());
}

/// A graph with every material role under names of its own, bound by `[material]`.
const ROLES: &str = r##"
format = "proctex/1"
seed = 3

[nodes.n]
type = "perlin"
frequency = 4.0

[nodes.u]
type = "clamp"
source = { type = "scale_bias", source = { ref = "n" }, scale = 0.5, bias = 0.5 }
min = 0.0
max = 1.0

[nodes.paint]
type = "color_ramp"
input = { ref = "u" }
stops = [{ at = 0.0, color = "#203040" }, { at = 1.0, color = "#c0a080" }]

[nodes.glow]
type = "color_ramp"
input = { ref = "u" }
stops = [{ at = 0.0, color = "#000000" }, { at = 1.0, color = "#ff8000" }]

[nodes.rough]
type = "scale_bias"
source = { ref = "u" }
scale = 0.6
bias = 0.2

[nodes.metal]
type = "checker"
frequency = 2.0

[nodes.occl]
type = "scale_bias"
source = { ref = "u" }
scale = 0.5
bias = 0.5

[outputs.paint]
node = "paint"

[outputs.bumps]
node = "u"
range = [0.0, 1.0]

[outputs.rough]
node = "rough"

[outputs.metal]
node = "metal"

[outputs.occl]
node = "occl"

[outputs.glow]
node = "glow"

[outputs.coat]
node = "u"

[outputs.trans]
node = "occl"

[material]
base_color = "paint"
height = "bumps"
roughness = "rough"
metallic = "metal"
occlusion = "occl"
emissive = "glow"
clearcoat = "coat"
transmission = "trans"
"##;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn gltf_and_glb_of_two_presets_and_every_role_pass_the_khronos_validator() {
    let tmp = tempfile::tempdir().unwrap();
    // pebbles tiled (repeating samplers), citrus with ambient occlusion (occlusionTexture).
    for (preset, textures, flag) in [("pebbles", 3, "--tileable"), ("citrus", 3, "--ao")] {
        let dir = tmp.path().join(preset);
        let d = dir.to_str().unwrap();
        bake(&[preset, "-o", d, "--size", "64", "--gltf", "--glb", flag]);
        assert_clean_report(&dir.join("material.gltf"), textures);
        assert_clean_report(&dir.join("material.glb"), textures);
    }
    // Every role, the extensions included, on the plane, without tiling.
    let doc = write(tmp.path(), "roles.toml", ROLES);
    let dir = tmp.path().join("roles");
    let d = dir.to_str().unwrap();
    bake(&[
        &doc, "-o", d, "--size", "32", "--gltf", "--glb", "--mesh", "plane",
    ]);
    assert_clean_report(&dir.join("material.gltf"), 6);
    assert_clean_report(&dir.join("material.glb"), 6);
    let gltf: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("material.gltf")).unwrap()).unwrap();
    let m = &gltf["materials"][0];
    let orm = m["occlusionTexture"]["index"].clone();
    assert_eq!(
        m["pbrMetallicRoughness"]["metallicRoughnessTexture"]["index"],
        orm
    );
    let uri = |t: &serde_json::Value| {
        let source = &gltf["textures"][t.as_u64().unwrap() as usize]["source"];
        gltf["images"][source.as_u64().unwrap() as usize]["uri"].clone()
    };
    assert_eq!(uri(&orm), "orm.png");
    assert_eq!(uri(&m["normalTexture"]["index"]), "normal.png");
    assert_eq!(
        uri(&m["pbrMetallicRoughness"]["baseColorTexture"]["index"]),
        "albedo.png"
    );
    assert_eq!(uri(&m["emissiveTexture"]["index"]), "emissive.png");
    let ext = &m["extensions"];
    assert_eq!(
        uri(&ext["KHR_materials_clearcoat"]["clearcoatTexture"]["index"]),
        "clearcoat.png"
    );
    assert_eq!(
        uri(&ext["KHR_materials_transmission"]["transmissionTexture"]["index"]),
        "transmission.png"
    );
    // Not tileable: the textures clamp.
    assert_eq!(gltf["samplers"][0]["wrapS"], 33071);
}

#[test]
fn the_packed_orm_channels_are_the_separate_maps_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let doc = write(tmp.path(), "roles.toml", ROLES);
    let dir = tmp.path().join("b");
    bake(&[&doc, "-o", dir.to_str().unwrap(), "--size", "40", "--orm"]);
    let orm = decode(&dir.join("orm.png"));
    assert_eq!(
        (orm.width, orm.height, orm.color),
        (40, 40, png::ColorType::Rgb)
    );
    for (c, file) in ["occlusion.png", "roughness.png", "metallic.png"]
        .into_iter()
        .enumerate()
    {
        let map = decode(&dir.join(file));
        assert_eq!(map.color, png::ColorType::Grayscale);
        let channel: Vec<u8> = orm.bytes.chunks_exact(3).map(|p| p[c]).collect();
        assert_eq!(channel, map.bytes, "channel {c} of orm.png is not {file}");
        let first = map.bytes[0];
        assert!(map.bytes.iter().any(|&b| b != first), "{file} is flat");
    }
    // Roughness from the Phong exponent (pebbles' h), default occlusion 1 and metallic 0.
    let dir = tmp.path().join("p");
    bake(&[
        "pebbles",
        "-o",
        dir.to_str().unwrap(),
        "--size",
        "24",
        "--orm",
    ]);
    let orm = decode(&dir.join("orm.png"));
    let rough = decode(&dir.join("roughness.png"));
    for (p, r) in orm.bytes.chunks_exact(3).zip(&rough.bytes) {
        assert_eq!([p[0], p[1], p[2]], [255, *r, 0]);
    }
    assert!(!dir.join("metallic.png").exists() && !dir.join("occlusion.png").exists());
}

#[test]
fn ambient_occlusion_darkens_the_creases_and_fills_the_red_channel() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ao");
    bake(&[
        "pebbles",
        "-o",
        dir.to_str().unwrap(),
        "--size",
        "64",
        "--ao",
        "--orm",
        "--tileable",
    ]);
    let ao = decode(&dir.join("occlusion.png"));
    let height = decode(&dir.join("height.png"));
    let orm = decode(&dir.join("orm.png"));
    let red: Vec<u8> = orm.bytes.chunks_exact(3).map(|p| p[0]).collect();
    assert_eq!(red, ao.bytes);
    // Occlusion is lower, on average, on the lowest tenth of the heights than on the highest.
    let h: Vec<u16> = height
        .bytes
        .chunks_exact(2)
        .map(|b| u16::from_be_bytes([b[0], b[1]]))
        .collect();
    let mut order: Vec<usize> = (0..h.len()).collect();
    order.sort_by_key(|&k| h[k]);
    let tenth = h.len() / 10;
    let mean =
        |ks: &[usize]| ks.iter().map(|&k| f64::from(ao.bytes[k])).sum::<f64>() / ks.len() as f64;
    let (low, high) = (mean(&order[..tenth]), mean(&order[h.len() - tenth..]));
    assert!(low + 10.0 < high, "creases {low}, tops {high}");
    assert!(ao.bytes.iter().all(|&b| b > 0));
}

/// The level `k` of the pyramid of a loaded map, quantised to 8-bit RGBA as KTX2 stores it.
fn expected_levels(png: &Path, space: ColorSpace) -> Vec<Vec<u8>> {
    let t = load_table(
        png,
        LoadOptions {
            color_space: Some(space),
        },
    )
    .unwrap();
    let mip = MipMap::new(t, WrapMode::REPEAT);
    mip.levels()
        .iter()
        .map(|l| {
            let c = l.channels();
            l.data()
                .chunks_exact(c)
                .flat_map(|p| {
                    let rgb = if c >= 3 {
                        [p[0], p[1], p[2]]
                    } else {
                        [p[0]; 3]
                    };
                    let mut q = rgb.map(|v| quantize(v, space, false, 255) as u8).to_vec();
                    q.push(255);
                    q
                })
                .collect()
        })
        .collect()
}

#[test]
fn ktx2_files_hold_the_full_mip_chain_of_the_baked_maps() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("k");
    bake(&[
        "pebbles",
        "-o",
        dir.to_str().unwrap(),
        "--size",
        "48",
        "--ktx2",
    ]);
    for (name, space, format) in [
        ("albedo", ColorSpace::Srgb, ktx2::Format::R8G8B8A8_SRGB),
        ("normal", ColorSpace::Linear, ktx2::Format::R8G8B8A8_UNORM),
        ("orm", ColorSpace::Linear, ktx2::Format::R8G8B8A8_UNORM),
    ] {
        let bytes = std::fs::read(dir.join(format!("{name}.ktx2"))).unwrap();
        let reader = ktx2::Reader::new(&bytes[..]).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let h = reader.header();
        assert_eq!(h.format, Some(format), "{name}");
        assert_eq!((h.pixel_width, h.pixel_height), (48, 48));
        assert_eq!(h.supercompression_scheme, None);
        // 48, 24, 12, 6, 3, 1: the full chain.
        assert_eq!(h.level_count, 6, "{name}");
        let transfer = match space {
            ColorSpace::Srgb => ktx2::TransferFunction::SRGB,
            ColorSpace::Linear => ktx2::TransferFunction::Linear,
        };
        assert_eq!(reader.transfer_function(), Some(transfer), "{name}");
        let want = expected_levels(&dir.join(format!("{name}.png")), space);
        assert_eq!(want.len(), 6);
        for (k, (level, want)) in reader.levels().zip(&want).enumerate() {
            assert_eq!(level.data.len(), want.len(), "{name} level {k}");
            assert!(
                level.data == &want[..],
                "{name}: level {k} differs from the pyramid"
            );
        }
    }
}

#[test]
fn material_roles_rename_outputs_without_changing_a_byte() {
    let tmp = tempfile::tempdir().unwrap();
    // pebbles with its outputs renamed and bound by [material].
    let text = proctex::presets::find("pebbles").unwrap().text.to_string();
    let renamed = text
        .replace("[outputs.color]", "[outputs.stone]")
        .replace("[outputs.height]", "[outputs.relief]")
        .replace("[outputs.h]", "[outputs.shine]")
        + "\n[material]\nbase_color = \"stone\"\nheight = \"relief\"\nh = \"shine\"\n";
    let doc = write(tmp.path(), "renamed.toml", &renamed);
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    bake(&[
        "pebbles",
        "-o",
        a.to_str().unwrap(),
        "--size",
        "24",
        "--gltf",
    ]);
    bake(&[&doc, "-o", b.to_str().unwrap(), "--size", "24", "--gltf"]);
    assert_eq!(files_in(&a), files_in(&b));
    for f in files_in(&a) {
        if f == "material.gltf" {
            continue; // names the material after its folder
        }
        assert!(
            std::fs::read(a.join(&f)).unwrap() == std::fs::read(b.join(&f)).unwrap(),
            "{f} differs"
        );
    }
}

#[test]
fn bad_requests_fail_cleanly_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("none");
    let d = dir.to_str().unwrap();
    let o = proctex(&[
        "bake", "pebbles", "-o", d, "--size", "8", "--gltf", "--normal", "directx",
    ]);
    assert_clean_failure(&o, "glTF requires an OpenGL (+Y) normal map");
    assert!(!dir.exists());
    let o = proctex(&["bake", "marble", "-o", d, "--size", "8", "--ao"]);
    assert_clean_failure(&o, "no output plays the height role");
    assert!(!dir.exists());
    // A role bound to a missing output, with its line and column.
    let doc = write(
        tmp.path(),
        "bad.toml",
        &(proctex::presets::find("pebbles").unwrap().text.to_string()
            + "\n[material]\nmetallic = \"metal\"\n"),
    );
    let o = proctex(&["bake", &doc, "-o", d, "--size", "8"]);
    assert_clean_failure(
        &o,
        "material role 'metallic' names undefined output 'metal'",
    );
    assert!(stderr(&o).contains("bad.toml:"), "{}", stderr(&o));
    assert!(!dir.exists());
}
