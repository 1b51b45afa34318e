//! The camera: exactly OpenGL's `gluLookAt`, then `gluPerspective` or `glOrtho`.
//!
//! Right-handed, y up by default, looking down the view space's `-z`. NDC maps to pixels
//! with `x = (ndc_x + 1) / 2 * W` and `y = (1 - ndc_y) / 2 * H`, so row 0 is the top of the
//! image and the centre of pixel `(i, j)` is `(i + 0.5, j + 0.5)`.
//!
//! An orthographic camera (`--ortho H`) is `glOrtho(-H*W/(2*Hpx), H*W/(2*Hpx), -H/2, H/2,
//! near, far)` after the same look-at: a view volume `H` scene units high, as wide as the
//! image's aspect asks. Its rays are parallel, so the painter's order is taken from the
//! direction it looks along, not from the eye point ([`Viewpoint`]).

use glam::{DMat4, DVec2, DVec3, DVec4};

use crate::geom::Aabb;
pub use crate::geom::Viewpoint;

/// How a camera projects onto the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// `gluPerspective` with this vertical field of view, in degrees.
    Perspective {
        /// The vertical field of view in degrees, strictly between 0 and 180.
        fov_y_degrees: f64,
    },
    /// `glOrtho`: a view volume this many scene units high, as wide as the image's
    /// aspect asks.
    Orthographic {
        /// The view volume's height in scene units, positive.
        height: f64,
    },
}

/// A validated camera (perspective or orthographic) and image size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    eye: DVec3,
    target: DVec3,
    up: DVec3,
    projection: Projection,
    width: u32,
    height: u32,
    near: f64,
    far: f64,
}

/// Why camera parameters were refused.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum CameraError {
    /// A coordinate or parameter is NaN or infinite.
    #[error("camera parameters must be finite")]
    NotFinite,
    /// The eye and the target are the same point.
    #[error("the eye and the target are the same point")]
    EyeAtTarget,
    /// `up` is zero or parallel to the view direction.
    #[error("the up vector is zero or parallel to the view direction")]
    BadUp,
    /// The field of view is not strictly between 0 and 180 degrees.
    #[error("the field of view must be between 0 and 180 degrees, not {0}")]
    BadFov(f64),
    /// The orthographic view volume's height is not positive.
    #[error("the orthographic height must be positive, not {0}")]
    BadOrthoHeight(f64),
    /// Width or height is zero, or too large for a canvas.
    #[error("the image size {0}x{1} is not usable (each side 1 to 16384 pixels)")]
    BadSize(u32, u32),
    /// `near` is not positive or `far` is not beyond it.
    #[error("need 0 < near < far, got near {0} and far {1}")]
    BadDepthRange(f64, f64),
}

impl Camera {
    /// The largest image side accepted.
    pub const MAX_SIDE: u32 = 16384;

