//! glTF 2.0 assets of a baked material: the material, its textures and a preview mesh, as a
//! `.gltf` JSON file beside a `.bin` buffer and the images, or as one binary `.glb`.
//!
//! The material is glTF's metallic-roughness PBR (Khronos, *glTF 2.0 Specification*, §3.9):
//!
//! | glTF slot | texture | channels read |
//! | --- | --- | --- |
//! | `pbrMetallicRoughness.baseColorTexture` | `albedo.png` (sRGB) | RGB |
//! | `normalTexture` | `normal.png` (linear, OpenGL `+Y`) | RGB |
//! | `occlusionTexture` | `orm.png` (linear) | R |
//! | `pbrMetallicRoughness.metallicRoughnessTexture` | `orm.png` | G roughness, B metallic |
//! | `emissiveTexture` | `emissive.png` (sRGB) | RGB |
//! | `KHR_materials_clearcoat.clearcoatTexture` | `clearcoat.png` (linear) | R |
//! | `KHR_materials_transmission.transmissionTexture` | `transmission.png` (linear) | R |
//!
//! Factors are 1 so the textures carry the values. Samplers filter trilinearly and repeat
//! for a tileable bake (clamp to edge otherwise).
//!
//! **Preview mesh.** A UV sphere of radius 1 (north pole `+Y`; `u = 0` on the `+X` meridian,
//! growing through `−Z`, `−X`, `+Z`; `v = 0` at the north pole) or a 2 × 2 plane in XZ facing `+Y` (`v = 0` at `z = −1`), with unit
//! normals and tangents. The tangent points along `+u`; its `w` makes the bitangent
//! `cross(n, t)·w` point toward the image's top (decreasing `v`), the direction of a normal
//! map's `+Y` in glTF's convention. Triangles wind counter-clockwise seen from outside;
//! none is degenerate (the pole rows are single triangles).
//!
//! **GLB** (§4.4): the 12-byte header, a JSON chunk padded with spaces and a BIN chunk padded
//! with zeros to 4 bytes, holding the mesh data and the images (as buffer views with their
//! MIME type).

use serde_json::{json, Value};

/// The preview object of a glTF asset.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PreviewMesh {
    /// A UV sphere (64 segments, 32 rings).
    #[default]
    Sphere,
    /// A square plane facing `+Y`.
    Plane,
}

/// A triangle mesh with the vertex attributes a normal-mapped glTF material needs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals.
    pub normals: Vec<[f32; 3]>,
    /// Unit tangents along `+u`, `w = ±1` the bitangent sign.
    pub tangents: Vec<[f32; 4]>,
    /// Texture coordinates (glTF: `v = 0` is the image's top row).
    pub uvs: Vec<[f32; 2]>,
    /// Triangles, three vertex indices each.
    pub indices: Vec<u32>,
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a × b`.
#[must_use]
pub fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a · b`.
#[must_use]
pub fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Mesh {
    /// Pushes triangle `(a, b, c)`, wound counter-clockwise about the vertex normals.
    fn triangle(&mut self, a: u32, b: u32, c: u32) {
        let p = |i: u32| self.positions[i as usize];
        let n = self.normals[a as usize];
        let face = cross(sub(p(b), p(a)), sub(p(c), p(a)));
        if dot(face, n) >= 0.0 {
            self.indices.extend([a, b, c]);
        } else {
            self.indices.extend([a, c, b]);
        }
    }

    /// A UV sphere of radius 1 with `segments` around and `rings` from pole to pole.
    #[must_use]
    pub fn sphere(segments: usize, rings: usize) -> Mesh {
        let (segments, rings) = (segments.max(3), rings.max(2));
        let mut m = Mesh::default();
        for r in 0..=rings {
            let theta = core::f64::consts::PI * r as f64 / rings as f64;
            let (st, ct) = (libm::sin(theta), libm::cos(theta));
            for s in 0..=segments {
                let phi = 2.0 * core::f64::consts::PI * s as f64 / segments as f64;
                let (sp, cp) = (libm::sin(phi), libm::cos(phi));
                let p = [(st * cp) as f32, ct as f32, (-st * sp) as f32];
                m.positions.push(p);
                m.normals.push(p);
                m.tangents.push([-sp as f32, 0.0, -cp as f32, 1.0]);
                m.uvs
                    .push([s as f32 / segments as f32, r as f32 / rings as f32]);
            }
        }
        let row = segments as u32 + 1;
        for r in 0..rings as u32 {
            for s in 0..segments as u32 {
                let a = r * row + s;
                let (b, c, d) = (a + 1, a + row, a + row + 1);
                if r != 0 {
                    m.triangle(a, d, b);
                }
                if r + 1 != rings as u32 {
                    m.triangle(a, c, d);
                }
            }
        }
        m
    }

    /// The square `[−1, 1]²` in the XZ plane facing `+Y`.
    #[must_use]
    pub fn plane() -> Mesh {
        let mut m = Mesh::default();
        for (x, z) in [(-1.0f32, -1.0f32), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
            m.positions.push([x, 0.0, z]);
            m.normals.push([0.0, 1.0, 0.0]);
            m.tangents.push([1.0, 0.0, 0.0, 1.0]);
            m.uvs.push([(x + 1.0) / 2.0, (z + 1.0) / 2.0]);
        }
        m.triangle(0, 2, 3);
        m.triangle(0, 3, 1);
        m
    }

    /// The mesh of a [`PreviewMesh`].
    #[must_use]
    pub fn preview(kind: PreviewMesh) -> Mesh {
        match kind {
            PreviewMesh::Sphere => Mesh::sphere(64, 32),
            PreviewMesh::Plane => Mesh::plane(),
        }
    }
}

