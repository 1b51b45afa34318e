//! The one drawing path: an order source's polygons, clipped, projected and shaded into a
//! frame, handed to a sink.

use std::borrow::Cow;
use std::time::{Duration, Instant};

use rayon::prelude::*;
use tiny_skia::Pixmap;

use super::PaintOptions;
use super::edges::classify_edges;
use super::ids::IdImage;
use super::order::{Occlusion, OrderSource, SceneView};
use super::project::{ProjectedFrame, Projector, ScreenVertex, screen_bounds};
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
    /// Clipping, projection and shading. In a front-to-back frame, the walk with its
    /// projection and fills (they go together).
    pub project: Duration,
    /// The sink's work: filling the canvas (and resolving anti-aliasing), or rasterising
    /// with a depth test. In a front-to-back frame, the finish only.
    pub fill: Duration,
}

impl FrameTimes {
    /// The whole frame.
    #[must_use]
    pub fn total(&self) -> Duration {
        self.order + self.project + self.fill
    }
}

/// A sink drawing a front-to-back picture: its rows are split into bands, and each band
/// takes opaque polygons nearest first from a walk of its own and says where nothing drawn
/// later could show.
///
/// Why a walk per band, not one walk filling every band: a polygon can only be left out
/// once what is nearer has been filled, so one walk would fill each polygon as it comes,
/// on one core, or fill batches of them in parallel and not see what a batch hides until
/// it is filled. A walk per band (Molnar's "sort-first") fills each polygon as it comes
/// and runs the bands on all cores; a polygon or subtree that spans bands is projected
/// by each of them.
pub trait CullingSink {
    /// The picture's bands, top to bottom, for one walk each (in parallel).
    fn bands(&mut self) -> Vec<Box<dyn CullingBand + Send + '_>>;
    /// How long each band's walk took (in the order of [`bands`](Self::bands)), once
    /// they are done: a sink may place the next picture's bands by it. Nothing by
    /// default.
    fn walked(&mut self, _times: &[Duration]) {}
    /// Finishes the picture; returns how many pixels a polygon wrote, where it counts them.
    fn finish_counting(&mut self) -> u64;
    /// Pixel writes since the picture began.
    fn pixel_writes(&self) -> u64;
}

/// One band of rows of a front-to-back picture (see [`CullingSink`]).
pub trait CullingBand {
    /// The band's rows of the picture, `y0..y1`.
    fn rows(&self) -> (u32, u32);
    /// Whether every pixel of the band whose centre lies in the rectangle `(x0, y0, x1,
    /// y1)` (picture pixel coordinates) is finished. Must never say so wrongly.
    fn covered(&mut self, rect: (f64, f64, f64, f64)) -> bool;
    /// Fills an opaque polygon (picture coordinates) into the band's pixels that no
    /// polygon filled before it took.
    fn fill(&mut self, vertices: &[ScreenVertex], colour: [u8; 3]);
}

/// What a front-to-back frame left out and wrote. The counts of fragments and subtrees
/// are summed over the bands' walks (see [`CullingSink`]): a fragment filled in two bands
/// counts as drawn twice.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CullingStats {
    /// Fragments projected and filled.
    pub drawn: usize,
    /// Fragments projected but not filled: every pixel they could touch was finished.
    pub skipped: usize,
    /// Subtrees the walk did not go into, and nodes whose own fragments it did not hand
    /// over as a group: hidden, or outside the picture.
    pub subtrees_skipped: usize,
    /// Pixel writes (counted without anti-aliasing; 0 with it).
    pub pixel_writes: u64,
    /// Pixels any fragment wrote (without anti-aliasing; 0 with it).
    pub covered_pixels: u64,
}

impl std::ops::AddAssign for CullingStats {
    fn add_assign(&mut self, other: Self) {
        self.drawn += other.drawn;
        self.skipped += other.skipped;
        self.subtrees_skipped += other.subtrees_skipped;
        self.pixel_writes += other.pixel_writes;
        self.covered_pixels += other.covered_pixels;
    }
}

impl CullingStats {
    /// Pixel writes per covered pixel: 1.00 when each pixel is written once. `None`
    /// without a count of covered pixels.
    #[must_use]
    pub fn overdraw(&self) -> Option<f64> {
        (self.covered_pixels > 0).then(|| self.pixel_writes as f64 / self.covered_pixels as f64)
    }
}

/// One band's front-to-back walk: projects and shades each polygon it is given, drops it
/// if it misses the band or its screen box is finished there, fills the rest as they
/// come, and says which boxes are hidden.
struct CullingWalk<'c> {
    boxes: BoxProjection,
    shader: Shader<'c>,
    projector: &'c mut Projector,
    band: &'c mut dyn CullingBand,
    /// The band's rows, `y0..y1`.
    rows: (f64, f64),
    /// Holds the polygon being projected.
    scratch: &'c mut ProjectedFrame,
    stats: CullingStats,
}

/// Whether a screen rectangle's rows miss a band's rows `y0..y1`, as the band's fill sees
/// them.
fn misses_band((y0, y1): (f64, f64), (_, top, _, bottom): (f64, f64, f64, f64)) -> bool {
    bottom < y0 || top > y1
}