    /// A perspective camera at `eye` looking at `target` with `up` towards the top of the
    /// image, a vertical field of view in degrees, an image size in pixels and the depth
    /// range.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        eye: DVec3,
        target: DVec3,
        up: DVec3,
        fov_y_degrees: f64,
        size: (u32, u32),
        near: f64,
        far: f64,
    ) -> Result<Self, CameraError> {
        let projection = Projection::Perspective { fov_y_degrees };
        Self::with_projection(eye, target, up, projection, size, near, far)
    }

    /// An orthographic camera: as [`Camera::new`], with a view volume `height` scene units
    /// high instead of a field of view.
    #[allow(clippy::too_many_arguments)]
    pub fn orthographic(
        eye: DVec3,
        target: DVec3,
        up: DVec3,
        height: f64,
        size: (u32, u32),
        near: f64,
        far: f64,
    ) -> Result<Self, CameraError> {
        let projection = Projection::Orthographic { height };
        Self::with_projection(eye, target, up, projection, size, near, far)
    }

    /// A camera of either projection.
    #[allow(clippy::too_many_arguments)]
    pub fn with_projection(
        eye: DVec3,
        target: DVec3,
        up: DVec3,
        projection: Projection,
        (width, height): (u32, u32),
        near: f64,
        far: f64,
    ) -> Result<Self, CameraError> {
        let parameter = match projection {
            Projection::Perspective { fov_y_degrees } => fov_y_degrees,
            Projection::Orthographic { height } => height,
        };
        let finite = eye.is_finite()
            && target.is_finite()
            && up.is_finite()
            && parameter.is_finite()
            && near.is_finite()
            && far.is_finite();
        if !finite {
            return Err(CameraError::NotFinite);
        }
        let forward = target - eye;
        if forward.length_squared() == 0.0 {
            return Err(CameraError::EyeAtTarget);
        }
        if forward.normalize().cross(up.normalize_or_zero()).length() < 1e-9 {
            return Err(CameraError::BadUp);
        }
        match projection {
            Projection::Perspective { fov_y_degrees }
                if !(fov_y_degrees > 0.0 && fov_y_degrees < 180.0) =>
            {
                return Err(CameraError::BadFov(fov_y_degrees));
            }
            Projection::Orthographic { height } if height <= 0.0 => {
                return Err(CameraError::BadOrthoHeight(height));
            }
            _ => {}
        }
        if width == 0 || height == 0 || width > Self::MAX_SIDE || height > Self::MAX_SIDE {
            return Err(CameraError::BadSize(width, height));
        }
        if !(near > 0.0 && far > near) {
            return Err(CameraError::BadDepthRange(near, far));
        }
        Ok(Self {
            eye,
            target,
            up,
            projection,
            width,
            height,
            near,
            far,
        })
    }

    /// The eye position.
    #[must_use]
    pub fn eye(&self) -> DVec3 {
        self.eye
    }

    /// The point looked at.
    #[must_use]
    pub fn target(&self) -> DVec3 {
        self.target
    }

    /// The up vector as given.
    #[must_use]
    pub fn up(&self) -> DVec3 {
        self.up
    }

    /// How the camera projects.
    #[must_use]
    pub fn projection_kind(&self) -> Projection {
        self.projection
    }

    /// The vertical field of view in degrees, for a perspective camera.
    #[must_use]
    pub fn fov_y_degrees(&self) -> Option<f64> {
        match self.projection {
            Projection::Perspective { fov_y_degrees } => Some(fov_y_degrees),
            Projection::Orthographic { .. } => None,
        }
    }

    /// Where the picture is seen from, for putting surfaces in order.
    #[must_use]
    pub fn viewpoint(&self) -> Viewpoint {
        match self.projection {
            Projection::Perspective { .. } => Viewpoint::Point(self.eye),
            Projection::Orthographic { .. } => Viewpoint::Direction {
                forward: self.forward(),
                eye: self.eye,
            },
        }
    }

    /// The image width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// The image height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The near clipping distance.
    #[must_use]
    pub fn near(&self) -> f64 {
        self.near
    }

    /// The far clipping distance.
    #[must_use]
    pub fn far(&self) -> f64 {
        self.far
    }

    /// The unit view direction, from the eye towards the target.
    #[must_use]
    pub fn forward(&self) -> DVec3 {
        (self.target - self.eye).normalize()
    }

    /// `gluLookAt(eye, target, up)`: glam's right-handed look-at (`DMat4::look_at_rh`
    /// before glam 0.34 moved it to `dcamera::rh::view::look_at_mat4`).
    #[must_use]
    pub fn view(&self) -> DMat4 {
        glam::dcamera::rh::view::look_at_mat4(self.eye, self.target, self.up.normalize())
    }

    /// `gluPerspective(fov_y, width / height, near, far)`: glam's OpenGL perspective
    /// (`DMat4::perspective_rh_gl` before glam 0.34 moved it to
    /// `dcamera::rh::proj::opengl::perspective`), NDC depth in `[-1, 1]`; or
    /// `glOrtho(-h * aspect / 2, h * aspect / 2, -h / 2, h / 2, near, far)`.
    #[must_use]
    pub fn projection(&self) -> DMat4 {
        let aspect = f64::from(self.width) / f64::from(self.height);
        match self.projection {
            Projection::Perspective { fov_y_degrees } => {
                let fov = fov_y_degrees.to_radians();
                glam::dcamera::rh::proj::opengl::perspective(fov, aspect, self.near, self.far)
            }
            Projection::Orthographic { height } => {
                let (half_w, half_h) = (0.5 * height * aspect, 0.5 * height);
                glam::dcamera::rh::proj::opengl::orthographic(
                    -half_w, half_w, -half_h, half_h, self.near, self.far,
                )
            }
        }
    }

    /// Projection times view: world to clip space.
    #[must_use]
    pub fn view_projection(&self) -> DMat4 {
        self.projection() * self.view()
    }

    /// NDC `x, y` to pixel coordinates.
    #[must_use]
    pub fn ndc_to_pixel(&self, ndc: DVec2) -> DVec2 {
        DVec2::new(
            (ndc.x + 1.0) * 0.5 * f64::from(self.width),
            (1.0 - ndc.y) * 0.5 * f64::from(self.height),
        )
    }

    /// A world point's pixel position and NDC depth, or `None` if it is not in front of
    /// the eye (clip `w <= 0`).
    #[must_use]
    pub fn project_point(&self, p: DVec3) -> Option<(DVec2, f64)> {
        let clip = self.view_projection() * DVec4::new(p.x, p.y, p.z, 1.0);
        (clip.w > 0.0).then(|| {
            let ndc = clip.truncate() / clip.w;
            (self.ndc_to_pixel(ndc.truncate()), ndc.z)
        })
    }

    /// The same camera with another image size.
    ///
    /// # Errors
    /// If the size is not usable.
    pub fn resized(&self, size: (u32, u32)) -> Result<Self, CameraError> {
        Self::with_projection(
            self.eye,
            self.target,
            self.up,
            self.projection,
            size,
            self.near,
            self.far,
        )
    }

    /// The same camera with another eye and target (other settings kept), if valid.
    pub fn looking(&self, eye: DVec3, target: DVec3) -> Result<Self, CameraError> {
        Self::with_projection(
            eye,
            target,
            self.up,
            self.projection,
            (self.width, self.height),
            self.near,
            self.far,
        )
    }
}

