//! The HTTP API: routes, parameters, errors as JSON.

use std::collections::hash_map::DefaultHasher;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::io::Write as _;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::body::{Body, Bytes};
use axum::extract::{DefaultBodyLimit, Path, Query, State as AxState};
use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde_json::{json, Value};

use proctex_graph::document::OutputDef;
use proctex_graph::error::Span;
use proctex_graph::{
    Budget, CompileOptions, CompiledOutput, Document, ErrorKind, Graph, GraphError,
};
use proctex_tables::write::{Depth, Format};

use crate::analyze::{analyze, Grid, Options as AnalyzeOptions};
use crate::bake::{bake_in_memory, BakeOptions};
use crate::gltf::PreviewMesh;
use crate::material::GraphMaterial;
use crate::output::{encode_output, render_output_until, RenderOptions, Stop};
use crate::preview::{render_preview_turned, PreviewObject, PreviewSettings};

use super::jobs::Jobs;
use super::{assets, Config};

/// An error answer: a status and a JSON body with at least `message`.
#[derive(Debug)]
pub(super) struct ApiError {
    status: StatusCode,
    body: Value,
    stop: Option<Stop>,
}

impl ApiError {
    fn new(status: StatusCode, message: String) -> Self {
        ApiError {
            status,
            body: json!({ "message": message }),
            stop: None,
        }
    }
    /// 400: a bad query parameter.
    pub(super) fn bad(message: String) -> Self {
        Self::new(StatusCode::BAD_REQUEST, message)
    }
    /// 503: no worker, or out of time.
    pub(super) fn busy(message: String) -> Self {
        Self::new(StatusCode::SERVICE_UNAVAILABLE, message)
    }
    /// 500.
    pub(super) fn internal(message: String) -> Self {
        Self::new(StatusCode::INTERNAL_SERVER_ERROR, message)
    }
    /// 409: a newer request of the same client replaced this one.
    pub(super) fn superseded() -> Self {
        let mut e = Self::new(
            StatusCode::CONFLICT,
            "superseded by a newer request of the same client".into(),
        );
        e.stop = Some(Stop::Cancelled);
        e
    }
    fn stopped(stop: Stop) -> Self {
        match stop {
            Stop::Cancelled => Self::superseded(),
            Stop::Deadline => {
                let mut e = Self::busy("the render took too long".into());
                e.stop = Some(Stop::Deadline);
                e
            }
        }
    }
    /// Whether the job stopped for `s`.
    pub(super) fn is_stop(&self, s: Stop) -> bool {
        self.stop == Some(s)
    }
    /// Names the time limit in a deadline message.
    pub(super) fn with_time(mut self, limit: Duration) -> Self {
        if self.stop == Some(Stop::Deadline) {
            self.body = json!({
                "message": format!("the render took longer than the limit of {} s; ask for a smaller size", limit.as_secs())
            });
        }
        self
    }
    /// 422 (403 for a refused file) with the graph error's location.
    fn graph(e: &GraphError) -> Self {
        let status = if e.kind == ErrorKind::Forbidden {
            StatusCode::FORBIDDEN
        } else {
            StatusCode::UNPROCESSABLE_ENTITY
        };
        ApiError {
            status,
            body: json!({
                "message": e.message,
                "line": e.line,
                "column": e.column,
                "node": e.node,
                "key": e.key,
                "kind": format!("{:?}", e.kind),
                "text": e.to_string(),
            }),
            stop: None,
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.status, Json(self.body)).into_response()
    }
}

type ApiResult<T> = Result<T, ApiError>;

/// Compiled graphs by (document, options), so panning and zooming do not recompile.
#[derive(Debug, Default)]
struct Cache {
    entries: Vec<(u64, Arc<Graph>)>,
}

const CACHE_ENTRIES: usize = 16;

/// The server's state.
#[derive(Debug)]
pub(super) struct State {
    config: Config,
    jobs: Jobs,
    cache: Mutex<Cache>,
}

impl State {
    /// The state for `config`.
    pub(super) fn new(config: Config) -> Self {
        let l = config.limits;
        State {
            jobs: Jobs::new(l.workers, l.max_time, l.queue_wait),
            cache: Mutex::new(Cache::default()),
            config,
        }
    }
}

type St = AxState<Arc<State>>;

