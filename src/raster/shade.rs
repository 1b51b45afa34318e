//! Colours: flat Lambert shading from a headlight, unlit material colours, face-id colours;
//! and each fragment's opacity.

use super::PaintOptions;
use crate::camera::Camera;
use crate::geom::{FaceId, PolygonRef};
use crate::scene::{Opacity, Scene};

/// How fragments are coloured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Shading {
    /// The material's diffuse colour times a two-sided Lambert term `|n·l|`, with the light
    /// a headlight shining along the view direction. Depends only on the face's normal, so
    /// the fragments of one face get one colour and splits do not show.
    #[default]
    Flat,
    /// The material's diffuse colour as it is, `round(255 * Kd)` per channel, no lighting:
    /// the colours external checks compare with.
    Unlit,
    /// Face `id` in the 24-bit colour `id + 1` (red the high byte), on black: an image from
    /// which the visible face at every pixel can be read back.
    FaceId,
}

/// A shader for one camera.
#[derive(Clone, Copy, Debug)]
pub struct Shader<'a> {
    scene: &'a Scene,
    light: glam::DVec3,
    shading: Shading,
    opacity: Option<Opacity>,
}

impl<'a> Shader<'a> {
    /// A shader for `scene` seen by `camera`, drawn with `options` (its shading and
    /// opacity override).
    #[must_use]
    pub fn new(scene: &'a Scene, camera: &Camera, options: &PaintOptions) -> Self {
        Self {
            scene,
            light: camera.forward(),
            shading: options.shading,
            opacity: options.opacity,
        }
    }

    /// The colour of a fragment.
    #[must_use]
    pub fn colour<'p>(&self, polygon: impl Into<PolygonRef<'p>>) -> [u8; 3] {
        let polygon = polygon.into();
        match self.shading {
            Shading::FaceId => face_colour(polygon.face()),
            Shading::Flat => {
                let lambert = polygon.plane().normal().dot(self.light).abs() as f32;
                let kd = self.scene.material(polygon.material()).diffuse;
                kd.map(|c| to_byte(c * lambert))
            }
            Shading::Unlit => self.scene.material(polygon.material()).diffuse.map(to_byte),
        }
    }

    /// The 8-bit alpha a fragment composites with: its material's opacity (or the
    /// override); face-id images are always opaque.
    #[must_use]
    pub fn alpha<'p>(&self, polygon: impl Into<PolygonRef<'p>>) -> u8 {
        let polygon = polygon.into();
        match self.shading {
            Shading::FaceId => 255,
            Shading::Flat | Shading::Unlit => self
                .opacity
                .unwrap_or_else(|| self.scene.material(polygon.material()).opacity)
                .alpha(),
        }
    }
}

fn to_byte(c: f32) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The id-image colour of a face: `id + 1` as 24-bit RGB, red the high byte.
#[must_use]
pub fn face_colour(face: FaceId) -> [u8; 3] {
    let v = face.0.wrapping_add(1) & 0x00FF_FFFF;
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

/// The face an id-image pixel shows, or `None` for the black background.
#[must_use]
pub fn face_at(rgb: [u8; 3]) -> Option<FaceId> {
    let v = (u32::from(rgb[0]) << 16) | (u32::from(rgb[1]) << 8) | u32::from(rgb[2]);
    v.checked_sub(1).map(FaceId)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_colours_round_trip() {
        assert_eq!(face_colour(FaceId(0)), [0, 0, 1]);
        assert_eq!(face_colour(FaceId(0x01_02_02)), [1, 2, 3]);
        for id in [0, 1, 255, 256, 65535, 991, 3673, 0xFF_FFFE] {
            assert_eq!(face_at(face_colour(FaceId(id))), Some(FaceId(id)));
        }
        assert_eq!(face_at([0, 0, 0]), None);
    }
}