impl<'a> Occlusion<'a> for CullingWalk<'_> {
    fn hidden(&mut self, bounds: &Aabb) -> bool {
        let hidden = match self.boxes.screen_box(bounds) {
            ScreenBox::Nowhere => true,
            ScreenBox::Unknown => false,
            // Another band's: not hidden, so not counted.
            ScreenBox::Within(rect) if misses_band(self.rows, rect) => return true,
            ScreenBox::Within(rect) => self.band.covered(rect),
        };
        self.stats.subtrees_skipped += usize::from(hidden);
        hidden
    }

    fn polygon(&mut self, polygon: PolygonRef<'a>) {
        // Most polygons need no clipping: their corners are used where the projector
        // keeps them (a projected frame's bookkeeping cost a thirtieth of the frame from
        // the air). The others are clipped into the scratch frame. Shaded only once it
        // is to be filled: the walk's scenes are opaque (a translucent one is composited
        // back to front), and most polygons it meets are not filled.
        let vertices = match self.projector.unclipped_corners(polygon) {
            Some(corners) => corners,
            None => {
                self.scratch.clear();
                if !self.projector.project(polygon, [0; 3], 255, self.scratch) {
                    return;
                }
                self.scratch.vertices(&self.scratch.polygons()[0])
            }
        };
        let (lo, hi) = screen_bounds(vertices);
        let rect = (lo.0, lo.1, hi.0, hi.1);
        if misses_band(self.rows, rect) {
            return;
        }
        if self.band.covered(rect) {
            self.stats.skipped += 1;
            return;
        }
        self.stats.drawn += 1;
        self.band.fill(vertices, self.shader.colour(polygon));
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

/// What one band's front-to-back walk keeps from frame to frame.
#[derive(Clone, Debug, Default)]
struct BandWalk {
    projector: Option<Projector>,
    scratch: ProjectedFrame,
}

/// Draws frames from any order source into any sink, keeping its buffers from frame to
/// frame: the loop every picture of the crate goes through.
#[derive(Clone, Debug, Default)]
pub struct FrameDrawer {
    frame: ProjectedFrame,
    /// Kept from frame to frame with its buffers and its room for shared vertices.
    projector: Option<Projector>,
    /// Each band's projector and scratch for front-to-back frames, kept likewise.
    band_walks: Vec<BandWalk>,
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
        let stream = options.culls()
            && options.edges.is_none()
            && !options.is_translucent(scene)
            && source.walks_nearest_first();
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

    /// Draws a front-to-back frame onto `canvas`: for each of its bands, in parallel,
    /// `source` walks near to far, asking the band what is hidden, and the polygons it
    /// hands over are projected and filled as they come. The walk, the projection and the
    /// fills go together, so their time is all counted as projection (`order` is zero,
    /// and `fill` is the finish: the resolve of anti-aliasing, or the count of written
    /// pixels); timing each fill apart would cost more than a small fill. The drawer's
    /// [`frame`](Self::frame) is then empty.
    fn stream(
        &mut self,
        source: &dyn OrderSource,
        view: &SceneView<'_>,
        options: &PaintOptions,
        canvas: &mut dyn CullingSink,
        start: Instant,
    ) {
        self.frame.clear();
        let mut bands = canvas.bands();
        self.band_walks.resize_with(bands.len(), BandWalk::default);
        let walk_band = |(band, work): (&mut Box<dyn CullingBand + Send + '_>, &mut BandWalk)| {
            let (y0, y1) = band.rows();
            let mut walk = CullingWalk {
                boxes: BoxProjection::new(&view.camera),
                shader: Shader::new(view.scene, &view.camera, options),
                projector: aimed(&mut work.projector, &view.camera),
                band: band.as_mut(),
                rows: (f64::from(y0), f64::from(y1)),
                scratch: &mut work.scratch,
                stats: CullingStats::default(),
            };
            let walk_start = Instant::now();
            source.front_to_back(view, &mut walk);
            (walk.stats, walk_start.elapsed())
        };
        let walks: Vec<_> = if bands.len() > 1 {
            bands
                .par_iter_mut()
                .zip(self.band_walks.par_iter_mut())
                .map(walk_band)
                .collect()
        } else {
            bands
                .iter_mut()
                .zip(&mut self.band_walks)
                .map(walk_band)
                .collect()
        };
        drop(bands);
        let mut stats = CullingStats::default();
        let mut times = Vec::with_capacity(walks.len());
        for (band_stats, time) in walks {
            stats += band_stats;
            times.push(time);
        }
        canvas.walked(&times);
        let resolve = Instant::now();
        stats.covered_pixels = canvas.finish_counting();
        stats.pixel_writes = canvas.pixel_writes();
        self.ordered = stats.drawn + stats.skipped;
        self.culling = Some(stats);
        self.times = FrameTimes {
            order: Duration::ZERO,
            project: resolve - start,
            fill: resolve.elapsed(),
        };
    }

    /// What the last frame left out and wrote, if it was drawn front to back with culling.
    #[must_use]
    pub fn culling(&self) -> Option<CullingStats> {
        self.culling
    }

    /// The projected polygons of the last frame, in drawing (back-to-front) order; empty
    /// after a frame drawn front to back by bands (see [`CullingSink`](super::CullingSink)),
    /// whose polygons are filled as they are projected.
    #[must_use]
    pub fn frame(&self) -> &ProjectedFrame {
        &self.frame
    }

    /// How long the stages of the last frame took.
    #[must_use]
    pub fn times(&self) -> FrameTimes {
        self.times
    }

    /// How many polygons the order source gave for the last frame (before clipping). After
    /// a frame drawn front to back by bands: those the walks drew or found hidden, summed
    /// over the bands (see [`CullingStats`](super::CullingStats)).
    #[must_use]
    pub fn ordered(&self) -> usize {
        self.ordered
    }
}
