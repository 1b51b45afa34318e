//! The painter: the one drawing loop with the canvas at its end.

use tiny_skia::Pixmap;

use super::PaintOptions;
use super::canvas::Canvas;
use super::frame::{FrameDrawer, FrameTimes};
use super::order::OrderSource;
use super::project::ProjectedFrame;
use crate::camera::Camera;
use crate::scene::Scene;

/// The painter: any order source drawn onto a [`Canvas`], keeping canvas and buffers from
/// frame to frame.
#[derive(Clone, Debug)]
pub struct Painter {
    drawer: FrameDrawer,
    canvas: Canvas,
}

impl Default for Painter {
    fn default() -> Self {
        Self::new()
    }
}

impl Painter {
    /// A painter with no picture yet.
    #[must_use]
    pub fn new() -> Self {
        Self {
            drawer: FrameDrawer::new(),
            canvas: Canvas::blank(),
        }
    }

    /// Paints `source`'s order for `camera`: later polygons over earlier ones.
    pub fn paint(
        &mut self,
        source: &dyn OrderSource,
        scene: &Scene,
        camera: &Camera,
        options: &PaintOptions,
    ) -> &Pixmap {
        self.drawer
            .draw(source, scene, camera, options, &mut self.canvas);
        self.canvas.pixmap()
    }

    /// The projected polygons of the last frame, in drawing (back-to-front) order; empty
    /// after a frame drawn front to back by bands (see [`CullingSink`](super::CullingSink)),
    /// whose polygons are filled as they are projected.
    #[must_use]
    pub fn frame(&self) -> &ProjectedFrame {
        self.drawer.frame()
    }

    /// The canvas of the last frame.
    #[must_use]
    pub fn canvas(&self) -> &Canvas {
        &self.canvas
    }

    /// The canvas of the last frame, for drawing over it.
    pub fn canvas_mut(&mut self) -> &mut Canvas {
        &mut self.canvas
    }

    /// How long the stages of the last frame took.
    #[must_use]
    pub fn times(&self) -> FrameTimes {
        self.drawer.times()
    }

    /// What the last frame left out and wrote, if it was drawn front to back.
    #[must_use]
    pub fn culling(&self) -> Option<super::CullingStats> {
        self.drawer.culling()
    }

    /// How many polygons the order source gave for the last frame (before clipping). After
    /// a frame drawn front to back by bands: those the walks drew or found hidden, summed
    /// over the bands (see [`CullingStats`](super::CullingStats)).
    #[must_use]
    pub fn ordered(&self) -> usize {
        self.drawer.ordered()
    }
}
