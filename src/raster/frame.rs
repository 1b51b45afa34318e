//! The one drawing path: an order source's polygons, clipped, projected and shaded into a
//! frame, handed to a sink.

use std::borrow::Cow;
use std::time::{Duration, Instant};

use tiny_skia::Pixmap;

use super::PaintOptions;
use super::edges::classify_edges;
use super::ids::IdImage;
use super::order::{OrderSource, SceneView};
use super::project::{ProjectedFrame, Projector};
use super::shade::Shader;
use crate::camera::Camera;
use crate::geom::Polygon;
use crate::scene::Scene;

/// Where a frame's projected polygons go: a canvas, a depth buffer, a vector file.
///
/// The polygons come in painter's order (back to front); a sink may take them in any order
/// it needs (the anti-aliased canvas walks them front to back, the z-buffer ignores the
/// order but for ties).
pub trait FrameSink {
    /// Starts a picture of `size` pixels, drawn with `options` (as
    /// [`PaintOptions::effective`] gives them).
    fn begin(&mut self, size: (u32, u32), options: &PaintOptions);
    /// Takes every polygon of the frame.
    fn draw(&mut self, frame: &ProjectedFrame);
    /// Ends the picture.
    fn end(&mut self);
    /// Whether the sink needs to know what each edge is ([`EdgeFlags`](super::EdgeFlags)) even without
    /// `--edges`: a vector picture does, to hide seams.
    fn wants_edge_flags(&self) -> bool {
        false
    }
}

/// A sink whose picture is pixels.
pub trait RasterSink: FrameSink {
    /// The picture drawn last, in colour.
    fn picture(&self) -> Cow<'_, Pixmap>;
    /// The face visible at each pixel of the picture drawn last; meaningful for a canvas
    /// only when it was drawn with [`Shading::FaceId`](super::Shading::FaceId).
    fn id_image(&self) -> IdImage;
}

/// How long the stages of one frame took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameTimes {
    /// Putting the fragments in drawing order (the BSP walk, or a sort).
    pub order: Duration,
    /// Clipping, projection and shading.
    pub project: Duration,
    /// The sink's work: filling the canvas (and resolving anti-aliasing), or rasterising
    /// with a depth test.
    pub fill: Duration,
}

impl FrameTimes {
    /// The whole frame.
    #[must_use]
    pub fn total(&self) -> Duration {
        self.order + self.project + self.fill
    }
}

/// Clips, projects and shades polygons in the given order, appending to `frame`; with
/// `options.edges`, says what each edge is.
pub fn project_fragments<'a>(
    fragments: impl IntoIterator<Item = &'a Polygon>,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
    frame: &mut ProjectedFrame,
) {
    project_classified(
        fragments,
        scene,
        camera,
        options,
        options.edges.is_some(),
        frame,
    );
}

/// As [`project_fragments`], saying what each edge is when `classify` holds.
fn project_classified<'a>(
    fragments: impl IntoIterator<Item = &'a Polygon>,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
    classify: bool,
    frame: &mut ProjectedFrame,
) {
    let shader = Shader::new(scene, camera, options);
    let mut projector = Projector::new(camera);
    let viewpoint = camera.viewpoint();
    let mut flags = Vec::new();
    for polygon in fragments {
        let (colour, alpha) = (shader.colour(polygon), shader.alpha(polygon));
        if classify {
            classify_edges(polygon, scene, &viewpoint, &mut flags);
            projector.project_flagged(polygon, Some(&flags), colour, alpha, frame);
        } else {
            projector.project(polygon, colour, alpha, frame);
        }
    }
}

/// Draws frames from any order source into any sink, keeping its buffers from frame to
/// frame: the loop every picture of the crate goes through.
#[derive(Clone, Debug, Default)]
pub struct FrameDrawer {
    frame: ProjectedFrame,
    times: FrameTimes,
    ordered: usize,
}

impl FrameDrawer {
    /// A drawer with no buffers yet.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Draws one frame: `source`'s order for `camera`, clipped, projected and shaded, into
    /// `sink`. Returns how long each stage took.
    pub fn draw(
        &mut self,
        source: &dyn OrderSource,
        scene: &Scene,
        camera: &Camera,
        options: &PaintOptions,
        sink: &mut dyn FrameSink,
    ) -> FrameTimes {
        let options = options.effective();
        let start = Instant::now();
        let mut order: Vec<&Polygon> = Vec::new();
        let view = SceneView {
            scene,
            camera: *camera,
            cull_back_faces: options.cull_back_faces && !options.is_translucent(scene),
        };
        source.order(&view, &mut order);
        self.ordered = order.len();
        let ordered = Instant::now();
        self.frame.clear();
        let classify = options.edges.is_some() || sink.wants_edge_flags();
        project_classified(order, scene, camera, &options, classify, &mut self.frame);
        let projected = Instant::now();
        sink.begin((camera.width(), camera.height()), &options);
        sink.draw(&self.frame);
        sink.end();
        self.times = FrameTimes {
            order: ordered - start,
            project: projected - ordered,
            fill: projected.elapsed(),
        };
        self.times
    }

    /// The projected polygons of the last frame, in drawing (back-to-front) order.
    #[must_use]
    pub fn frame(&self) -> &ProjectedFrame {
        &self.frame
    }

    /// How long the stages of the last frame took.
    #[must_use]
    pub fn times(&self) -> FrameTimes {
        self.times
    }

    /// How many polygons the order source gave for the last frame (before clipping).
    #[must_use]
    pub fn ordered(&self) -> usize {
        self.ordered
    }
}
