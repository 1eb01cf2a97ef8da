//! Triangle meshes with a bounding volume hierarchy, and a procedural torus.
//!
//! # BVH
//! A binary BVH over triangle bounds, built top-down with the **midpoint split**: the node's
//! triangles are split on the longest axis of their centroid bounds at the middle of that
//! axis; when every centroid falls on one side the split falls back to the median (equal
//! counts). Leaves hold at most [`LEAF_SIZE`] triangles. Both strategies are pbrt's
//! `SplitMethod::Middle` and `EqualCounts` (pbrt 4th ed., §7.3.2); SAH would give faster
//! traversal, the midpoint split is simpler and builds in one pass per level, which suits a
//! preview renderer with meshes of at most a few hundred thousand triangles. The tree is
//! flattened depth-first (the left child follows its parent) and traversed with a stack,
//! near child first.
//!
//! Triangles are intersected with the Möller–Trumbore algorithm (T. Möller, B. Trumbore,
//! "Fast, minimum storage ray/triangle intersection", JGT 2(1), 1997). The surface
//! derivatives come from the texture coordinates by pbrt's formula (§6.5.3).
//!
//! ```
//! use proctex_render::{Mesh, Ray, Vec3};
//! let torus = Mesh::torus(1.0, 0.25, 48, 24);
//! let hit = torus.intersect(&Ray::new(Vec3::new(1.01, 5.0, 0.013), Vec3::new(0.0, -1.0, 0.0)), 0.0, f64::INFINITY);
//! assert!((hit.unwrap().p.y - 0.25).abs() < 0.01);
//! ```

use std::f64::consts::PI;

use crate::math::{Aabb, Ray, Vec3};
use crate::shape::LocalHit;

/// Largest number of triangles in a BVH leaf.
pub const LEAF_SIZE: usize = 4;

/// Barycentric tolerance of the triangle test.
const EDGE_EPS: f64 = 1e-12;

/// Levels built with the midpoint split before switching to median splits.
const MIDPOINT_DEPTH: usize = 48;

#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// Leaf: first index into `order`; inner: index of the right child.
    offset: u32,
    /// Leaf: triangle count (> 0); inner: 0.
    count: u16,
    /// Inner: split axis.
    axis: u8,
}

/// An indexed triangle mesh with optional per-vertex normals and texture coordinates.
#[derive(Clone, Debug)]
pub struct Mesh {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<[f64; 2]>,
    /// Vertex indices per triangle (into positions; also into normals/uvs when present).
    tris: Vec<[u32; 3]>,
    /// Per-triangle normal indices when they differ from the position indices (OBJ).
    tri_normals: Vec<[u32; 3]>,
    /// Per-triangle uv indices when they differ from the position indices (OBJ).
    tri_uvs: Vec<[u32; 3]>,
    nodes: Vec<Node>,
    order: Vec<u32>,
}

/// Why a mesh could not be built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MeshError {
    /// The mesh has no triangle.
    Empty,
    /// A triangle refers to a vertex, normal or uv that does not exist.
    IndexOutOfRange {
        /// Triangle number.
        triangle: usize,
    },
    /// A position is not finite.
    NonFinite,
}

impl core::fmt::Display for MeshError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            MeshError::Empty => write!(f, "the mesh has no triangle"),
            MeshError::IndexOutOfRange { triangle } => {
                write!(
                    f,
                    "triangle {triangle} refers to a missing vertex, normal or uv"
                )
            }
            MeshError::NonFinite => write!(f, "a vertex position is not finite"),
        }
    }
}

impl std::error::Error for MeshError {}

/// The data of one triangle ready for intersection.
struct TriHit {
    t: f64,
    b1: f64,
    b2: f64,
    tri: usize,
}

