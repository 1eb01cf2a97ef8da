//! Graph materials in the ray tracer, `proctex preview` and `proctex caustics`.

mod common;
use common::{assert_clean_failure, files_in, proctex, stderr};

use proctex::material::{GraphMaterial, MaterialMapping, DEFAULT_H, DEFAULT_KD};
use proctex::preview::{
    graph_preview_scene, render_preview, PreviewError, PreviewObject, PreviewSettings,
};
use proctex::render::{ShadingContext, SurfaceShader, Vec3};
use proctex::tables::load::{load_table, LoadOptions};
use proctex::Graph;

fn graph(text: &str) -> Graph {
    Graph::compile(&proctex::parse(text, None).unwrap()).unwrap()
}

fn preset(name: &str) -> Graph {
    graph(proctex::presets::find(name).unwrap().text)
}

/// The hit of the pixel-centre ray with the unit sphere at the origin, found here by
/// solving |o + t d|² = 1 (independently of the renderer's intersection code).
fn sphere_hit(x: usize, y: usize, w: usize, h: usize) -> Option<Vec3> {
    let scene = graph_preview_scene(
        &GraphMaterial::new(&preset("marble")).unwrap(),
        &PreviewObject::Sphere,
        true,
    );
    let cr = scene.camera.ray(x as f64 + 0.5, y as f64 + 0.5, w, h, 1.0);
    let (o, d) = (cr.ray.origin, cr.ray.dir);
    let a = d.dot(d);
    let b = o.dot(d);
    let c = o.dot(o) - 1.0;
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / a;
    (t > 0.0).then(|| o + d * t)
}

/// Pixels (x, y) of a `n × n` image on a grid over the sphere, away from its silhouette.
fn sphere_pixels(n: usize) -> Vec<(usize, usize, Vec3)> {
    let mut v = Vec::new();
    for y in (2..n).step_by(5) {
        for x in (2..n).step_by(5) {
            if let Some(p) = sphere_hit(x, y, n, n) {
                let q = sphere_hit(x + 1, y, n, n).and(sphere_hit(x, y + 1, n, n));
                if q.is_some() && x > 0 && y > 0 && sphere_hit(x - 1, y - 1, n, n).is_some() {
                    v.push((x, y, p));
                }
            }
        }
    }
    v
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() <= 1e-4 * (1.0 + b.abs())
}

