//! A borrowed polygon: what the drawing path and the tree's walks hand around.
//!
//! A scene's polygons own their vertices ([`Polygon`]); a BSP tree's fragments do not:
//! they index one shared vertex pool, so that a vertex shared by several fragments (a mesh
//! vertex, or a point where a split cut an edge) is stored once, and a frame can transform
//! it once. [`PolygonRef`] reads either the same way.

use glam::DVec3;

use super::polygon::{Polygon, sides_of_points};
use super::{Classification, FaceId, Facing, MaterialId, Plane, PointSides, Tolerance};

/// A convex polygon borrowed from a scene or a tree: its vertices, plane, face and
/// material. Cheap to copy.
#[derive(Clone, Copy)]
pub struct PolygonRef<'a> {
    corners: Corners<'a>,
    plane: &'a Plane,
    face: FaceId,
    material: MaterialId,
}

/// Where a borrowed polygon's vertices are.
#[derive(Clone, Copy)]
enum Corners<'a> {
    /// In the polygon itself.
    Own(&'a [DVec3]),
    /// In a pool shared with other polygons, by index.
    Pooled {
        pool: &'a [DVec3],
        indices: &'a [u32],
    },
}

impl<'a> PolygonRef<'a> {
    /// A polygon whose vertices are `pool[i]` for each `i` of `indices`, in order.
    #[must_use]
    pub(crate) fn pooled(
        pool: &'a [DVec3],
        indices: &'a [u32],
        plane: &'a Plane,
        face: FaceId,
        material: MaterialId,
    ) -> Self {
        Self {
            corners: Corners::Pooled { pool, indices },
            plane,
            face,
            material,
        }
    }

    /// The vertices, counter-clockwise around the plane's normal.
    #[must_use]
    pub fn vertices(&self) -> Vertices<'a> {
        Vertices(match self.corners {
            Corners::Own(vertices) => VertexIter::Own(vertices.iter()),
            Corners::Pooled { pool, indices } => VertexIter::Pooled(pool, indices.iter()),
        })
    }

    /// How many vertices the polygon has.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        match self.corners {
            Corners::Own(vertices) => vertices.len(),
            Corners::Pooled { indices, .. } => indices.len(),
        }
    }

    /// For a polygon whose vertices are in a shared pool: the pool, and the vertices'
    /// indices in it. A frame transforms each pooled vertex once and looks it up by
    /// these. `None` for a polygon that owns its vertices.
    #[must_use]
    pub fn pooled_corners(&self) -> Option<(&'a [DVec3], &'a [u32])> {
        match self.corners {
            Corners::Own(_) => None,
            Corners::Pooled { pool, indices } => Some((pool, indices)),
        }
    }

    /// The polygon's plane.
    #[must_use]
    pub fn plane(&self) -> &'a Plane {
        self.plane
    }

    /// The id of the input face the polygon came from.
    #[must_use]
    pub fn face(&self) -> FaceId {
        self.face
    }

    /// The polygon's material.
    #[must_use]
    pub fn material(&self) -> MaterialId {
        self.material
    }

    /// Where the polygon lies relative to `plane` (as [`Polygon::classify`]).
    #[must_use]
    pub fn classify(&self, plane: &Plane, tolerance: Tolerance) -> Classification {
        match sides_of_points(self.vertices(), plane, tolerance) {
            PointSides::Both => Classification::Spanning,
            PointSides::Front => Classification::Front,
            PointSides::Back => Classification::Back,
            PointSides::On => {
                Classification::Coplanar(if self.plane.normal().dot(plane.normal()) >= 0.0 {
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
        match self.corners {
            Corners::Own(vertices) => super::polygon_area(vertices),
            Corners::Pooled { .. } => super::polygon_area(&self.vertices().collect::<Vec<_>>()),
        }
    }

    /// The average of the vertices.
    #[must_use]
    pub fn centroid(&self) -> DVec3 {
        self.vertices().sum::<DVec3>() / self.vertex_count() as f64
    }

    /// An owned copy, with the same vertices, plane, face and material.
    #[must_use]
    pub fn to_polygon(&self) -> Polygon {
        Polygon::with_parts(
            self.vertices().collect(),
            *self.plane,
            self.face,
            self.material,
        )
    }
}

impl<'a> From<&'a Polygon> for PolygonRef<'a> {
    fn from(polygon: &'a Polygon) -> Self {
        Self {
            corners: Corners::Own(polygon.vertices()),
            plane: polygon.plane(),
            face: polygon.face(),
            material: polygon.material(),
        }
    }
}

/// Equal when the vertices, plane, face and material are: wherever the vertices are kept.
impl PartialEq for PolygonRef<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.plane == other.plane
            && self.face == other.face
            && self.material == other.material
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
            .field("plane", self.plane)
            .field("face", &self.face)
            .field("material", &self.material)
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

    fn triangle() -> Polygon {
        Polygon::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::Y],
            FaceId(7),
            MaterialId(1),
            Tolerance::new(1e-9).expect("tolerance"),
        )
        .expect("triangle")
    }

    #[test]
    fn pooled_and_owned_read_the_same() {
        let owned = triangle();
        let pool = [DVec3::Z, DVec3::Y, DVec3::ZERO, DVec3::X];
        let indices = [2, 3, 1];
        let pooled = PolygonRef::pooled(
            &pool,
            &indices,
            owned.plane(),
            owned.face(),
            owned.material(),
        );
        assert_eq!(pooled, PolygonRef::from(&owned));
        assert_eq!(pooled.to_polygon(), owned);
        assert_eq!(pooled.vertex_count(), 3);
        assert_eq!(pooled.pooled_corners(), Some((&pool[..], &indices[..])));
        assert_eq!(PolygonRef::from(&owned).pooled_corners(), None);
        assert!((pooled.area() - 0.5).abs() < 1e-15);
        let reversed: Vec<DVec3> = pooled.vertices().rev().collect();
        assert_eq!(reversed, vec![DVec3::Y, DVec3::X, DVec3::ZERO]);
        let other_indices = [2, 3, 0];
        let moved = PolygonRef::pooled(
            &pool,
            &other_indices,
            owned.plane(),
            owned.face(),
            owned.material(),
        );
        assert_ne!(moved, pooled);
    }
}