/// Camera settings with gaps: whatever is not given is chosen from the scene's bounds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CameraSettings {
    /// The eye; default: on [`DEFAULT_DIRECTION`] from the target, far enough to fit the
    /// scene's bounding sphere in the field of view.
    pub eye: Option<DVec3>,
    /// The target; default: the centre of the scene's bounding box.
    pub target: Option<DVec3>,
    /// Up; default `+y`.
    pub up: Option<DVec3>,
    /// Vertical field of view in degrees; default [`DEFAULT_FOV_Y`].
    pub fov_y_degrees: Option<f64>,
    /// Image size; default [`DEFAULT_SIZE`].
    pub size: Option<(u32, u32)>,
    /// Near distance; default: just before the scene's bounding sphere as seen from the eye.
    pub near: Option<f64>,
    /// Far distance; default: just past the scene's bounding sphere.
    pub far: Option<f64>,
    /// An orthographic camera with a view volume this many scene units high, instead of
    /// the perspective (whose field of view is then ignored).
    pub ortho: Option<f64>,
}

/// The direction from the target to the default eye: in front, to the right and above.
pub const DEFAULT_DIRECTION: DVec3 = DVec3::new(0.5, 0.35, 0.8);
/// The default vertical field of view, degrees.
pub const DEFAULT_FOV_Y: f64 = 45.0;
/// The default image size.
pub const DEFAULT_SIZE: (u32, u32) = (800, 600);

