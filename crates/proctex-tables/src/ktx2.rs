//! KTX 2.0 files: GPU-ready 8-bit RGBA textures with their full mip chain.
//!
//! Layout (Khronos, *KTX File Format Specification 2.0*, §3): the 12-byte identifier, the
//! header (`vkFormat`, `typeSize = 1`, width, height, depth 0, layers 0, faces 1,
//! `levelCount`, no supercompression), the index of the data format descriptor and the
//! key/value data, the level index (offset, length, uncompressed length per level, finest
//! first), the data format descriptor, the key/value data (`KTXwriter`), and the levels
//! themselves stored coarsest first, each at an offset aligned to 4 bytes (the least common
//! multiple of the 4-byte texel and 4, §3.9.7).
//!
//! Formats: `VK_FORMAT_R8G8B8A8_SRGB` (43) for colour maps, `VK_FORMAT_R8G8B8A8_UNORM` (37)
//! for data (normals, roughness, masks). The descriptor is the basic DFD block of the
//! *Khronos Data Format Specification 1.3*, §5: colour model RGBSDA, BT.709 primaries,
//! sRGB or linear transfer, four 8-bit samples R, G, B, A (alpha flagged linear).
//!
//! The mip chain is the project's own [`MipMap`] pyramid (area-weighted box filter, in
//! linear values): level 0 is quantised exactly as the PNG writer quantises
//! ([`quantize`]); every coarser level is the pyramid of level 0's *decoded* codes
//! (`srgb_to_linear(b / 255)` for sRGB maps, `b / 255` for data), quantised the same way. So
//! level 0 equals the 8-bit PNG of the same map bit for bit, and the chain equals the
//! pyramid a reader builds from that PNG.

use std::io::Write;
use std::path::Path;

use crate::color_space::{srgb_to_linear, ColorSpace};
use crate::mipmap::MipMap;
use crate::table::Table;
use crate::wrap::WrapMode;
use crate::write::{quantize, AtomicFile, WriteError};

/// `VK_FORMAT_R8G8B8A8_UNORM`.
pub const VK_FORMAT_R8G8B8A8_UNORM: u32 = 37;
/// `VK_FORMAT_R8G8B8A8_SRGB`.
pub const VK_FORMAT_R8G8B8A8_SRGB: u32 = 43;

/// The KTX 2.0 file identifier, `«KTX 20»\r\n\x1A\n`.
pub const IDENTIFIER: [u8; 12] = [
    0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A,
];

/// One mip level: `width × height` texels of 8-bit RGBA, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Level {
    /// Width in texels.
    pub width: usize,
    /// Height in texels.
    pub height: usize,
    /// `width · height · 4` bytes.
    pub rgba: Vec<u8>,
}

/// Quantises a table (1, 3 or 4 channels; grey is broadcast to RGB, missing alpha is 1) to
/// 8-bit RGBA.
fn to_rgba8(t: &Table, space: ColorSpace) -> Level {
    let c = t.channels();
    let mut rgba = Vec::with_capacity(t.width() * t.height() * 4);
    for px in t.data().chunks_exact(c) {
        let rgb = match c {
            1 | 2 => [px[0]; 3],
            _ => [px[0], px[1], px[2]],
        };
        for v in rgb {
            rgba.push(quantize(v, space, false, 255) as u8);
        }
        let a = match c {
            2 => px[1],
            4 => px[3],
            _ => 1.0,
        };
        rgba.push(quantize(a, space, true, 255) as u8);
    }
    Level {
        width: t.width(),
        height: t.height(),
        rgba,
    }
}

/// The decoded (linear) values of an 8-bit RGBA level, as a 4-channel table.
fn decode(level: &Level, space: ColorSpace) -> Result<Table, WriteError> {
    let colour = |b: u8| match space {
        ColorSpace::Srgb => srgb_to_linear(f32::from(b) / 255.0),
        ColorSpace::Linear => f32::from(b) / 255.0,
    };
    let data = level
        .rgba
        .chunks_exact(4)
        .flat_map(|p| {
            [
                colour(p[0]),
                colour(p[1]),
                colour(p[2]),
                f32::from(p[3]) / 255.0,
            ]
        })
        .collect();
    Table::new(level.width, level.height, 4, data).map_err(|e| WriteError::Shape(e.to_string()))
}

/// The full mip chain of `table` as 8-bit RGBA levels, finest first (see the module doc).
///
/// # Errors
/// [`WriteError::Shape`] when the table cannot be re-read as a 4-channel table (never for a
/// valid table).
pub fn mip_chain(table: &Table, space: ColorSpace) -> Result<Vec<Level>, WriteError> {
    let base = to_rgba8(table, space);
    let mip = MipMap::new(decode(&base, space)?, WrapMode::REPEAT);
    let mut levels = vec![base];
    levels.extend(mip.levels()[1..].iter().map(|t| to_rgba8(t, space)));
    Ok(levels)
}

