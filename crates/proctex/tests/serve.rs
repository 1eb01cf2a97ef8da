//! The playground's HTTP API on a real server bound to a random loopback port: every
//! endpoint, byte equality with the CLI, errors with line and column, the assets folder
//! rules, size limits, many clients at once, and cancellation.

mod common;
use common::{proctex, stderr};

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use proctex::serve::{Config, Limits};
use serde_json::Value;

/// Starts a server with `assets` and `limits` on a free port.
fn start(assets: Option<PathBuf>, limits: Limits) -> String {
    let (tx, rx) = mpsc::channel::<SocketAddr>();
    std::thread::spawn(move || {
        let config = Config { assets, limits };
        let addr: SocketAddr = "127.0.0.1:0".parse().unwrap();
        proctex::serve::run(addr, config, |a| tx.send(a).unwrap()).unwrap();
    });
    let addr = rx
        .recv_timeout(Duration::from_secs(20))
        .expect("server started");
    format!("http://{addr}")
}

fn server() -> String {
    start(None, Limits::default())
}

fn agent(timeout: Duration) -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(timeout))
        .build()
        .into()
}

struct Answer {
    status: u16,
    content_type: String,
    body: Vec<u8>,
}

impl Answer {
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|_| panic!("not JSON: {}", String::from_utf8_lossy(&self.body)))
    }
}

fn answer(mut r: ureq::http::Response<ureq::Body>) -> Answer {
    let content_type = r
        .headers()
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_string();
    let status = r.status().as_u16();
    let body = r
        .body_mut()
        .with_config()
        .limit(256 << 20)
        .read_to_vec()
        .unwrap();
    Answer {
        status,
        content_type,
        body,
    }
}

fn get(base: &str, path: &str) -> Answer {
    answer(
        agent(Duration::from_secs(60))
            .get(format!("{base}{path}"))
            .call()
            .unwrap(),
    )
}

fn post(base: &str, path: &str, body: &str) -> Answer {
    answer(
        agent(Duration::from_secs(60))
            .post(format!("{base}{path}"))
            .send(body)
            .unwrap(),
    )
}

fn preset(name: &str) -> &'static str {
    proctex::presets::find(name).unwrap().text
}

/// The bytes `proctex render` writes for `args`.
fn cli_render(doc: &str, out_name: &str, args: &[&str]) -> Vec<u8> {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join(out_name);
    let mut all = vec!["render", doc, "-o", out.to_str().unwrap(), "--quiet"];
    all.extend_from_slice(args);
    let o = proctex(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::read(out).unwrap()
}

#[test]
fn presets_nodes_schema_and_the_page() {
    let base = server();
    let list = get(&base, "/api/presets").json();
    let names: Vec<&str> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names.len(), proctex::presets::PRESETS.len());
    assert!(names.contains(&"marble") && names.contains(&"pebbles"));
    assert!(list[0]["description"].as_str().unwrap().len() > 10);
    let marble = get(&base, "/api/presets/marble");
    assert_eq!(marble.status, 200);
    assert_eq!(marble.body, preset("marble").as_bytes());
    let missing = get(&base, "/api/presets/nope");
    assert_eq!(missing.status, 404);
    assert!(missing.json()["message"]
        .as_str()
        .unwrap()
        .contains("marble"));

    let nodes = get(&base, "/api/nodes").json();
    let all = nodes["nodes"].as_array().unwrap();
    assert_eq!(all.len(), proctex::graph::registry::all().len());
    let fractal = all.iter().find(|n| n["name"] == "fractal").unwrap();
    let octaves = fractal["params"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "octaves")
        .unwrap();
    assert_eq!(
        (octaves["type"].clone(), octaves["min"].clone()),
        ("integer".into(), 1.into())
    );
    let kind = fractal["params"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "kind")
        .unwrap();
    assert!(kind["choices"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c == "turbulence"));

    let schema = get(&base, "/api/schema").json();
    assert_eq!(
        schema["$schema"],
        "https://json-schema.org/draft/2020-12/schema"
    );
    assert_eq!(
        schema["$defs"]["node_perlin"]["properties"]["type"]["const"],
        "perlin"
    );
    assert!(schema["properties"]["material"]["properties"]["metallic"].is_object());

    let page = get(&base, "/");
    assert_eq!(page.status, 200);
    assert!(page.content_type.starts_with("text/html"));
    let html = String::from_utf8(page.body).unwrap();
    assert!(html.contains("/assets/app.js"));
    // Nothing is fetched from elsewhere: every script and style is ours.
    assert!(!html.contains("http://") && !html.contains("https://"));
    let js = get(&base, "/assets/app.js");
    assert_eq!(js.status, 200);
    assert!(js.content_type.starts_with("text/javascript"));
    assert!(js.body.len() > 10_000);
    assert_eq!(get(&base, "/assets/nothing.js").status, 404);
}

