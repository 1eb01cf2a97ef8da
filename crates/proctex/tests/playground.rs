//! The playground in a real browser: `web/e2e/e2e.mjs` drives Debian's headless Chromium
//! with playwright-core against `proctex serve` (this build's binary). Needs Node.js,
//! `npm ci --prefix crates/proctex/web` and `/usr/bin/chromium` (`apt-get install -y
//! chromium`); `.ci/run` installs them. Screenshots land in `target/playground/`.

use std::path::Path;
use std::process::Command;

#[test]
fn the_page_works_in_a_real_browser() {
    let web = Path::new(env!("CARGO_MANIFEST_DIR")).join("web");
    assert!(
        web.join("node_modules/playwright-core").is_dir(),
        "playwright-core is not installed: run `npm ci --prefix crates/proctex/web`"
    );
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    assert!(
        Path::new(&chromium).exists(),
        "no Chromium at {chromium}: run `apt-get install -y chromium` (or set CHROMIUM)"
    );
    let shots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/playground");
    let o = Command::new("node")
        .current_dir(&web)
        .arg("e2e/e2e.mjs")
        .arg(env!("CARGO_BIN_EXE_proctex"))
        .arg(&shots)
        .env("CHROMIUM", &chromium)
        .output()
        .expect("run node (Node.js is needed for the browser tests)");
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "browser tests failed:\n{out}\n{err}");
    assert!(out.contains("8 checks passed"), "{out}");
}
