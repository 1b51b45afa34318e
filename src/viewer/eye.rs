//! The viewer's eye: where it is, where it looks, and how the mouse and keys move it.
//!
//! Pure geometry with no egui in it, so each motion is tested on its own. Orbit turns the
//! eye around the target about the world's up axis and the camera's right axis; pan moves
//! eye and target together in the image plane; dolly moves the eye towards the target;
//! fly moves both along the view direction, the right axis and up.

use glam::DVec3;

use crate::camera::{Camera, CameraError, CameraSettings};
use crate::geom::Aabb;

/// The eye, the target it looks at and the vertical field of view (or the orthographic
/// view volume's height); up is always `+y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eye {
    /// The eye position.
    pub eye: DVec3,
    /// The point looked at, the centre of orbiting.
    pub target: DVec3,
    /// Vertical field of view, degrees (kept while orthographic, for switching back).
    pub fov_y_degrees: f64,
    /// An orthographic view volume this many scene units high, instead of the perspective.
    pub ortho: Option<f64>,
}

/// The steepest the eye may look up or down, short of straight along the up axis, where
/// `gluLookAt` has no defined roll.
const MAX_PITCH_DEGREES: f64 = 89.0;
/// Radians of orbit per pixel dragged.
const ORBIT_PER_PIXEL: f64 = 0.008;
/// Dolly factor per point of scroll: 100 points move the eye ~18% closer.
const DOLLY_PER_POINT: f64 = 0.002;

impl Eye {
    /// The default view of a scene: what `bspaint render` shows without camera flags.
    ///
    /// # Errors
    /// Never for a scene's finite bounds; a camera error otherwise.
    pub fn framing(bounds: &Aabb) -> Result<Self, CameraError> {
        let camera = CameraSettings::default().resolve(bounds)?;
        Ok(Self {
            eye: camera.eye(),
            target: camera.target(),
            fov_y_degrees: camera
                .fov_y_degrees()
                .unwrap_or(crate::camera::DEFAULT_FOV_Y),
            ortho: None,
        })
    }

    /// The eye a scene starts with: its own default view if it has one (`city:N` stands
    /// in a street), else [`framing`](Self::framing) it.
    ///
    /// # Errors
    /// If the framing camera cannot be made (see [`framing`](Self::framing)).
    pub fn for_scene(scene: &crate::scene::Scene) -> Result<Self, CameraError> {
        match scene.default_view() {
            Some((eye, target)) => Ok(Self {
                eye,
                target,
                fov_y_degrees: crate::camera::DEFAULT_FOV_Y,
                ortho: None,
            }),
            None => Self::framing(scene.bounds()),
        }
    }

    /// The camera for this eye at an image size, its depth range fitted to the scene as
    /// `bspaint render` fits it (so the same flags reproduce the picture).
    ///
    /// # Errors
    /// If the eye is on the target or looks straight along the up axis.
    pub fn camera(&self, bounds: &Aabb, size: (u32, u32)) -> Result<Camera, CameraError> {
        self.settings(size).resolve(bounds)
    }

    /// The camera settings that reproduce this eye at `size`.
    #[must_use]
    pub fn settings(&self, size: (u32, u32)) -> CameraSettings {
        CameraSettings {
            eye: Some(self.eye),
            target: Some(self.target),
            up: Some(DVec3::Y),
            fov_y_degrees: Some(self.fov_y_degrees),
            size: Some(size),
            near: None,
            far: None,
            ortho: self.ortho,
        }
    }

    /// The height in scene units that the image shows at the target's distance: the
    /// orthographic height, or what the field of view spans there.
    #[must_use]
    pub fn height_at_target(&self) -> f64 {
        match self.ortho {
            Some(height) => height,
            None => 2.0 * self.distance() * (self.fov_y_degrees.to_radians() * 0.5).tan(),
        }
    }

