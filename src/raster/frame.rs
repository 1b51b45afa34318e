//! The one drawing path: an order source's polygons, clipped, projected and shaded into a
//! frame, handed to a sink.

use std::borrow::Cow;
use std::time::{Duration, Instant};

use tiny_skia::Pixmap;

use super::PaintOptions;
use super::edges::classify_edges;
use super::ids::IdImage;
use super::order::{Occlusion, OrderSource, SceneView};
use super::project::{ProjectedFrame, Projector, screen_bounds};
use super::shade::Shader;
use crate::camera::Camera;
use crate::geom::{Aabb, PolygonRef};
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
    /// The sink as one that takes polygons nearest first and says what is already
    /// hidden, when it is drawing such a picture (the canvas, with
    /// [`PaintOptions::culls`]): then the frame is drawn by a walk that asks it. `None` (the
    /// default) for every other sink.
    fn culling(&mut self) -> Option<&mut dyn CullingSink> {
        None
    }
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

/// A sink drawing a front-to-back picture: it takes opaque polygons nearest first, in
/// batches, and says where nothing drawn later could show.
pub trait CullingSink {
    /// Whether every pixel whose centre lies in the rectangle `(x0, y0, x1, y1)` (pixel
    /// coordinates) is finished. Must never say so wrongly.
    fn covered(&mut self, rect: (f64, f64, f64, f64)) -> bool;
    /// Fills a batch of opaque polygons that come nearest first, in their order.
    fn fill_nearest_first(&mut self, batch: &ProjectedFrame);
    /// Finishes the picture; returns how many pixels a polygon wrote, where it counts them.
    fn finish_counting(&mut self) -> u64;
    /// Pixel writes since the picture began.
    fn pixel_writes(&self) -> u64;
}

/// What a front-to-back frame left out and wrote.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CullingStats {
    /// Fragments projected and filled.
    pub drawn: usize,
    /// Fragments projected but not filled: every pixel they could touch was finished.
    pub skipped: usize,
    /// Subtrees the walk did not go into: hidden, or outside the picture.
    pub subtrees_skipped: usize,
    /// Pixel writes (counted without anti-aliasing; 0 with it).
    pub pixel_writes: u64,
    /// Pixels any fragment wrote (without anti-aliasing; 0 with it).
    pub covered_pixels: u64,
}

impl CullingStats {
    /// Pixel writes per covered pixel: 1.00 when each pixel is written once. `None`
    /// without a count of covered pixels.
    #[must_use]
    pub fn overdraw(&self) -> Option<f64> {
        (self.covered_pixels > 0).then(|| self.pixel_writes as f64 / self.covered_pixels as f64)
    }
}

/// A front-to-back frame's polygons are filled in batches, each once its polygons' screen
/// boxes add up to this share of the picture: the walk's view of what is hidden lags by
/// one batch, and each fill runs the bands in parallel (a batch of the walk's nearby
/// polygons often lies in one band, so small batches would fill on one core).
const BATCH_SHARE: f64 = 0.125;

/// The front-to-back walk's side: projects and shades each polygon it is given, drops it
/// if its screen box is finished, fills the rest in batches, and says which boxes are
/// hidden.
struct CullingWalk<'c> {
    camera: Camera,
    boxes: BoxProjection,
    shader: Shader<'c>,
    projector: &'c mut Projector,
    canvas: &'c mut dyn CullingSink,
    batch: &'c mut ProjectedFrame,
    stats: CullingStats,
    fill: Duration,
    /// The summed screen boxes of the batch's polygons, in pixels.
    batch_area: f64,
}

impl CullingWalk<'_> {
    fn flush(&mut self) {
        if !self.batch.polygons().is_empty() {
            let start = Instant::now();
            self.canvas.fill_nearest_first(self.batch);
            self.fill += start.elapsed();
            self.batch.clear();
            self.batch_area = 0.0;
        }
    }
}

impl<'a> Occlusion<'a> for CullingWalk<'_> {
    fn hidden(&mut self, bounds: &Aabb) -> bool {
        let hidden = match self.boxes.screen_box(bounds) {
            ScreenBox::Nowhere => true,
            ScreenBox::Unknown => false,
            ScreenBox::Within(rect) => self.canvas.covered(rect),
        };
        self.stats.subtrees_skipped += usize::from(hidden);
        hidden
    }

    fn polygon(&mut self, polygon: PolygonRef<'a>) {
        let before = self.batch.polygons().len();
        let (colour, alpha) = (self.shader.colour(polygon), self.shader.alpha(polygon));
        if !self.projector.project(polygon, colour, alpha, self.batch) {
            return;
        }
        let projected = self.batch.polygons()[before];
        let (lo, hi) = screen_bounds(self.batch.vertices(&projected));
        if self.canvas.covered((lo.0, lo.1, hi.0, hi.1)) {
            self.batch.truncate(before);
            self.stats.skipped += 1;
            return;
        }
        self.stats.drawn += 1;
        let (width, height) = (
            f64::from(self.camera.width()),
            f64::from(self.camera.height()),
        );
        let extent = |lo: f64, hi: f64, side: f64| (hi.min(side) - lo.max(0.0)).max(0.0) + 1.0;
        self.batch_area += extent(lo.0, hi.0, width) * extent(lo.1, hi.1, height);
        if self.batch_area >= BATCH_SHARE * width * height {
            self.flush();
        }
    }
}

