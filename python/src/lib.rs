//! `proctex._proctex`: the compiled core of the Python package. The Python layer
//! (`proctex/__init__.py`) adds broadcasting, dtype checks and the noise functions on top.
//!
//! Every evaluation releases the GIL and runs on rayon (all cores, or a pool of `threads`).
//! Errors become `proctex.ProctexError` (a `ValueError`) carrying the CLI's message, with
//! `line`, `column`, `node` and `key` attributes where known.

// Graph errors are large (file, line, column, node, key) and built once per failure.
#![allow(clippy::result_large_err)]

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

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

/// Runs `f` on `threads` threads: the global rayon pool for `None`, a pool of that many
/// threads otherwise (built once per count and kept, so a call does not pay for spawning).
fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    match threads {
        None => Ok(f()),
        Some(0) => Err(PyValueError::new_err("threads must be at least 1")),
        Some(n) => {
            let pools = POOLS.get_or_init(|| Mutex::new(HashMap::new()));
            let pool = {
                let mut pools = pools.lock().map_err(other_err)?;
                match pools.get(&n) {
                    Some(p) => p.clone(),
                    None => {
                        let p = Arc::new(
                            rayon::ThreadPoolBuilder::new()
                                .num_threads(n)
                                .build()
                                .map_err(other_err)?,
                        );
                        pools.insert(n, p.clone());
                        p
                    }
                }
            };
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
    compiled: Mutex<HashMap<CompileKey, Arc<Compiled>>>,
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
    ) -> PyResult<Arc<Compiled>> {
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
        let g = Arc::new(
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
    #[pyo3(signature = (width, height, output=None, region=(0.0, 0.0, 1.0, 1.0), t=0.0, z=0.0, seed=None, tileable=false, threads=None, rect=None, footprint=false))]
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
        footprint: bool,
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
            footprint,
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

    /// Evaluates `output` at points given as equal-length float32 arrays (`z` and `t` 0
    /// where `None`) into `out` (`len · channels` float32, channels interleaved).
    #[pyo3(signature = (x, y, z, t, out, output=None, threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn _eval(
        &self,
        py: Python<'_>,
        x: PyReadonlyArray1<'_, f32>,
        y: PyReadonlyArray1<'_, f32>,
        z: Option<PyReadonlyArray1<'_, f32>>,
        t: Option<PyReadonlyArray1<'_, f32>>,
        out: &Bound<'_, PyArray1<f32>>,
        output: Option<&str>,
        threads: Option<usize>,
    ) -> PyResult<()> {
        let g = self.compiled(py, None, false)?;
        let o = g.output(output).map_err(|e| graph_err(py, &e))?;
        eval_into(py, o, x, y, z, t, out, threads)
    }

    /// The value of a scalar `output` at one point given as Python numbers (`int` or
    /// `float`, converted to float32 as numpy converts them): the kernels' path for scalar
    /// arguments, without arrays.
    #[pyo3(signature = (x, y, z=None, t=None))]
    fn _eval_point(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
        z: Option<&Bound<'_, PyAny>>,
        t: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<f32> {
        let g = self.compiled(py, None, false)?;
        let o = g.output(None).map_err(|e| graph_err(py, &e))?;
        if o.program.channels() != 1 {
            return Err(PyValueError::new_err("_eval_point takes a scalar output"));
        }
        let p = [
            number(x)?,
            number(y)?,
            z.map(number).transpose()?.unwrap_or(0.0),
            t.map(number).transpose()?.unwrap_or(0.0),
        ];
        Ok(o.program.eval_point(p)[0])
    }
}

/// A Python `int` or `float` as float32, rounded once as numpy's conversion rounds it
/// (an `int` directly from its 64-bit value, a `float` from its double).
fn number(v: &Bound<'_, PyAny>) -> PyResult<f32> {
    if let Ok(f) = v.cast::<pyo3::types::PyFloat>() {
        return Ok(f.value() as f32);
    }
    let i: i64 = v
        .extract()
        .map_err(|_| PyTypeError::new_err("coordinates must be numbers"))?;
    Ok(i as f32)
}

#[allow(clippy::too_many_arguments)]
fn eval_into(
    py: Python<'_>,
    o: &proctex::graph::CompiledOutput,
    x: PyReadonlyArray1<'_, f32>,
    y: PyReadonlyArray1<'_, f32>,
    z: Option<PyReadonlyArray1<'_, f32>>,
    t: Option<PyReadonlyArray1<'_, f32>>,
    out: &Bound<'_, PyArray1<f32>>,
    threads: Option<usize>,
) -> PyResult<()> {
    let n = x.len();
    let len = |a: &Option<PyReadonlyArray1<'_, f32>>| a.as_ref().map_or(n, |a| a.len());
    if y.len() != n || len(&z) != n || len(&t) != n {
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
    const CHUNK: usize = 4096;
    let zeros = vec![0.0f32; n.min(CHUNK)];
    let xs = x.as_slice()?;
    let ys = y.as_slice()?;
    let zs = z.as_ref().map(|a| a.as_slice()).transpose()?;
    let ts = t.as_ref().map(|a| a.as_slice()).transpose()?;
    let dst = out
        .as_slice_mut()
        .map_err(|_| PyTypeError::new_err("out must be a contiguous float32 array"))?;
    let zeros: &[f32] = &zeros;
    // The points a..b, a missing coordinate 0.
    fn part<'a>(s: Option<&'a [f32]>, zeros: &'a [f32], a: usize, b: usize) -> &'a [f32] {
        s.map_or(&zeros[..b - a], |s| &s[a..b])
    }
    let points = |a: usize, b: usize| {
        Points::new(
            &xs[a..b],
            &ys[a..b],
            part(zs, zeros, a, b),
            part(ts, zeros, a, b),
        )
    };
    if n <= CHUNK {
        // One block: evaluated here, without the thread pool's hand-off.
        o.program
            .eval_block(points(0, n), &mut o.program.scratch(), dst);
        return Ok(());
    }
    py.detach(|| {
        if threads == Some(1) {
            // One thread: this one, in order.
            let mut scratch = o.program.scratch();
            for (k, chunk) in dst.chunks_mut(CHUNK * c).enumerate() {
                let a = k * CHUNK;
                o.program
                    .eval_block(points(a, a + chunk.len() / c), &mut scratch, chunk);
            }
            return Ok(());
        }
        with_threads(threads, || {
            dst.par_chunks_mut(CHUNK * c).enumerate().for_each_init(
                || o.program.scratch(),
                |scratch, (k, chunk)| {
                    let a = k * CHUNK;
                    o.program
                        .eval_block(points(a, a + chunk.len() / c), scratch, chunk);
                },
            );
        })
    })
}

/// Bakes the material set of `graph` into `folder` (as `proctex bake`); returns the files
/// written.
#[pyfunction]
#[pyo3(signature = (graph, folder, size=512, tileable=true, threads=None, footprint=false))]
fn bake(
    py: Python<'_>,
    graph: &Graph,
    folder: std::path::PathBuf,
    size: usize,
    tileable: bool,
    threads: Option<usize>,
    footprint: bool,
) -> PyResult<Vec<String>> {
    let opts = BakeOptions {
        size,
        tileable,
        threads,
        footprint,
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
