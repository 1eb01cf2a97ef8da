//! PNG image data (the zlib stream of the `IDAT` chunks), filtered and deflated in parallel.
//!
//! The rows are cut into segments of a fixed number of rows, [`segment_rows`], which depends
//! on the row length only. Each segment is filtered (Up) and deflated on its
//! own — a fresh compressor, no dictionary shared with its neighbours — ending in a sync flush (an empty stored block that leaves the stream byte-aligned), the
//! last segment in the final block. The segments' deflate streams concatenated are one valid
//! deflate stream (RFC 1951 §3.2.3: a decoder reads blocks until one has `BFINAL`), wrapped in
//! the zlib header and the Adler-32 of all the filtered bytes (RFC 1950), combined from the
//! segments' checksums. This is the scheme of pigz; the price is a few hundred bytes per
//! segment for the lost matches across its first 32 KiB.
//!
//! Because the cut depends on the row length and not on the threads or on how the caller
//! hands the rows over, the bytes are the same for any thread count and for a whole image
//! or the same image in bands.

use rayon::prelude::*;

/// Raw bytes per segment, at least: large enough that a fresh dictionary costs little,
/// small enough that a 1024² image gives every core several segments.
const SEGMENT_BYTES: usize = 256 * 1024;

/// The zlib level of each segment (zlib-rs's fast level: greedy matching).
const LEVEL: u32 = 2;

/// Rows per segment for rows of `row_bytes` bytes (without the filter-type byte).
#[must_use]
pub fn segment_rows(row_bytes: usize) -> usize {
    SEGMENT_BYTES.div_ceil(row_bytes.max(1)).max(1)
}

/// Streaming encoder of a PNG's image data: takes raw (unfiltered) rows in order, in any
/// grouping, and returns the zlib stream in pieces, one per segment, each to be written as
/// an `IDAT` chunk.
pub struct ImageData {
    row_bytes: usize,
    height: usize,
    segment: usize,
    /// Rows already encoded.
    done: usize,
    /// Raw rows received and not yet encoded (fewer than a segment, unless the last).
    pending: Vec<u8>,
    /// The last raw row encoded (the prior row of the next segment's first row).
    prior: Vec<u8>,
    adler: u32,
}

impl ImageData {
    /// An encoder for `height` rows of `row_bytes` bytes.
    #[must_use]
    pub fn new(row_bytes: usize, height: usize) -> Self {
        ImageData {
            row_bytes,
            height,
            segment: segment_rows(row_bytes),
            done: 0,
            pending: Vec::new(),
            prior: vec![0; row_bytes],
            adler: 1,
        }
    }

    /// Takes the next whole rows (`rows.len()` a multiple of the row length) and returns the
    /// encoded segments they complete: the zlib header leads the first, the checksum ends
    /// the last (once `height` rows have come).
    ///
    /// # Errors
    /// A message when more than `height` rows are given or the compressor fails.
    pub fn push(&mut self, rows: &[u8]) -> Result<Vec<Vec<u8>>, String> {
        if self.row_bytes == 0 || !rows.len().is_multiple_of(self.row_bytes) {
            return Err(format!(
                "image data of {} bytes is not a whole number of {}-byte rows",
                rows.len(),
                self.row_bytes
            ));
        }
        let count = rows.len() / self.row_bytes + self.pending.len() / self.row_bytes;
        if self.done + count > self.height {
            return Err(format!(
                "{} rows of image data given for an image {} rows high",
                self.done + count,
                self.height
            ));
        }
        // The rows to encode now: whole segments, or everything once the last row is here.
        let last = self.done + count == self.height;
        let take = if last {
            count
        } else {
            count - count % self.segment
        };
        let mut owned = Vec::new();
        let data: &[u8] = if self.pending.is_empty() {
            rows
        } else {
            owned.reserve(self.pending.len() + rows.len());
            owned.extend_from_slice(&self.pending);
            owned.extend_from_slice(rows);
            &owned
        };
        let (now, rest) = data.split_at(take * self.row_bytes);
        let pieces = self.encode(now, last)?;
        self.pending = rest.to_vec();
        Ok(pieces)
    }