/// Every route.
pub(super) fn routes(state: Arc<State>) -> Router {
    let max_body = state.config.limits.max_body;
    Router::new()
        .route("/", get(assets::index))
        .route("/assets/{file}", get(assets::file))
        .route("/api/presets", get(presets))
        .route("/api/presets/{name}", get(preset))
        .route("/api/nodes", get(nodes))
        .route("/api/schema", get(schema))
        .route("/api/stats", get(stats))
        .route("/api/validate", post(validate))
        .route("/api/render", post(render))
        .route("/api/preview", post(preview))
        .route("/api/analyze", post(analyze_route))
        .route("/api/bake", post(bake_route))
        .layer(DefaultBodyLimit::max(max_body))
        .with_state(state)
}

async fn presets() -> Json<Value> {
    let list: Vec<Value> = crate::presets::PRESETS
        .iter()
        .map(|p| {
            let description = p.document().map(|d| d.description).unwrap_or_default();
            json!({ "name": p.name, "description": description })
        })
        .collect();
    Json(json!(list))
}

async fn preset(Path(name): Path<String>) -> Response {
    match crate::presets::find(&name) {
        Some(p) => (
            [(header::CONTENT_TYPE, "application/toml; charset=utf-8")],
            p.text,
        )
            .into_response(),
        None => ApiError::new(
            StatusCode::NOT_FOUND,
            format!("no preset '{name}' (valid: {})", crate::presets::names()),
        )
        .into_response(),
    }
}

async fn nodes() -> Json<Value> {
    Json(proctex_graph::schema::registry_json())
}

async fn schema() -> Json<Value> {
    Json(proctex_graph::schema::schema())
}

async fn stats(AxState(s): St) -> Json<Value> {
    Json(s.jobs.stats.to_json())
}

fn text_of(body: &Bytes) -> ApiResult<&str> {
    std::str::from_utf8(body).map_err(|_| ApiError::bad("the document is not UTF-8 text".into()))
}

fn parse_doc(body: &Bytes) -> ApiResult<Document> {
    proctex_graph::load(text_of(body)?, Some("document")).map_err(|e| ApiError::graph(&e))
}

/// The graph of `doc` with one output: `output` (default: the first) or the named node's
/// own output for `node`.
fn compile(
    state: &State,
    body: &Bytes,
    doc: &Document,
    output: Option<&str>,
    node: Option<&str>,
    tileable: bool,
) -> ApiResult<Arc<Graph>> {
    let mut key = DefaultHasher::new();
    (body.as_ref(), output, node, tileable).hash(&mut key);
    let key = key.finish();
    if let Ok(c) = state.cache.lock() {
        if let Some((_, g)) = c.entries.iter().find(|(k, _)| *k == key) {
            return Ok(g.clone());
        }
    }
    let mut doc = doc.clone();
    let (outputs, material) = match (node, output) {
        (Some(n), _) => {
            let Some(def) = doc.node(n) else {
                let names: Vec<&str> = doc
                    .nodes
                    .iter()
                    .filter(|d| !d.inline)
                    .map(|d| d.name.as_str())
                    .collect();
                return Err(ApiError::bad(format!(
                    "no node named '{n}' (valid: {})",
                    names.join(", ")
                )));
            };
            let def = OutputDef {
                name: format!("node:{}", def.name),
                node: def.name.clone(),
                node_span: Span(None),
                range: None,
                span: Span(None),
            };
            (vec![def], Vec::new())
        }
        (None, Some(o)) => {
            let Some(def) = doc.output(o) else {
                let names: Vec<&str> = doc.outputs.iter().map(|d| d.name.as_str()).collect();
                return Err(ApiError::bad(format!(
                    "no output named '{o}' (valid: {})",
                    names.join(", ")
                )));
            };
            (vec![def.clone()], Vec::new())
        }
        (None, None) => (doc.outputs.clone(), doc.material.clone()),
    };
    doc.outputs = outputs;
    doc.material = material;
    let opts = CompileOptions {
        tileable,
        budget: Budget::DEFAULT,
        files: state.config.files(),
        ..CompileOptions::default()
    };
    let graph = Arc::new(Graph::compile_with(&doc, &opts).map_err(|e| ApiError::graph(&e))?);
    if let Ok(mut c) = state.cache.lock() {
        if c.entries.len() >= CACHE_ENTRIES {
            c.entries.remove(0);
        }
        c.entries.push((key, graph.clone()));
    }
    Ok(graph)
}

