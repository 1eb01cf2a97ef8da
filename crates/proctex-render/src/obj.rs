//! A small Wavefront OBJ reader: `v`, `vn`, `vt` and `f`.
//!
//! Faces may use `v`, `v/vt`, `v//vn` or `v/vt/vn` references, with 1-based or negative
//! (relative) indices; polygons with more than three vertices are triangulated as a fan
//! around their first vertex (exact for convex polygons). Statements the preview does not
//! need (`o`, `g`, `s`, `usemtl`, `mtllib`, `l`, `p`, …) and comments are skipped. A
//! malformed number or index is an error with its line number; nothing panics.
//!
//! ```
//! use proctex_render::obj::parse_obj;
//! let mesh = parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").unwrap();
//! assert_eq!(mesh.triangle_count(), 2);
//! assert!(parse_obj("v 0 0\nf 1 2 3\n").is_err());
//! ```

use crate::math::Vec3;
use crate::mesh::{Mesh, MeshError};

/// Why an OBJ text could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ObjError {
    /// A statement is malformed.
    Syntax {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The mesh it describes is invalid.
    Mesh(MeshError),
}

impl core::fmt::Display for ObjError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ObjError::Syntax { line, message } => write!(f, "OBJ line {line}: {message}"),
            ObjError::Mesh(e) => write!(f, "OBJ mesh: {e}"),
        }
    }
}

impl std::error::Error for ObjError {}

fn floats<const N: usize>(
    it: &mut core::str::SplitWhitespace<'_>,
    line: usize,
    what: &str,
) -> Result<[f64; N], ObjError> {
    let mut out = [0.0; N];
    for v in &mut out {
        let tok = it.next().ok_or_else(|| ObjError::Syntax {
            line,
            message: format!("`{what}` needs {N} numbers"),
        })?;
        *v = tok
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| ObjError::Syntax {
                line,
                message: format!("`{tok}` is not a finite number"),
            })?;
    }
    Ok(out)
}

/// Resolves a 1-based or negative OBJ index against `len` elements read so far.
fn resolve(tok: &str, len: usize, line: usize, what: &str) -> Result<u32, ObjError> {
    let bad = |m: String| ObjError::Syntax { line, message: m };
    let i: i64 = tok
        .parse()
        .map_err(|_| bad(format!("`{tok}` is not a {what} index")))?;
    let idx = if i > 0 {
        i - 1
    } else if i < 0 {
        len as i64 + i
    } else {
        return Err(bad(format!(
            "{what} index 0 is not valid (OBJ counts from 1)"
        )));
    };
    if idx < 0 || idx >= len as i64 || idx > i64::from(u32::MAX) {
        return Err(bad(format!(
            "{what} index {i} is out of range ({len} defined)"
        )));
    }
    Ok(idx as u32)
}

/// Parses OBJ text into a [`Mesh`].
///
/// # Errors
/// [`ObjError::Syntax`] with the line number for a malformed statement or an index out of
/// range; [`ObjError::Mesh`] when no face is given.
pub fn parse_obj(text: &str) -> Result<Mesh, ObjError> {
    let mut pos = Vec::new();
    let mut nrm = Vec::new();
    let mut tex = Vec::new();
    let mut tris = Vec::new();
    let mut tri_n = Vec::new();
    let mut tri_t = Vec::new();
    // Whether every face so far had normals / uvs; attributes are kept only if all do.
    let mut all_n = true;
    let mut all_t = true;
    for (ln, raw) in text.lines().enumerate() {
        let line = ln + 1;
        let content = raw.split('#').next().unwrap_or("");
        let mut it = content.split_whitespace();
        let Some(kw) = it.next() else { continue };
        match kw {
            "v" => pos.push(Vec3::from_array(floats::<3>(&mut it, line, "v")?)),
            "vn" => nrm.push(Vec3::from_array(floats::<3>(&mut it, line, "vn")?)),
            "vt" => {
                let u = floats::<1>(&mut it, line, "vt")?[0];
                let v = match it.next() {
                    Some(tok) => tok.parse::<f64>().map_err(|_| ObjError::Syntax {
                        line,
                        message: format!("`{tok}` is not a number"),
                    })?,
                    None => 0.0,
                };
                tex.push([u, v]);
            }
            "f" => {
                let mut verts: Vec<(u32, Option<u32>, Option<u32>)> = Vec::new();
                for tok in it {
                    let mut parts = tok.split('/');
                    let p = resolve(parts.next().unwrap_or(""), pos.len(), line, "vertex")?;
                    let t = match parts.next() {
                        Some("") | None => None,
                        Some(s) => Some(resolve(s, tex.len(), line, "texture")?),
                    };
                    let n = match parts.next() {
                        Some("") | None => None,
                        Some(s) => Some(resolve(s, nrm.len(), line, "normal")?),
                    };
                    if parts.next().is_some() {
                        return Err(ObjError::Syntax {
                            line,
                            message: format!("`{tok}` has too many `/` fields"),
                        });
                    }
                    verts.push((p, t, n));
                }
                if verts.len() < 3 {
                    return Err(ObjError::Syntax {
                        line,
                        message: "a face needs at least 3 vertices".into(),
                    });
                }
                for k in 1..verts.len() - 1 {
                    let (a, b, c) = (verts[0], verts[k], verts[k + 1]);
                    tris.push([a.0, b.0, c.0]);
                    match (a.1, b.1, c.1) {
                        (Some(x), Some(y), Some(z)) => tri_t.push([x, y, z]),
                        _ => all_t = false,
                    }
                    match (a.2, b.2, c.2) {
                        (Some(x), Some(y), Some(z)) => tri_n.push([x, y, z]),
                        _ => all_n = false,
                    }
                }
            }
            _ => {}
        }
    }
    if !all_n {
        tri_n.clear();
    }
    if !all_t {
        tri_t.clear();
    }
    Mesh::with_attribute_indices(pos, nrm, tex, tris, tri_n, tri_t).map_err(ObjError::Mesh)
}