/// Where a texture goes in the material.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Slot {
    /// `baseColorTexture`.
    BaseColor,
    /// `normalTexture`.
    Normal,
    /// `occlusionTexture` (R).
    Occlusion,
    /// `metallicRoughnessTexture` (G roughness, B metallic).
    MetallicRoughness,
    /// `emissiveTexture`.
    Emissive,
    /// `KHR_materials_clearcoat` `clearcoatTexture` (R).
    Clearcoat,
    /// `KHR_materials_transmission` `transmissionTexture` (R).
    Transmission,
}

/// One image of the material: its file name, its encoded bytes (PNG) and the slots it
/// serves (one image may serve several: `orm.png` is occlusion and metallic-roughness).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// The file name beside the `.gltf` (its `uri`).
    pub file: String,
    /// The PNG bytes (embedded in a `.glb`).
    pub bytes: Vec<u8>,
    /// The slots it fills.
    pub slots: Vec<Slot>,
}

/// A material to export.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Material {
    /// The material's (and the asset's) name.
    pub name: String,
    /// Its images.
    pub images: Vec<Image>,
    /// Repeat the textures (a tileable bake); else clamp to edge.
    pub repeat: bool,
}

/// How the images are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage<'a> {
    /// Files beside the `.gltf`; the mesh buffer in the file named here.
    Files {
        /// The `.bin` file's name.
        buffer: &'a str,
    },
    /// Everything in the one buffer of a `.glb`.
    Embedded,
}

const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const LINEAR: u32 = 9729;
const LINEAR_MIPMAP_LINEAR: u32 = 9987;
const REPEAT: u32 = 10497;
const CLAMP_TO_EDGE: u32 = 33071;

/// A binary buffer under construction, with its views.
struct Buffer {
    bytes: Vec<u8>,
    views: Vec<Value>,
}

impl Buffer {
    fn view(&mut self, data: &[u8], target: Option<u32>) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        let mut v =
            json!({ "buffer": 0, "byteOffset": self.bytes.len(), "byteLength": data.len() });
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bytes.extend_from_slice(data);
        self.views.push(v);
        self.views.len() - 1
    }
}

fn floats<const N: usize>(v: &[[f32; N]]) -> Vec<u8> {
    v.iter().flatten().flat_map(|f| f.to_le_bytes()).collect()
}

