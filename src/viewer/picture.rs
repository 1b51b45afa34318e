//! Making the viewer's picture for one frame: the painter, the z-buffer, their
//! difference, or both side by side, with the figures of how long each stage took.
//!
//! Only what the mode shows is computed: the painter mode never touches the z-buffer, and
//! the comparison runs only in the diff mode. The buffers of every renderer are kept from
//! frame to frame, so moving the eye allocates nothing but the picture handed to egui.

use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::ColorImage;
use tiny_skia::Pixmap;

use crate::bsp::{BspTree, MovingFrame, NodeId, Order};
use crate::camera::Camera;
use crate::geom::{FaceId, Plane, PolygonRef};
use crate::lab::check::{Reference, Timing, Truth, evaluate};
use crate::lab::method::{Method, Renderer};
use crate::raster::{
    AaMethod, DepthPrecision, EdgeStyle, FirstOf, OrderSource, PaintOptions, Painter,
    ProjectedFrame, Projector, Shading,
};
use crate::scene::{Opacity, Scene};

/// What the picture shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Mode {
    /// The BSP painter's picture.
    #[default]
    Painter,
    /// The z-buffer reference's picture.
    ZBuffer,
    /// The A-buffer reference's picture: every fragment per pixel, sorted and composited.
    ABuffer,
    /// The painter's picture in grey, pixels where it differs from the reference in red
    /// (the z-buffer by face; the A-buffer by colour where anything is translucent).
    Diff,
    /// Painter on the left, the reference on the right, each half the width.
    Split,
}

impl Mode {
    /// Every mode, in the order the viewer lists them.
    pub const ALL: [Mode; 5] = [
        Mode::Painter,
        Mode::ZBuffer,
        Mode::ABuffer,
        Mode::Diff,
        Mode::Split,
    ];

    /// The name shown on the mode's button.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Mode::Painter => "Painter",
            Mode::ZBuffer => "Z-buffer",
            Mode::ABuffer => "A-buffer",
            Mode::Diff => "Diff",
            Mode::Split => "Split",
        }
    }
}

/// How the picture is drawn: the mode, the painter's options, and how much of the
/// painter's order to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawSettings {
    /// What the picture shows.
    pub mode: Mode,
    /// Anti-aliased edges (painter only; the z-buffer samples pixel centres).
    pub anti_alias: bool,
    /// How opaque frames are anti-aliased.
    pub aa_method: AaMethod,
    /// The whole picture (not a step-through, which follows the back-to-front order)
    /// drawn front to back, hidden subtrees and fragments skipped: the default.
    pub front_to_back: bool,
    /// Flat shading or face-id colours.
    pub shading: Shading,
    /// Skip fragments facing away from the eye (painter only; the diff ignores it, since
    /// the z-buffer draws every face).
    pub cull_back_faces: bool,
    /// Draw only the first `k` fragments of the back-to-front order and outline the
    /// `k`-th. `None` draws them all. The diff always compares the whole order.
    pub step: Option<usize>,
    /// Every material's opacity replaced by this one; `None` keeps the scene's.
    pub opacity: Option<Opacity>,
    /// Each face's outline drawn after it, hidden lines removed (painter only).
    pub edges: Option<EdgeStyle>,
}

impl Default for DrawSettings {
    fn default() -> Self {
        Self {
            mode: Mode::Painter,
            anti_alias: true,
            aa_method: AaMethod::default(),
            front_to_back: true,
            shading: Shading::Flat,
            cull_back_faces: false,
            step: None,
            opacity: None,
            edges: None,
        }
    }
}

impl DrawSettings {
    /// The painter's options for these settings, over `background`.
    #[must_use]
    pub fn paint_options(&self, background: [u8; 3]) -> PaintOptions {
        PaintOptions {
            shading: self.shading,
            anti_alias: self.anti_alias,
            aa_method: self.aa_method,
            // A step-through draws a prefix of the back-to-front order.
            order: if self.front_to_back && self.step.is_none() {
                crate::raster::PaintOrder::FrontToBack
            } else {
                crate::raster::PaintOrder::BackToFront
            },
            background,
            cull_back_faces: self.cull_back_faces,
            opacity: self.opacity,
            edges: self.edges,
        }
    }
}

