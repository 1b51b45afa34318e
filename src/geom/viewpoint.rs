//! Where a picture is seen from, for putting surfaces in order.
//!
//! A perspective camera sees from its eye point; an orthographic one along parallel rays,
//! from a point at infinity. Every order decision (which side of a plane is near, which
//! polygon is farther) asks the viewpoint, so both projections share one painter.

use glam::DVec3;

use super::Plane;

/// Where a picture is seen from, for putting surfaces in order: the eye point of a
/// perspective camera, or, for an orthographic one, the direction its parallel rays come
/// from (a point at infinity behind the camera).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viewpoint {
    /// Rays from this point.
    Point(DVec3),
    /// Parallel rays along `forward`; `eye` decides for planes parallel to them.
    Direction {
        /// The unit view direction.
        forward: DVec3,
        /// The camera's eye.
        eye: DVec3,
    },
}

impl Viewpoint {
    /// Which side of the plane the viewpoint is on: positive in front, negative behind.
    /// A point gives its signed distance; a direction the side its rays come from, and for
    /// a plane parallel to them the eye's signed distance.
    #[must_use]
    pub fn side(&self, plane: &Plane) -> f64 {
        match *self {
            Viewpoint::Point(eye) => plane.signed_distance(eye),
            Viewpoint::Direction { forward, eye } => {
                let towards = -plane.normal().dot(forward);
                if towards == 0.0 {
                    plane.signed_distance(eye)
                } else {
                    towards
                }
            }
        }
    }

    /// Whether the viewpoint sees the plane's front: an eye exactly on it counts as in
    /// front (either order is right there).
    #[must_use]
    pub fn in_front_of(&self, plane: &Plane) -> bool {
        self.side(plane) >= 0.0
    }

    /// How far `p` is from the viewpoint, to sort by: the squared distance from the point,
    /// or the depth along the direction.
    #[must_use]
    pub fn distance_key(&self, p: DVec3) -> f64 {
        match *self {
            Viewpoint::Point(eye) => p.distance_squared(eye),
            Viewpoint::Direction { forward, eye } => (p - eye).dot(forward),
        }
    }
}

impl From<DVec3> for Viewpoint {
    fn from(eye: DVec3) -> Self {
        Viewpoint::Point(eye)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_direction_viewpoint_is_on_the_side_its_rays_come_from() {
        let plane = Plane::new(DVec3::Z, 0.0).unwrap();
        let looking_down_z = Viewpoint::Direction {
            forward: DVec3::NEG_Z,
            eye: DVec3::new(0.0, 0.0, -5.0),
        };
        // The rays come from +z, whatever the eye's own side.
        assert!(looking_down_z.in_front_of(&plane));
        let parallel = Plane::new(DVec3::X, 0.0).unwrap();
        assert!(!looking_down_z.in_front_of(&Plane::new(DVec3::NEG_Z, 0.0).unwrap()));
        assert_eq!(looking_down_z.side(&parallel), 0.0, "the eye decides");
    }

    #[test]
    fn a_point_viewpoint_sorts_by_distance_and_a_direction_by_depth() {
        let point = Viewpoint::from(DVec3::ZERO);
        assert!(point.distance_key(DVec3::new(0.0, 0.0, -2.0)) > point.distance_key(DVec3::X));
        let along = Viewpoint::Direction {
            forward: DVec3::NEG_Z,
            eye: DVec3::ZERO,
        };
        // Sideways offsets do not count along parallel rays.
        assert_eq!(along.distance_key(DVec3::new(9.0, 0.0, -2.0)), 2.0);
    }
}