#[test]
fn solid_sphere_preview_equals_the_graph_at_the_hit_points() {
    let n = 48;
    let g = preset("marble");
    let program = &g.output(Some("color")).unwrap().program;
    let m = GraphMaterial::new(&g).unwrap();
    let settings = PreviewSettings {
        width: n,
        height: n,
        spp: 1,
        threads: Some(1),
        unlit: true,
        ..PreviewSettings::default()
    };
    let img = render_preview(&m, &PreviewObject::Sphere, &settings, None).unwrap();
    let pixels = sphere_pixels(n);
    assert!(
        pixels.len() >= 20,
        "only {} pixels on the sphere",
        pixels.len()
    );
    let mut distinct = std::collections::BTreeSet::new();
    for &(x, y, p) in &pixels {
        let want = program.eval_point([p.x as f32, p.y as f32, p.z as f32, 0.0]);
        let got = img.pixel(x, y);
        for k in 0..3 {
            assert!(
                close(got[k], want[k]),
                "pixel ({x}, {y}) channel {k}: {got:?} vs {want:?}"
            );
        }
        distinct.insert(got[0].to_bits());
    }
    // A textured sphere, not a constant.
    assert!(
        distinct.len() > pixels.len() / 2,
        "{} distinct values",
        distinct.len()
    );

    // Through the CLI, as a linear EXR: the same values.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ball.exr");
    let size = format!("{n}x{n}");
    let o = proctex(&[
        "preview",
        "marble",
        "-o",
        out.to_str().unwrap(),
        "--size",
        &size,
        "--spp",
        "1",
        "--unlit",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = load_table(&out, LoadOptions::default()).unwrap();
    assert_eq!((t.width(), t.height(), t.channels()), (n, n, 3));
    for &(x, y, _) in &pixels {
        let got = t.texel(x, n - 1 - y);
        assert_eq!(got, img.pixel(x, y), "pixel ({x}, {y})");
    }
}

#[test]
fn uv_and_spherical_mappings_evaluate_at_the_surface_coordinates() {
    let g = preset("bumpy");
    let program = &g.output(Some("color")).unwrap().program;
    // A hit on the unit sphere with its uv as the sphere shape gives it.
    let p = Vec3::new(0.3, 0.5, -0.2);
    let p = p * (1.0 / p.length());
    let mut ctx = ShadingContext::at_point(p, p);
    let phi = (-p.z).atan2(p.x).rem_euclid(std::f64::consts::TAU);
    let u = phi / std::f64::consts::TAU;
    let v = 1.0 - p.y.acos() / std::f64::consts::PI;
    ctx.texture.uv = [u as f32, v as f32];
    let uv = GraphMaterial::new(&g)
        .unwrap()
        .with_mapping(MaterialMapping::Uv);
    let want = program.eval_point([u as f32, v as f32, 0.0, 0.0]);
    assert_eq!(uv.shade(&ctx).colour.x, f64::from(want[0]));
    // The polar mapping computes the same (u, v) from the point (in f32).
    let sph = GraphMaterial::new(&g)
        .unwrap()
        .with_mapping(MaterialMapping::Spherical);
    let got = sph.shade(&ctx).colour.x as f32;
    assert!((got - want[0]).abs() < 1e-3, "{got} vs {}", want[0]);
    // At the pole u is 0 and v is 1: finite, no NaN.
    let pole = ShadingContext::at_point(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
    let want = program.eval_point([0.0, 1.0, 0.0, 0.0]);
    assert_eq!(sph.shade(&pole).colour.x, f64::from(want[0]));
    let field = SurfaceShader::height(&sph).expect("bumpy has a height");
    assert!(field.height(&pole.texture).is_finite());
    // The bump is strength × height.
    let h = g
        .output(Some("height"))
        .unwrap()
        .program
        .eval_point([0.0, 1.0, 0.0, 0.0])[0];
    let half = sph.clone().with_bump(0.5);
    let b = SurfaceShader::height(&half).unwrap().height(&pole.texture);
    assert_eq!(b, (0.5 * f64::from(h)) as f32);
    assert!(SurfaceShader::height(&sph.with_bump(0.0)).is_none());
}

#[test]
fn scalar_outputs_drive_grey_colour_and_phong_parameters() {
    let g = graph(
        r#"
format = "proctex/1"
[nodes.board]
type = "checker"
frequency = 2.0
[nodes.shine]
type = "scale_bias"
source = { ref = "board" }
scale = 0.5
bias = 0.25
[outputs.mask]
node = "board"
range = [0.0, 2.0]
[outputs.ks]
node = "shine"
"#,
    );
    let m = GraphMaterial::new(&g).unwrap();
    let mask = &g.output(Some("mask")).unwrap().program;
    let shine = &g.output(Some("ks")).unwrap().program;
    for p in [[0.1, 0.1, 0.0], [0.6, 0.1, 0.0]] {
        let ctx = ShadingContext::at_point(Vec3::new(p[0], p[1], p[2]), Vec3::new(0.0, 0.0, 1.0));
        let s = m.shade(&ctx);
        let pt = [p[0] as f32, p[1] as f32, 0.0, 0.0];
        // The first output (no `color`) as grey through its range [0, 2].
        let grey = f64::from(mask.eval_point(pt)[0]) / 2.0;
        assert_eq!(s.colour, Vec3::splat(grey));
        assert_eq!(s.ks, f64::from(shine.eval_point(pt)[0]));
        assert_eq!((s.kd, s.h), (DEFAULT_KD, DEFAULT_H));
    }
    // A colour where a scalar parameter is needed is refused.
    let bad = graph(
        r##"
format = "proctex/1"
[nodes.c]
type = "mix"
a = "#ff0000"
b = "#0000ff"
t = 0.5
[outputs.color]
node = "c"
[outputs.kd]
node = "c"
"##,
    );
    let e = GraphMaterial::new(&bad).unwrap_err();
    assert!(e.to_string().contains("'kd'"), "{e}");
}

#[test]
fn one_and_two_threads_give_identical_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(format!("t{threads}.png"));
        let o = proctex(&[
            "preview",
            "bumpy",
            "-o",
            out.to_str().unwrap(),
            "--size",
            "40x32",
            "--spp",
            "4",
            "--mapping",
            "spherical",
            "--threads",
            threads,
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        bytes.push(std::fs::read(&out).unwrap());
    }
    assert_eq!(bytes[0], bytes[1]);
    // Lit and bumped, the image is not flat.
    assert!(bytes[0].len() > 1000);
}

#[test]
fn bad_objects_fail_cleanly_and_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ball.png");
    let out_s = out.to_str().unwrap();
    let missing = dir.path().join("missing.obj");
    let o = proctex(&[
        "preview",
        "marble",
        "-o",
        out_s,
        "--object",
        missing.to_str().unwrap(),
    ]);
    assert_clean_failure(&o, "missing.obj");
    let broken = dir.path().join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n").unwrap();
    let o = proctex(&[
        "preview",
        "marble",
        "-o",
        out_s,
        "--object",
        broken.to_str().unwrap(),
    ]);
    assert_clean_failure(&o, "line 4");
    let o = proctex(&["preview", "marble", "-o", out_s, "--object", "cone"]);
    assert_clean_failure(&o, "unknown object 'cone'");
    let o = proctex(&["preview", "marble", "-o", out_s, "--spp", "3"]);
    assert_clean_failure(&o, "square");
    let o = proctex(&["preview", "marble", "-o", out_s, "--mapping", "polar"]);
    assert!(
        !o.status.success() && stderr(&o).contains("spherical"),
        "{}",
        stderr(&o)
    );
    assert_eq!(files_in(dir.path()), vec!["broken.obj"]);
    // The library reports the same errors as values.
    assert!(matches!(
        PreviewObject::parse("cone"),
        Err(PreviewError::Object(_))
    ));
}

#[test]
fn a_valid_obj_and_a_scene_file_render() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("tet.obj");
    std::fs::write(
        &obj,
        "v 0 1 0\nv -1 -1 1\nv 1 -1 1\nv 0 -1 -1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n",
    )
    .unwrap();
    let out = dir.path().join("tet.png");
    let o = proctex(&[
        "preview",
        "wood",
        "-o",
        out.to_str().unwrap(),
        "--object",
        obj.to_str().unwrap(),
        "--size",
        "24",
        "--spp",
        "1",
        "--mapping",
        "triplanar",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.is_file());
    let scene = dir.path().join("scene.toml");
    std::fs::write(
        &scene,
        "[render]\nwidth = 20\nheight = 12\n[camera]\nposition = [0, 1, 4]\nlook_at = [0, 0, 0]\n\
         [[object]]\nshape = \"sphere\"\nmaterial = \"marble\"\n\
         [[object]]\nshape = \"plane\"\nmaterial = \"matte\"\ntranslate = [0, -1, 0]\n\
         [[light]]\nkind = \"directional\"\ndirection = [1, 1, 1]\n",
    )
    .unwrap();
    let out = dir.path().join("scene.png");
    let o = proctex(&[
        "preview",
        "--scene",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = load_table(&out, LoadOptions::default()).unwrap();
    assert_eq!((t.width(), t.height()), (20, 12));
    // An unknown material name is a one-line error.
    std::fs::write(&scene, "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 0, 0]\n[[object]]\nshape = \"sphere\"\nmaterial = \"nope\"\n").unwrap();
    let bad = dir.path().join("bad.png");
    let o = proctex(&[
        "preview",
        "--scene",
        scene.to_str().unwrap(),
        "-o",
        bad.to_str().unwrap(),
    ]);
    assert_clean_failure(&o, "nope");
    assert!(!bad.exists());
}

#[test]
fn caustics_writes_the_image_and_an_energy_conserving_light_map() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("pool.png");
    let map = dir.path().join("map.exr");
    let o = proctex(&[
        "caustics",
        "-o",
        out.to_str().unwrap(),
        "--rays",
        "16384",
        "--map-size",
        "32",
        "--size",
        "40x24",
        "--spp",
        "1",
        "--lightmap",
        map.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = load_table(&out, LoadOptions::default()).unwrap();
    assert_eq!((img.width(), img.height(), img.channels()), (40, 24, 3));
    // One linear float channel `Y` (read with the exr crate: proctex-tables' loader reads
    // RGB(A) EXR only).
    let lm = exr::prelude::read_first_flat_layer_from_file(&map).unwrap();
    let layer = &lm.layer_data;
    assert_eq!((layer.size.0, layer.size.1), (32, 32));
    assert_eq!(layer.channel_data.list.len(), 1);
    let texels: Vec<f32> = layer.channel_data.list[0]
        .sample_data
        .values_as_f32()
        .collect();
    assert_eq!(texels.len(), 1024);
    let sum: f64 = texels.iter().map(|&v| f64::from(v)).sum();
    let lo = texels.iter().copied().fold(f32::INFINITY, f32::min);
    let hi = texels.iter().copied().fold(0.0f32, f32::max);
    let mean = sum / 1024.0;
    assert!((mean - 1.0).abs() < 1e-4, "mean irradiance {mean}");
    // The water focuses light: brighter and darker texels than flat water.
    assert!(lo < 1.0 && hi > 1.0, "{lo}..{hi}");
    // Bad parameters: one line, no file.
    let o = proctex(&[
        "caustics",
        "-o",
        dir.path().join("x.png").to_str().unwrap(),
        "--spp",
        "2",
    ]);
    assert_clean_failure(&o, "square");
    assert_eq!(files_in(dir.path()), vec!["map.exr", "pool.png"]);
}

#[test]
fn plane_card_with_uv_mapping_shows_the_unit_square() {
    let g = preset("checker");
    let program = &g.output(Some("color")).unwrap().program;
    let m = GraphMaterial::new(&g)
        .unwrap()
        .with_mapping(MaterialMapping::Uv);
    let n = 40;
    let settings = PreviewSettings {
        width: n,
        height: n,
        spp: 1,
        threads: Some(2),
        unlit: true,
        ..PreviewSettings::default()
    };
    let img = render_preview(&m, &PreviewObject::Plane, &settings, None).unwrap();
    let scene = graph_preview_scene(&m, &PreviewObject::Plane, true);
    // The card: the plane through the origin with normal (0, cos 70°, sin 70°); object
    // space is world space turned back by −70° about x.
    let (s, c) = 70f64.to_radians().sin_cos();
    let normal = Vec3::new(0.0, c, s);
    let mut checked = 0;
    for y in (1..n).step_by(3) {
        for x in (1..n).step_by(3) {
            let cr = scene.camera.ray(x as f64 + 0.5, y as f64 + 0.5, n, n, 1.0);
            let t = -cr.ray.origin.dot(normal) / cr.ray.dir.dot(normal);
            let p = cr.ray.origin + cr.ray.dir * t;
            // Inverse rotation about x: y_o = c·y + s·z, z_o = −s·y + c·z.
            let (xo, zo) = (p.x, -s * p.y + c * p.z);
            let (u, v) = ((1.0 + xo) * 0.5, (1.0 - zo) * 0.5);
            let inside = |a: f64| (0.0..1.0).contains(&a);
            // Away from the card's edges and the squares' edges (8 per side).
            let clear = |a: f64| ((a * 8.0).fract() - 0.5).abs() < 0.35;
            if !(inside(u) && inside(v) && clear(u) && clear(v)) {
                continue;
            }
            let want = program.eval_point([u as f32, v as f32, 0.0, 0.0]);
            assert_eq!(
                img.pixel(x, y),
                [want[0], want[1], want[2]],
                "pixel ({x}, {y}) uv ({u}, {v})"
            );
            checked += 1;
        }
    }
    assert!(checked >= 20, "only {checked} pixels checked");
}

#[test]
fn a_material_footprint_from_ray_differentials_filters_and_zero_is_point_sampling() {
    let checker = graph(
        "format = \"proctex/1\"\n[nodes.c]\ntype = \"checker_aa\"\nfrequency = 8.0\n[outputs.color]\nnode = \"c\"\n",
    );
    let m = GraphMaterial::new(&checker).unwrap();
    let filtered = m.clone().with_footprint(true);
    for k in 0..50 {
        let p = Vec3::new(0.013 * k as f64, 0.37 + 0.007 * k as f64, 0.2);
        let mut ctx = ShadingContext::at_point(p, Vec3::new(0.0, 0.0, 1.0));
        // No differentials: a zero footprint, the point-sampled colour bit for bit.
        assert_eq!(m.shade(&ctx).colour, filtered.shade(&ctx).colour);
        // One whole checker period (two squares of 1/8) along both axes: mid grey.
        ctx.texture.dpdx = [0.25, 0.0, 0.0];
        ctx.texture.dpdy = [0.0, 0.25, 0.0];
        let c = filtered.shade(&ctx).colour;
        assert!((c.x - 0.5).abs() < 1e-5, "{c:?}");
        let point = m.shade(&ctx).colour.x;
        assert!(
            point == 0.0 || point == 1.0,
            "point sampling ignores it: {point}"
        );
    }
}

#[test]
fn the_receding_ground_loses_its_far_aliasing_under_footprints_and_keeps_near_rows() {
    let settings = PreviewSettings {
        width: 160,
        height: 100,
        spp: 1,
        unlit: true,
        ..PreviewSettings::default()
    };
    // Turbulence whose finest octave has 1.5 · 2³ = 12 cycles per texture unit.
    let turbulence = graph(
        "format = \"proctex/1\"\n[nodes.t]\ntype = \"fractal\"\nkind = \"turbulence\"\nsource = { type = \"perlin\", frequency = 1.5 }\noctaves = 4\n[outputs.color]\nnode = \"t\"\nrange = [0.0, 0.6]\n",
    );
    let m = GraphMaterial::new(&turbulence)
        .unwrap()
        .with_mapping(MaterialMapping::Uv);
    let point = render_preview(&m, &PreviewObject::Ground, &settings, None).unwrap();
    let filtered = render_preview(
        &m.clone().with_footprint(true),
        &PreviewObject::Ground,
        &settings,
        None,
    )
    .unwrap();
    let row = |img: &[f32], r: usize| -> f64 {
        // Mean squared difference of horizontal neighbours (green channel) along row r.
        let g: Vec<f64> = (0..160)
            .map(|i| f64::from(img[(r * 160 + i) * 3 + 1]))
            .collect();
        g.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum::<f64>() / 159.0
    };
    // Rows 12–20 lie just below the horizon: dozens of texture units per pixel.
    let (ep, ef): (f64, f64) = (12..20)
        .map(|r| (row(&point.rgb, r), row(&filtered.rgb, r)))
        .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    assert!(ef < 0.01 * ep, "far rows: {ep} point, {ef} filtered");
    // The bottom rows resolve every octave (a pixel spans under 0.1 of a cycle of the
    // finest): their pixels keep their bits.
    let near = 80 * 160 * 3..point.rgb.len();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&point.rgb[near.clone()]), bits(&filtered.rgb[near]));
}

#[test]
fn the_cli_previews_the_ground_with_and_without_footprints() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let mut args = vec![
            "preview",
            "clouds",
            "--object",
            "ground",
            "--mapping",
            "uv",
            "--spp",
            "1",
            "--size",
            "48x32",
            "--unlit",
            "-q",
            "-o",
        ];
        let path = out.to_str().unwrap().to_string();
        args.push(&path);
        args.extend_from_slice(extra);
        let o = proctex(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(&out).unwrap()
    };
    let point = run("point.png", &[]);
    let filtered = run("filtered.png", &["--footprint"]);
    assert!(point != filtered, "the far ground is filtered");
    let o = proctex(&["preview", "clouds", "--object", "floor", "-o", "x.png"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("ground"), "{}", stderr(&o));
}
