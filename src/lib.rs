//! # bspaint: hidden-surface removal by the painter's algorithm over a BSP tree
//!
//! ```text
//!  OBJ file / built-in scene
//!        │  scene::load            faces → convex polygons (triangulate, drop degenerate)
//!        ▼
//!  Scene (polygons, materials)
//!        │  BspTree::build         free planes between parts that lie apart, then per
//!        │                         part (in parallel) choose splitters (Heuristic),
//!        │                         split spanning polygons
//!        ▼
//!  BspTree (nodes, fragments)    packed: each distinct vertex and plane once, a fragment
//!        │                         a few indices (geom::PackedPolygons)
//!        │  BspTree::traverse(eye) far subtree, node, near subtree
//!        ▼
//!  fragments back to front       geom::PolygonRef: a scene polygon or a packed fragment
//!        │  raster::Projector      each shared vertex into view space once a frame;
//!        │                         near-plane clip, guard band, divide
//!        ▼
//!  ProjectedFrame (screen polygons, colours)
//!        │  raster::FrameSink      the painter's Canvas (tiny-skia: opaque fills back to
//!        ▼                         front, or exact-area coverage front to back), ZBuffer,
//!  Pixmap → PNG                    ABuffer, or vector::VectorSink → SVG / PDF
//! ```
//!
//! No depth buffer is used anywhere on the painter's path: the order alone hides surfaces.
//! Opaque frames are drawn the other way round by default ([`raster::PaintOrder`],
//! `--order front-to-back`): each band of rows walks the tree nearest first on its own
//! thread, asks its rows before each subtree whether its bounding box is already covered,
//! skips it if so, and writes each pixel once; the picture is the back-to-front one
//! (`--order back-to-front`, the reference), byte for byte.
//!
//! Changing scenes keep their tree: for an animated scene ([`scene::AnimatedScene`]),
//! [`bsp::MovingScene`] builds the static parts' tree and each moving object's tree once,
//! and [`bsp::MovingFrame::update`] poses the objects and merges them into the static tree
//! each frame, splitting only where an object straddles a plane; the frame's walk is an
//! exact painter's order like the tree's.
//! The tree's walk is one [`raster::OrderSource`]; every drawing method is an order source
//! and every picture a [`raster::FrameSink`], joined by the one loop of
//! [`raster::FrameDrawer`], so any method can draw into any sink.
//!
//! The crate has three layers, each using only those before it:
//!
//! - **core**: [`geom`], [`scene`], [`camera`], [`bsp`], [`raster`], [`vector`],
//!   [`output`];
//! - **lab** ([`lab`]): baselines (depth sorts, Newell–Newell–Sancha) as order sources,
//!   [`Method`]s behind one [`Renderer`], the one evaluation path of [`lab::check`]
//!   (an independent software z-buffer as the reference, compared by *interior
//!   mismatch*: pixels whose 3x3 neighbourhood is one face in both pictures yet differs),
//!   and the reports, charts and stability table built on it;
//! - **front ends**: the `bspaint` command line (cargo feature `cli`, on by default) and
//!   `viewer` (feature `viewer`, on by default), the eframe/egui app behind `bspaint view`.
//!
//! Without default features the library depends only on what drawing and checking need
//! (glam, tiny-skia, tobj, image, pdf-writer, rayon, thiserror, serde, csv, and
//! hashbrown and rustc-hash for the build's and the packer's look-ups).
//!
//! ## Conventions
//!
//! - **Numbers.** Geometry, planes, splitting and the tree are `f64` (`glam::DVec3`,
//!   `DMat4`); values become `f32` only at the canvas.
//! - **Plane.** `n·p + d = 0` with `|n| = 1`; the front is where `n·p + d > 0`. A polygon's
//!   plane comes from its vertices by Newell's method; its front is the side its vertices
//!   wind counter-clockwise around.
//! - **Tolerance.** One [`Tolerance`] decides "on the plane": `|n·p + d| <= eps`. By default
//!   `1e-6` of the scene's bounding-box diagonal ([`Tolerance::for_bounds`]); it is carried
//!   in [`BuildOptions`] and printed in reports.
//! - **Camera.** Exactly `gluLookAt(eye, target, up)` and
//!   `gluPerspective(fov_y, width / height, near, far)`, or with `--ortho H`
//!   `glOrtho(-H*W/(2*Hpx), H*W/(2*Hpx), -H/2, H/2, near, far)`: right-handed, y up by default.
//!   NDC to pixels: `x = (ndc_x + 1) / 2 * W`, `y = (1 - ndc_y) / 2 * H` (row 0 at the top);
//!   the centre of pixel `(i, j)` is `(i + 0.5, j + 0.5)`. Polygons are clipped against the
//!   near plane in view space before the divide.
//! - **Face ids.** The index of a face's `f` statement in the OBJ file, from 0, in file
//!   order across objects and groups; a built-in scene numbers its polygons in order. Every
//!   fragment keeps its face's id. An id image paints face `id` in the 24-bit colour
//!   `id + 1` (red the high byte), without anti-aliasing, on black.
//!   [`scene::export_obj`] writes any scene back as OBJ with these ids kept.
//! - **Vector output.** An SVG's `viewBox` is `0 0 W H`, y down, the PNG's pixel
//!   coordinates; the painter's order is the document order; `--no-aa` writes
//!   `shape-rendering="crispEdges"`; a PDF page is `W x H` points (see [`vector`]).
//!
//! ## Example
//!
//! ```
//! use bspaint::{BspTree, BuildOptions, CameraSettings, PaintOptions, Painter, scene};
//!
//! let scene = scene::load("cube", &Default::default()).unwrap();
//! let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene)).unwrap();
//! tree.assert_well_formed();
//! let camera = CameraSettings::default().resolve(scene.bounds()).unwrap();
//! let mut painter = Painter::new();
//! let pixmap = painter.paint(&tree, &scene, &camera, &PaintOptions::default());
//! assert_eq!((pixmap.width(), pixmap.height()), (800, 600));
//! ```
//!
//! # Limitations
//!
//! - The tree is an auto-partition (every splitter is a polygon's plane); fragment counts
//!   can grow quadratically on adversarial inputs such as random triangle soups.
//! - Where coplanar polygons overlap, the picture follows a documented order (see
//!   [`bsp::Traversal`]), which no depth buffer reproduces.

// Core: geometry, scenes, the camera, the tree, drawing.
pub mod bsp;
pub mod camera;
pub mod geom;
pub mod output;
mod prefetch;
pub mod raster;
mod rng;
pub mod scene;
pub mod vector;

// Lab: other methods, checks and measurements.
pub mod lab;

// Front ends (the command line is the binary's).
#[cfg(feature = "viewer")]
pub mod viewer;

pub use bsp::{BspTree, BuildOptions, Heuristic, Order};
pub use camera::{Camera, CameraSettings};
pub use geom::{FaceId, Plane, Polygon, PolygonRef, Tolerance};
pub use lab::method::{Method, Renderer};
pub use raster::{OrderSource, PaintOptions, Painter, Shading};
pub use scene::{Scene, SceneOptions};
