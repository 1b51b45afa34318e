//! Every hidden-surface method behind one interface, so any two can be timed and compared.
//!
//! A method is an order source and a sink: the BSP painter is the tree's walk onto the
//! canvas, a depth sort its sort onto the canvas, the z-buffer the scene's own order into
//! a depth-tested buffer. [`Renderer`] puts the two together once and draws through the
//! core's one path ([`FrameDrawer`]).

use std::borrow::Cow;
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use tiny_skia::Pixmap;

use super::baselines::{Baseline, SortKey};
use crate::bsp::{
    BspTree, BuildError, BuildOptions, Heuristic, MovingFrame, MovingScene, MovingSceneError,
    Placement, UpdateStats,
};
use crate::camera::Camera;
use crate::raster::{
    ABuffer, Canvas, CullingStats, DepthPrecision, FrameDrawer, FrameSink, FrameTimes, IdImage,
    MAX_SUPERSAMPLE, OrderSource, PaintOptions, RasterSink, SceneOrder, SupersampledZBuffer,
    ZBuffer,
};
use crate::scene::{AnimatedScene, Scene, SceneOptions};

/// A hidden-surface method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// The painter's algorithm over a BSP tree built with the heuristic.
    Bsp(Heuristic),
    /// The painter's algorithm over a depth sort of whole polygons.
    DepthSort(SortKey),
    /// Newell, Newell and Sancha's depth sort with overlap tests, without splitting.
    Newell,
    /// The z-buffer reference.
    ZBuffer(DepthPrecision),
    /// The z-buffer with `S x S` samples per pixel (64-bit depth), box-filtered: the
    /// reference for anti-aliased pictures.
    SupersampledZBuffer(u8),
    /// The A-buffer: every fragment kept per pixel, sorted by depth and composited; the
    /// reference for translucent scenes.
    ABuffer,
    /// For animated scenes: the static parts' tree built once, each moving object's own
    /// tree built once, and the posed objects merged into the static tree per frame
    /// ([`MovingFrame`]). On a static scene, the BSP painter.
    Moving(Heuristic),
    /// Like [`Moving`](Method::Moving), but each object placed whole by its centre: the
    /// shortcut that misorders objects straddling a plane (a baseline).
    CentrePlacement(Heuristic),
}

impl Method {
    /// The methods a comparison chart shows: the BSP painter per heuristic, the depth
    /// sorts and the z-buffer at both depth precisions.
    #[must_use]
    pub fn catalogue() -> Vec<Method> {
        let mut methods: Vec<Method> = Heuristic::catalogue()
            .into_iter()
            .map(Method::Bsp)
            .collect();
        methods.extend([
            Method::DepthSort(SortKey::Centroid),
            Method::DepthSort(SortKey::FarthestVertex),
            Method::Newell,
            Method::ZBuffer(DepthPrecision::F32),
            Method::ZBuffer(DepthPrecision::F64),
        ]);
        methods
    }

    /// Whether the method is one of the painters (it draws polygons in an order).
    #[must_use]
    pub fn is_painter(&self) -> bool {
        !matches!(
            self,
            Method::ZBuffer(_) | Method::ABuffer | Method::SupersampledZBuffer(_)
        )
    }

    /// The methods the translucent rows of a comparison show: the BSP painter with its
    /// default tree, the depth sorts, and the z-buffer (which keeps only the nearest
    /// surface), against the A-buffer.
    #[must_use]
    pub fn translucent_catalogue() -> Vec<Method> {
        vec![
            Method::Bsp(Heuristic::default()),
            Method::Bsp(Heuristic::Sampled { k: 32 }),
            Method::Bsp(Heuristic::Weighted { weight: 11.0 }),
            Method::DepthSort(SortKey::Centroid),
            Method::DepthSort(SortKey::FarthestVertex),
            Method::Newell,
            Method::ZBuffer(DepthPrecision::F32),
            Method::ABuffer,
        ]
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Method::Bsp(h) => write!(f, "bsp/{h}"),
            Method::DepthSort(SortKey::Centroid) => write!(f, "centroid-sort"),
            Method::DepthSort(SortKey::FarthestVertex) => write!(f, "farthest-sort"),
            Method::Newell => write!(f, "newell"),
            Method::ZBuffer(DepthPrecision::F32) => write!(f, "zbuffer/f32"),
            Method::ZBuffer(DepthPrecision::F64) => write!(f, "zbuffer/f64"),
            Method::SupersampledZBuffer(s) => write!(f, "zbuffer/ss{s}"),
            Method::ABuffer => write!(f, "abuffer"),
            Method::Moving(h) => write!(f, "moving/{h}"),
            Method::CentrePlacement(h) => write!(f, "centre-placement/{h}"),
        }
    }
}