/// Where a world box lands on the screen.
enum ScreenBox {
    /// Wholly outside the picture (beside it, behind the near plane or beyond the far one).
    Nowhere,
    /// It reaches behind the near plane: no screen bound is cheap.
    Unknown,
    /// Within this pixel rectangle `(x0, y0, x1, y1)`.
    Within((f64, f64, f64, f64)),
}

/// A camera's view and projection as four linear functions of a world point: its depth
/// in front of the eye and its clip `x`, `y` and `w`. Because they are linear, a box's
/// eight corners are its lowest corner's values plus sums of three steps (one per axis),
/// so a box costs four dot products and additions rather than eight matrix products.
#[derive(Clone, Copy, Debug)]
struct BoxProjection {
    /// Depth, clip x, clip y, clip w, each as `(coefficients, constant)`.
    rows: [(glam::DVec3, f64); 4],
    near: f64,
    far: f64,
    width: f64,
    height: f64,
}

impl BoxProjection {
    fn new(camera: &Camera) -> Self {
        let (view, projection) = (camera.view(), camera.projection());
        let clip = projection * view;
        let row = |m: &glam::DMat4, i: usize, sign: f64| {
            let r = m.row(i) * sign;
            (r.truncate(), r.w)
        };
        Self {
            // Depth is minus the view-space z.
            rows: [
                row(&view, 2, -1.0),
                row(&clip, 0, 1.0),
                row(&clip, 1, 1.0),
                row(&clip, 3, 1.0),
            ],
            near: camera.near(),
            far: camera.far(),
            width: f64::from(camera.width()),
            height: f64::from(camera.height()),
        }
    }

    /// The screen rectangle holding a world box's projection: the bounds of its eight
    /// corners' projections, which hold all of it when the whole box lies beyond the near
    /// plane (a convex set in front of the eye projects into the hull of its corners).
    fn screen_box(&self, bounds: &Aabb) -> ScreenBox {
        let size = bounds.max() - bounds.min();
        // Per function: its value at the lowest corner, and its step along each axis.
        let base = self.rows.map(|(r, c)| r.dot(bounds.min()) + c);
        let steps = self.rows.map(|(r, _)| r * size);
        let corner = |k: usize, i: usize| {
            let mut value = base[k];
            if i & 1 != 0 {
                value += steps[k].x;
            }
            if i & 2 != 0 {
                value += steps[k].y;
            }
            if i & 4 != 0 {
                value += steps[k].z;
            }
            value
        };
        let depths: [f64; 8] = std::array::from_fn(|i| corner(0, i));
        if depths.iter().all(|&d| d < self.near) || depths.iter().all(|&d| d > self.far) {
            return ScreenBox::Nowhere;
        }
        if depths.iter().any(|&d| d < self.near) {
            return ScreenBox::Unknown;
        }
        let (mut lo, mut hi) = (glam::DVec2::INFINITY, glam::DVec2::NEG_INFINITY);
        for i in 0..8 {
            let w = corner(3, i);
            // As `Camera::ndc_to_pixel`.
            let pixel = glam::DVec2::new(
                (corner(1, i) / w + 1.0) * 0.5 * self.width,
                (1.0 - corner(2, i) / w) * 0.5 * self.height,
            );
            (lo, hi) = (lo.min(pixel), hi.max(pixel));
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return ScreenBox::Unknown;
        }
        if hi.x < 0.0 || hi.y < 0.0 || lo.x > self.width || lo.y > self.height {
            return ScreenBox::Nowhere;
        }
        ScreenBox::Within((lo.x, lo.y, hi.x, hi.y))
    }
}

/// Clips, projects and shades polygons in the given order, appending to `frame`; with
/// `options.edges`, says what each edge is.
pub fn project_fragments<'a, P: Into<PolygonRef<'a>>>(
    fragments: impl IntoIterator<Item = P>,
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
        (&mut Projector::new(camera), options.edges.is_some()),
        frame,
    );
}

