//! Drawing: projection and clipping, shading, the painter's tiny-skia canvas.
//!
//! Every drawing method goes through the same two steps, so any two can be compared:
//! fragments in some order are clipped, projected and shaded into a [`ProjectedFrame`];
//! the frame is then filled onto a [`Canvas`] in that order.

mod canvas;
mod project;
mod shade;
mod zbuffer;

pub use canvas::Canvas;
pub use project::{GUARD_BAND, ProjectedFrame, ProjectedPolygon, Projector, ScreenVertex};
pub use shade::{Shader, Shading, face_at, face_colour};
pub use zbuffer::{DepthPrecision, IdImage, ZBuffer};

use tiny_skia::Pixmap;

use crate::bsp::BspTree;
use crate::camera::Camera;
use crate::geom::Polygon;
use crate::scene::Scene;

/// How a picture is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PaintOptions {
    /// How fragments are coloured.
    pub shading: Shading,
    /// Anti-aliased edges. Ignored for [`Shading::FaceId`], whose colours must stay exact.
    pub anti_alias: bool,
    /// The background colour. Face-id images always use black.
    pub background: [u8; 3],
    /// Skip fragments whose front faces away from the eye.
    pub cull_back_faces: bool,
}

impl Default for PaintOptions {
    fn default() -> Self {
        Self {
            shading: Shading::Flat,
            anti_alias: true,
            background: [255, 255, 255],
            cull_back_faces: false,
        }
    }
}

impl PaintOptions {
    /// Options for a face-id image: id colours, no anti-aliasing, black background.
    #[must_use]
    pub fn face_ids() -> Self {
        Self {
            shading: Shading::FaceId,
            anti_alias: false,
            background: [0, 0, 0],
            cull_back_faces: false,
        }
    }

    /// The options as actually applied: face-id images force anti-aliasing off and a
    /// black background.
    #[must_use]
    pub fn effective(self) -> Self {
        match self.shading {
            Shading::FaceId => Self {
                cull_back_faces: self.cull_back_faces,
                ..Self::face_ids()
            },
            Shading::Flat => self,
        }
    }
}

/// Clips, projects and shades fragments in the given order, appending to `frame`.
pub fn project_fragments<'a>(
    fragments: impl IntoIterator<Item = &'a Polygon>,
    scene: &Scene,
    camera: &Camera,
    shading: Shading,
    frame: &mut ProjectedFrame,
) {
    let shader = Shader::new(scene, camera, shading);
    let mut projector = Projector::new(camera);
    for polygon in fragments {
        projector.project(polygon, shader.colour(polygon), frame);
    }
}

/// Paints fragments in the order given (the painter's algorithm: later ones on top).
///
/// # Panics
/// Never for a valid [`Camera`], whose size tiny-skia always accepts.
#[must_use]
pub fn paint_in_order<'a>(
    fragments: impl IntoIterator<Item = &'a Polygon>,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
) -> Pixmap {
    let options = options.effective();
    let mut frame = ProjectedFrame::new();
    project_fragments(fragments, scene, camera, options.shading, &mut frame);
    let mut canvas =
        Canvas::new(camera.width(), camera.height()).expect("a valid camera's size fits a canvas");
    canvas.begin(options.anti_alias, options.background);
    canvas.fill_frame(&frame);
    canvas.into_pixmap()
}

/// Draws the scene with the z-buffer reference: every polygon in scene order, depth-tested.
/// Returns the buffer, from which both the colour and the face-id image can be read.
#[must_use]
pub fn render_zbuffer(
    scene: &Scene,
    camera: &Camera,
    shading: Shading,
    precision: DepthPrecision,
) -> ZBuffer {
    let mut frame = ProjectedFrame::new();
    project_fragments(scene.polygons(), scene, camera, shading, &mut frame);
    let mut zbuffer = ZBuffer::new(camera.width(), camera.height(), precision);
    zbuffer.draw_frame(&frame);
    zbuffer
}

/// Paints the tree's fragments back to front from the camera's eye: the BSP painter.
#[must_use]
pub fn paint_bsp(tree: &BspTree, scene: &Scene, camera: &Camera, options: &PaintOptions) -> Pixmap {
    let order = tree
        .traverse(camera.eye(), crate::bsp::Order::BackToFront)
        .cull_back_faces(options.cull_back_faces)
        .map(|(_, p)| p);
    paint_in_order(order, scene, camera, options)
}