/// The largest OBJ file [`load_obj`] reads: 1 GiB.
pub const MAX_OBJ_BYTES: u64 = 1 << 30;

/// Reads and parses an OBJ file: a regular file of at most [`MAX_OBJ_BYTES`] (a device such
/// as `/dev/zero` or a FIFO, which a scene file may name, is refused instead of being read
/// forever).
///
/// # Errors
/// An I/O error or a refused file as [`ObjError::Syntax`] at line 0, or any error of
/// [`parse_obj`].
pub fn load_obj(path: &std::path::Path) -> Result<Mesh, ObjError> {
    use std::io::Read;
    let fail = |why: String| ObjError::Syntax {
        line: 0,
        message: format!("cannot read {}: {why}", path.display()),
    };
    // Checked before opening too: opening a FIFO blocks until someone writes to it.
    let regular = |m: std::fs::Metadata| {
        if !m.is_file() {
            Err(fail("not a regular file".into()))
        } else if m.len() > MAX_OBJ_BYTES {
            Err(fail(format!(
                "the file is {} bytes, more than the {MAX_OBJ_BYTES} a mesh may have",
                m.len()
            )))
        } else {
            Ok(())
        }
    };
    regular(std::fs::metadata(path).map_err(|e| fail(e.to_string()))?)?;
    let file = std::fs::File::open(path).map_err(|e| fail(e.to_string()))?;
    regular(file.metadata().map_err(|e| fail(e.to_string()))?)?;
    let mut text = String::new();
    file.take(MAX_OBJ_BYTES)
        .read_to_string(&mut text)
        .map_err(|e| fail(e.to_string()))?;
    parse_obj(&text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Ray;

    #[test]
    fn devices_and_folders_are_refused() {
        for p in ["/dev/zero", "/"] {
            let path = std::path::Path::new(p);
            if !path.exists() {
                continue;
            }
            match load_obj(path) {
                Err(ObjError::Syntax { line: 0, message }) => {
                    assert!(message.contains("not a regular file"), "{message}");
                }
                other => panic!("{p}: {other:?}"),
            }
        }
    }

    #[test]
    fn all_reference_forms() {
        let text = "# a quad\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
                    vn 0 1 0\ng quad\nusemtl x\nf 1/1/1 2/2/1 3/3/1\nf -4/-4/-1 -2/-2/-1 -1/-1/-1\n";
        let m = parse_obj(text).unwrap();
        assert_eq!(m.triangle_count(), 2);
        let h = m
            .intersect(
                &Ray::new(Vec3::new(0.5, 1.0, 0.25), Vec3::new(0.0, -1.0, 0.0)),
                0.0,
                5.0,
            )
            .unwrap();
        assert!((h.t - 1.0).abs() < 1e-12);
        // uv follows x and z through the vt coordinates: u = (x+1)/2, v = (z+1)/2.
        assert!((h.uv[0] - 0.75).abs() < 1e-12 && (h.uv[1] - 0.625).abs() < 1e-12);
        assert_eq!(h.ns, Vec3::new(0.0, 1.0, 0.0));
        assert!(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n").is_err());
        assert!(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n").is_err());
        assert!(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").is_err());
        assert!(parse_obj("v 0 0 x\n").is_err());
        assert_eq!(
            parse_obj("v 0 0 0\n").unwrap_err(),
            ObjError::Mesh(MeshError::Empty)
        );
        match parse_obj("v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap_err() {
            ObjError::Syntax { line, .. } => assert_eq!(line, 3),
            e => panic!("{e}"),
        }
    }
}