/// How many fragments the tree's back-to-front order holds for `camera`: all of them,
/// or with back faces culled, those facing the eye.
fn whole_order_length(tree: &BspTree, camera: &Camera, settings: &DrawSettings) -> usize {
    if settings.cull_back_faces {
        tree.traverse(camera.viewpoint(), Order::BackToFront)
            .cull_back_faces(true)
            .count()
    } else {
        tree.fragments().len()
    }
}

/// The fragment the step-through stopped at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// Its place in the back-to-front order, from 1.
    pub index: usize,
    /// The face it came from.
    pub face: FaceId,
    /// The node it lies in.
    pub node: NodeId,
    /// That node's depth in the tree (the root is 0).
    pub depth: u32,
    /// That node's splitting plane.
    pub plane: Plane,
    /// Whether the eye is on the front side of the plane.
    pub eye_in_front: bool,
}

/// What one frame cost and found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameFigures {
    /// The painter's stages: the tree walk, projection, fill. `None` when not drawn.
    pub painter: Option<crate::raster::FrameTimes>,
    /// The z-buffer's stages (projection, rasterisation), when drawn.
    pub zbuffer: Option<crate::raster::FrameTimes>,
    /// The A-buffer's stages (projection, rasterisation and compositing), when drawn.
    pub abuffer: Option<crate::raster::FrameTimes>,
    /// The painter's face-id picture and the comparison, in the diff mode.
    pub diff: Option<Duration>,
    /// Fragments in this eye's back-to-front order (after culling).
    pub fragments_in_order: usize,
    /// Fragments the painter drew (fewer when stepping through).
    pub fragments_drawn: usize,
    /// Drawn front to back: what the walk skipped and the pixels it wrote.
    pub culling: Option<crate::raster::CullingStats>,
    /// In the diff mode: interior pixels compared, and those that differ.
    pub interior: Option<(usize, usize)>,
    /// In the diff mode: all differing pixels, edges included.
    pub differing: Option<usize>,
    /// Turning the canvas into the image egui shows.
    pub convert: Duration,
}

/// A finished picture.
pub struct Picture {
    /// The pixels, one per physical pixel of the picture's panel.
    pub image: ColorImage,
    /// What it cost and found.
    pub figures: FrameFigures,
    /// Where the step-through stopped, when stepping.
    pub step: Option<StepInfo>,
}

/// The outline colour of the step-through's current fragment.
const STEP_OUTLINE: [u8; 3] = [255, 0, 200];

/// The depth precision of the z-buffer the diff mode checks opaque scenes against.
const DIFF_PRECISION: DepthPrecision = DepthPrecision::F64;

/// The methods the pictures are drawn with, their buffers kept from frame to frame: the
/// painter (on the core's path, cut short for the step-through), the z-buffer reference,
/// and for the diff mode the BSP method under check (the lab's one evaluation path).
pub struct PictureMaker {
    painter: Painter,
    zbuffer: Renderer,
    abuffer: Renderer,
    /// The BSP method the diff mode checks, with the tree it was made for.
    checked: Option<(Arc<BspTree>, Renderer)>,
    background: [u8; 3],
}

impl Default for PictureMaker {
    fn default() -> Self {
        Self {
            painter: Painter::new(),
            zbuffer: Renderer::zbuffer(DepthPrecision::F64),
            abuffer: Renderer::abuffer(),
            checked: None,
            background: [255, 255, 255],
        }
    }
}