impl CameraSettings {
    /// Fills the gaps from the scene's bounds and validates the result.
    pub fn resolve(&self, bounds: &Aabb) -> Result<Camera, CameraError> {
        let center = bounds.center();
        let radius = (0.5 * bounds.diagonal()).max(1e-9 * bounds.max_abs_coordinate().max(1.0));
        let fov = self.fov_y_degrees.unwrap_or(DEFAULT_FOV_Y);
        let size = self.size.unwrap_or(DEFAULT_SIZE);
        let target = self.target.unwrap_or(center);
        let up = self.up.unwrap_or(DVec3::Y);
        let eye = match self.eye {
            Some(eye) => eye,
            None => {
                let distance = fit_distance(radius, fov, size);
                target + DEFAULT_DIRECTION.normalize() * distance
            }
        };
        // Depth range from the bounding sphere as seen from the eye; inside the sphere,
        // near is a small fraction of its radius.
        let to_center = eye.distance(center);
        let far = self.far.unwrap_or((to_center + radius) * 1.01);
        let near = self
            .near
            .unwrap_or(((to_center - radius) * 0.99).max(radius * 1e-3));
        let projection = match self.ortho {
            Some(height) => Projection::Orthographic { height },
            None => Projection::Perspective { fov_y_degrees: fov },
        };
        Camera::with_projection(eye, target, up, projection, size, near, far.max(near * 2.0))
    }
}

