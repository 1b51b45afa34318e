//! Face outlines: the edges each face has before any split, and the face across each.
//!
//! A face is one polygon of the input, or several when a non-convex face was cut into
//! triangles; the diagonals of that cut are no part of its outline. A fragment's edge is
//! on its face's outline where both its ends lie on one outline segment: the lines that
//! splitting (or triangulating) made are never drawn as edges.
//!
//! The face across an outline edge is found by exact vertex equality, as a mesh shares
//! its vertices: where it faces the same way as the fragment, the edge is inside the
//! picture of a surface (a seam to hide), where it faces the other way or there is none,
//! the edge may be a contour.

use std::ops::Range;

use glam::DVec3;
use rustc_hash::FxHashMap;

use super::{FaceId, Plane, Polygon, Tolerance};

/// One edge of a face's outline, and the plane of the face across it, if any.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutlineSegment {
    /// One end.
    pub a: DVec3,
    /// The other end.
    pub b: DVec3,
    /// The plane of the face that shares this edge (the first found), if any.
    pub neighbour: Option<Plane>,
}

impl OutlineSegment {
    /// Whether `p` lies on the segment, within `tolerance`.
    #[must_use]
    pub fn holds(&self, p: DVec3, tolerance: f64) -> bool {
        let d = self.b - self.a;
        let length_squared = d.length_squared();
        if length_squared == 0.0 {
            return p.distance(self.a) <= tolerance;
        }
        let t = ((p - self.a).dot(d) / length_squared).clamp(0.0, 1.0);
        p.distance(self.a + d * t) <= tolerance
    }
}

/// Every face's outline segments, looked up by face id.
#[derive(Clone, Debug, Default)]
pub struct FaceOutlines {
    ranges: FxHashMap<FaceId, Range<u32>>,
    segments: Vec<OutlineSegment>,
}

/// An edge by its two ends' exact bits, the same whichever way it is walked.
type EdgeKey = ([u64; 3], [u64; 3]);

fn edge_key(a: DVec3, b: DVec3) -> EdgeKey {
    let bits = |v: DVec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
    let (a, b) = (bits(a), bits(b));
    if a <= b { (a, b) } else { (b, a) }
}

impl FaceOutlines {
    /// The outlines of the faces that `polygons` make up (polygons of one face share its
    /// id).
    #[must_use]
    pub fn new(polygons: &[Polygon]) -> Self {
        // Every edge, with the faces that have it (a face twice: a diagonal inside it).
        let mut users: FxHashMap<EdgeKey, Vec<usize>> = FxHashMap::default();
        for (index, polygon) in polygons.iter().enumerate() {
            for (a, b) in ring_edges(polygon.vertices()) {
                users.entry(edge_key(a, b)).or_default().push(index);
            }
        }
        let mut by_face: Vec<usize> = (0..polygons.len()).collect();
        by_face.sort_by_key(|&i| polygons[i].face());
        let mut outlines = Self::default();
        for group in by_face.chunk_by(|&i, &j| polygons[i].face() == polygons[j].face()) {
            let face = polygons[group[0]].face();
            let start = outlines.segments.len() as u32;
            for &index in group {
                for (a, b) in ring_edges(polygons[index].vertices()) {
                    let sharing = &users[&edge_key(a, b)];
                    let same_face = sharing
                        .iter()
                        .filter(|&&j| polygons[j].face() == face)
                        .count();
                    if same_face > 1 {
                        continue; // a diagonal of the face's triangulation
                    }
                    let neighbour = sharing
                        .iter()
                        .find(|&&j| polygons[j].face() != face)
                        .map(|&j| *polygons[j].plane());
                    outlines.segments.push(OutlineSegment { a, b, neighbour });
                }
            }
            let end = outlines.segments.len() as u32;
            outlines.ranges.insert(face, start..end);
        }
        outlines
    }

    /// The outline segments of `face` (none for an unknown face).
    #[must_use]
    pub fn of(&self, face: FaceId) -> &[OutlineSegment] {
        self.ranges
            .get(&face)
            .map_or(&[], |r| &self.segments[r.start as usize..r.end as usize])
    }

    /// The outline segment that the edge from `a` to `b` of a fragment of `face` lies on,
    /// if any.
    #[must_use]
    pub fn segment_under(
        &self,
        face: FaceId,
        a: DVec3,
        b: DVec3,
        tolerance: Tolerance,
    ) -> Option<&OutlineSegment> {
        let eps = tolerance.get();
        self.of(face)
            .iter()
            .find(|s| s.holds(a, eps) && s.holds(b, eps))
    }
}

/// The edges of a ring, each from a vertex to the next.
fn ring_edges(vertices: &[DVec3]) -> impl Iterator<Item = (DVec3, DVec3)> + '_ {
    let n = vertices.len();
    (0..n).map(move |i| (vertices[i], vertices[(i + 1) % n]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::MaterialId;

    fn polygon(points: &[[f64; 3]], face: u32) -> Polygon {
        let vertices = points.iter().map(|&p| DVec3::from(p)).collect();
        Polygon::new(vertices, FaceId(face), MaterialId(0), tolerance()).unwrap()
    }

    fn tolerance() -> Tolerance {
        Tolerance::new(1e-9).unwrap()
    }

    #[test]
    fn a_triangulated_face_has_no_diagonal_and_knows_its_neighbour() {
        // Face 0: a square as two triangles; face 1: a triangle on its right edge.
        let polygons = [
            polygon(&[[0., 0., 0.], [1., 0., 0.], [1., 1., 0.]], 0),
            polygon(&[[0., 0., 0.], [1., 1., 0.], [0., 1., 0.]], 0),
            polygon(&[[1., 0., 0.], [2., 0., 1.], [1., 1., 0.]], 1),
        ];
        let outlines = FaceOutlines::new(&polygons);
        assert_eq!(
            outlines.of(FaceId(0)).len(),
            4,
            "the diagonal is not outline"
        );
        assert_eq!(outlines.of(FaceId(1)).len(), 3);
        let (a, b) = (DVec3::new(1., 0.25, 0.), DVec3::new(1., 0.75, 0.));
        let shared = outlines
            .segment_under(FaceId(0), a, b, tolerance())
            .unwrap();
        assert_eq!(shared.neighbour, Some(*polygons[2].plane()));
        // Part of the diagonal: no outline.
        let (c, d) = (DVec3::new(0.2, 0.2, 0.), DVec3::new(0.6, 0.6, 0.));
        assert!(
            outlines
                .segment_under(FaceId(0), c, d, tolerance())
                .is_none()
        );
        // The left edge has no face across it.
        let (e, f) = (DVec3::new(0., 0.1, 0.), DVec3::new(0., 0.9, 0.));
        let left = outlines
            .segment_under(FaceId(0), e, f, tolerance())
            .unwrap();
        assert_eq!(left.neighbour, None);
        assert!(outlines.of(FaceId(7)).is_empty());
    }
}
