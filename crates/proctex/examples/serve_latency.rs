//! Edit-to-picture latency of the playground's API, from request to last byte, on a real
//! server over loopback (this process serves and asks):
//!
//! - a 512 × 512 `marble` render through `POST /api/render` (the document already
//!   compiled once, as while editing), and the same with a new document each time (every
//!   request recompiles);
//! - the first coarse frame after a pan: the view's 16 coarse 32² tiles of a region not
//!   seen before, four requests in flight as the page sends them, and the first of them.
//!
//! `cargo run --release -p proctex --example serve_latency` prints the medians and 90th
//! percentiles over 40 runs.

use std::net::SocketAddr;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use proctex::serve::{Config, Limits};

fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .timeout_global(Some(Duration::from_secs(60)))
        .build()
        .into()
}

fn post(agent: &ureq::Agent, url: &str, body: &str) -> usize {
    let mut r = agent.post(url).send(body).expect("request");
    r.body_mut().read_to_vec().expect("body").len()
}

fn summary(name: &str, mut ms: Vec<f64>) {
    ms.sort_by(f64::total_cmp);
    let q = |p: f64| ms[((ms.len() - 1) as f64 * p).round() as usize];
    println!(
        "{name:<52} median {:>7.1} ms   p90 {:>7.1} ms",
        q(0.5),
        q(0.9)
    );
}

fn main() {
    let (tx, rx) = mpsc::channel::<SocketAddr>();
    std::thread::spawn(move || {
        let config = Config {
            assets: None,
            limits: Limits::default(),
        };
        proctex::serve::run("127.0.0.1:0".parse().unwrap(), config, |a| {
            tx.send(a).unwrap()
        })
        .unwrap();
    });
    let base = format!("http://{}", rx.recv().unwrap());
    let marble = proctex::presets::find("marble").unwrap().text;
    let a = agent();
    let runs = 40;

    let url = format!("{base}/api/render?width=512&height=512");
    post(&a, &url, marble);
    let ms: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            post(&a, &url, marble);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    summary("512² marble, compiled document", ms);

    let ms: Vec<f64> = (0..runs)
        .map(|k| {
            let doc = format!("{marble}\n# edit {k}\n");
            let t = Instant::now();
            post(&a, &url, &doc);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    summary("512² marble, every request a new document", ms);

    // A pan to a new place: 4 × 4 coarse tiles of 0.25 × 0.25, four in flight.
    let mut first = Vec::new();
    let mut all = Vec::new();
    for k in 0..runs {
        let ox = 10.0 + k as f64;
        let urls: Vec<String> = (0..16)
            .map(|i| {
                let (ix, iy) = ((i % 4) as f64, (i / 4) as f64);
                format!(
                    "{base}/api/render?width=32&height=32&x0={}&y0={}&x1={}&y1={}",
                    ox + ix * 0.25,
                    iy * 0.25,
                    ox + (ix + 1.0) * 0.25,
                    (iy + 1.0) * 0.25
                )
            })
            .collect();
        let t = Instant::now();
        let (done_tx, done_rx) = mpsc::channel::<f64>();
        std::thread::scope(|s| {
            for lane in 0..4 {
                let urls = &urls;
                let done_tx = done_tx.clone();
                s.spawn(move || {
                    let a = agent();
                    for u in urls.iter().skip(lane).step_by(4) {
                        post(&a, u, marble);
                        done_tx.send(t.elapsed().as_secs_f64() * 1e3).unwrap();
                    }
                });
            }
        });
        drop(done_tx);
        let times: Vec<f64> = done_rx.iter().collect();
        first.push(times.iter().copied().fold(f64::MAX, f64::min));
        all.push(t.elapsed().as_secs_f64() * 1e3);
    }
    summary("pan: first coarse 32² tile", first);
    summary("pan: all 16 coarse tiles (the first coarse frame)", all);
}