fn dfd(space: ColorSpace) -> Vec<u8> {
    const SAMPLES: usize = 4;
    let block = 24 + 16 * SAMPLES;
    let mut d = Vec::with_capacity(4 + block);
    d.extend_from_slice(&((4 + block) as u32).to_le_bytes()); // dfdTotalSize
    d.extend_from_slice(&0u32.to_le_bytes()); // vendorId 0 (Khronos), descriptorType 0 (basic)
    d.extend_from_slice(&2u16.to_le_bytes()); // versionNumber (KDF 1.3)
    d.extend_from_slice(&(block as u16).to_le_bytes()); // descriptorBlockSize
    let transfer = match space {
        ColorSpace::Srgb => 2, // KHR_DF_TRANSFER_SRGB
        ColorSpace::Linear => 1,
    };
    // colorModel RGBSDA (1), primaries BT.709 (1), transfer, flags: straight alpha (0).
    d.extend_from_slice(&[1, 1, transfer, 0]);
    d.extend_from_slice(&[0, 0, 0, 0]); // texelBlockDimension 1×1×1×1 (stored minus one)
    d.extend_from_slice(&[4, 0, 0, 0, 0, 0, 0, 0]); // bytesPlane0..7
    for (k, channel) in [0u8, 1, 2, 15].into_iter().enumerate() {
        let linear_alpha = channel == 15 && space == ColorSpace::Srgb;
        let channel_type = channel | if linear_alpha { 0x10 } else { 0 };
        d.extend_from_slice(&((8 * k) as u16).to_le_bytes()); // bitOffset
        d.extend_from_slice(&[7, channel_type]); // bitLength − 1, channelType
        d.extend_from_slice(&[0, 0, 0, 0]); // samplePosition
        d.extend_from_slice(&0u32.to_le_bytes()); // sampleLower
        d.extend_from_slice(&255u32.to_le_bytes()); // sampleUpper
    }
    d
}

fn key_value_data() -> Vec<u8> {
    let entry: &[u8] = b"KTXwriter\0proctex\0";
    let mut kv = Vec::new();
    kv.extend_from_slice(&(entry.len() as u32).to_le_bytes());
    kv.extend_from_slice(entry);
    while !kv.len().is_multiple_of(4) {
        kv.push(0);
    }
    kv
}

/// Encodes mip levels (finest first, each half the previous, rounded down, at least 1) as
/// a KTX 2.0 file.
///
/// # Errors
/// [`WriteError::Shape`] when there are no levels, a level's byte count is not
/// `width · height · 4`, or a dimension exceeds the format's 32-bit fields.
pub fn encode(levels: &[Level], space: ColorSpace) -> Result<Vec<u8>, WriteError> {
    let Some(base) = levels.first() else {
        return Err(WriteError::Shape(
            "a KTX2 file needs at least one level".into(),
        ));
    };
    for (k, l) in levels.iter().enumerate() {
        let (w, h) = ((base.width >> k).max(1), (base.height >> k).max(1));
        if (l.width, l.height) != (w, h) || l.rgba.len() != w * h * 4 {
            return Err(WriteError::Shape(format!(
                "mip level {k} is {}×{} with {} bytes; expected {w}×{h} with {}",
                l.width,
                l.height,
                l.rgba.len(),
                w * h * 4
            )));
        }
    }
    let dim = |v: usize| {
        u32::try_from(v).map_err(|_| WriteError::Shape(format!("{v} texels is too large")))
    };
    let dfd = dfd(space);
    let kvd = key_value_data();
    // Identifier, nine header fields, the DFD and KVD index (four u32), the SGD index (two u64).
    let header_len = 12 + 9 * 4 + 4 * 4 + 2 * 8;
    let index_len = levels.len() * 24;
    let dfd_offset = header_len + index_len;
    let kvd_offset = dfd_offset + dfd.len();
    let mut data_start = kvd_offset + kvd.len();
    data_start = data_start.div_ceil(4) * 4;

    // Levels are stored coarsest first.
    let mut offsets = vec![0usize; levels.len()];
    let mut at = data_start;
    for k in (0..levels.len()).rev() {
        at = at.div_ceil(4) * 4;
        offsets[k] = at;
        at += levels[k].rgba.len();
    }

    let vk_format = match space {
        ColorSpace::Srgb => VK_FORMAT_R8G8B8A8_SRGB,
        ColorSpace::Linear => VK_FORMAT_R8G8B8A8_UNORM,
    };
    let mut out = Vec::with_capacity(at);
    out.extend_from_slice(&IDENTIFIER);
    for v in [
        vk_format,
        1, // typeSize
        dim(base.width)?,
        dim(base.height)?,
        0, // pixelDepth
        0, // layerCount
        1, // faceCount
        dim(levels.len())?,
        0, // supercompressionScheme
        dim(dfd_offset)?,
        dim(dfd.len())?,
        dim(kvd_offset)?,
        dim(kvd.len())?,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&0u64.to_le_bytes()); // sgdByteOffset
    out.extend_from_slice(&0u64.to_le_bytes()); // sgdByteLength
    for (k, l) in levels.iter().enumerate() {
        for v in [offsets[k], l.rgba.len(), l.rgba.len()] {
            out.extend_from_slice(&(v as u64).to_le_bytes());
        }
    }
    out.extend_from_slice(&dfd);
    out.extend_from_slice(&kvd);
    for k in (0..levels.len()).rev() {
        out.resize(offsets[k], 0);
        out.extend_from_slice(&levels[k].rgba);
    }
    Ok(out)
}