async fn validate(AxState(s): St, body: Bytes) -> ApiResult<Json<Value>> {
    let doc = parse_doc(&body)?;
    let nodes: Vec<Value> = doc
        .nodes
        .iter()
        .filter(|n| !n.inline)
        .map(|n| json!({ "name": n.name, "type": n.node_type }))
        .collect();
    let state = s.clone();
    let graph = s
        .jobs
        .run(None, move |_| {
            compile(&state, &body, &doc, None, None, false)
        })
        .await?;
    Ok(Json(json!({
        "ok": true,
        "nodes": nodes,
        "outputs": graph.outputs().iter().map(|o| json!({
            "name": o.name,
            "channels": o.program.channels(),
            "range": o.range,
        })).collect::<Vec<_>>(),
    })))
}

/// Query parameters, as text (so that a bad value is our 400 with a message).
type Params = Query<HashMap<String, String>>;

fn param<T: std::str::FromStr>(q: &HashMap<String, String>, key: &str, default: T) -> ApiResult<T> {
    match q.get(key) {
        None => Ok(default),
        Some(v) if v.is_empty() => Ok(default),
        Some(v) => v
            .parse()
            .map_err(|_| ApiError::bad(format!("parameter '{key}': cannot read '{v}'"))),
    }
}

fn finite(q: &HashMap<String, String>, key: &str, default: f32) -> ApiResult<f32> {
    let v: f32 = param(q, key, default)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ApiError::bad(format!(
            "parameter '{key}' must be a finite number"
        )))
    }
}

fn size(q: &HashMap<String, String>, state: &State, default: usize) -> ApiResult<(usize, usize)> {
    let l = state.config.limits;
    let w: usize = param(q, "width", default)?;
    let h: usize = param(q, "height", w)?;
    if w == 0 || h == 0 || w > l.max_side || h > l.max_side || w * h > l.max_pixels {
        return Err(ApiError::bad(format!(
            "size {w}x{h} is outside the limits: sides 1 to {}, at most {} pixels",
            l.max_side, l.max_pixels
        )));
    }
    Ok((w, h))
}

fn client(q: &HashMap<String, String>) -> Option<String> {
    q.get("client")
        .filter(|c| !c.is_empty())
        .map(|c| c.chars().take(64).collect())
}

fn timed(bytes: Vec<u8>, content_type: &'static str, started: Instant) -> Response {
    let ms = started.elapsed().as_secs_f64() * 1000.0;
    let mut r = Response::new(Body::from(bytes));
    let h = r.headers_mut();
    h.insert(header::CONTENT_TYPE, HeaderValue::from_static(content_type));
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    if let Ok(v) = HeaderValue::from_str(&format!("{ms:.1}")) {
        h.insert("x-render-ms", v);
    }
    r
}

/// Which output a request shows: `output=NAME` or `node=NAME` (a node's own output).
struct Shown {
    output: Option<String>,
    node: Option<String>,
}

fn shown(q: &HashMap<String, String>) -> Shown {
    Shown {
        output: q.get("output").cloned(),
        node: q.get("node").filter(|n| !n.is_empty()).cloned(),
    }
}

/// Compiles the shown output of `doc` and renders it with `opts`, stopping when the
/// ticket says so.
fn rendered(
    state: &State,
    body: &Bytes,
    doc: &Document,
    shown: &Shown,
    opts: &RenderOptions,
    ticket: &super::jobs::Ticket,
) -> ApiResult<(CompiledOutput, proctex_graph::render::Raster)> {
    // Only the output shown is compiled (the first by default), not every output.
    let first = doc.outputs.first().map(|o| o.name.as_str());
    let output = match (&shown.output, &shown.node) {
        (Some(o), _) => Some(o.as_str()),
        (None, None) => first,
        (None, Some(_)) => None,
    };
    let graph = compile(state, body, doc, output, shown.node.as_deref(), false)?;
    let out = one_output(&graph)?;
    let raster = render_output_until(&out, opts, &|| ticket.stop())
        .map_err(|e| ApiError::bad(e.to_string()))?
        .map_err(ApiError::stopped)?;
    Ok((out, raster))
}

fn one_output(graph: &Graph) -> ApiResult<CompiledOutput> {
    graph
        .outputs()
        .first()
        .cloned()
        .ok_or_else(|| ApiError::bad("the document has no output".into()))
}