/// A method serializes as its name, as `--method` spells it.
impl serde::Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

/// A method name that [`Method::from_str`] does not know.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown method {0:?}: expected bsp, bsp/HEURISTIC, centroid-sort, farthest-sort, newell, zbuffer, zbuffer/f32, zbuffer/f64, zbuffer/ssS (S x S samples a pixel, S up to 16), abuffer, moving, moving/HEURISTIC, centre-placement or centre-placement/HEURISTIC"
)]
pub struct ParseMethodError(String);

impl FromStr for Method {
    type Err = ParseMethodError;

    /// Parses the names [`Display`](fmt::Display) writes; `bsp`, `moving` and
    /// `centre-placement` alone take the default heuristic (fewest-splits), and `zbuffer`
    /// alone is `zbuffer/f32`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || ParseMethodError(s.to_owned());
        match s.split_once('/') {
            None => match s {
                "bsp" => Ok(Method::Bsp(Heuristic::default())),
                "centroid-sort" => Ok(Method::DepthSort(SortKey::Centroid)),
                "farthest-sort" => Ok(Method::DepthSort(SortKey::FarthestVertex)),
                "newell" => Ok(Method::Newell),
                "zbuffer" => Ok(Method::ZBuffer(DepthPrecision::F32)),
                "abuffer" => Ok(Method::ABuffer),
                "moving" => Ok(Method::Moving(Heuristic::default())),
                "centre-placement" => Ok(Method::CentrePlacement(Heuristic::default())),
                _ => Err(bad()),
            },
            Some(("bsp", h)) => h.parse().map(Method::Bsp).map_err(|_| bad()),
            Some(("moving", h)) => h.parse().map(Method::Moving).map_err(|_| bad()),
            Some(("centre-placement", h)) => {
                h.parse().map(Method::CentrePlacement).map_err(|_| bad())
            }
            Some(("zbuffer", "f32")) => Ok(Method::ZBuffer(DepthPrecision::F32)),
            Some(("zbuffer", "f64")) => Ok(Method::ZBuffer(DepthPrecision::F64)),
            Some(("zbuffer", samples)) => samples
                .strip_prefix("ss")
                .and_then(|n| n.parse::<u8>().ok())
                .filter(|&n| (1..=MAX_SUPERSAMPLE as u8).contains(&n))
                .map(Method::SupersampledZBuffer)
                .ok_or_else(bad),
            _ => Err(bad()),
        }
    }
}

/// A method ready to draw a scene: its order source (the tree built, for the BSP
/// painter) and its sink, with the buffers of both kept from frame to frame.
pub struct Renderer {
    method: Method,
    tree: Option<Arc<BspTree>>,
    /// For the moving methods: what the frame's update did.
    update: Option<UpdateStats>,
    source: Arc<dyn OrderSource + Send + Sync>,
    drawer: FrameDrawer,
    sink: Sink,
}

/// Where a method's frames go.
#[derive(Debug)]
enum Sink {
    Canvas(Canvas),
    ZBuffer(ZBuffer),
    ABuffer(ABuffer),
    Supersampled(SupersampledZBuffer),
}

impl Sink {
    fn raster(&self) -> &dyn RasterSink {
        match self {
            Sink::Canvas(canvas) => canvas,
            Sink::ZBuffer(zbuffer) => zbuffer,
            Sink::ABuffer(abuffer) => abuffer,
            Sink::Supersampled(zbuffer) => zbuffer,
        }
    }