/// Writes `table` as a KTX 2.0 file with its full mip chain ([`mip_chain`], [`encode`]),
/// atomically: a failure leaves no partial file and any existing file intact.
///
/// # Errors
/// [`WriteError`] when the file cannot be written.
pub fn write_ktx2(path: &Path, table: &Table, space: ColorSpace) -> Result<(), WriteError> {
    let bytes = encode(&mip_chain(table, space)?, space)?;
    let mut file = AtomicFile::create(path)?;
    file.writer()
        .write_all(&bytes)
        .map_err(|e| WriteError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u32_at(b: &[u8], o: usize) -> u32 {
        u32::from_le_bytes(b[o..o + 4].try_into().unwrap())
    }

    #[test]
    fn header_index_and_levels_are_consistent() {
        let t = Table::from_texels(6, 5, 3, |i, j, o| {
            o.copy_from_slice(&[i as f32 / 6.0, j as f32 / 5.0, 0.5]);
        })
        .unwrap();
        let levels = mip_chain(&t, ColorSpace::Srgb).unwrap();
        assert_eq!(
            levels
                .iter()
                .map(|l| (l.width, l.height))
                .collect::<Vec<_>>(),
            [(6, 5), (3, 2), (1, 1)]
        );
        let b = encode(&levels, ColorSpace::Srgb).unwrap();
        assert_eq!(b[..12], IDENTIFIER);
        assert_eq!(u32_at(&b, 12), VK_FORMAT_R8G8B8A8_SRGB);
        assert_eq!((u32_at(&b, 20), u32_at(&b, 24)), (6, 5));
        assert_eq!(u32_at(&b, 40), 3);
        // Each level's bytes stand where the index says, 4-byte aligned.
        for (k, l) in levels.iter().enumerate() {
            let o = 80 + 24 * k;
            let off = u64::from_le_bytes(b[o..o + 8].try_into().unwrap()) as usize;
            let len = u64::from_le_bytes(b[o + 8..o + 16].try_into().unwrap()) as usize;
            assert_eq!(off % 4, 0);
            assert_eq!(&b[off..off + len], &l.rgba[..]);
        }
        // The descriptor and the key/value data stand where the index says.
        let (dfd_at, dfd_len) = (u32_at(&b, 48) as usize, u32_at(&b, 52) as usize);
        assert_eq!(dfd_at, 80 + 24 * levels.len());
        assert_eq!(u32_at(&b, dfd_at) as usize, dfd_len);
        let (kvd_at, kvd_len) = (u32_at(&b, 56) as usize, u32_at(&b, 60) as usize);
        assert_eq!(kvd_at, dfd_at + dfd_len);
        assert_eq!(&b[kvd_at + 4..kvd_at + 14], b"KTXwriter\0");
        assert_eq!(u32_at(&b, kvd_at) as usize + 4, kvd_len - 2); // padded to 4 bytes
                                                                  // Levels are stored coarsest first, so level 0 ends the file.
        let o0 = u64::from_le_bytes(b[80..88].try_into().unwrap()) as usize;
        assert_eq!(o0 + levels[0].rgba.len(), b.len());
    }

    #[test]
    fn a_flat_table_keeps_its_code_on_every_level() {
        let t = Table::filled(8, 4, 1, 0.3).unwrap();
        for space in [ColorSpace::Srgb, ColorSpace::Linear] {
            let levels = mip_chain(&t, space).unwrap();
            assert_eq!(levels.len(), 4);
            let code = levels[0].rgba[0];
            for l in &levels {
                assert!(l.rgba.chunks_exact(4).all(|p| p == [code, code, code, 255]));
            }
        }
    }

    #[test]
    fn mismatched_levels_are_refused() {
        let l = Level {
            width: 2,
            height: 2,
            rgba: vec![0; 16],
        };
        let bad = Level {
            width: 2,
            height: 1,
            rgba: vec![0; 8],
        };
        assert!(encode(&[l, bad], ColorSpace::Linear).is_err());
        assert!(encode(&[], ColorSpace::Linear).is_err());
    }
}