/// The glTF JSON and its binary buffer for `material` on `mesh`.
#[must_use]
pub fn document(material: &Material, mesh: &Mesh, storage: Storage<'_>) -> (Value, Vec<u8>) {
    let mut buf = Buffer {
        bytes: Vec::new(),
        views: Vec::new(),
    };
    let mut accessors = Vec::new();
    let mut attribute = |buf: &mut Buffer, data: Vec<u8>, count: usize, kind: &str, minmax| {
        let view = buf.view(&data, Some(ARRAY_BUFFER));
        let mut a =
            json!({ "bufferView": view, "componentType": FLOAT, "count": count, "type": kind });
        if let Some((lo, hi)) = minmax {
            a["min"] = lo;
            a["max"] = hi;
        }
        accessors.push(a);
        accessors.len() - 1
    };
    let n = mesh.positions.len();
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for p in &mesh.positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let position = attribute(
        &mut buf,
        floats(&mesh.positions),
        n,
        "VEC3",
        Some((json!(lo), json!(hi))),
    );
    let normal = attribute(&mut buf, floats(&mesh.normals), n, "VEC3", None);
    let tangent = attribute(&mut buf, floats(&mesh.tangents), n, "VEC4", None);
    let uv = attribute(&mut buf, floats(&mesh.uvs), n, "VEC2", None);
    let (index_bytes, index_type): (Vec<u8>, u32) = if n <= usize::from(u16::MAX) {
        let b = mesh
            .indices
            .iter()
            .flat_map(|&i| (i as u16).to_le_bytes())
            .collect();
        (b, UNSIGNED_SHORT)
    } else {
        let b = mesh.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        (b, UNSIGNED_INT)
    };
    let view = buf.view(&index_bytes, Some(ELEMENT_ARRAY_BUFFER));
    accessors.push(json!({
        "bufferView": view, "componentType": index_type,
        "count": mesh.indices.len(), "type": "SCALAR"
    }));
    let indices = accessors.len() - 1;

    let mut images = Vec::new();
    let mut textures = Vec::new();
    let mut pbr = json!({ "metallicFactor": 1.0, "roughnessFactor": 1.0 });
    let mut mat = json!({ "name": material.name });
    let mut extensions = serde_json::Map::new();
    for img in &material.images {
        images.push(match storage {
            Storage::Files { .. } => json!({ "uri": img.file }),
            Storage::Embedded => {
                let view = buf.view(&img.bytes, None);
                json!({ "bufferView": view, "mimeType": "image/png", "name": img.file })
            }
        });
        textures.push(json!({ "sampler": 0, "source": images.len() - 1 }));
        let info = json!({ "index": textures.len() - 1 });
        for slot in &img.slots {
            match slot {
                Slot::BaseColor => pbr["baseColorTexture"] = info.clone(),
                Slot::MetallicRoughness => pbr["metallicRoughnessTexture"] = info.clone(),
                Slot::Normal => mat["normalTexture"] = info.clone(),
                Slot::Occlusion => mat["occlusionTexture"] = info.clone(),
                Slot::Emissive => {
                    mat["emissiveTexture"] = info.clone();
                    mat["emissiveFactor"] = json!([1.0, 1.0, 1.0]);
                }
                Slot::Clearcoat => {
                    extensions.insert(
                        "KHR_materials_clearcoat".into(),
                        json!({ "clearcoatFactor": 1.0, "clearcoatTexture": info.clone() }),
                    );
                }
                Slot::Transmission => {
                    extensions.insert(
                        "KHR_materials_transmission".into(),
                        json!({ "transmissionFactor": 1.0, "transmissionTexture": info.clone() }),
                    );
                }
            }
        }
    }
    mat["pbrMetallicRoughness"] = pbr;
    let used: Vec<String> = extensions.keys().cloned().collect();
    if !extensions.is_empty() {
        mat["extensions"] = Value::Object(extensions);
    }
    let wrap = if material.repeat {
        REPEAT
    } else {
        CLAMP_TO_EDGE
    };
    let mut buffer = json!({ "byteLength": buf.bytes.len() });
    if let Storage::Files { buffer: uri } = storage {
        buffer["uri"] = json!(uri);
    }
    let mut doc = json!({
        "asset": { "version": "2.0", "generator": concat!("proctex ", env!("CARGO_PKG_VERSION")) },
        "scene": 0,
        "scenes": [{ "name": material.name, "nodes": [0] }],
        "nodes": [{ "name": material.name, "mesh": 0 }],
        "meshes": [{
            "name": material.name,
            "primitives": [{
                "attributes": { "POSITION": position, "NORMAL": normal, "TANGENT": tangent, "TEXCOORD_0": uv },
                "indices": indices,
                "material": 0
            }]
        }],
        "materials": [mat],
        "samplers": [{ "magFilter": LINEAR, "minFilter": LINEAR_MIPMAP_LINEAR, "wrapS": wrap, "wrapT": wrap }],
        "buffers": [buffer],
        "bufferViews": buf.views,
        "accessors": accessors,
    });
    if !textures.is_empty() {
        doc["textures"] = json!(textures);
        doc["images"] = json!(images);
    }
    if !used.is_empty() {
        doc["extensionsUsed"] = json!(used);
    }
    (doc, buf.bytes)
}