impl Mesh {
    /// A mesh from positions and triangles; `normals` and `uvs` are either empty or one per
    /// position. Builds the BVH.
    ///
    /// # Errors
    /// [`MeshError`] for an empty mesh, an index out of range or a non-finite position.
    pub fn new(
        positions: Vec<Vec3>,
        normals: Vec<Vec3>,
        uvs: Vec<[f64; 2]>,
        tris: Vec<[u32; 3]>,
    ) -> Result<Mesh, MeshError> {
        let tn = if normals.is_empty() {
            Vec::new()
        } else {
            tris.clone()
        };
        let tu = if uvs.is_empty() {
            Vec::new()
        } else {
            tris.clone()
        };
        Self::with_attribute_indices(positions, normals, uvs, tris, tn, tu)
    }

    /// A mesh whose normals and uvs have their own index lists (as in OBJ). `tri_normals`
    /// and `tri_uvs` are either empty or one entry per triangle.
    ///
    /// # Errors
    /// [`MeshError`] for an empty mesh, an index out of range or a non-finite position.
    pub fn with_attribute_indices(
        positions: Vec<Vec3>,
        normals: Vec<Vec3>,
        uvs: Vec<[f64; 2]>,
        tris: Vec<[u32; 3]>,
        tri_normals: Vec<[u32; 3]>,
        tri_uvs: Vec<[u32; 3]>,
    ) -> Result<Mesh, MeshError> {
        if tris.is_empty() {
            return Err(MeshError::Empty);
        }
        if positions.iter().any(|p| !p.is_finite()) {
            return Err(MeshError::NonFinite);
        }
        let check = |ids: &[[u32; 3]], len: usize| -> Result<(), MeshError> {
            for (i, t) in ids.iter().enumerate() {
                if t.iter().any(|&k| k as usize >= len) {
                    return Err(MeshError::IndexOutOfRange { triangle: i });
                }
            }
            Ok(())
        };
        check(&tris, positions.len())?;
        if !tri_normals.is_empty() {
            if tri_normals.len() != tris.len() {
                return Err(MeshError::IndexOutOfRange {
                    triangle: tri_normals.len(),
                });
            }
            check(&tri_normals, normals.len())?;
        }
        if !tri_uvs.is_empty() {
            if tri_uvs.len() != tris.len() {
                return Err(MeshError::IndexOutOfRange {
                    triangle: tri_uvs.len(),
                });
            }
            check(&tri_uvs, uvs.len())?;
        }
        let mut m = Mesh {
            positions,
            normals,
            uvs,
            tris,
            tri_normals,
            tri_uvs,
            nodes: Vec::new(),
            order: Vec::new(),
        };
        m.build();
        Ok(m)
    }