    /// Encodes whole segments of `data` (the last one shorter when `last`).
    fn encode(&mut self, data: &[u8], last: bool) -> Result<Vec<Vec<u8>>, String> {
        if data.is_empty() {
            return Ok(Vec::new());
        }
        let seg_bytes = self.segment * self.row_bytes;
        let n = data.len().div_ceil(seg_bytes);
        let row_bytes = self.row_bytes;
        let prior = &self.prior;
        let encoded: Vec<Result<Segment, String>> = data
            .par_chunks(seg_bytes)
            .with_max_len(1)
            .enumerate()
            .map(|(i, seg)| {
                let before = if i == 0 {
                    prior.as_slice()
                } else {
                    &data[i * seg_bytes - row_bytes..i * seg_bytes]
                };
                let filtered = filter_rows(before, seg, row_bytes);
                let adler = adler32(&filtered);
                Ok(Segment {
                    deflated: deflate(&filtered, last && i == n - 1)?,
                    adler,
                    len: filtered.len(),
                })
            })
            .collect();
        let mut pieces = Vec::with_capacity(n);
        for (i, piece) in encoded.into_iter().enumerate() {
            let Segment {
                deflated: mut bytes,
                adler,
                len,
            } = piece?;
            self.adler = adler32_combine(self.adler, adler, len);
            if self.done == 0 && i == 0 {
                // CMF: deflate with a 32 KiB window; FLG: check bits, no dictionary, level 0.
                bytes.splice(0..0, [0x78, 0x01]);
            }
            pieces.push(bytes);
        }
        if last {
            if let Some(piece) = pieces.last_mut() {
                piece.extend_from_slice(&self.adler.to_be_bytes());
            }
        }
        self.done += data.len() / self.row_bytes;
        self.prior
            .copy_from_slice(&data[data.len() - self.row_bytes..]);
        Ok(pieces)
    }
}

/// One segment encoded: its deflate stream, and the Adler-32 and length of its filtered
/// bytes.
struct Segment {
    deflated: Vec<u8>,
    adler: u32,
    len: usize,
}

/// The filtered rows of `seg` (each its filter-type byte, then the filtered bytes), `prior`
/// being the raw row above the first (zeros above the image's first row).
///
/// Every row takes the Up filter (PNG §9.2: `Up(x) = Raw(x) − Prior(x)` mod 256): rendered
/// textures are smooth in both directions, and with zlib's matching Up gives smaller files
/// than the adaptive choice among the five filters (which picks Paeth nearly everywhere): a
/// 2048² fBm through a colour ramp 1.63 MB against 1.75 MB, the `marble` preset 1.57 against
/// 1.69, at a tenth of the filtering time.
fn filter_rows(prior: &[u8], seg: &[u8], row_bytes: usize) -> Vec<u8> {
    let rows = seg.len() / row_bytes;
    let mut out = vec![0u8; rows * (row_bytes + 1)];
    let mut above = prior;
    for (row, dst) in seg
        .chunks_exact(row_bytes)
        .zip(out.chunks_exact_mut(row_bytes + 1))
    {
        dst[0] = UP;
        for ((d, &x), &b) in dst[1..].iter_mut().zip(row).zip(above) {
            *d = x.wrapping_sub(b);
        }
        above = row;
    }
    out
}

/// The filter-type byte of Up.
const UP: u8 = 2;

/// A raw deflate stream of `data` from a fresh compressor, ending with the final block when
/// `last`, else with a sync flush.
fn deflate(data: &[u8], last: bool) -> Result<Vec<u8>, String> {
    use flate2::{Compress, Compression, FlushCompress, Status};
    let mut c = Compress::new(Compression::new(LEVEL), false);
    let flush = if last {
        FlushCompress::Finish
    } else {
        FlushCompress::Sync
    };
    let mut out = Vec::with_capacity(data.len() / 2 + 1024);
    loop {
        let consumed = c.total_in() as usize;
        let status = c
            .compress_vec(&data[consumed..], &mut out, flush)
            .map_err(|e| format!("deflate: {e}"))?;
        let all_in = c.total_in() as usize == data.len();
        // Done: the final block written, or (sync flush) all input taken with room to spare.
        if status == Status::StreamEnd || (!last && all_in && out.len() < out.capacity()) {
            return Ok(out);
        }
        out.reserve(out.capacity().max(4096));
    }
}

/// Adler-32 (RFC 1950 §9) of `data`.
fn adler32(data: &[u8]) -> u32 {
    let mut a = simd_adler32::Adler32::new();
    a.write(data);
    a.finish()
}

const ADLER_BASE: u64 = 65521;

