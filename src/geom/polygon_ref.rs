//! A borrowed polygon: what the drawing path and the tree's walks hand around.
//!
//! A scene's polygons own their vertices ([`Polygon`]); a BSP tree's fragments do not:
//! they index one shared vertex pool, so that a vertex shared by several fragments (a mesh
//! vertex, or a point where a split cut an edge) is stored once, and a frame can transform
//! it once. [`PolygonRef`] reads either the same way.

use glam::DVec3;

use super::packed::PackedPolygons;
use super::polygon::{Polygon, sides_of_points};
use super::{Classification, FaceId, Facing, MaterialId, Plane, PointSides, Split, Tolerance};

/// A convex polygon borrowed from a scene or a tree: its vertices, plane, face and
/// material. Two words, cheap to copy: the drawing path passes thousands a frame.
#[derive(Clone, Copy)]
pub struct PolygonRef<'a>(Source<'a>);

/// Where a borrowed polygon is.
#[derive(Clone, Copy)]
enum Source<'a> {
    /// A polygon that owns its vertices.
    Own(&'a Polygon),
    /// Polygon `index` of packed ones, its vertices in their shared pool.
    Packed(&'a PackedPolygons, u32),
}

impl<'a> PolygonRef<'a> {
    /// Polygon `index` of `packed`.
    pub(crate) fn packed(packed: &'a PackedPolygons, index: u32) -> Self {
        Self(Source::Packed(packed, index))
    }

    /// The vertices, counter-clockwise around the plane's normal.
    #[must_use]
    pub fn vertices(&self) -> Vertices<'a> {
        Vertices(match self.0 {
            Source::Own(polygon) => VertexIter::Own(polygon.vertices().iter()),
            Source::Packed(packed, index) => {
                VertexIter::Pooled(packed.pool(), packed.corners(index).iter())
            }
        })
    }

    /// How many vertices the polygon has.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        match self.0 {
            Source::Own(polygon) => polygon.vertices().len(),
            Source::Packed(packed, index) => packed.corners(index).len(),
        }
    }

    /// For a polygon whose vertices are in a shared pool: the pool, and the vertices'
    /// indices in it. A frame transforms each pooled vertex once and looks it up by
    /// these. `None` for a polygon that owns its vertices.
    #[must_use]
    pub fn pooled_corners(&self) -> Option<(&'a [DVec3], &'a [u32])> {
        match self.0 {
            Source::Own(_) => None,
            Source::Packed(packed, index) => Some((packed.pool(), packed.corners(index))),
        }
    }

    /// The polygon's plane.
    #[must_use]
    pub fn plane(&self) -> &'a Plane {
        match self.0 {
            Source::Own(polygon) => polygon.plane(),
            Source::Packed(packed, index) => packed.parts(index).0,
        }
    }

    /// The id of the input face the polygon came from.
    #[must_use]
    pub fn face(&self) -> FaceId {
        match self.0 {
            Source::Own(polygon) => polygon.face(),
            Source::Packed(packed, index) => packed.parts(index).1,
        }
    }

    /// The polygon's material.
    #[must_use]
    pub fn material(&self) -> MaterialId {
        match self.0 {
            Source::Own(polygon) => polygon.material(),
            Source::Packed(packed, index) => packed.parts(index).2,
        }
    }

    /// Where the polygon lies relative to `plane` (as [`Polygon::classify`]).
    #[must_use]
    pub fn classify(&self, plane: &Plane, tolerance: Tolerance) -> Classification {
        match sides_of_points(self.vertices(), plane, tolerance) {
            PointSides::Both => Classification::Spanning,
            PointSides::Front => Classification::Front,
            PointSides::Back => Classification::Back,
            PointSides::On => {
                Classification::Coplanar(if self.plane().normal().dot(plane.normal()) >= 0.0 {
                    Facing::Same
                } else {
                    Facing::Opposite
                })
            }
        }
    }

    /// The polygon's area.
    #[must_use]
    pub fn area(&self) -> f64 {
        match self.0 {
            Source::Own(polygon) => polygon.area(),
            Source::Packed(..) => super::polygon_area(&self.vertices().collect::<Vec<_>>()),
        }
    }

    /// Splits the polygon by `plane` (as [`Polygon::split`]). A scene polygon is split in
    /// place; a packed one is copied out first, since the pieces own their vertices.
    pub fn split(&self, plane: &Plane, tolerance: Tolerance) -> Split {
        match self.0 {
            Source::Own(polygon) => polygon.split(plane, tolerance),
            Source::Packed(..) => self.to_polygon().split(plane, tolerance),
        }
    }

    /// An owned copy, with the same vertices, plane, face and material.
    #[must_use]
    pub fn to_polygon(&self) -> Polygon {
        match self.0 {
            Source::Own(polygon) => polygon.clone(),
            Source::Packed(..) => Polygon::with_parts(
                self.vertices().collect(),
                *self.plane(),
                self.face(),
                self.material(),
            ),
        }
    }
}