async fn render(AxState(s): St, Query(q): Params, body: Bytes) -> ApiResult<Response> {
    let started = Instant::now();
    let (width, height) = size(&q, &s, 512)?;
    let window = [
        finite(&q, "x0", 0.0)?,
        finite(&q, "y0", 0.0)?,
        finite(&q, "x1", 1.0)?,
        finite(&q, "y1", 1.0)?,
    ];
    if window[0] == window[2] || window[1] == window[3] {
        return Err(ApiError::bad(
            "the region is empty (x0 = x1 or y0 = y1)".into(),
        ));
    }
    let t = finite(&q, "t", 0.0)?;
    let z = finite(&q, "z", 0.0)?;
    let format = match q.get("format").map(String::as_str) {
        None | Some("png") => Format::Png,
        Some("exr") => Format::Exr,
        Some(f) => return Err(ApiError::bad(format!("format '{f}' (valid: png, exr)"))),
    };
    let depth = match q.get("depth").map(String::as_str) {
        None | Some("8") => Depth::Eight,
        Some("16") => Depth::Sixteen,
        Some(d) => return Err(ApiError::bad(format!("depth '{d}' (valid: 8, 16)"))),
    };
    let footprint: bool = param(&q, "footprint", false)?;
    let doc = parse_doc(&body)?;
    let shown = shown(&q);
    let state = s.clone();
    let bytes = s
        .jobs
        .run(client(&q), move |ticket| {
            let opts = RenderOptions {
                width,
                height,
                z,
                t,
                depth,
                window,
                threads: None,
                footprint,
                ..RenderOptions::default()
            };
            let (out, raster) = rendered(&state, &body, &doc, &shown, &opts, ticket)?;
            encode_output(&out, raster, format, depth)
                .map_err(|e| ApiError::internal(e.to_string()))
        })
        .await?;
    let ct = if format == Format::Exr {
        "image/x-exr"
    } else {
        "image/png"
    };
    Ok(timed(bytes, ct, started))
}

fn object(q: &HashMap<String, String>) -> ApiResult<PreviewObject> {
    Ok(match q.get("object").map(String::as_str) {
        None | Some("sphere") => PreviewObject::Sphere,
        Some("plane") => PreviewObject::Plane,
        Some("ground") => PreviewObject::Ground,
        Some("box") => PreviewObject::Box,
        Some("torus") => PreviewObject::Torus,
        Some(o) => {
            return Err(ApiError::bad(format!(
                "object '{o}' (valid: sphere, plane, ground, box, torus)"
            )))
        }
    })
}

async fn preview(AxState(s): St, Query(q): Params, body: Bytes) -> ApiResult<Response> {
    let started = Instant::now();
    let l = s.config.limits;
    let (width, height) = size(&q, &s, 256)?;
    let spp: usize = param(&q, "spp", 1)?;
    if spp == 0 || spp > l.max_spp {
        return Err(ApiError::bad(format!(
            "spp {spp} (valid: 1 to {})",
            l.max_spp
        )));
    }
    let object = object(&q)?;
    let yaw = f64::from(finite(&q, "yaw", 0.0)?);
    let pitch = f64::from(finite(&q, "pitch", 0.0)?);
    let bump: bool = param(&q, "bump", true)?;
    let footprint: bool = param(&q, "footprint", false)?;
    let t = finite(&q, "t", 0.0)?;
    let doc = parse_doc(&body)?;
    let state = s.clone();
    let bytes = s
        .jobs
        .run(client(&q), move |ticket| {
            let graph = compile(&state, &body, &doc, None, None, false)?;
            let mut material =
                GraphMaterial::new(&graph).map_err(|e| ApiError::bad(e.to_string()))?;
            material = material.with_time(t).with_footprint(footprint);
            if !bump {
                material = material.with_bump(0.0);
            }
            let settings = PreviewSettings {
                width,
                height,
                spp,
                threads: None,
                unlit: false,
                max_samples: l.max_preview_samples,
            };
            if let Some(stop) = ticket.stop() {
                return Err(ApiError::stopped(stop));
            }
            let image = render_preview_turned(&material, &object, &settings, yaw, pitch, None)
                .map_err(|e| ApiError::bad(e.to_string()))?;
            let r = proctex_tables::write::RasterRef {
                width: image.width,
                height: image.height,
                channels: 3,
                data: &image.rgb,
            };
            let mut bytes = Vec::new();
            proctex_tables::write::encode_png(
                &mut bytes,
                r,
                Depth::Eight,
                proctex_tables::ColorSpace::Srgb,
            )
            .map_err(ApiError::internal)?;
            Ok(bytes)
        })
        .await?;
    Ok(timed(bytes, "image/png", started))
}