/// The Adler-32 of `A ++ B` from `adler_a`, `adler_b` and `len_b = |B|`: with
/// `s1 = 1 + Σ bytes` and `s2 = Σ s1 after each byte` (mod 65521), appending `B` adds
/// `s1(B) − 1` to `s1` and `len_b · (s1(A) − 1) + s2(B)` to `s2` (zlib's `adler32_combine`).
fn adler32_combine(adler_a: u32, adler_b: u32, len_b: usize) -> u32 {
    let rem = len_b as u64 % ADLER_BASE;
    let (a1, a2) = (u64::from(adler_a & 0xffff), u64::from(adler_a >> 16));
    let (b1, b2) = (u64::from(adler_b & 0xffff), u64::from(adler_b >> 16));
    let s1 = (a1 + b1 + ADLER_BASE - 1) % ADLER_BASE;
    let s2 = (a2 + b2 + rem * (a1 + ADLER_BASE - 1)) % ADLER_BASE;
    (s1 | (s2 << 16)) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inflate(stream: &[u8]) -> Vec<u8> {
        use std::io::Read;
        let mut out = Vec::new();
        flate2::read::ZlibDecoder::new(stream)
            .read_to_end(&mut out)
            .expect("a valid zlib stream with a valid checksum");
        out
    }

    fn unfilter(filtered: &[u8], row_bytes: usize) -> Vec<u8> {
        let mut out: Vec<u8> = Vec::new();
        for (r, row) in filtered.chunks_exact(row_bytes + 1).enumerate() {
            assert_eq!(row[0], UP, "row {r}");
            let start = out.len();
            for (i, &x) in row[1..].iter().enumerate() {
                let b = if r > 0 { out[start - row_bytes + i] } else { 0 };
                out.push(x.wrapping_add(b));
            }
        }
        out
    }

    fn image(row_bytes: usize, rows: usize) -> Vec<u8> {
        // Smooth gradients with some noise, and rows of noise.
        let mut s = 0x9e37_79b9u32;
        (0..row_bytes * rows)
            .map(|i| {
                s ^= s << 13;
                s ^= s >> 17;
                s ^= s << 5;
                let (x, y) = (i % row_bytes, i / row_bytes);
                let smooth = (x * 3 + y * 5) as u32;
                (if y % 7 == 3 { s } else { smooth + (s & 3) }) as u8
            })
            .collect()
    }

    #[test]
    fn adler_of_a_concatenation_is_the_combination() {
        let data = image(1000, 300);
        for cut in [0, 1, 5552, 65521, 100_000, 299_999, 300_000] {
            let (a, b) = data.split_at(cut);
            assert_eq!(
                adler32_combine(adler32(a), adler32(b), b.len()),
                adler32(&data),
                "cut at {cut}"
            );
        }
    }

    #[test]
    fn the_stream_inflates_to_the_filtered_rows_and_unfilters_to_the_image() {
        for (row_bytes, rows) in [(3000, 200), (7, 1), (8, 3), (400, 1500)] {
            let raw = image(row_bytes, rows);
            let mut enc = ImageData::new(row_bytes, rows);
            let pieces = enc.push(&raw).unwrap();
            let segments = rows.div_ceil(segment_rows(row_bytes));
            assert_eq!(pieces.len(), segments, "{row_bytes} × {rows}");
            let filtered = inflate(&pieces.concat());
            assert_eq!(filtered.len(), rows * (row_bytes + 1));
            assert_eq!(unfilter(&filtered, row_bytes), raw, "{row_bytes} × {rows}");
        }
    }

    #[test]
    fn bands_and_threads_do_not_change_the_bytes() {
        let (row_bytes, rows) = (3000, 400);
        let raw = image(row_bytes, rows);
        let whole = ImageData::new(row_bytes, rows).push(&raw).unwrap();
        assert!(whole.len() >= 4, "{} segments", whole.len());
        let whole = whole.concat();
        for band in [1, 7, 87, 88, 399] {
            let mut enc = ImageData::new(row_bytes, rows);
            let mut bytes = Vec::new();
            for rows in raw.chunks(band * row_bytes) {
                bytes.extend(enc.push(rows).unwrap().concat());
            }
            assert_eq!(bytes, whole, "bands of {band} rows");
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let one = pool.install(|| ImageData::new(row_bytes, rows).push(&raw).unwrap());
        assert_eq!(one.concat(), whole);
    }

    #[test]
    fn wrong_amounts_of_data_are_errors() {
        let mut enc = ImageData::new(10, 2);
        assert!(enc.push(&[0; 15]).unwrap_err().contains("whole number"));
        assert!(enc.push(&[0; 30]).unwrap_err().contains("3 rows"));
        // One row of two: less than a segment, held back; the second completes the image.
        assert!(enc.push(&[1; 10]).unwrap().is_empty());
        let stream = enc.push(&[2; 10]).unwrap().concat();
        assert_eq!(unfilter(&inflate(&stream), 10), [[1; 10], [2; 10]].concat());
        assert!(enc.push(&[0; 10]).unwrap_err().contains("3 rows"));
    }
}
