//! Bounding spheres: what a rigidly moving object's subtrees are bounded by, since a
//! sphere stays a sphere under any rotation (a box would not stay axis-aligned).

use glam::{DQuat, DVec3};

use super::{Aabb, Plane, Tolerance};

/// A ball: every point within `radius` of `centre`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// The centre.
    pub centre: DVec3,
    /// The radius (never negative).
    pub radius: f64,
}

/// Where a sphere lies relative to a plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SphereSide {
    /// Wholly in front, farther than the tolerance from the plane.
    Front,
    /// Wholly behind, farther than the tolerance from the plane.
    Back,
    /// The plane cuts the sphere (or passes within the tolerance of it).
    Straddling,
}

impl Sphere {
    /// The sphere around a box: its centre, half its diagonal.
    #[must_use]
    pub fn around(bounds: &Aabb) -> Self {
        Self {
            centre: bounds.center(),
            radius: bounds.diagonal() / 2.0,
        }
    }

    /// The sphere moved rigidly: rotated about the origin, then translated.
    #[must_use]
    pub fn moved_rigidly(&self, rotation: DQuat, translation: DVec3) -> Self {
        Self {
            centre: rotation * self.centre + translation,
            radius: self.radius,
        }
    }

    /// Which side of `plane` the sphere lies on.
    #[must_use]
    pub fn side(&self, plane: &Plane, tolerance: Tolerance) -> SphereSide {
        let distance = plane.signed_distance(self.centre);
        let reach = self.radius + tolerance.get();
        if distance > reach {
            SphereSide::Front
        } else if distance < -reach {
            SphereSide::Back
        } else {
            SphereSide::Straddling
        }
    }

    /// The smallest sphere holding both.
    #[must_use]
    pub fn union(&self, other: &Sphere) -> Sphere {
        let offset = other.centre - self.centre;
        let distance = offset.length();
        if distance + other.radius <= self.radius {
            return *self;
        }
        if distance + self.radius <= other.radius {
            return *other;
        }
        let radius = (distance + self.radius + other.radius) / 2.0;
        Sphere {
            centre: self.centre + offset * ((radius - self.radius) / distance),
            radius,
        }
    }

    /// A plane with `self` wholly in front and `other` wholly behind, each farther than
    /// the tolerance from it; `None` if the spheres are too close for one.
    #[must_use]
    pub fn separating_plane(&self, other: &Sphere, tolerance: Tolerance) -> Option<Plane> {
        let offset = self.centre - other.centre;
        let distance = offset.length();
        let gap = distance - self.radius - other.radius;
        if gap <= 4.0 * tolerance.get() {
            return None;
        }
        let middle = other.centre + offset * ((other.radius + gap / 2.0) / distance);
        Plane::from_point_normal(middle, offset)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ball(x: f64, radius: f64) -> Sphere {
        Sphere {
            centre: DVec3::new(x, 0.0, 0.0),
            radius,
        }
    }

    #[test]
    fn sides_of_a_plane() {
        let tolerance = Tolerance::new(1e-9).unwrap();
        let plane = Plane::new(DVec3::X, 0.0).unwrap();
        assert_eq!(ball(2.0, 1.0).side(&plane, tolerance), SphereSide::Front);
        assert_eq!(ball(-2.0, 1.0).side(&plane, tolerance), SphereSide::Back);
        assert_eq!(
            ball(0.5, 1.0).side(&plane, tolerance),
            SphereSide::Straddling
        );
    }

    #[test]
    fn union_holds_both() {
        let (a, b) = (ball(0.0, 1.0), ball(3.0, 0.5));
        let u = a.union(&b);
        assert!((u.radius - 2.25).abs() < 1e-12);
        assert!((u.centre.x - 1.25).abs() < 1e-12);
        assert_eq!(a.union(&ball(0.2, 0.1)), a);
    }

    #[test]
    fn separating_plane_separates() {
        let tolerance = Tolerance::new(1e-9).unwrap();
        let (a, b) = (ball(3.0, 1.0), ball(0.0, 1.0));
        let plane = a.separating_plane(&b, tolerance).unwrap();
        assert_eq!(a.side(&plane, tolerance), SphereSide::Front);
        assert_eq!(b.side(&plane, tolerance), SphereSide::Back);
        assert_eq!(a.separating_plane(&ball(1.5, 1.0), tolerance), None);
    }
}