    /// Switches between perspective and an orthographic view of the same height at the
    /// target, so the target's surroundings keep their size on screen.
    pub fn set_orthographic(&mut self, orthographic: bool) {
        self.ortho = if orthographic {
            Some(self.height_at_target())
        } else {
            None
        };
    }

    /// From the eye towards the target, unit length.
    #[must_use]
    pub fn forward(&self) -> DVec3 {
        (self.target - self.eye).normalize_or(DVec3::NEG_Z)
    }

    /// The image's right, unit length.
    #[must_use]
    pub fn right(&self) -> DVec3 {
        self.forward().cross(DVec3::Y).normalize_or(DVec3::X)
    }

    /// The image's up (perpendicular to forward and right), unit length.
    #[must_use]
    pub fn image_up(&self) -> DVec3 {
        self.right().cross(self.forward())
    }

    /// The distance from the eye to the target.
    #[must_use]
    pub fn distance(&self) -> f64 {
        self.eye.distance(self.target)
    }

    /// Turns the eye around the target by a mouse drag of `(dx, dy)` pixels: right drags
    /// the scene right (the eye goes left), down drags it down. The pitch stops short of
    /// the poles.
    pub fn orbit(&mut self, dx: f64, dy: f64) {
        let offset = self.eye - self.target;
        let radius = offset.length();
        if radius == 0.0 {
            return;
        }
        let yaw = offset.z.atan2(offset.x) + dx * ORBIT_PER_PIXEL;
        let limit = MAX_PITCH_DEGREES.to_radians();
        let pitch = ((offset.y / radius).clamp(-1.0, 1.0).asin() + dy * ORBIT_PER_PIXEL)
            .clamp(-limit, limit);
        let (sin_pitch, cos_pitch) = pitch.sin_cos();
        let (sin_yaw, cos_yaw) = yaw.sin_cos();
        self.eye =
            self.target + radius * DVec3::new(cos_pitch * cos_yaw, sin_pitch, cos_pitch * sin_yaw);
    }

    /// Moves eye and target together by a drag of `(dx, dy)` pixels in an image
    /// `height` pixels high, so that the target follows the pointer.
    pub fn pan(&mut self, dx: f64, dy: f64, height: f64) {
        let per_pixel = self.height_at_target() / height.max(1.0);
        let shift = (-dx * self.right() + dy * self.image_up()) * per_pixel;
        self.eye += shift;
        self.target += shift;
    }

    /// Moves the eye towards the target by a scroll of `points` (positive: closer). The eye
    /// never reaches the target: within `min_distance` of it, the target is pushed ahead,
    /// so scrolling on carries the eye into and through the scene. An orthographic view
    /// has no perspective to approach with: there the scroll zooms (the view volume's
    /// height shrinks by the factor the distance would) and the eye stays.
    pub fn dolly(&mut self, points: f64, min_distance: f64) {
        let factor = (-points * DOLLY_PER_POINT).exp();
        if let Some(height) = self.ortho.as_mut() {
            *height *= factor;
            return;
        }
        let distance = self.distance();
        let wanted = distance * factor;
        if wanted >= min_distance {
            self.eye = self.target - self.forward() * wanted;
        } else {
            let forward = self.forward();
            let step = distance - wanted;
            self.eye += forward * step;
            self.target = self.eye + forward * min_distance.max(distance);
        }
    }

    /// Flies eye and target together: `ahead` along the view direction, `sideways` to
    /// the right, `upwards` along `+y`, each in scene units.
    pub fn fly(&mut self, ahead: f64, sideways: f64, upwards: f64) {
        let shift = ahead * self.forward() + sideways * self.right() + upwards * DVec3::Y;
        self.eye += shift;
        self.target += shift;
    }