    fn raster_mut(&mut self) -> &mut dyn RasterSink {
        match self {
            Sink::Canvas(canvas) => canvas,
            Sink::ZBuffer(zbuffer) => zbuffer,
            Sink::ABuffer(abuffer) => abuffer,
            Sink::Supersampled(zbuffer) => zbuffer,
        }
    }
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Renderer")
            .field("method", &self.method)
            .field("sink", &self.sink)
            .finish_non_exhaustive()
    }
}

impl Renderer {
    /// Prepares `method` for `scene`; `options` are used (with the method's heuristic) if
    /// it needs a tree.
    pub fn new(method: Method, scene: &Scene, options: &BuildOptions) -> Result<Self, BuildError> {
        let (source, sink): (Arc<dyn OrderSource + Send + Sync>, Sink) = match method {
            Method::Bsp(heuristic) => {
                let tree = BspTree::build_scene(scene, &options.with_heuristic(heuristic))?;
                return Ok(Self::bsp(tree));
            }
            Method::Moving(heuristic) | Method::CentrePlacement(heuristic) => {
                // A static scene is all static parts: its tree is the static tree.
                let tree = BspTree::build_scene(scene, &options.with_heuristic(heuristic))?;
                return Ok(Self {
                    method,
                    ..Self::bsp(tree)
                });
            }
            Method::DepthSort(key) => (
                Arc::new(Baseline::DepthSort(key)),
                Sink::Canvas(Canvas::blank()),
            ),
            Method::Newell => (Arc::new(Baseline::Newell), Sink::Canvas(Canvas::blank())),
            Method::ZBuffer(precision) => return Ok(Self::zbuffer(precision)),
            Method::ABuffer => return Ok(Self::abuffer()),
            Method::SupersampledZBuffer(samples) => (
                Arc::new(SceneOrder),
                Sink::Supersampled(SupersampledZBuffer::new(u32::from(samples))),
            ),
        };
        Ok(Self {
            method,
            tree: None,
            update: None,
            source,
            drawer: FrameDrawer::new(),
            sink,
        })
    }

    /// Prepares `method` for an animated scene at `time` (seconds). The moving methods
    /// build the static and object trees and merge the objects posed at `time`; any
    /// other method draws the scene posed at `time` as a static one.
    pub fn for_animated(
        method: Method,
        animated: &AnimatedScene,
        time: f64,
        options: &BuildOptions,
    ) -> Result<Self, MovingSceneError> {
        let (heuristic, placement) = match method {
            Method::Moving(h) => (h, Placement::Exact),
            Method::CentrePlacement(h) => (h, Placement::ByCentre),
            _ => {
                let scene_options = SceneOptions {
                    tolerance: Some(options.tolerance),
                    time,
                };
                let posed = animated.pose(time, &scene_options)?;
                return Ok(Self::new(method, &posed, options)?);
            }
        };
        let moving = MovingScene::build(animated, &options.with_heuristic(heuristic))?;
        let mut frame = MovingFrame::new(Arc::new(moving), placement);
        let update = frame.update(time)?;
        Ok(Self {
            update: Some(update),
            ..Self::painter(method, Arc::new(frame))
        })
    }

    /// A painter's method around an order source made elsewhere (a moving scene's frame,
    /// say), drawing onto the canvas.
    #[must_use]
    pub fn painter(method: Method, source: Arc<dyn OrderSource + Send + Sync>) -> Self {
        Self {
            method,
            tree: None,
            update: None,
            source,
            drawer: FrameDrawer::new(),
            sink: Sink::Canvas(Canvas::blank()),
        }
    }

    /// For the supersampled z-buffer: per pixel of the last picture, whether its samples
    /// show more than one face (the edge pixels, where anti-aliasing is judged).
    #[must_use]
    pub fn edge_pixels(&self) -> Option<&[bool]> {
        match &self.sink {
            Sink::Supersampled(zbuffer) => Some(zbuffer.edge_pixels()),
            _ => None,
        }
    }

    /// For the moving methods, what the frame's update did (splits, fragments, time).
    #[must_use]
    pub fn update_stats(&self) -> Option<UpdateStats> {
        self.update
    }

    /// The z-buffer reference at a depth precision (needs no tree, so cannot fail).
    #[must_use]
    pub fn zbuffer(precision: DepthPrecision) -> Self {
        Self {
            method: Method::ZBuffer(precision),
            tree: None,
            update: None,
            source: Arc::new(SceneOrder),
            drawer: FrameDrawer::new(),
            sink: Sink::ZBuffer(ZBuffer::new(1, 1, precision)),
        }
    }