/// As [`project_fragments`], with `projector` aimed at `camera`, saying what each edge is
/// when `classify` holds.
fn project_classified<'a, P: Into<PolygonRef<'a>>>(
    fragments: impl IntoIterator<Item = P>,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
    (projector, classify): (&mut Projector, bool),
    frame: &mut ProjectedFrame,
) {
    let shader = Shader::new(scene, camera, options);
    let viewpoint = camera.viewpoint();
    let mut flags = Vec::new();
    for polygon in fragments {
        let polygon = polygon.into();
        let (colour, alpha) = (shader.colour(polygon), shader.alpha(polygon));
        if classify {
            classify_edges(polygon, scene, &viewpoint, &mut flags);
            projector.project_flagged(polygon, Some(&flags), colour, alpha, frame);
        } else {
            projector.project(polygon, colour, alpha, frame);
        }
    }
}

/// The projector kept in `slot` (made on first use), aimed at `camera` for a new frame.
fn aimed<'p>(slot: &'p mut Option<Projector>, camera: &Camera) -> &'p mut Projector {
    let projector = slot.get_or_insert_with(|| Projector::new(camera));
    projector.aim(camera);
    projector
}

/// Draws frames from any order source into any sink, keeping its buffers from frame to
/// frame: the loop every picture of the crate goes through.
#[derive(Clone, Debug, Default)]
pub struct FrameDrawer {
    frame: ProjectedFrame,
    /// Kept from frame to frame with its buffers and its room for shared vertices.
    projector: Option<Projector>,
    times: FrameTimes,
    ordered: usize,
    culling: Option<CullingStats>,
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
        let mut order: Vec<PolygonRef<'_>> = Vec::new();
        let view = SceneView {
            scene,
            camera: *camera,
            cull_back_faces: options.cull_back_faces && !options.is_translucent(scene),
        };
        let size = (camera.width(), camera.height());
        // Outlines go after their faces, so a walk that fills nearest first cannot take
        // them; translucent faces must be composited back to front.
        let stream = options.culls() && options.edges.is_none() && !options.is_translucent(scene);
        self.culling = None;
        if stream {
            sink.begin(size, &options);
            if let Some(canvas) = sink.culling() {
                self.stream(source, &view, &options, canvas, start);
                sink.end();
                return self.times;
            }
        }
        source.order(&view, &mut order);
        self.ordered = order.len();
        let ordered = Instant::now();
        self.frame.clear();
        let classify = options.edges.is_some() || sink.wants_edge_flags();
        let projector = aimed(&mut self.projector, camera);
        project_classified(
            order,
            scene,
            camera,
            &options,
            (projector, classify),
            &mut self.frame,
        );
        let projected = Instant::now();
        if !stream {
            sink.begin(size, &options);
        }
        sink.draw(&self.frame);
        sink.end();
        self.times = FrameTimes {
            order: ordered - start,
            project: projected - ordered,
            fill: projected.elapsed(),
        };
        self.times
    }

    /// Draws a front-to-back frame onto `canvas`: `source` walks near to far, asking the
    /// canvas what is hidden, and the polygons it hands over are projected and filled in
    /// batches. The walk and the projection go together, so their time is all counted as
    /// projection (`order` is zero); the last frame then holds the last batch only.
    fn stream(
        &mut self,
        source: &dyn OrderSource,
        view: &SceneView<'_>,
        options: &PaintOptions,
        canvas: &mut dyn CullingSink,
        start: Instant,
    ) {
        self.frame.clear();
        let camera = view.camera;
        let projector = aimed(&mut self.projector, &camera);
        let mut walk = CullingWalk {
            camera,
            boxes: BoxProjection::new(&camera),
            shader: Shader::new(view.scene, &camera, options),
            projector,
            canvas,
            batch: &mut self.frame,
            stats: CullingStats::default(),
            fill: Duration::ZERO,
            batch_area: 0.0,
        };
        source.front_to_back(view, &mut walk);
        walk.flush();
        let (fill, mut stats) = (walk.fill, walk.stats);
        let resolve = Instant::now();
        stats.covered_pixels = canvas.finish_counting();
        stats.pixel_writes = canvas.pixel_writes();
        self.ordered = stats.drawn + stats.skipped;
        self.culling = Some(stats);
        let fill = fill + resolve.elapsed();
        self.times = FrameTimes {
            order: Duration::ZERO,
            project: start.elapsed().saturating_sub(fill),
            fill,
        };
    }

    /// What the last frame left out and wrote, if it was drawn front to back with culling.
    #[must_use]
    pub fn culling(&self) -> Option<CullingStats> {
        self.culling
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