/// The `.gltf` text (pretty JSON) and the `.bin` bytes, the images left as files.
#[must_use]
pub fn gltf(material: &Material, mesh: &Mesh, buffer_file: &str) -> (String, Vec<u8>) {
    let (doc, bin) = document(
        material,
        mesh,
        Storage::Files {
            buffer: buffer_file,
        },
    );
    let text = serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n";
    (text, bin)
}

/// The `.glb` bytes: JSON and buffer (mesh and images) in one file.
#[must_use]
pub fn glb(material: &Material, mesh: &Mesh) -> Vec<u8> {
    let (doc, mut bin) = document(material, mesh, Storage::Embedded);
    let mut json = serde_json::to_vec(&doc).unwrap_or_default();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn norm(v: [f32; 3]) -> f32 {
        dot(v, v).sqrt()
    }

    /// Unit normals and tangents, `w = ±1`, the bitangent toward decreasing `v`, no
    /// degenerate triangle and every triangle facing along its normals.
    fn check(m: &Mesh) {
        for k in 0..m.positions.len() {
            let (n, t) = (m.normals[k], m.tangents[k]);
            assert!((norm(n) - 1.0).abs() < 1e-5);
            assert!((norm([t[0], t[1], t[2]]) - 1.0).abs() < 1e-5);
            assert!(t[3] == 1.0 || t[3] == -1.0);
            assert!(dot(n, [t[0], t[1], t[2]]).abs() < 1e-5);
        }
        for tri in m.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
            let (pa, pb, pc) = (m.positions[a], m.positions[b], m.positions[c]);
            let face = cross(sub(pb, pa), sub(pc, pa));
            assert!(norm(face) > 1e-7, "degenerate triangle");
            assert!(dot(face, m.normals[a]) > 0.0, "clockwise triangle");
            // Along the triangle, the bitangent cross(n, t)·w points where v decreases.
            let t = m.tangents[a];
            let bt = cross(m.normals[a], [t[0], t[1], t[2]]).map(|x| x * t[3]);
            let (ua, ub, uc) = (m.uvs[a], m.uvs[b], m.uvs[c]);
            // dP/dv from the triangle's two edges.
            let (e1, e2) = (sub(pb, pa), sub(pc, pa));
            let (du1, dv1, du2, dv2) = (ub[0] - ua[0], ub[1] - ua[1], uc[0] - ua[0], uc[1] - ua[1]);
            let det = du1 * dv2 - du2 * dv1;
            let dpdv = [0, 1, 2].map(|k| (du1 * e2[k] - du2 * e1[k]) / det);
            assert!(dot(bt, dpdv) < 0.0, "bitangent along +v");
        }
    }

    #[test]
    fn preview_meshes_are_well_formed() {
        check(&Mesh::sphere(64, 32));
        check(&Mesh::sphere(5, 3));
        check(&Mesh::plane());
        let s = Mesh::sphere(64, 32);
        // 2·64 pole triangles and 2·64 per inner ring band.
        assert_eq!(s.indices.len() / 3, 64 * 2 + 64 * 2 * 30);
    }

    #[test]
    fn glb_chunks_are_aligned_and_sized() {
        let m = Material {
            name: "t".into(),
            images: vec![Image {
                file: "albedo.png".into(),
                bytes: vec![1, 2, 3],
                slots: vec![Slot::BaseColor],
            }],
            repeat: true,
        };
        let b = glb(&m, &Mesh::plane());
        assert_eq!(&b[..4], b"glTF");
        let total = u32::from_le_bytes(b[8..12].try_into().unwrap()) as usize;
        assert_eq!(total, b.len());
        let json_len = u32::from_le_bytes(b[12..16].try_into().unwrap()) as usize;
        assert_eq!(json_len % 4, 0);
        let doc: Value = serde_json::from_slice(&b[20..20 + json_len]).unwrap();
        assert_eq!(doc["samplers"][0]["wrapS"], REPEAT);
        assert_eq!(doc["images"][0]["mimeType"], "image/png");
        let bin_len = u32::from_le_bytes(b[20 + json_len..24 + json_len].try_into().unwrap());
        assert_eq!(bin_len as usize % 4, 0);
        let declared = doc["buffers"][0]["byteLength"].as_u64().unwrap();
        assert!(declared <= u64::from(bin_len) && u64::from(bin_len) - declared < 4);
    }
}
