//! `proctex._proctex`: the compiled core of the Python package. The Python layer
//! (`proctex/__init__.py`) adds broadcasting, dtype checks and the noise functions on top.
//!
//! Every evaluation releases the GIL and runs on rayon (all cores, or a pool of `threads`).
//! Errors become `proctex.ProctexError` (a `ValueError`) carrying the CLI's message, with
//! `line`, `column`, `node` and `key` attributes where known.

// Graph errors are large (file, line, column, node, key) and built once per failure.
#![allow(clippy::result_large_err)]

use std::collections::HashMap;
use std::sync::Mutex;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use proctex::bake::{bake_document, BakeOptions};
use proctex::graph::{CompileOptions, Document, Graph as Compiled, GraphError};
use proctex::output::{render_output, render_rect, RenderOptions};
use proctex::Points;
use rayon::prelude::*;

create_exception!(
    _proctex,
    ProctexError,
    PyValueError,
    "A document or request proctex cannot take: the message is the CLI's (file:line:column: node, key: ...)."
);

/// The largest image (pixels × channels) one call may render: 2³¹ floats, 8 GiB.
const MAX_FLOATS: u128 = 1 << 31;

fn graph_err(py: Python<'_>, e: &GraphError) -> PyErr {
    let err = ProctexError::new_err(e.to_string());
    let v = err.value(py);
    let _ = v.setattr("line", e.line);
    let _ = v.setattr("column", e.column);
    let _ = v.setattr("node", e.node.clone());
    let _ = v.setattr("key", e.key.clone());
    let _ = v.setattr("message", e.message.clone());
    err
}

fn other_err(e: impl std::fmt::Display) -> PyErr {
    ProctexError::new_err(e.to_string())
}

fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(PyValueError::new_err("threads must be at least 1")),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(other_err)?;
            Ok(pool.install(f))
        }
    }
}

/// (seed override, tileable).
type CompileKey = (Option<u64>, bool);

/// A texture graph: a parsed, validated document and its compiled forms.
#[pyclass(module = "proctex._proctex", name = "Graph", frozen)]
struct Graph {
    doc: Document,
    /// Compiled forms by (seed override, tileable).
    compiled: Mutex<HashMap<CompileKey, std::sync::Arc<Compiled>>>,
}

impl Graph {
    fn new(py: Python<'_>, text: &str, file: Option<&str>) -> PyResult<Self> {
        let doc = proctex::graph::load(text, file).map_err(|e| graph_err(py, &e))?;
        // Compile once now, so a document that validates but does not compile fails here.
        Compiled::compile(&doc).map_err(|e| graph_err(py, &e))?;
        Ok(Graph {
            doc,
            compiled: Mutex::new(HashMap::new()),
        })
    }

    fn compiled(
        &self,
        py: Python<'_>,
        seed: Option<u64>,
        tileable: bool,
    ) -> PyResult<std::sync::Arc<Compiled>> {
        let key = (seed, tileable);
        if let Some(g) = self.compiled.lock().ok().and_then(|c| c.get(&key).cloned()) {
            return Ok(g);
        }
        let mut doc = self.doc.clone();
        if let Some(s) = seed {
            doc.seed = s;
        }
        let opts = CompileOptions {
            tileable,
            ..CompileOptions::default()
        };
        let g = std::sync::Arc::new(
            py.detach(|| Compiled::compile_with(&doc, &opts))
                .map_err(|e| graph_err(py, &e))?,
        );
        if let Ok(mut c) = self.compiled.lock() {
            c.insert(key, g.clone());
        }
        Ok(g)
    }
}