/// The distance at which a sphere of `radius` fills the smaller of the two fields of view.
fn fit_distance(radius: f64, fov_y_degrees: f64, (width, height): (u32, u32)) -> f64 {
    let half_y = (fov_y_degrees.to_radians() * 0.5).clamp(1e-6, 1.5);
    let aspect = f64::from(width.max(1)) / f64::from(height.max(1));
    let half_x = (half_y.tan() * aspect).atan();
    radius / half_y.min(half_x).sin()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(eye: DVec3, target: DVec3, up: DVec3) -> Camera {
        Camera::new(eye, target, up, 60.0, (200, 100), 0.5, 100.0).unwrap()
    }

    #[test]
    fn target_projects_to_the_image_centre() {
        let c = camera(
            DVec3::new(3.0, 4.0, 5.0),
            DVec3::new(-1.0, 0.5, 2.0),
            DVec3::Y,
        );
        let (pixel, _) = c.project_point(c.target()).unwrap();
        assert!((pixel - DVec2::new(100.0, 50.0)).length() < 1e-9, "{pixel}");
    }

    #[test]
    fn a_point_on_the_near_plane_has_ndc_depth_minus_one() {
        let c = camera(DVec3::ZERO, DVec3::new(0.0, 0.0, -10.0), DVec3::Y);
        let (_, z) = c.project_point(DVec3::new(0.1, 0.1, -0.5)).unwrap();
        assert!((z + 1.0).abs() < 1e-12, "{z}");
        let (_, z_far) = c.project_point(DVec3::new(0.0, 0.0, -100.0)).unwrap();
        assert!((z_far - 1.0).abs() < 1e-9, "{z_far}");
    }

    #[test]
    fn up_points_to_the_top_of_the_image() {
        let c = camera(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, DVec3::Y);
        let (above, _) = c.project_point(DVec3::new(0.0, 1.0, 0.0)).unwrap();
        assert!(above.y < 50.0, "row {} should be above the centre", above.y);
        // Right-handed: +x is to the right when looking down -z with y up.
        let (right, _) = c.project_point(DVec3::new(1.0, 0.0, 0.0)).unwrap();
        assert!(right.x > 100.0);
        // A tilted up vector turns the image: with up = +x, +x is at the top.
        let tilted = camera(DVec3::new(0.0, 0.0, 10.0), DVec3::ZERO, DVec3::X);
        let (p, _) = tilted.project_point(DVec3::new(1.0, 0.0, 0.0)).unwrap();
        assert!(p.y < 50.0 && (p.x - 100.0).abs() < 1e-9);
    }

    #[test]
    fn points_behind_the_eye_do_not_project() {
        let c = camera(DVec3::ZERO, DVec3::new(0.0, 0.0, -1.0), DVec3::Y);
        assert!(c.project_point(DVec3::new(0.0, 0.0, 1.0)).is_none());
    }

    #[test]
    fn an_orthographic_view_volume_is_as_high_as_asked_and_as_wide_as_the_aspect() {
        let c = Camera::orthographic(
            DVec3::new(0.0, 0.0, 10.0),
            DVec3::ZERO,
            DVec3::Y,
            4.0,
            (200, 100),
            0.5,
            100.0,
        )
        .unwrap();
        // 4 units high, 8 wide: (0, 2) at the top edge, (4, 0) at the right edge.
        let (top, _) = c.project_point(DVec3::new(0.0, 2.0, 0.0)).unwrap();
        assert!((top - DVec2::new(100.0, 0.0)).length() < 1e-9, "{top}");
        let (right, _) = c.project_point(DVec3::new(4.0, 0.0, -30.0)).unwrap();
        assert!((right - DVec2::new(200.0, 50.0)).length() < 1e-9, "{right}");
        // Parallel rays: distance does not shrink anything.
        let (far, _) = c.project_point(DVec3::new(0.0, 2.0, -50.0)).unwrap();
        assert!((far - top).length() < 1e-9);
        assert_eq!(c.fov_y_degrees(), None);
        assert!(matches!(c.viewpoint(), Viewpoint::Direction { .. }));
    }

    #[test]
    fn rejects_bad_parameters() {
        let (e, t) = (DVec3::ZERO, DVec3::Z);
        let make = |eye, up, fov, size, near, far| Camera::new(eye, t, up, fov, size, near, far);
        assert_eq!(
            make(t, DVec3::Y, 45.0, (1, 1), 1.0, 2.0),
            Err(CameraError::EyeAtTarget)
        );
        assert_eq!(
            make(e, DVec3::Z, 45.0, (1, 1), 1.0, 2.0),
            Err(CameraError::BadUp)
        );
        assert_eq!(
            make(e, DVec3::Y, 180.0, (1, 1), 1.0, 2.0),
            Err(CameraError::BadFov(180.0))
        );
        assert_eq!(
            make(e, DVec3::Y, 45.0, (0, 1), 1.0, 2.0),
            Err(CameraError::BadSize(0, 1))
        );
        assert!(matches!(
            make(e, DVec3::Y, 45.0, (1, 1), 2.0, 1.0),
            Err(CameraError::BadDepthRange(..))
        ));
        assert_eq!(
            make(DVec3::splat(f64::NAN), DVec3::Y, 45.0, (1, 1), 1.0, 2.0),
            Err(CameraError::NotFinite)
        );
    }

    #[test]
    fn default_framing_sees_the_whole_bounding_sphere() {
        let bounds =
            Aabb::from_points([DVec3::new(-1.0, -2.0, -3.0), DVec3::new(5.0, 2.0, 1.0)]).unwrap();
        let c = CameraSettings::default().resolve(&bounds).unwrap();
        let radius = bounds.diagonal() / 2.0;
        assert!(c.near() < c.eye().distance(bounds.center()) - radius);
        assert!(c.far() > c.eye().distance(bounds.center()) + radius);
        for corner in [bounds.min(), bounds.max()] {
            let (p, z) = c.project_point(corner).unwrap();
            assert!(
                p.x >= 0.0 && p.x <= 800.0 && p.y >= 0.0 && p.y <= 600.0,
                "{p}"
            );
            assert!((-1.0..=1.0).contains(&z));
        }
    }
}