    /// A torus around the y axis: major radius `major` (centre of the tube to the axis),
    /// minor radius `minor`, `nu` segments around the axis and `nv` around the tube.
    /// `p(φ, θ) = ((R + r cos θ) cos φ, r sin θ, (R + r cos θ) sin φ)`, `u = φ/2π`,
    /// `v = 1 − θ/2π` (so `∂p/∂u × ∂p/∂v` points outwards), with exact normals `(cos θ cos φ, sin θ, cos θ sin φ)`.
    #[must_use]
    pub fn torus(major: f64, minor: f64, nu: usize, nv: usize) -> Mesh {
        let nu = nu.max(3);
        let nv = nv.max(3);
        let mut positions = Vec::with_capacity((nu + 1) * (nv + 1));
        let mut normals = Vec::with_capacity(positions.capacity());
        let mut uvs = Vec::with_capacity(positions.capacity());
        for i in 0..=nu {
            let u = i as f64 / nu as f64;
            let (sp, cp) = libm::sincos(2.0 * PI * u);
            for j in 0..=nv {
                let v = j as f64 / nv as f64;
                let (st, ct) = libm::sincos(2.0 * PI * v);
                let ring = major + minor * ct;
                positions.push(Vec3::new(ring * cp, minor * st, ring * sp));
                normals.push(Vec3::new(ct * cp, st, ct * sp));
                uvs.push([u, 1.0 - v]);
            }
        }
        let id = |i: usize, j: usize| (i * (nv + 1) + j) as u32;
        let mut tris = Vec::with_capacity(2 * nu * nv);
        for i in 0..nu {
            for j in 0..nv {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                // Counter-clockwise seen from outside: (a, d, c) and (a, c, b).
                tris.push([a, d, c]);
                tris.push([a, c, b]);
            }
        }
        // Indices are in range and positions finite by construction; fall back to a
        // minimal torus only if the caller passed non-finite radii.
        Mesh::new(positions, normals, uvs, tris).unwrap_or_else(|_| Mesh::torus(1.0, 0.25, 3, 3))
    }

    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Bounds of the whole mesh.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, |n| n.bounds)
    }

    /// Depth of the BVH (1 for a single leaf).
    #[must_use]
    pub fn bvh_depth(&self) -> usize {
        fn depth(nodes: &[Node], i: usize) -> usize {
            let n = &nodes[i];
            if n.count > 0 {
                1
            } else {
                1 + depth(nodes, i + 1).max(depth(nodes, n.offset as usize))
            }
        }
        if self.nodes.is_empty() {
            0
        } else {
            depth(&self.nodes, 0)
        }
    }

    fn tri_bounds(&self, t: usize) -> Aabb {
        let [a, b, c] = self.tris[t];
        Aabb::EMPTY
            .grow(self.positions[a as usize])
            .grow(self.positions[b as usize])
            .grow(self.positions[c as usize])
    }

    fn build(&mut self) {
        let n = self.tris.len();
        let bounds: Vec<Aabb> = (0..n).map(|t| self.tri_bounds(t)).collect();
        let centres: Vec<Vec3> = bounds.iter().map(Aabb::centre).collect();
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut nodes = Vec::with_capacity(2 * n / LEAF_SIZE + 1);
        build_rec(&bounds, &centres, &mut order, 0, 0, &mut nodes);
        self.nodes = nodes;
        self.order = order;
    }

    fn tri_intersect(&self, t: usize, ray: &Ray, t_min: f64, t_max: f64) -> Option<TriHit> {
        let [a, b, c] = self.tris[t];
        let p0 = self.positions[a as usize];
        let e1 = self.positions[b as usize] - p0;
        let e2 = self.positions[c as usize] - p0;
        let pv = ray.dir.cross(e2);
        let det = e1.dot(pv);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let inv = 1.0 / det;
        let tv = ray.origin - p0;
        // A tolerance of EDGE_EPS in the barycentric tests closes the cracks rounding opens
        // along shared edges (a ray through an edge may then hit both triangles; the
        // nearest-hit search keeps one).
        let b1 = tv.dot(pv) * inv;
        if !(-EDGE_EPS..=1.0 + EDGE_EPS).contains(&b1) {
            return None;
        }
        let qv = tv.cross(e1);
        let b2 = ray.dir.dot(qv) * inv;
        if b2 < -EDGE_EPS || b1 + b2 > 1.0 + EDGE_EPS {
            return None;
        }
        let th = e2.dot(qv) * inv;
        if th > t_min && th < t_max {
            Some(TriHit {
                t: th,
                b1,
                b2,
                tri: t,
            })
        } else {
            None
        }
    }

    fn traverse(&self, ray: &Ray, t_min: f64, mut t_max: f64, any: bool) -> Option<TriHit> {
        let d = ray.dir;
        let inv = Vec3::new(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
        let neg = [inv.x < 0.0, inv.y < 0.0, inv.z < 0.0];
        let mut stack = [0u32; 128];
        let mut sp = 0usize;
        let mut idx = 0usize;
        let mut best: Option<TriHit> = None;
        loop {
            let node = &self.nodes[idx];
            if node.bounds.hit(ray.origin, inv, t_min, t_max).is_some() {
                if node.count > 0 {
                    let first = node.offset as usize;
                    for &t in &self.order[first..first + node.count as usize] {
                        if let Some(h) = self.tri_intersect(t as usize, ray, t_min, t_max) {
                            t_max = h.t;
                            best = Some(h);
                            if any {
                                return best;
                            }
                        }
                    }
                } else {
                    // Near child first.
                    let (near, far) = if neg[node.axis as usize] {
                        (node.offset as usize, idx + 1)
                    } else {
                        (idx + 1, node.offset as usize)
                    };
                    stack[sp] = far as u32;
                    sp += 1;
                    idx = near;
                    continue;
                }
            }
            if sp == 0 {
                break;
            }
            sp -= 1;
            idx = stack[sp] as usize;
        }
        best
    }

    /// The nearest hit with `t_min < t < t_max`.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<LocalHit> {
        let h = self.traverse(ray, t_min, t_max, false)?;
        Some(self.local_hit(ray, &h))
    }

    /// True when any triangle is hit with `t_min < t < t_max`.
    #[must_use]
    pub fn occludes(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.traverse(ray, t_min, t_max, true).is_some()
    }

    fn local_hit(&self, ray: &Ray, h: &TriHit) -> LocalHit {
        let [a, b, c] = self.tris[h.tri].map(|i| i as usize);
        let b0 = 1.0 - h.b1 - h.b2;
        let (p0, p1, p2) = (self.positions[a], self.positions[b], self.positions[c]);
        let p = p0 * b0 + p1 * h.b1 + p2 * h.b2;
        let mut n = (p1 - p0).cross(p2 - p0).normalize();
        let ns = if self.tri_normals.is_empty() {
            n
        } else {
            let [na, nb, nc] = self.tri_normals[h.tri].map(|i| self.normals[i as usize]);
            let s = (na * b0 + nb * h.b1 + nc * h.b2).normalize();
            if s.dot(s) > 0.0 {
                if s.dot(n) < 0.0 {
                    n = -n;
                }
                s
            } else {
                n
            }
        };
        let tuv = if self.tri_uvs.is_empty() {
            [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
        } else {
            self.tri_uvs[h.tri].map(|i| self.uvs[i as usize])
        };
        let uv = [
            tuv[0][0] * b0 + tuv[1][0] * h.b1 + tuv[2][0] * h.b2,
            tuv[0][1] * b0 + tuv[1][1] * h.b1 + tuv[2][1] * h.b2,
        ];
        // pbrt §6.5.3: solve [duv02; duv12] [dpdu; dpdv] = [dp02; dp12].
        let duv02 = [tuv[0][0] - tuv[2][0], tuv[0][1] - tuv[2][1]];
        let duv12 = [tuv[1][0] - tuv[2][0], tuv[1][1] - tuv[2][1]];
        let dp02 = p0 - p2;
        let dp12 = p1 - p2;
        let det = duv02[0] * duv12[1] - duv02[1] * duv12[0];
        let (dpdu, dpdv) = if det.abs() > 1e-14 {
            let inv = 1.0 / det;
            (
                (dp02 * duv12[1] - dp12 * duv02[1]) * inv,
                (dp12 * duv02[0] - dp02 * duv12[0]) * inv,
            )
        } else {
            frame(n)
        };
        let _ = ray;
        LocalHit {
            t: h.t,
            p,
            n,
            ns,
            uv,
            dpdu,
            dpdv,
        }
    }
}

