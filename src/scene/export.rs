//! A scene written back as OBJ and MTL text, face ids kept.
//!
//! Face `k` of the scene is the `k`-th `f` statement of the file, as the loader counts
//! them (see the crate docs on face ids), so an outside tool that loads the file sees the
//! same ids in a face-id picture:
//!
//! - a face kept whole is written as its polygon;
//! - a face the loader triangulated (not convex, or not planar) is written as the points
//!   it was given, so that loading the file triangulates it the same way again;
//! - a face the loader dropped (degenerate) is written as a single point repeated, which
//!   is dropped again and so keeps the ids after it in place.
//!
//! Numbers are written in Rust's shortest form that reads back to the same value, so a
//! loaded export has exactly the scene's coordinates and colours. Vertices shared by
//! faces (the same coordinates bit for bit) are written once, so meshes stay connected.

use std::collections::HashMap;
use std::fmt::Write as _;

use glam::DVec3;

use super::Scene;
use crate::geom::{FaceId, MaterialId};

/// A scene as the text of an OBJ file and of the MTL file it refers to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjExport {
    /// The OBJ file: `mtllib`, vertices, then one `f` statement per face id.
    pub obj: String,
    /// The MTL file: one material per scene material, `Kd` and `d`.
    pub mtl: String,
    /// Distinct vertices written.
    pub vertices: usize,
    /// `f` statements written: one per face id, placeholders for dropped faces included.
    pub faces: usize,
}

/// Writes the scene as OBJ text whose `mtllib` names `mtl_file` (a path relative to the
/// OBJ file, as the loader resolves it), with the MTL text beside it.
#[must_use]
pub fn export_obj(scene: &Scene, mtl_file: &str) -> ObjExport {
    let faces = face_rings(scene);
    let mut vertices = VertexTable::default();
    let rings: Vec<(MaterialId, Vec<usize>)> = faces
        .iter()
        .map(|(material, points)| {
            (
                *material,
                points.iter().map(|&p| vertices.index(p)).collect(),
            )
        })
        .collect();

    let mut obj = String::new();
    let _ = writeln!(
        obj,
        "# {} exported by bspaint: one f statement per face id",
        scene.name()
    );
    let _ = writeln!(obj, "mtllib {mtl_file}");
    for p in &vertices.points {
        let _ = writeln!(obj, "v {} {} {}", p.x, p.y, p.z);
    }
    let mut current = None;
    for (material, ring) in &rings {
        if current != Some(*material) {
            let _ = writeln!(obj, "usemtl {}", material_name(*material));
            current = Some(*material);
        }
        obj.push('f');
        for index in ring {
            let _ = write!(obj, " {}", index + 1);
        }
        obj.push('\n');
    }

    let mut mtl = String::new();
    let _ = writeln!(mtl, "# materials of {} exported by bspaint", scene.name());
    for (i, material) in scene.materials().iter().enumerate() {
        let [r, g, b] = material.diffuse;
        let _ = writeln!(mtl, "# {}", material.name);
        let _ = writeln!(mtl, "newmtl {}", material_name(MaterialId(i as u32)));
        let _ = writeln!(mtl, "Kd {r} {g} {b}");
        let _ = writeln!(mtl, "d {}", material.opacity.get());
    }
    ObjExport {
        obj,
        mtl,
        vertices: vertices.points.len(),
        faces: rings.len(),
    }
}

/// The name a material is written under: its index, since scene names may be empty,
/// repeated or hold spaces (the original name goes in a comment).
fn material_name(id: MaterialId) -> String {
    format!("m{}", id.0)
}

/// Each face id's material and points, in id order, as the module docs describe.
fn face_rings(scene: &Scene) -> Vec<(MaterialId, Vec<DVec3>)> {
    let polygons = scene.polygons();
    let last = polygons.iter().map(|p| p.face().0).max().unwrap_or(0);
    let count = (last as usize + 1).max(scene.stats().faces);
    // A point of the scene, for the placeholders of dropped faces.
    let anywhere = polygons.first().map_or(DVec3::ZERO, |p| p.vertices()[0]);
    let mut by_face: HashMap<FaceId, (MaterialId, &[DVec3])> = HashMap::new();
    for polygon in polygons {
        by_face
            .entry(polygon.face())
            .or_insert((polygon.material(), polygon.vertices()));
    }
    (0..count as u32)
        .map(FaceId)
        .map(
            |face| match (by_face.get(&face), scene.triangulated_ring(face)) {
                (Some(&(material, _)), Some(ring)) => (material, ring.to_vec()),
                (Some(&(material, vertices)), None) => (material, vertices.to_vec()),
                (None, _) => (MaterialId(0), vec![anywhere; 3]),
            },
        )
        .collect()
}

/// Distinct vertices in first-use order, found by their exact bits.
#[derive(Default)]
struct VertexTable {
    points: Vec<DVec3>,
    index: HashMap<[u64; 3], usize>,
}

impl VertexTable {
    fn index(&mut self, p: DVec3) -> usize {
        let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
        *self.index.entry(key).or_insert_with(|| {
            self.points.push(p);
            self.points.len() - 1
        })
    }
}