/// Where the painter's order comes from.
#[derive(Clone, Copy)]
pub enum Source<'a> {
    /// A static scene's tree.
    Tree(&'a Arc<BspTree>),
    /// An animated scene's frame: the posed objects merged into the static tree.
    Moving(&'a Arc<MovingFrame>),
}

impl Source<'_> {
    fn order(&self) -> &dyn OrderSource {
        match self {
            Source::Tree(tree) => tree.as_ref(),
            Source::Moving(frame) => frame.as_ref(),
        }
    }
}

/// One picture to make: what, from where, how.
#[derive(Clone, Copy)]
struct Shot<'a> {
    source: Source<'a>,
    scene: &'a Scene,
    camera: Camera,
    settings: DrawSettings,
}

impl PictureMaker {
    /// Draws one frame of `scene` in the order of `source` for `camera` (whose size is the
    /// picture's).
    pub fn make(
        &mut self,
        source: Source<'_>,
        scene: &Scene,
        camera: &Camera,
        settings: &DrawSettings,
    ) -> Picture {
        let shot = Shot {
            source,
            scene,
            camera: *camera,
            settings: *settings,
        };
        let mut figures = FrameFigures::default();
        match settings.mode {
            Mode::Painter => {
                let step = self.paint(&shot, &mut figures);
                finish(&[self.painter.canvas().pixmap()], figures, step)
            }
            Mode::ZBuffer | Mode::ABuffer => {
                let pixmap = self.reference_picture(&shot, settings.mode, &mut figures);
                finish(&[&pixmap], figures, None)
            }
            Mode::Diff => self.diff(&shot, figures),
            Mode::Split => self.split(&shot, figures),
        }
    }

    /// The painter's picture in grey, where it differs from the z-buffer's in red.
    fn diff(&mut self, shot: &Shot<'_>, mut figures: FrameFigures) -> Picture {
        // The check is of the whole order with every face, as the z-buffer draws them.
        let whole = Shot {
            settings: DrawSettings {
                step: None,
                cull_back_faces: false,
                ..shot.settings
            },
            ..*shot
        };
        self.paint(&whole, &mut figures);
        let start = Instant::now();
        // Compared by face where all is opaque; by colour, hard-edged, where not.
        let options = PaintOptions {
            anti_alias: false,
            ..shot.settings.paint_options(self.background)
        };
        let reference = Reference::for_scene(shot.scene, &options, DIFF_PRECISION);
        let truth = Truth::with_options(reference, shot.scene, [shot.camera], &options);
        let times = truth.views().first().map(|v| v.times);
        match reference {
            Reference::ABuffer => figures.abuffer = times,
            _ => figures.zbuffer = times,
        }
        // A moving frame changes every update: its renderer is made for this check only,
        // so that the frame is not shared when it is next updated.
        let mut frame_check;
        let checked = match (&mut self.checked, shot.source) {
            (_, Source::Moving(frame)) => {
                let method = Method::Moving(frame.moving_scene().heuristic());
                let source = Arc::clone(frame) as Arc<dyn OrderSource + Send + Sync>;
                frame_check = Renderer::painter(method, source);
                &mut frame_check
            }
            (Some((checked_tree, renderer)), Source::Tree(tree))
                if Arc::ptr_eq(checked_tree, tree) =>
            {
                renderer
            }
            (slot, Source::Tree(tree)) => {
                let renderer = Renderer::bsp(Arc::clone(tree));
                &mut slot.insert((Arc::clone(tree), renderer)).1
            }
        };
        let evaluation = evaluate(checked, shot.scene, &truth, Timing::NONE, |_| {});
        let Some(view) = evaluation.views.first() else {
            return finish(&[self.painter.canvas().pixmap()], figures, None);
        };
        let comparison = &view.comparison;
        let marked = comparison.diff_image(self.painter.canvas().pixmap());
        figures.diff = Some(start.elapsed());
        figures.interior = Some((comparison.interior, comparison.interior_differing));
        figures.differing = Some(comparison.differing);
        finish(&[&marked], figures, None)
    }

