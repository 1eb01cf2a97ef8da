//! Textures larger than one machine renders: a Zarr v3 array (through the `zarrs` crate)
//! filled chunk by chunk, by any number of independent processes.
//!
//! The array at the store's root is `H × W` float32 (scalars) or `H × W × 3` (colours),
//! row 0 at the top like every image, in chunks of `C × C` (× 3), uncompressed, fill value
//! NaN, dimension names `y`, `x` (, `c`). Its attributes (`proctex`) record the document,
//! output, region and time. The chunks are numbered row-major; shard `I` of `N` renders the
//! chunks `k` with `k mod N = I`, each with [`render_rect`], so every chunk carries the
//! bits of the whole render and the shards need no coordination: a Kubernetes Indexed Job
//! or a Slurm array job can run them anywhere that sees the store. Shard 0 writes the
//! metadata; [`verify`] lists the chunks still missing.

use std::path::Path;
use std::sync::Arc;

use proctex_graph::CompiledOutput;
use serde_json::json;
use zarrs::array::{Array, ArrayBuilder};
use zarrs::filesystem::FilesystemStore;
use zarrs::storage::ReadableWritableListableStorage;

use crate::output::{render_rect, Error, RenderOptions};

/// What to render into the store.
#[derive(Clone, Debug, PartialEq)]
pub struct ZarrJob {
    /// Width and height of the whole texture.
    pub width: u64,
    /// Height of the whole texture.
    pub height: u64,
    /// Chunk side.
    pub chunk: u64,
    /// This shard (0-based) and the number of shards.
    pub shard: (u64, u64),
    /// The domain window, time and z (as [`RenderOptions`]).
    pub window: [f32; 4],
    /// The time coordinate.
    pub t: f32,
    /// The z of the slice.
    pub z: f32,
    /// Worker threads per chunk (`None`: all cores).
    pub threads: Option<usize>,
    /// Filter each pixel over its footprint ([`RenderOptions::footprint`]).
    pub footprint: bool,
}

fn zerr(e: impl std::fmt::Display) -> Error {
    Error::Size(format!("zarr: {e}"))
}

fn store(path: &Path) -> Result<ReadableWritableListableStorage, Error> {
    Ok(Arc::new(FilesystemStore::new(path).map_err(|e| {
        Error::Size(format!(
            "cannot open the Zarr store '{}': {e}",
            path.display()
        ))
    })?))
}

fn array_for(
    store: ReadableWritableListableStorage,
    output: &CompiledOutput,
    job: &ZarrJob,
    document: &str,
) -> Result<Array<dyn zarrs::storage::ReadableWritableListableStorageTraits>, Error> {
    let c = output.program.channels() as u64;
    let (mut shape, mut chunks) = (vec![job.height, job.width], vec![job.chunk, job.chunk]);
    let mut names = vec!["y", "x"];
    if c > 1 {
        shape.push(c);
        chunks.push(c);
        names.push("c");
    }
    let attrs = json!({ "proctex": {
        "document": document,
        "output": output.name,
        "region": job.window,
        "t": job.t,
        "z": job.z,
        "chunk": job.chunk,
        "footprint": job.footprint,
    }});
    ArrayBuilder::new(shape, chunks, zarrs::array::data_type::float32(), f32::NAN)
        .dimension_names(names.into())
        .attributes(attrs.as_object().cloned().unwrap_or_default())
        .build(store, "/")
        .map_err(zerr)
}

/// The chunk grid `(rows, columns)` of `job`.
#[must_use]
pub fn grid(job: &ZarrJob) -> (u64, u64) {
    (
        job.height.div_ceil(job.chunk),
        job.width.div_ceil(job.chunk),
    )
}

/// Renders the chunks of `job.shard` into the Zarr store at `path` (created when missing);
/// `progress(done, total)` after each chunk. Returns the number of chunks written.
///
/// # Errors
/// [`Error::Size`] for a bad job (zero sizes, shard out of range, a chunk over the size
/// limit) or a store that cannot be written.
pub fn render_shard(
    output: &CompiledOutput,
    job: &ZarrJob,
    document: &str,
    path: &Path,
    progress: &dyn Fn(u64, u64),
) -> Result<u64, Error> {
    let (i, n) = job.shard;
    if job.width == 0 || job.height == 0 || job.chunk == 0 {
        return Err(Error::Size("size and chunk must be at least 1".into()));
    }
    if n == 0 || i >= n {
        return Err(Error::Size(format!(
            "shard {i}/{n}: the index must be below the count (0/1 to {}/{n})",
            n.max(1) - 1
        )));
    }
    std::fs::create_dir_all(path).map_err(|e| {
        Error::Size(format!(
            "cannot create the Zarr store '{}': {e}",
            path.display()
        ))
    })?;
    let array = array_for(store(path)?, output, job, document)?;
    if i == 0 {
        array.store_metadata().map_err(zerr)?;
    }
    let (rows, cols) = grid(job);
    let mine: Vec<u64> = (0..rows * cols).filter(|k| k % n == i).collect();
    let full = RenderOptions {
        width: usize::try_from(job.width).map_err(zerr)?,
        height: usize::try_from(job.height).map_err(zerr)?,
        window: job.window,
        t: job.t,
        z: job.z,
        threads: job.threads,
        footprint: job.footprint,
        ..RenderOptions::default()
    };
    let c = output.program.channels() as u64;
    for (done, &k) in mine.iter().enumerate() {
        let (r, q) = (k / cols, k % cols);
        let (r0, c0) = (r * job.chunk, q * job.chunk);
        let (r1, c1) = (
            (r0 + job.chunk).min(job.height),
            (c0 + job.chunk).min(job.width),
        );
        let rect = [c0, r0, c1, r1].map(|v| v as usize);
        let raster = render_rect(output, &full, rect)?;
        let mut subset = vec![r0..r1, c0..c1];
        if c > 1 {
            subset.push(0..c);
        }
        array
            .store_array_subset(&subset.as_slice(), raster.data.as_slice())
            .map_err(zerr)?;
        progress(done as u64 + 1, mine.len() as u64);
    }
    Ok(mine.len() as u64)
}

/// What [`verify`] found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Verified {
    /// The array shape.
    pub shape: Vec<u64>,
    /// Chunks in the grid.
    pub chunks: u64,
    /// The chunk indices `[row, column]` with no data in the store.
    pub missing: Vec<[u64; 2]>,
}

/// Opens the Zarr array at `path` and lists the chunks that are not in the store.
///
/// # Errors
/// [`Error::Size`] when the store or its metadata cannot be read.
pub fn verify(path: &Path) -> Result<Verified, Error> {
    let store = store(path)?;
    let array = Array::open(store.clone(), "/").map_err(|e| {
        Error::Size(format!(
            "'{}' holds no Zarr array (shard 0 writes the metadata): {e}",
            path.display()
        ))
    })?;
    let shape = array.shape().to_vec();
    let grid = array.chunk_grid_shape().to_vec();
    let (rows, cols) = (grid[0], grid.get(1).copied().unwrap_or(1));
    let mut missing = Vec::new();
    for r in 0..rows {
        for q in 0..cols {
            let mut idx = vec![r, q];
            idx.extend(std::iter::repeat_n(0, grid.len().saturating_sub(2)));
            let key = array.chunk_key(&idx);
            if store.size_key(&key).map_err(zerr)?.is_none() {
                missing.push([r, q]);
            }
        }
    }
    Ok(Verified {
        shape,
        chunks: rows * cols,
        missing,
    })
}