#[pymethods]
impl Graph {
    /// The embedded preset `name`.
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        let p = proctex::presets::find(name).ok_or_else(|| {
            ProctexError::new_err(format!(
                "no preset '{name}' (valid: {})",
                proctex::presets::names()
            ))
        })?;
        Self::new(py, p.text, Some(&format!("preset:{name}")))
    }

    /// A graph from TOML (or JSON) text.
    #[staticmethod]
    #[pyo3(signature = (text, file=None))]
    fn from_toml(py: Python<'_>, text: &str, file: Option<&str>) -> PyResult<Self> {
        Self::new(py, text, file)
    }

    /// The graph in the file at `path` (TOML, or JSON when it starts with `{`).
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("cannot read '{}': {e}", path.display()))
        })?;
        Self::new(py, &text, Some(&path.to_string_lossy()))
    }

    /// The output names, in document order.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.doc.outputs.iter().map(|o| o.name.clone()).collect()
    }

    /// The document as TOML.
    #[getter]
    fn toml(&self) -> String {
        self.doc.to_toml()
    }

    /// The document seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.doc.seed
    }

    /// Channels of `output` (1 or 3).
    #[pyo3(signature = (output=None))]
    fn channels(&self, py: Python<'_>, output: Option<&str>) -> PyResult<usize> {
        let g = self.compiled(py, None, false)?;
        let o = g.output(output).map_err(|e| graph_err(py, &e))?;
        Ok(o.program.channels())
    }

    /// Renders `output` into a new flat float32 array (row-major, top row first, channels
    /// interleaved).
    #[pyo3(signature = (width, height, output=None, region=(0.0, 0.0, 1.0, 1.0), t=0.0, z=0.0, seed=None, tileable=false, threads=None, rect=None))]
    #[allow(clippy::too_many_arguments)]
    fn _render<'py>(
        &self,
        py: Python<'py>,
        width: usize,
        height: usize,
        output: Option<&str>,
        region: (f32, f32, f32, f32),
        t: f32,
        z: f32,
        seed: Option<u64>,
        tileable: bool,
        threads: Option<usize>,
        rect: Option<(usize, usize, usize, usize)>,
    ) -> PyResult<(Bound<'py, PyArray1<f32>>, usize)> {
        if width == 0 || height == 0 {
            return Err(PyValueError::new_err(format!(
                "size {width}x{height}: both sides must be at least 1"
            )));
        }
        let (x0, y0, x1, y1) = region;
        if ![x0, y0, x1, y1, t, z].iter().all(|v| v.is_finite()) || x0 == x1 || y0 == y1 {
            return Err(PyValueError::new_err(format!(
                "region {region:?}: four finite numbers with x0 != x1 and y0 != y1"
            )));
        }
        let g = self.compiled(py, seed, tileable)?;
        let o = g.output(output).map_err(|e| graph_err(py, &e))?.clone();
        let c = o.program.channels();
        let (pw, ph) = match rect {
            Some((c0, r0, c1, r1)) => (c1.saturating_sub(c0), r1.saturating_sub(r0)),
            None => (width, height),
        };
        let floats = pw as u128 * ph as u128 * c as u128;
        if floats > MAX_FLOATS {
            return Err(PyValueError::new_err(format!(
                "a {pw}x{ph} render of {c} channel(s) needs {} GiB; the limit is 8 GiB (render it in chunks, e.g. with proctex.dask.render)",
                (floats * 4) >> 30
            )));
        }
        let opts = RenderOptions {
            width,
            height,
            threads,
            t,
            z,
            window: [x0, y0, x1, y1],
            ..RenderOptions::default()
        };
        let raster = py
            .detach(|| match rect {
                None => render_output(&o, &opts, &|_, _| {}),
                Some((c0, r0, c1, r1)) => render_rect(&o, &opts, [c0, r0, c1, r1]),
            })
            .map_err(other_err)?;
        Ok((PyArray1::from_vec(py, raster.data), c))
    }

    /// Evaluates `output` at points given as four equal-length float32 arrays into `out`
    /// (`len · channels` float32, channels interleaved).
    #[pyo3(signature = (x, y, z, t, out, output=None, threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn _eval(
        &self,
        py: Python<'_>,
        x: PyReadonlyArray1<'_, f32>,
        y: PyReadonlyArray1<'_, f32>,
        z: PyReadonlyArray1<'_, f32>,
        t: PyReadonlyArray1<'_, f32>,
        out: &Bound<'_, PyArray1<f32>>,
        output: Option<&str>,
        threads: Option<usize>,
    ) -> PyResult<()> {
        let g = self.compiled(py, None, false)?;
        let o = g.output(output).map_err(|e| graph_err(py, &e))?;
        eval_into(py, o, x, y, z, t, out, threads)
    }
}

#[allow(clippy::too_many_arguments)]
fn eval_into(
    py: Python<'_>,
    o: &proctex::graph::CompiledOutput,
    x: PyReadonlyArray1<'_, f32>,
    y: PyReadonlyArray1<'_, f32>,
    z: PyReadonlyArray1<'_, f32>,
    t: PyReadonlyArray1<'_, f32>,
    out: &Bound<'_, PyArray1<f32>>,
    threads: Option<usize>,
) -> PyResult<()> {
    let n = x.len();
    if y.len() != n || z.len() != n || t.len() != n {
        return Err(PyValueError::new_err("x, y, z and t differ in length"));
    }
    let c = o.program.channels();
    let mut out = out
        .try_readwrite()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    if out.len() != n * c {
        return Err(PyValueError::new_err(format!(
            "out holds {} values; {n} points of {c} channel(s) need {}",
            out.len(),
            n * c
        )));
    }
    let (xs, ys, zs, ts) = (x.as_slice()?, y.as_slice()?, z.as_slice()?, t.as_slice()?);
    let dst = out
        .as_slice_mut()
        .map_err(|_| PyTypeError::new_err("out must be a contiguous float32 array"))?;
    const CHUNK: usize = 4096;
    if n <= CHUNK {
        // One block: evaluated here, without the thread pool's hand-off.
        let p = Points::new(xs, ys, zs, ts);
        o.program.eval_block(p, &mut o.program.scratch(), dst);
        return Ok(());
    }
    py.detach(|| {
        with_threads(threads, || {
            dst.par_chunks_mut(CHUNK * c).enumerate().for_each_init(
                || o.program.scratch(),
                |scratch, (k, chunk)| {
                    let a = k * CHUNK;
                    let b = a + chunk.len() / c;
                    let p = Points::new(&xs[a..b], &ys[a..b], &zs[a..b], &ts[a..b]);
                    o.program.eval_block(p, scratch, chunk);
                },
            );
        })
    })
}

/// Bakes the material set of `graph` into `folder` (as `proctex bake`); returns the files
/// written.
#[pyfunction]
#[pyo3(signature = (graph, folder, size=512, tileable=true, threads=None))]
fn bake(
    py: Python<'_>,
    graph: &Graph,
    folder: std::path::PathBuf,
    size: usize,
    tileable: bool,
    threads: Option<usize>,
) -> PyResult<Vec<String>> {
    let opts = BakeOptions {
        size,
        tileable,
        threads,
        ..BakeOptions::default()
    };
    let report = py
        .detach(|| bake_document(&graph.doc, &folder, &opts, &|_, _, _| {}))
        .map_err(|e| match e {
            proctex::output::Error::Graph(g) => graph_err(py, &g),
            other => other_err(other),
        })?;
    Ok(report
        .written
        .iter()
        .map(|f| f.path.to_string_lossy().into_owned())
        .collect())
}

/// The Python module.
#[pymodule]
fn _proctex(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Graph>()?;
    m.add_function(wrap_pyfunction!(bake, m)?)?;
    m.add("ProctexError", m.py().get_type::<ProctexError>())?;
    Ok(())
}