/// Two tangents `(s, t)` with `s × t = n` for a unit `n` (Duff et al., "Building an
/// orthonormal basis, revisited", JCGT 6(1), 2017).
#[must_use]
pub(crate) fn frame(n: Vec3) -> (Vec3, Vec3) {
    let sign = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let s = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let t = Vec3::new(b, sign + n.y * n.y * a, -n.y);
    (s, t)
}

fn build_rec(
    bounds: &[Aabb],
    centres: &[Vec3],
    order: &mut [u32],
    first: usize,
    depth: usize,
    nodes: &mut Vec<Node>,
) -> usize {
    let me = nodes.len();
    let bb = order
        .iter()
        .fold(Aabb::EMPTY, |b, &t| b.union(bounds[t as usize]));
    if order.len() <= LEAF_SIZE {
        nodes.push(Node {
            bounds: bb,
            offset: first as u32,
            count: order.len() as u16,
            axis: 0,
        });
        return me;
    }
    let cb = order
        .iter()
        .fold(Aabb::EMPTY, |b, &t| b.grow(centres[t as usize]));
    let ext = cb.max - cb.min;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    if ext[axis] <= 0.0 {
        // All centroids coincide: one leaf (split into chunks of LEAF_SIZE would not help
        // traversal; keep counts within u16).
        if order.len() <= u16::MAX as usize {
            nodes.push(Node {
                bounds: bb,
                offset: first as u32,
                count: order.len() as u16,
                axis: 0,
            });
            return me;
        }
    }
    let mid = 0.5 * (cb.min[axis] + cb.max[axis]);
    // Past MIDPOINT_DEPTH levels only median splits are made, which bounds the depth by
    // MIDPOINT_DEPTH + log2(n) and so the traversal stack.
    let mut split = if depth < MIDPOINT_DEPTH {
        partition(order, |t| centres[t as usize][axis] < mid)
    } else {
        0
    };
    if split == 0 || split == order.len() {
        split = order.len() / 2;
        order.select_nth_unstable_by(split, |&a, &b| {
            centres[a as usize][axis].total_cmp(&centres[b as usize][axis])
        });
    }
    nodes.push(Node {
        bounds: bb,
        offset: 0,
        count: 0,
        axis: axis as u8,
    });
    let (lo, hi) = order.split_at_mut(split);
    build_rec(bounds, centres, lo, first, depth + 1, nodes);
    let right = build_rec(bounds, centres, hi, first + split, depth + 1, nodes);
    nodes[me].offset = right as u32;
    me
}