impl<'a> From<&'a Polygon> for PolygonRef<'a> {
    fn from(polygon: &'a Polygon) -> Self {
        Self(Source::Own(polygon))
    }
}

/// Equal when the vertices, plane, face and material are: wherever the vertices are kept.
impl PartialEq for PolygonRef<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.plane() == other.plane()
            && self.face() == other.face()
            && self.material() == other.material()
            && self.vertices().eq(other.vertices())
    }
}

impl PartialEq<Polygon> for PolygonRef<'_> {
    fn eq(&self, other: &Polygon) -> bool {
        *self == PolygonRef::from(other)
    }
}

impl std::fmt::Debug for PolygonRef<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PolygonRef")
            .field("vertices", &self.vertices().collect::<Vec<_>>())
            .field("plane", self.plane())
            .field("face", &self.face())
            .field("material", &self.material())
            .finish()
    }
}

/// A borrowed polygon's vertices, in order.
#[derive(Clone, Debug)]
pub struct Vertices<'a>(VertexIter<'a>);

#[derive(Clone, Debug)]
enum VertexIter<'a> {
    Own(std::slice::Iter<'a, DVec3>),
    Pooled(&'a [DVec3], std::slice::Iter<'a, u32>),
}

impl Iterator for Vertices<'_> {
    type Item = DVec3;

    #[inline]
    fn next(&mut self) -> Option<DVec3> {
        match &mut self.0 {
            VertexIter::Own(vertices) => vertices.next().copied(),
            VertexIter::Pooled(pool, indices) => indices.next().map(|&i| pool[i as usize]),
        }
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = match &self.0 {
            VertexIter::Own(vertices) => vertices.len(),
            VertexIter::Pooled(_, indices) => indices.len(),
        };
        (n, Some(n))
    }
}

impl ExactSizeIterator for Vertices<'_> {}

impl DoubleEndedIterator for Vertices<'_> {
    fn next_back(&mut self) -> Option<DVec3> {
        match &mut self.0 {
            VertexIter::Own(vertices) => vertices.next_back().copied(),
            VertexIter::Pooled(pool, indices) => indices.next_back().map(|&i| pool[i as usize]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Packer;

    fn polygon(points: [[f64; 3]; 3], face: u32) -> Polygon {
        Polygon::new(
            points.into_iter().map(DVec3::from).collect(),
            FaceId(face),
            MaterialId(1),
            Tolerance::new(1e-9).expect("tolerance"),
        )
        .expect("triangle")
    }

    #[test]
    fn packed_and_owned_read_the_same() {
        let first = polygon([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], 7);
        let second = polygon([[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]], 8);
        let mut packer = Packer::with_capacity(2);
        packer.push(&first);
        packer.push(&second);
        let packed = packer.finish();
        let (a, b) = (packed.get(0), packed.get(1));
        assert_eq!(a, PolygonRef::from(&first));
        assert_eq!(b, PolygonRef::from(&second));
        assert_ne!(a, b);
        assert_eq!(b.to_polygon(), second);
        assert_eq!(
            (b.vertex_count(), b.face(), b.material()),
            (3, FaceId(8), MaterialId(1))
        );
        assert!((b.area() - 0.5).abs() < 1e-15);
        // The two triangles share an edge: four vertices in the pool, not six.
        let (pool, corners) = b.pooled_corners().expect("packed");
        assert_eq!(pool.len(), 4);
        assert_eq!(corners.len(), 3);
        assert_eq!(PolygonRef::from(&first).pooled_corners(), None);
        let reversed: Vec<DVec3> = b.vertices().rev().collect();
        assert_eq!(reversed, vec![DVec3::Y, DVec3::ONE.with_z(0.0), DVec3::X]);
        assert_eq!(std::mem::size_of::<PolygonRef<'_>>(), 16);
    }
}