async fn analyze_route(AxState(s): St, Query(q): Params, body: Bytes) -> ApiResult<Json<Value>> {
    let started = Instant::now();
    let n: usize = param(&q, "size", 256)?;
    if !(8..=1024).contains(&n) {
        return Err(ApiError::bad(format!("size {n} (valid: 8 to 1024)")));
    }
    let bins: usize = param(&q, "bins", 64)?;
    if !(2..=1024).contains(&bins) {
        return Err(ApiError::bad(format!("bins {bins} (valid: 2 to 1024)")));
    }
    let doc = parse_doc(&body)?;
    let shown = shown(&q);
    let state = s.clone();
    let report = s
        .jobs
        .run(client(&q), move |ticket| {
            let opts = RenderOptions {
                width: n,
                height: n,
                ..RenderOptions::default()
            };
            let (_, raster) = rendered(&state, &body, &doc, &shown, &opts, ticket)?;
            let (data, what) = crate::analyze::luminance(&raster.data, raster.channels);
            let grid = Grid {
                width: n,
                height: n,
                data,
                what,
            };
            let report = analyze(
                &grid,
                &AnalyzeOptions {
                    bins,
                    ..AnalyzeOptions::default()
                },
            )
            .map_err(|e| ApiError::bad(e.to_string()))?;
            Ok(json!({
                "what": report.what,
                "width": report.width,
                "height": report.height,
                "stats": {
                    "count": report.stats.count,
                    "mean": report.stats.mean,
                    "sd": report.stats.sd(),
                    "min": report.stats.min,
                    "max": report.stats.max,
                },
                "histogram": {
                    "lo": report.histogram.lo,
                    "hi": report.histogram.hi,
                    "counts": report.histogram.counts,
                },
                "spectrum": report.spectrum.power,
                "fit": report.fit.map(|f| json!({
                    "slope": f.slope, "r_squared": f.r_squared,
                    "from": report.fit_range.0, "to": report.fit_range.1,
                })),
                "autocorrelation": report.autocorrelation.map(|a| json!({ "x": a.x, "y": a.y })),
            }))
        })
        .await?;
    let mut report = report;
    report["render_ms"] = json!(started.elapsed().as_secs_f64() * 1000.0);
    Ok(Json(report))
}

async fn bake_route(AxState(s): St, Query(q): Params, body: Bytes) -> ApiResult<Response> {
    let started = Instant::now();
    let l = s.config.limits;
    let n: usize = param(&q, "size", 512)?;
    if n == 0 || n > l.max_bake {
        return Err(ApiError::bad(format!(
            "size {n} (valid: 1 to {})",
            l.max_bake
        )));
    }
    let tileable: bool = param(&q, "tileable", false)?;
    let doc = parse_doc(&body)?;
    let state = s.clone();
    let bytes = s
        .jobs
        .run(client(&q), move |ticket| {
            let graph = compile(&state, &body, &doc, None, None, tileable)?;
            let opts = BakeOptions {
                size: n,
                tileable,
                threads: None,
                glb: true,
                orm: true,
                mesh: PreviewMesh::Sphere,
                ..BakeOptions::default()
            };
            if let Some(stop) = ticket.stop() {
                return Err(ApiError::stopped(stop));
            }
            let files = bake_in_memory(&graph, "proctex", &opts, &|_, _, _| {}, &mut Vec::new())
                .map_err(|e| ApiError::bad(e.to_string()))?;
            let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
            let options = zip::write::SimpleFileOptions::default()
                .last_modified_time(zip::DateTime::default());
            for (name, bytes) in &files {
                zip.start_file(name.as_str(), options)
                    .map_err(|e| ApiError::internal(e.to_string()))?;
                zip.write_all(bytes)
                    .map_err(|e| ApiError::internal(e.to_string()))?;
            }
            let out = zip
                .finish()
                .map_err(|e| ApiError::internal(e.to_string()))?;
            Ok(out.into_inner())
        })
        .await?;
    Ok(timed(bytes, "application/zip", started))
}