/// In-place partition; returns the number of elements for which `pred` holds (moved first).
fn partition(v: &mut [u32], pred: impl Fn(u32) -> bool) -> usize {
    let mut i = 0;
    for j in 0..v.len() {
        if pred(v[j]) {
            v.swap(i, j);
            i += 1;
        }
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force over all triangles agrees with the BVH.
    #[test]
    fn bvh_matches_brute_force() {
        let m = Mesh::torus(1.0, 0.3, 40, 20);
        assert!(m.bvh_depth() > 4);
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut hits = 0;
        for _ in 0..300 {
            let o = Vec3::new(rnd() * 3.0, rnd() * 3.0, rnd() * 3.0);
            let d = Vec3::new(rnd(), rnd(), rnd());
            let r = Ray::new(o, d);
            let fast = m.traverse(&r, 0.0, f64::INFINITY, false).map(|h| h.t);
            let mut brute: Option<f64> = None;
            for t in 0..m.triangle_count() {
                if let Some(h) = m.tri_intersect(t, &r, 0.0, brute.unwrap_or(f64::INFINITY)) {
                    brute = Some(h.t);
                }
            }
            assert_eq!(fast, brute);
            assert_eq!(m.occludes(&r, 0.0, f64::INFINITY), brute.is_some());
            hits += usize::from(brute.is_some());
        }
        assert!(hits > 10, "too few rays hit the torus: {hits}");
    }

    #[test]
    fn torus_normals_point_outwards() {
        let m = Mesh::torus(1.0, 0.25, 64, 32);
        let h = m
            .intersect(
                &Ray::new(Vec3::new(3.0, 0.013, 0.021), Vec3::new(-1.0, 0.0, 0.0)),
                0.0,
                10.0,
            )
            .unwrap();
        assert!((h.p.x - 1.25).abs() < 1e-2, "{h:?}");
        assert!(h.n.dot(Vec3::new(1.0, 0.0, 0.0)) > 0.99);
        assert!(h.ns.dot(Vec3::new(1.0, 0.0, 0.0)) > 0.99);
        assert!(h.dpdu.cross(h.dpdv).dot(h.n) > 0.0);
    }

    #[test]
    fn bad_meshes_are_errors() {
        assert_eq!(
            Mesh::new(vec![], vec![], vec![], vec![]).unwrap_err(),
            MeshError::Empty
        );
        let p = vec![
            Vec3::ZERO,
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        assert_eq!(
            Mesh::new(p.clone(), vec![], vec![], vec![[0, 1, 3]]).unwrap_err(),
            MeshError::IndexOutOfRange { triangle: 0 }
        );
        let mut q = p;
        q[1].x = f64::NAN;
        assert_eq!(
            Mesh::new(q, vec![], vec![], vec![[0, 1, 2]]).unwrap_err(),
            MeshError::NonFinite
        );
    }
}