    /// The A-buffer reference (needs no tree, so cannot fail).
    #[must_use]
    pub fn abuffer() -> Self {
        Self {
            method: Method::ABuffer,
            tree: None,
            update: None,
            source: Arc::new(SceneOrder),
            drawer: FrameDrawer::new(),
            sink: Sink::ABuffer(ABuffer::new(1, 1)),
        }
    }

    /// The BSP painter around an already built tree.
    #[must_use]
    pub fn bsp(tree: impl Into<Arc<BspTree>>) -> Self {
        let tree: Arc<BspTree> = tree.into();
        Self {
            method: Method::Bsp(tree.heuristic()),
            source: Arc::clone(&tree) as Arc<dyn OrderSource + Send + Sync>,
            tree: Some(tree),
            update: None,
            drawer: FrameDrawer::new(),
            sink: Sink::Canvas(Canvas::blank()),
        }
    }

    /// The method.
    #[must_use]
    pub fn method(&self) -> Method {
        self.method
    }

    /// The tree, for the BSP painter.
    #[must_use]
    pub fn tree(&self) -> Option<&BspTree> {
        self.tree.as_deref()
    }

    /// Draws one frame into the method's own sink and returns how long its stages took;
    /// [`picture`](Self::picture) and [`id_image`](Self::id_image) then read it. The
    /// z-buffer has no anti-aliasing and ignores back-face culling.
    pub fn render(&mut self, scene: &Scene, camera: &Camera, options: &PaintOptions) -> FrameTimes {
        self.drawer.draw(
            self.source.as_ref(),
            scene,
            camera,
            options,
            self.sink.raster_mut(),
        )
    }

    /// Draws one frame into another sink (a vector file, say), in the method's order.
    pub fn render_into(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        options: &PaintOptions,
        sink: &mut dyn FrameSink,
    ) -> FrameTimes {
        self.drawer
            .draw(self.source.as_ref(), scene, camera, options, sink)
    }

    /// Draws one frame and returns its picture.
    pub fn draw(&mut self, scene: &Scene, camera: &Camera, options: &PaintOptions) -> Pixmap {
        self.render(scene, camera, options);
        self.picture().into_owned()
    }

    /// Draws one frame and returns only the time it took, by stage (for timing runs).
    pub fn time_frame(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        options: &PaintOptions,
    ) -> FrameTimes {
        self.render(scene, camera, options)
    }

    /// The face-id image of one frame.
    pub fn ids(&mut self, scene: &Scene, camera: &Camera) -> IdImage {
        self.render(scene, camera, &PaintOptions::face_ids());
        self.id_image()
    }

    /// The picture of the last frame.
    #[must_use]
    pub fn picture(&self) -> Cow<'_, Pixmap> {
        self.sink.raster().picture()
    }

    /// The face-id image of the last frame (drawn with face-id shading, for painters).
    #[must_use]
    pub fn id_image(&self) -> IdImage {
        self.sink.raster().id_image()
    }

    /// How long the stages of the last frame took.
    #[must_use]
    pub fn times(&self) -> FrameTimes {
        self.drawer.times()
    }

    /// What the last frame left out and wrote, if it was drawn front to back with culling.
    #[must_use]
    pub fn culling(&self) -> Option<CullingStats> {
        self.drawer.culling()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let moving = [
            Method::ABuffer,
            Method::SupersampledZBuffer(8),
            Method::Moving(Heuristic::Sampled { k: 8 }),
            Method::CentrePlacement(Heuristic::FewestSplits),
        ];
        for m in Method::catalogue().into_iter().chain(moving) {
            assert_eq!(m.to_string().parse::<Method>(), Ok(m));
        }
        assert_eq!("bsp".parse(), Ok(Method::Bsp(Heuristic::FewestSplits)));
        assert!("bsp/nope".parse::<Method>().is_err());
        assert_eq!(
            "moving".parse(),
            Ok(Method::Moving(Heuristic::FewestSplits))
        );
        assert!("zbuffer/f16".parse::<Method>().is_err());
    }
}
