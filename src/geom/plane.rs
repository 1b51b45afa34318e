//! Planes `n·p + d = 0` with unit normals.

use glam::{DQuat, DVec3};

use super::Tolerance;

/// A plane `n·p + d = 0` with `n` of unit length (`A, B, C = n`, `D = d`).
///
/// The front side is where `n·p + d > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    normal: DVec3,
    d: f64,
}

/// Where a point lies relative to a plane, decided with a [`Tolerance`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointSide {
    /// `n·p + d > eps`.
    Front,
    /// `n·p + d < -eps`.
    Back,
    /// `|n·p + d| <= eps`.
    On,
}

impl Plane {
    /// The plane `normal·p + d = 0`, scaled so the normal has unit length.
    ///
    /// `None` if the normal is zero or anything is not finite.
    #[must_use]
    pub fn new(normal: DVec3, d: f64) -> Option<Self> {
        let length = normal.length();
        (length.is_finite() && length > 0.0 && d.is_finite()).then(|| Self {
            normal: normal / length,
            d: d / length,
        })
    }

    /// The plane through `point` with the given (not necessarily unit) normal.
    #[must_use]
    pub fn from_point_normal(point: DVec3, normal: DVec3) -> Option<Self> {
        let unit = normal.try_normalize()?;
        Self::new(unit, -unit.dot(point))
    }

    /// The plane of a polygon by Newell's method.
    ///
    /// Newell's normal is the vector of the polygon's projected areas, so slightly
    /// non-planar input still gets a stable normal, and its front is the side around which
    /// the vertices wind counter-clockwise. The plane passes through the vertices' centroid.
    /// `None` for fewer than three points or zero area.
    #[must_use]
    pub fn newell(points: &[DVec3]) -> Option<Self> {
        let (normal, centroid) = newell_normal(points)?;
        Self::from_point_normal(centroid, normal)
    }

    /// The unit normal `n`.
    #[must_use]
    pub fn normal(&self) -> DVec3 {
        self.normal
    }

    /// The offset `d`.
    #[must_use]
    pub fn d(&self) -> f64 {
        self.d
    }

    /// `n·p + d`: positive in front, negative behind, in scene units.
    #[must_use]
    #[inline]
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p) + self.d
    }

    /// Which side of the plane `p` is on, with `|n·p + d| <= eps` counting as on it.
    #[must_use]
    #[inline]
    pub fn side_of(&self, p: DVec3, tolerance: Tolerance) -> PointSide {
        side_of_distance(self.signed_distance(p), tolerance)
    }

    /// The plane moved rigidly with what lies in it: rotated about the origin, then
    /// translated. Distances to moved points are the distances to the points before.
    #[must_use]
    pub fn moved_rigidly(&self, rotation: DQuat, translation: DVec3) -> Plane {
        let normal = rotation * self.normal;
        Plane {
            normal,
            d: self.d - normal.dot(translation),
        }
    }

    /// The same plane facing the other way.
    #[must_use]
    pub fn flipped(&self) -> Plane {
        Plane {
            normal: -self.normal,
            d: -self.d,
        }
    }
}

/// Classifies a signed distance with the tolerance.
#[must_use]
#[inline]
pub fn side_of_distance(distance: f64, tolerance: Tolerance) -> PointSide {
    let eps = tolerance.get();
    if distance > eps {
        PointSide::Front
    } else if distance < -eps {
        PointSide::Back
    } else {
        PointSide::On
    }
}

/// Newell's normal (twice the area vector) and the centroid of the vertices.
///
/// The sums run over coordinates relative to the centroid: the result is the same in exact
/// arithmetic and keeps its digits for polygons far from the origin.
pub(crate) fn newell_normal(points: &[DVec3]) -> Option<(DVec3, DVec3)> {
    if points.len() < 3 {
        return None;
    }
    let centroid = points.iter().copied().sum::<DVec3>() / points.len() as f64;
    let mut normal = DVec3::ZERO;
    for (i, a) in points.iter().enumerate() {
        let b = points[(i + 1) % points.len()];
        let (a, b) = (*a - centroid, b - centroid);
        normal += a.cross(b);
    }
    (normal.is_finite() && normal != DVec3::ZERO).then_some((normal, centroid))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eps(e: f64) -> Tolerance {
        Tolerance::new(e).unwrap()
    }

    #[test]
    fn new_normalises() {
        let p = Plane::new(DVec3::new(0.0, 0.0, 2.0), -4.0).unwrap();
        assert_eq!(p.normal(), DVec3::Z);
        assert_eq!(p.d(), -2.0);
        assert_eq!(p.signed_distance(DVec3::new(5.0, 5.0, 3.0)), 1.0);
        assert!(Plane::new(DVec3::ZERO, 1.0).is_none());
        assert!(Plane::new(DVec3::X, f64::NAN).is_none());
    }

    #[test]
    fn newell_front_is_counter_clockwise_side() {
        // Counter-clockwise seen from +z.
        let square = [[0., 0.], [1., 0.], [1., 1.], [0., 1.]].map(|[x, y]| DVec3::new(x, y, 1.0));
        let p = Plane::newell(&square).unwrap();
        assert!((p.normal() - DVec3::Z).length() < 1e-15);
        assert!((p.d() + 1.0).abs() < 1e-15);
        let mut reversed = square;
        reversed.reverse();
        assert!((Plane::newell(&reversed).unwrap().normal() + DVec3::Z).length() < 1e-15);
    }

    #[test]
    fn newell_averages_slightly_non_planar_input() {
        let skewed = [
            DVec3::new(0.0, 0.0, 0.001),
            DVec3::new(1.0, 0.0, -0.001),
            DVec3::new(1.0, 1.0, 0.001),
            DVec3::new(0.0, 1.0, -0.001),
        ];
        let p = Plane::newell(&skewed).unwrap();
        assert!(p.normal().z > 0.999_99);
        for v in skewed {
            assert!(p.signed_distance(v).abs() <= 0.001 + 1e-12);
        }
    }

    #[test]
    fn newell_rejects_degenerate() {
        assert!(Plane::newell(&[DVec3::ZERO, DVec3::X]).is_none());
        assert!(Plane::newell(&[DVec3::ZERO, DVec3::X, DVec3::X * 2.0]).is_none());
    }

    #[test]
    fn side_boundaries_are_inclusive_of_eps() {
        let p = Plane::new(DVec3::Y, 0.0).unwrap();
        let e = eps(0.25);
        assert_eq!(p.side_of(DVec3::new(0.0, 0.25, 0.0), e), PointSide::On);
        assert_eq!(p.side_of(DVec3::new(0.0, -0.25, 0.0), e), PointSide::On);
        assert_eq!(p.side_of(DVec3::new(0.0, 0.2501, 0.0), e), PointSide::Front);
        assert_eq!(p.side_of(DVec3::new(0.0, -0.2501, 0.0), e), PointSide::Back);
    }

    #[test]
    fn flipped_swaps_sides() {
        let p = Plane::new(DVec3::X, -1.0).unwrap();
        let q = p.flipped();
        let pt = DVec3::new(3.0, 0.0, 0.0);
        assert_eq!(p.signed_distance(pt), -q.signed_distance(pt));
    }
}