    /// The painter on the left half, the z-buffer on the right.
    fn split(&mut self, shot: &Shot<'_>, mut figures: FrameFigures) -> Picture {
        let camera = shot.camera;
        let (width, height) = (camera.width(), camera.height());
        let left_width = (width / 2).max(1);
        let right_width = (width - left_width).max(1);
        let half = |w: u32| Shot {
            camera: camera.resized((w, height)).unwrap_or(camera),
            ..*shot
        };
        let options = shot.settings.paint_options(self.background);
        let mode = if options.is_translucent(shot.scene) {
            Mode::ABuffer
        } else {
            Mode::ZBuffer
        };
        let reference = self.reference_picture(&half(right_width), mode, &mut figures);
        let step = self.paint(&half(left_width), &mut figures);
        finish(&[self.painter.canvas().pixmap(), &reference], figures, step)
    }

    /// The painter's picture, drawn up to the step limit, its last fragment outlined.
    fn paint(&mut self, shot: &Shot<'_>, figures: &mut FrameFigures) -> Option<StepInfo> {
        let (scene, camera, settings) = (shot.scene, &shot.camera, shot.settings);
        let options = settings.paint_options(self.background);
        let Some(k) = settings.step else {
            self.painter
                .paint(shot.source.order(), scene, camera, &options);
            figures.painter = Some(self.painter.times());
            figures.culling = self.painter.culling();
            figures.fragments_drawn = self.painter.ordered();
            // A walk that skipped hidden subtrees handed over fewer fragments than the
            // order holds; the step-through counts in the whole order.
            figures.fragments_in_order = match (shot.source, figures.culling) {
                (Source::Tree(tree), Some(_)) => whole_order_length(tree, camera, &settings),
                _ => self.painter.ordered(),
            };
            return None;
        };
        let tree = match shot.source {
            Source::Tree(tree) => tree,
            Source::Moving(frame) => {
                self.step_through_frame(frame, shot, k, figures);
                return None;
            }
        };
        // Stepping: the first k of the whole order, the k-th outlined.
        let in_order = || {
            tree.traverse(camera.viewpoint(), Order::BackToFront)
                .cull_back_faces(settings.cull_back_faces)
        };
        let total = whole_order_length(tree, camera, &settings);
        let drawn = k.min(total);
        let first = FirstOf {
            source: tree.as_ref(),
            count: drawn,
        };
        self.painter.paint(&first, scene, camera, &options);
        figures.painter = Some(self.painter.times());
        figures.fragments_in_order = total;
        figures.fragments_drawn = drawn;
        let last = drawn.checked_sub(1)?;
        let (node, polygon) = in_order().nth(last)?;
        self.outline(polygon, camera);
        Some(step_info(tree, camera, last, (node, polygon)))
    }

    /// The step-through on a moving frame: the first `k` of its order, the `k`-th
    /// outlined (a frame's nodes are not the tree's, so there is no node to report).
    fn step_through_frame(
        &mut self,
        frame: &MovingFrame,
        shot: &Shot<'_>,
        k: usize,
        figures: &mut FrameFigures,
    ) {
        let options = shot.settings.paint_options(self.background);
        let mut order = Vec::new();
        let viewpoint = shot.camera.viewpoint();
        frame.back_to_front(viewpoint, shot.settings.cull_back_faces, &mut order);
        let drawn = k.min(order.len());
        let first = FirstOf {
            source: frame,
            count: drawn,
        };
        self.painter
            .paint(&first, shot.scene, &shot.camera, &options);
        figures.painter = Some(self.painter.times());
        figures.fragments_in_order = order.len();
        figures.fragments_drawn = drawn;
        if let Some(last) = drawn.checked_sub(1) {
            self.outline(order[last], &shot.camera);
        }
    }

    fn outline(&mut self, polygon: PolygonRef<'_>, camera: &Camera) {
        let mut frame = ProjectedFrame::new();
        if Projector::new(camera).project(polygon, STEP_OUTLINE, 255, &mut frame)
            && let Some(projected) = frame.polygons().first()
        {
            self.painter
                .canvas_mut()
                .outline(frame.vertices(projected), STEP_OUTLINE, 2.5);
        }
    }