#[test]
fn validate_answers_outputs_or_the_error_with_line_and_column() {
    let base = server();
    let ok = post(&base, "/api/validate", preset("pebbles"));
    assert_eq!(ok.status, 200);
    let v = ok.json();
    assert_eq!(v["ok"], true);
    let outs: Vec<&str> = v["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["name"].as_str().unwrap())
        .collect();
    assert_eq!(outs, ["color", "height", "kd", "ks", "h"]);
    assert!(v["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|n| n["name"] == "creases"));

    let bad = post(
        &base,
        "/api/validate",
        "format = \"proctex/1\"\n[nodes.n]\ntype = \"perlin\"\nfrequency = -3.0\n[outputs.c]\nnode = \"n\"\n",
    );
    assert_eq!(bad.status, 422);
    let e = bad.json();
    assert_eq!(
        (e["line"].clone(), e["column"].clone()),
        (4.into(), 13.into())
    );
    assert_eq!(
        (e["node"].clone(), e["key"].clone()),
        ("n".into(), "frequency".into())
    );
    assert!(
        e["message"].as_str().unwrap().contains("out of range"),
        "{e}"
    );
    let syntax = post(&base, "/api/validate", "format = \"proctex/1\"\n[nodes.n\n");
    assert_eq!(syntax.status, 422);
    assert_eq!(syntax.json()["line"], 2);
    // The same 422 from the render route.
    let r = post(&base, "/api/render", "format = \"proctex/1\"\n[nodes.n\n");
    assert_eq!(r.status, 422);
    assert_eq!(r.json()["line"], 2);
}

#[test]
fn renders_are_the_bytes_the_cli_writes() {
    let base = server();
    let tmp = tempfile::tempdir().unwrap();
    let marble = tmp.path().join("marble.toml");
    std::fs::write(&marble, preset("marble")).unwrap();
    let m = marble.to_str().unwrap();
    for (query, name, args) in [
        ("width=64&height=48", "a.png", vec!["--size", "64x48"]),
        (
            "width=40&height=40&x0=-1&y0=-0.5&x1=2&y1=1.5",
            "b.png",
            vec!["--size", "40", "--region", "-1,-0.5,2,1.5"],
        ),
        (
            "width=32&height=32&format=exr",
            "c.exr",
            vec!["--size", "32"],
        ),
        (
            "width=24&height=24&depth=16&t=1.5",
            "d.png",
            vec!["--size", "24", "--depth", "16", "--time", "1.5"],
        ),
    ] {
        let api = post(&base, &format!("/api/render?{query}"), preset("marble"));
        assert_eq!(
            api.status,
            200,
            "{query}: {}",
            String::from_utf8_lossy(&api.body)
        );
        let want = if name.ends_with("exr") {
            "image/x-exr"
        } else {
            "image/png"
        };
        assert_eq!(api.content_type, want);
        assert!(
            api.body == cli_render(m, name, &args),
            "{query}: bytes differ from the CLI"
        );
    }
    // A scalar output by name.
    let pebbles = tmp.path().join("pebbles.toml");
    std::fs::write(&pebbles, preset("pebbles")).unwrap();
    let api = post(
        &base,
        "/api/render?width=32&output=height",
        preset("pebbles"),
    );
    let cli = cli_render(
        pebbles.to_str().unwrap(),
        "h.png",
        &["--size", "32", "--output", "height"],
    );
    assert!(api.body == cli);
    // A node's own output differs from the output, and equals an output naming that node.
    let node = post(
        &base,
        "/api/render?width=32&node=creases",
        preset("pebbles"),
    );
    assert_eq!(node.status, 200);
    assert!(node.body != api.body);
    let with_output = format!(
        "{}\n[outputs.creases_out]\nnode = \"creases\"\n",
        preset("pebbles")
    );
    let named = post(
        &base,
        "/api/render?width=32&output=creases_out",
        &with_output,
    );
    assert!(node.body == named.body);
    // Bad parameters are 400 with a message.
    for q in [
        "width=0",
        "width=100000",
        "format=gif",
        "depth=12",
        "x0=1&x1=1",
        "t=nan",
        "output=nope",
        "node=nope",
    ] {
        let r = post(&base, &format!("/api/render?{q}"), preset("marble"));
        assert_eq!(r.status, 400, "{q}");
        assert!(!r.json()["message"].as_str().unwrap().is_empty());
    }
}

#[test]
fn preview_analyze_and_bake_answer() {
    let base = server();
    let p = post(
        &base,
        "/api/preview?width=64&height=48&object=torus&spp=4&yaw=30",
        preset("pebbles"),
    );
    assert_eq!(p.status, 200);
    let img = image_size(&p.body);
    assert_eq!(img, (64, 48));
    let turned = post(
        &base,
        "/api/preview?width=64&height=48&object=torus&spp=4&yaw=60",
        preset("pebbles"),
    );
    assert!(turned.body != p.body, "orbiting changes the picture");
    // The ground with footprints: its far rows are filtered, so the picture changes; a bad
    // flag is a 400.
    let ground = |q: &str| {
        post(
            &base,
            &format!("/api/preview?width=64&height=48&object=ground&spp=1{q}"),
            preset("clouds"),
        )
    };
    let (point, filtered) = (ground(""), ground("&footprint=true"));
    assert_eq!((point.status, filtered.status), (200, 200));
    assert!(
        point.body != filtered.body,
        "footprints filter the far ground"
    );
    assert_eq!(ground("&footprint=maybe").status, 400);
    assert_eq!(
        post(&base, "/api/preview?object=/etc/passwd", preset("pebbles")).status,
        400
    );
    assert_eq!(
        post(&base, "/api/preview?spp=1000", preset("pebbles")).status,
        400
    );

    let a = post(&base, "/api/analyze?size=64", preset("clouds")).json();
    assert_eq!(a["width"], 64);
    let counts: u64 = a["histogram"]["counts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_u64().unwrap())
        .sum();
    assert_eq!(counts, 64 * 64);
    assert!(
        a["fit"]["slope"].as_f64().unwrap() < 0.0,
        "fBm has a falling spectrum"
    );
    assert!(a["render_ms"].as_f64().unwrap() >= 0.0);

    let zip = post(&base, "/api/bake?size=32&tileable=true", preset("pebbles"));
    assert_eq!(zip.status, 200);
    assert_eq!(zip.content_type, "application/zip");
    let names = zip_names(&zip.body);
    for f in ["albedo.png", "normal.png", "orm.png", "material.glb"] {
        assert!(names.iter().any(|n| n == f), "{f} not in {names:?}");
    }
}

fn image_size(png_bytes: &[u8]) -> (u32, u32) {
    let dec = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let r = dec.read_info().unwrap();
    (r.info().width, r.info().height)
}

/// The file names of a zip archive, from its central directory.
fn zip_names(b: &[u8]) -> Vec<String> {
    let mut names = Vec::new();
    let mut i = 0;
    while i + 46 <= b.len() {
        if b[i..i + 4] == [0x50, 0x4b, 0x01, 0x02] {
            let n = u16::from_le_bytes([b[i + 28], b[i + 29]]) as usize;
            names.push(String::from_utf8_lossy(&b[i + 46..i + 46 + n]).into_owned());
            i += 46 + n;
        } else {
            i += 1;
        }
    }
    names
}

fn write_png(path: &Path) {
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), 2, 2);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()
        .unwrap()
        .write_image_data(&[0, 255, 255, 0])
        .unwrap();
}

fn image_doc(path: &str) -> String {
    format!(
        "format = \"proctex/1\"\n[nodes.t]\ntype = \"image\"\npath = \"{path}\"\n[outputs.c]\nnode = \"t\"\n"
    )
}

#[test]
fn image_nodes_read_only_inside_the_assets_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let assets = tmp.path().join("assets");
    std::fs::create_dir_all(assets.join("sub")).unwrap();
    write_png(&assets.join("sub/tex.png"));
    let outside = tmp.path().join("secret.png");
    write_png(&outside);
    std::os::unix::fs::symlink(&outside, assets.join("link.png")).unwrap();
    let base = start(Some(assets.clone()), Limits::default());

    let ok = post(&base, "/api/render?width=8", &image_doc("sub/tex.png"));
    assert_eq!(ok.status, 200, "{}", String::from_utf8_lossy(&ok.body));
    for (path, why) in [
        (outside.to_str().unwrap(), "absolute paths are not allowed"),
        ("../secret.png", "'..' is not allowed"),
        ("sub/../../secret.png", "'..' is not allowed"),
        ("link.png", "outside the assets folder"),
    ] {
        let r = post(&base, "/api/render?width=8", &image_doc(path));
        assert_eq!(r.status, 403, "{path}");
        let e = r.json();
        assert!(e["message"].as_str().unwrap().contains(why), "{path}: {e}");
        assert_eq!(
            (e["node"].clone(), e["key"].clone()),
            ("t".into(), "path".into())
        );
    }
    // A missing file inside is a 422 naming the file, not a 403.
    let r = post(&base, "/api/render?width=8", &image_doc("none.png"));
    assert_eq!(r.status, 422);
    // Without an assets folder, no file at all.
    let base = server();
    let r = post(&base, "/api/render?width=8", &image_doc("sub/tex.png"));
    assert_eq!(r.status, 403);
    assert!(r.json()["message"]
        .as_str()
        .unwrap()
        .contains("not allowed"));
}

#[test]
fn oversize_requests_are_refused_before_the_work() {
    let limits = Limits {
        max_body: 4096,
        ..Limits::default()
    };
    let base = start(None, limits);
    let big = format!("{}\n# {}\n", preset("marble"), "x".repeat(8000));
    assert_eq!(post(&base, "/api/validate", &big).status, 413);
    let r = post(
        &base,
        "/api/render?width=4096&height=4096",
        preset("marble"),
    );
    assert_eq!(r.status, 400);
    assert!(r.json()["message"]
        .as_str()
        .unwrap()
        .contains("at most 4194304 pixels"));
    assert_eq!(
        post(&base, "/api/bake?size=4096", preset("marble")).status,
        400
    );
    assert_eq!(
        post(&base, "/api/analyze?size=100000", preset("marble")).status,
        400
    );
    // Over the work budget: 422 with the budget's message.
    let heavy = "format = \"proctex/1\"\n[nodes.a]\ntype = \"fractal\"\noctaves = 24\nsource = { type = \"fractal\", octaves = 24, source = { type = \"gabor\", density = 64.0 } }\n[outputs.c]\nnode = \"a\"\n";
    let r = post(&base, "/api/render?width=8", heavy);
    assert_eq!(r.status, 422);
    assert!(r.json()["message"].as_str().unwrap().contains("budget"));
}

#[test]
fn fifty_clients_at_once_all_get_their_own_picture() {
    let base = server();
    let names = ["marble", "wood", "pebbles", "clouds", "checker"];
    let expected: Vec<Vec<u8>> = names
        .iter()
        .map(|n| post(&base, "/api/render?width=48&height=32", preset(n)).body)
        .collect();
    let handles: Vec<_> = (0..50)
        .map(|k| {
            let base = base.clone();
            std::thread::spawn(move || {
                let n = names[k % names.len()];
                (k, post(&base, "/api/render?width=48&height=32", preset(n)))
            })
        })
        .collect();
    for h in handles {
        let (k, a) = h.join().unwrap();
        assert_eq!(a.status, 200, "request {k}");
        assert!(
            a.body == expected[k % names.len()],
            "request {k} got another picture"
        );
    }
}

const HEAVY: &str = "format = \"proctex/1\"\n[nodes.n]\ntype = \"fractal\"\noctaves = 24\nsource = { type = \"worley\", frequency = 4.0, dimensions = 3 }\n[outputs.v]\nnode = \"n\"\n";

fn stats(base: &str) -> Value {
    get(base, "/api/stats").json()
}

#[test]
fn a_superseded_render_stops_and_answers_409() {
    let base = server();
    let b = base.clone();
    // Several seconds of work at 2048², under the client key "slider".
    let slow = std::thread::spawn(move || {
        post(
            &b,
            "/api/render?width=2048&height=2048&client=slider",
            HEAVY,
        )
    });
    // Wait until it runs, then send the next value of the slider.
    for _ in 0..200 {
        if stats(&base)["running"].as_u64().unwrap() >= 1 {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let quick = post(&base, "/api/render?width=16&height=16&client=slider", HEAVY);
    assert_eq!(quick.status, 200);
    let old = slow.join().unwrap();
    assert_eq!(old.status, 409, "the superseded render ran to the end");
    assert!(old.json()["message"]
        .as_str()
        .unwrap()
        .contains("superseded"));
    assert!(stats(&base)["cancelled"].as_u64().unwrap() >= 1);
}

#[test]
fn a_render_whose_client_hangs_up_stops() {
    let base = server();
    let before = stats(&base);
    // The client gives up after 300 ms; the render would take seconds.
    let r = agent(Duration::from_millis(300))
        .post(format!("{base}/api/render?width=2048&height=2048"))
        .send(HEAVY);
    assert!(r.is_err(), "the request should time out on the client side");
    let mut cancelled = false;
    for _ in 0..300 {
        let s = stats(&base);
        if s["cancelled"].as_u64() > before["cancelled"].as_u64() && s["running"] == 0 {
            cancelled = true;
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        cancelled,
        "the abandoned render was not stopped: {}",
        stats(&base)
    );
    assert_eq!(
        stats(&base)["finished"],
        before["finished"],
        "it ran to the end"
    );
}
