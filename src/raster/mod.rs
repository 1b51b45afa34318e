//! Drawing: projection and clipping, shading, the painter's tiny-skia canvas.
//!
//! Every drawing method goes through the same two steps, so any two can be compared:
//! fragments in some order are clipped, projected and shaded into a [`ProjectedFrame`];
//! the frame is then filled onto a [`Canvas`] in that order.

mod canvas;
mod coverage;
mod project;
mod shade;
mod zbuffer;

pub use canvas::Canvas;
pub use project::{GUARD_BAND, ProjectedFrame, ProjectedPolygon, Projector, ScreenVertex};
pub use shade::{Shader, Shading, face_at, face_colour};
pub use zbuffer::{DepthPrecision, IdImage, ZBuffer};

use std::time::{Duration, Instant};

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

/// How long the stages of one painted frame took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameTimes {
    /// Putting the fragments in drawing order (the BSP walk, or a sort).
    pub order: Duration,
    /// Clipping, projection and shading.
    pub project: Duration,
    /// Filling the canvas (and resolving anti-aliasing).
    pub fill: Duration,
}

impl FrameTimes {
    /// The whole frame.
    #[must_use]
    pub fn total(&self) -> Duration {
        self.order + self.project + self.fill
    }
}

/// A painter that keeps its canvas and buffers from frame to frame.
#[derive(Clone, Debug, Default)]
pub struct Painter {
    frame: ProjectedFrame,
    canvas: Option<Canvas>,
    times: FrameTimes,
}

impl Painter {
    /// A painter with no buffers yet.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Paints fragments given back to front (the painter's order: later ones on top).
    pub fn paint<'a>(
        &mut self,
        fragments: impl IntoIterator<Item = &'a Polygon>,
        scene: &Scene,
        camera: &Camera,
        options: &PaintOptions,
    ) -> &Pixmap {
        let start = Instant::now();
        let order: Vec<&Polygon> = fragments.into_iter().collect();
        self.paint_ordered(order, start, scene, camera, options)
    }

    /// Paints the tree back to front from the camera's eye: the BSP painter.
    pub fn paint_bsp(
        &mut self,
        tree: &BspTree,
        scene: &Scene,
        camera: &Camera,
        options: &PaintOptions,
    ) -> &Pixmap {
        let start = Instant::now();
        let order: Vec<&Polygon> = tree
            .traverse(camera.eye(), crate::bsp::Order::BackToFront)
            .cull_back_faces(options.cull_back_faces)
            .map(|(_, p)| p)
            .collect();
        self.paint_ordered(order, start, scene, camera, options)
    }

    /// Paints fragments already put in painter's order; the time since `start` counts as
    /// the ordering stage.
    pub fn paint_ordered(
        &mut self,
        order: Vec<&Polygon>,
        start: Instant,
        scene: &Scene,
        camera: &Camera,
        options: &PaintOptions,
    ) -> &Pixmap {
        let options = options.effective();
        let ordered = Instant::now();
        self.frame.clear();
        project_fragments(order, scene, camera, options.shading, &mut self.frame);
        let projected = Instant::now();
        let canvas = canvas_for(&mut self.canvas, camera);
        canvas.begin(options.anti_alias, options.background);
        canvas.fill_frame(&self.frame);
        canvas.finish();
        self.times = FrameTimes {
            order: ordered - start,
            project: projected - ordered,
            fill: projected.elapsed(),
        };
        canvas_for(&mut self.canvas, camera).pixmap()
    }

    /// The projected polygons of the last frame, in drawing (back-to-front) order.
    #[must_use]
    pub fn frame(&self) -> &ProjectedFrame {
        &self.frame
    }

    /// The canvas of the last frame.
    #[must_use]
    pub fn canvas(&self) -> Option<&Canvas> {
        self.canvas.as_ref()
    }

    /// The canvas of the last frame, for drawing over it.
    pub fn canvas_mut(&mut self) -> Option<&mut Canvas> {
        self.canvas.as_mut()
    }

    /// How long the stages of the last frame took.
    #[must_use]
    pub fn times(&self) -> FrameTimes {
        self.times
    }
}

/// A canvas of the camera's size, reusing the one in `slot` when the size is the same.
///
/// # Panics
/// Never for a valid [`Camera`], whose size tiny-skia always accepts.
fn canvas_for<'a>(slot: &'a mut Option<Canvas>, camera: &Camera) -> &'a mut Canvas {
    let size = (camera.width(), camera.height());
    let reusable = slot
        .as_ref()
        .is_some_and(|c| (c.width(), c.height()) == size);
    if !reusable {
        *slot = Canvas::new(size.0, size.1);
    }
    slot.get_or_insert_with(|| Canvas::new(1, 1).expect("a 1x1 canvas"))
}

/// Paints fragments in the order given (the painter's algorithm: later ones on top).
#[must_use]
pub fn paint_in_order<'a>(
    fragments: impl IntoIterator<Item = &'a Polygon>,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
) -> Pixmap {
    Painter::new()
        .paint(fragments, scene, camera, options)
        .clone()
}

/// The z-buffer reference renderer, keeping its buffers from frame to frame.
#[derive(Clone, Debug)]
pub struct ReferenceRenderer {
    precision: DepthPrecision,
    frame: ProjectedFrame,
    zbuffer: Option<ZBuffer>,
    times: FrameTimes,
}

impl ReferenceRenderer {
    /// A renderer storing depth with the given precision.
    #[must_use]
    pub fn new(precision: DepthPrecision) -> Self {
        Self {
            precision,
            frame: ProjectedFrame::new(),
            zbuffer: None,
            times: FrameTimes::default(),
        }
    }

    /// How long the last frame took: projection, then rasterisation (as the fill stage;
    /// there is no ordering stage).
    #[must_use]
    pub fn times(&self) -> FrameTimes {
        self.times
    }

    /// The buffer of the last frame drawn, if any.
    #[must_use]
    pub fn last(&self) -> Option<&ZBuffer> {
        self.zbuffer.as_ref()
    }

    /// Draws every polygon of the scene in scene order, depth-tested. The buffer holds
    /// both the colour and the face-id image.
    pub fn render(&mut self, scene: &Scene, camera: &Camera, shading: Shading) -> &ZBuffer {
        let start = Instant::now();
        self.frame.clear();
        project_fragments(scene.polygons(), scene, camera, shading, &mut self.frame);
        let projected = Instant::now();
        let size = (camera.width(), camera.height());
        if self.zbuffer.as_ref().is_some_and(|z| z.size() == size) {
            if let Some(z) = &mut self.zbuffer {
                z.clear();
            }
        } else {
            self.zbuffer = Some(ZBuffer::new(size.0, size.1, self.precision));
        }
        let zbuffer = self
            .zbuffer
            .get_or_insert_with(|| ZBuffer::new(size.0, size.1, self.precision));
        zbuffer.draw_frame(&self.frame);
        self.times = FrameTimes {
            order: Duration::ZERO,
            project: projected - start,
            fill: projected.elapsed(),
        };
        zbuffer
    }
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
    let mut renderer = ReferenceRenderer::new(precision);
    renderer.render(scene, camera, shading);
    renderer
        .zbuffer
        .unwrap_or_else(|| ZBuffer::new(1, 1, precision))
}

/// Paints the tree's fragments back to front from the camera's eye: the BSP painter.
#[must_use]
pub fn paint_bsp(tree: &BspTree, scene: &Scene, camera: &Camera, options: &PaintOptions) -> Pixmap {
    Painter::new()
        .paint_bsp(tree, scene, camera, options)
        .clone()
}