    /// The z-buffer's picture (`mode` [`Mode::ZBuffer`]) or the A-buffer's.
    fn reference_picture(
        &mut self,
        shot: &Shot<'_>,
        mode: Mode,
        figures: &mut FrameFigures,
    ) -> Pixmap {
        let options = PaintOptions {
            anti_alias: false,
            ..shot.settings.paint_options(self.background)
        };
        let (renderer, slot) = match mode {
            Mode::ABuffer => (&mut self.abuffer, &mut figures.abuffer),
            _ => (&mut self.zbuffer, &mut figures.zbuffer),
        };
        let pixmap = renderer.draw(shot.scene, &shot.camera, &options);
        *slot = Some(renderer.times());
        pixmap
    }
}

fn step_info(
    tree: &BspTree,
    camera: &Camera,
    last: usize,
    (node, polygon): (NodeId, PolygonRef<'_>),
) -> StepInfo {
    let plane = *tree.node_plane(node);
    StepInfo {
        index: last + 1,
        face: polygon.face(),
        node,
        depth: tree.node(node).depth(),
        plane,
        eye_in_front: camera.viewpoint().in_front_of(&plane),
    }
}

/// The picture of `pixmaps` side by side, with the time the conversion took.
fn finish(pixmaps: &[&Pixmap], mut figures: FrameFigures, step: Option<StepInfo>) -> Picture {
    let start = Instant::now();
    let image = to_image(pixmaps);
    figures.convert = start.elapsed();
    Picture {
        image,
        figures,
        step,
    }
}

/// Pixmaps of the same height side by side, as one egui image.
fn to_image(pixmaps: &[&Pixmap]) -> ColorImage {
    let height = pixmaps.iter().map(|p| p.height()).max().unwrap_or(1) as usize;
    let width: usize = pixmaps.iter().map(|p| p.width() as usize).sum();
    if let [single] = pixmaps {
        // Opaque pixels: premultiplied and straight alpha are the same bytes.
        return ColorImage::from_rgba_premultiplied([width, height], single.data());
    }
    let mut rgba = vec![0u8; width * height * 4];
    let mut x0 = 0;
    for pixmap in pixmaps {
        let w = pixmap.width() as usize;
        for (y, row) in pixmap.data().chunks_exact(w * 4).enumerate() {
            let at = (y * width + x0) * 4;
            rgba[at..at + w * 4].copy_from_slice(row);
        }
        x0 += w;
    }
    ColorImage::from_rgba_premultiplied([width, height], &rgba)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_to_back_shows_the_same_picture_with_what_it_skipped() {
        let scene = crate::scene::load("teapot", &Default::default()).expect("teapot");
        let tree = Arc::new(
            BspTree::build_scene(&scene, &crate::BuildOptions::for_scene(&scene)).expect("tree"),
        );
        let camera = crate::CameraSettings {
            size: Some((160, 120)),
            ..Default::default()
        }
        .resolve(scene.bounds())
        .expect("camera");
        let mut maker = PictureMaker::default();
        let mut make = |front_to_back: bool, step: Option<usize>| {
            let settings = DrawSettings {
                anti_alias: false,
                front_to_back,
                step,
                ..DrawSettings::default()
            };
            maker.make(Source::Tree(&tree), &scene, &camera, &settings)
        };
        let (back, front) = (make(false, None), make(true, None));
        assert!(
            back.image.pixels == front.image.pixels,
            "the pictures differ"
        );
        assert!(back.figures.culling.is_none());
        let culling = front.figures.culling.expect("drawn front to back");
        assert!(culling.drawn > 0 && culling.pixel_writes == culling.covered_pixels);
        // A step-through is a prefix of the back-to-front order.
        assert!(make(true, Some(10)).figures.culling.is_none());
    }
}