    /// Whether every number is finite and the eye is not on the target: what a typed-in
    /// field must leave for the camera to exist.
    #[must_use]
    pub fn is_usable(&self) -> bool {
        self.eye.is_finite()
            && self.target.is_finite()
            && self.eye != self.target
            && self.forward().cross(DVec3::Y).length() > 1e-9
            && self.fov_y_degrees > 0.0
            && self.fov_y_degrees < 180.0
            && self.ortho.is_none_or(|h| h.is_finite() && h > 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eye() -> Eye {
        Eye {
            eye: DVec3::new(0.0, 0.0, 10.0),
            target: DVec3::ZERO,
            fov_y_degrees: 45.0,
            ortho: None,
        }
    }

    #[test]
    fn orbit_keeps_the_distance_and_stops_short_of_the_pole() {
        let mut e = eye();
        e.orbit(100.0, 0.0);
        assert!((e.distance() - 10.0).abs() < 1e-9);
        assert!(
            e.eye.x.abs() > 1.0,
            "a sideways drag moves the eye sideways"
        );
        e.orbit(0.0, 1e6);
        assert!((e.distance() - 10.0).abs() < 1e-9);
        assert!(
            e.eye.y < 10.0 && e.is_usable(),
            "pitch is clamped: {:?}",
            e.eye
        );
    }

    #[test]
    fn pan_moves_eye_and_target_together_in_the_image_plane() {
        let mut e = eye();
        e.pan(100.0, 0.0, 600.0);
        assert_eq!(e.eye - e.target, DVec3::new(0.0, 0.0, 10.0));
        // Dragging right moves the scene right, so the camera goes left (-x here).
        assert!(e.target.x < 0.0 && e.target.y == 0.0);
        let mut e = eye();
        e.pan(0.0, 300.0, 600.0);
        // Half the image height at the target's distance: tan(22.5 deg) * 10.
        assert!((e.target.y - 10.0 * 22.5f64.to_radians().tan()).abs() < 1e-9);
    }

    #[test]
    fn dolly_approaches_and_then_carries_the_target_ahead() {
        let mut e = eye();
        e.dolly(100.0, 0.1);
        assert!(e.distance() < 10.0 && e.eye.z > 0.0);
        for _ in 0..100 {
            e.dolly(1000.0, 0.1);
        }
        assert!(
            e.eye.z < 0.0,
            "scrolling on goes through the target: {:?}",
            e.eye
        );
        assert!(
            e.forward().dot(DVec3::NEG_Z) > 0.999_999,
            "still looking the same way"
        );
        e.dolly(-100.0, 0.1);
        assert!(e.is_usable());
    }

    #[test]
    fn fly_moves_along_the_view_and_the_world_up() {
        let mut e = eye();
        e.fly(1.0, 2.0, 3.0);
        assert!(
            (e.eye - DVec3::new(2.0, 3.0, 9.0)).length() < 1e-12,
            "{:?}",
            e.eye
        );
        assert!((e.target - DVec3::new(2.0, 3.0, -1.0)).length() < 1e-12);
    }

    #[test]
    fn orthographic_keeps_the_size_at_the_target_and_scroll_zooms() {
        let mut e = eye();
        let before = e.height_at_target();
        e.set_orthographic(true);
        assert!((e.ortho.unwrap() - before).abs() < 1e-12);
        e.dolly(100.0, 0.1);
        assert_eq!(e.eye, DVec3::new(0.0, 0.0, 10.0), "the eye stays");
        assert!(e.ortho.unwrap() < before && e.is_usable());
        // A drag of the full image height pans by the view volume's height.
        let height = e.ortho.unwrap();
        e.pan(0.0, 600.0, 600.0);
        assert!((e.target.y - height).abs() < 1e-9);
        e.set_orthographic(false);
        assert_eq!(e.ortho, None);
    }

    #[test]
    fn framing_matches_the_render_default() {
        let bounds = Aabb::from_points([DVec3::splat(-1.0), DVec3::splat(1.0)]).unwrap();
        let framed = Eye::framing(&bounds).unwrap();
        let default = CameraSettings::default().resolve(&bounds).unwrap();
        let camera = framed.camera(&bounds, (800, 600)).unwrap();
        assert_eq!(camera, default);
    }
}
