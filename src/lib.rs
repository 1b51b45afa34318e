//! # bspaint: hidden-surface removal by the painter's algorithm over a BSP tree
//!
//! ```text
//!  OBJ file / built-in scene
//!        │  scene::load            faces → convex polygons (triangulate, drop degenerate)
//!        ▼
//!  Scene (polygons, materials)
//!        │  BspTree::build         choose splitters (Heuristic), split spanning polygons
//!        ▼
//!  BspTree (nodes, fragments)
//!        │  BspTree::traverse(eye) far subtree, node, near subtree
//!        ▼
//!  fragments back to front
//!        │  raster::Projector      near-plane clip in view space, guard band, divide
//!        ▼
//!  ProjectedFrame (screen polygons, colours)
//!        │  raster::Canvas         tiny-skia pixmap: opaque fills back to front, or
//!        ▼                         exact-area coverage front to back (anti-aliased)
//!  Pixmap → PNG
//! ```
//!
//! No depth buffer is used anywhere on this path: the order alone hides surfaces.
//!
//! Around that path:
//!
//! - [`raster::ZBuffer`], an independent software z-buffer (edge functions, top-left
//!   rule, perspective-correct depth in `f32` or `f64`) that shares only the scene, the
//!   camera and the near-plane clip; [`check`] compares face-id images pixel by pixel
//!   and counts the *interior mismatch* (pixels whose 3x3 neighbourhood is one face in
//!   both pictures yet differs), the project's measure of being right.
//! - [`depth_sort`] and [`method`]: baselines (centroid and farthest-vertex depth sorts,
//!   Newell–Newell–Sancha) behind the same [`Renderer`] interface.
//! - [`report`], [`chart`], [`stability`]: split counts and balance, speed against
//!   accuracy, and the hard cases where methods fail.
//! - `viewer` (cargo feature `viewer`, on by default): the eframe/egui app behind
//!   `bspaint view`, which draws the same pictures live, steps through the painter's
//!   order and diffs it against the z-buffer.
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
//!   `gluPerspective(fov_y, width / height, near, far)`: right-handed, y up by default.
//!   NDC to pixels: `x = (ndc_x + 1) / 2 * W`, `y = (1 - ndc_y) / 2 * H` (row 0 at the top);
//!   the centre of pixel `(i, j)` is `(i + 0.5, j + 0.5)`. Polygons are clipped against the
//!   near plane in view space before the divide.
//! - **Face ids.** The index of a face's `f` statement in the OBJ file, from 0, in file
//!   order across objects and groups; a built-in scene numbers its polygons in order. Every
//!   fragment keeps its face's id. An id image paints face `id` in the 24-bit colour
//!   `id + 1` (red the high byte), without anti-aliasing, on black.
//!
//! ## Example
//!
//! ```
//! use bspaint::{BspTree, BuildOptions, CameraSettings, PaintOptions, scene};
//!
//! let scene = scene::load("cube", &Default::default()).unwrap();
//! let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene)).unwrap();
//! tree.assert_well_formed();
//! let camera = CameraSettings::default().resolve(scene.bounds()).unwrap();
//! let pixmap = bspaint::raster::paint_bsp(&tree, &scene, &camera, &PaintOptions::default());
//! assert_eq!((pixmap.width(), pixmap.height()), (800, 600));
//! ```
//!
//! # Limitations
//!
//! - The tree is an auto-partition (every splitter is a polygon's plane); fragment counts
//!   can grow quadratically on adversarial inputs such as random triangle soups.
//! - Where coplanar polygons overlap, the picture follows a documented order (see
//!   [`bsp::Traversal`]), which no depth buffer reproduces.

pub mod bsp;
pub mod camera;
pub mod chart;
pub mod check;
pub mod depth_sort;
pub mod experiment;
pub mod geom;
pub mod method;
pub mod output;
pub mod raster;
pub mod report;
mod rng;
pub mod scene;
pub mod stability;
#[cfg(feature = "viewer")]
pub mod viewer;

pub use bsp::{BspTree, BuildOptions, Heuristic, Order};
pub use camera::{Camera, CameraSettings};
pub use geom::{FaceId, Plane, Polygon, Tolerance};
pub use method::{Method, Renderer};
pub use raster::{PaintOptions, Shading};
pub use scene::{Scene, SceneOptions};
