//! What a method's pictures are checked against, and the reference pictures of a set of
//! views, drawn once for every method compared with them.

use std::fmt;
use std::time::Instant;

use serde::{Serialize, Serializer};
use tiny_skia::Pixmap;

use crate::camera::Camera;
use crate::geom::{Classification, Polygon};
use crate::lab::method::Renderer;
use crate::raster::{
    ABuffer, DepthPrecision, FrameSink, FrameTimes, IdImage, PaintOptions, ProjectedFrame,
    RasterSink, Shading, ZBuffer, project_fragments,
};
use crate::scene::Scene;

/// The picture a method is checked against.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Reference {
    /// The z-buffer at this depth precision, drawn through the same path as any method
    /// (it is [`Method::ZBuffer`](crate::lab::method::Method::ZBuffer)).
    ZBuffer(DepthPrecision),
    /// The BSP painter's documented order for coplanar polygons ([`coplanar_rule`]):
    /// where polygons overlap in one plane (or lie within the tolerance of one), no depth
    /// test is a valid reference.
    CoplanarRule,
    /// The A-buffer ([`Method::ABuffer`](crate::lab::method::Method::ABuffer)): every
    /// fragment per pixel, sorted by depth and composited. The reference for translucent
    /// scenes, compared by colour.
    ABuffer,
}

impl Reference {
    /// The name tables and JSON use: `z-buffer32`, `z-buffer64`, `coplanar-rule`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Reference::ZBuffer(DepthPrecision::F32) => "z-buffer32",
            Reference::ZBuffer(DepthPrecision::F64) => "z-buffer64",
            Reference::CoplanarRule => "coplanar-rule",
            Reference::ABuffer => "a-buffer",
        }
    }

    /// Whether pictures of `scene` drawn with `options` are compared with this
    /// reference's by colour rather than by the face visible at each pixel: always for the
    /// A-buffer, and for the coplanar rule where anything is translucent.
    #[must_use]
    pub fn by_colour(self, scene: &Scene, options: &PaintOptions) -> bool {
        match self {
            Reference::ABuffer => true,
            Reference::CoplanarRule => options.is_translucent(scene),
            Reference::ZBuffer(_) => false,
        }
    }

    /// The reference a scene drawn with `options` is checked against: the A-buffer by
    /// colour where anything is translucent, else the z-buffer at `precision` by face.
    #[must_use]
    pub fn for_scene(scene: &Scene, options: &PaintOptions, precision: DepthPrecision) -> Self {
        if options.is_translucent(scene) {
            Reference::ABuffer
        } else {
            Reference::ZBuffer(precision)
        }
    }

    /// The options colour pictures are compared with by default: unlit (the material
    /// colours exactly), no anti-aliasing, on white.
    pub const COLOUR_OPTIONS: PaintOptions = PaintOptions {
        shading: Shading::Unlit,
        anti_alias: false,
        ..PaintOptions::DEFAULT
    };

    /// The reference's colour picture for one camera, drawn with `options`, and how long
    /// it took.
    #[must_use]
    pub fn picture(
        self,
        scene: &Scene,
        camera: &Camera,
        options: &PaintOptions,
    ) -> (Pixmap, FrameTimes) {
        let start = Instant::now();
        let mut renderer = match self {
            Reference::ZBuffer(precision) => Renderer::zbuffer(precision),
            Reference::ABuffer => Renderer::abuffer(),
            Reference::CoplanarRule => {
                let picture = coplanar_rule_picture(scene, camera, options);
                let times = FrameTimes {
                    fill: start.elapsed(),
                    ..FrameTimes::default()
                };
                return (picture, times);
            }
        };
        let picture = renderer.draw(scene, camera, options);
        (picture, renderer.times())
    }

    /// The reference's face-id image for one camera, and how long it took to draw.
    #[must_use]
    pub fn ids(self, scene: &Scene, camera: &Camera) -> (IdImage, FrameTimes) {
        match self {
            Reference::ZBuffer(precision) => {
                let mut renderer = Renderer::zbuffer(precision);
                let ids = renderer.ids(scene, camera);
                (ids, renderer.times())
            }
            Reference::ABuffer => {
                let mut renderer = Renderer::abuffer();
                let ids = renderer.ids(scene, camera);
                (ids, renderer.times())
            }
            Reference::CoplanarRule => {
                let start = Instant::now();
                let ids = coplanar_rule(scene, camera);
                let times = FrameTimes {
                    fill: start.elapsed(),
                    ..FrameTimes::default()
                };
                (ids, times)
            }
        }
    }
}

impl fmt::Display for Reference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Reference {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

/// A reference picture: the face at each pixel, or the colours.
#[derive(Clone, Debug)]
pub enum TruthPicture {
    /// The face visible at each pixel.
    Ids(IdImage),
    /// The colours, drawn with the truth's [options](Truth::options).
    Colours(Pixmap),
}

/// The reference's picture of one camera.
#[derive(Clone, Debug)]
pub struct TruthView {
    /// The camera.
    pub camera: Camera,
    /// What the reference shows.
    pub picture: TruthPicture,
    /// How long the reference took to draw it.
    pub times: FrameTimes,
}

/// The reference's pictures of a set of cameras, drawn once and compared with as many
/// methods as needed.
#[derive(Clone, Debug)]
pub struct Truth {
    reference: Reference,
    options: PaintOptions,
    views: Vec<TruthView>,
}

impl Truth {
    /// Draws the reference's picture of every camera (colours with
    /// [`Reference::COLOUR_OPTIONS`] where the reference compares by colour).
    pub fn new(
        reference: Reference,
        scene: &Scene,
        cameras: impl IntoIterator<Item = Camera>,
    ) -> Self {
        Self::with_options(reference, scene, cameras, &Reference::COLOUR_OPTIONS)
    }

    /// Draws the reference's picture of every camera, colour pictures with `options`.
    pub fn with_options(
        reference: Reference,
        scene: &Scene,
        cameras: impl IntoIterator<Item = Camera>,
        options: &PaintOptions,
    ) -> Self {
        let views = cameras
            .into_iter()
            .map(|camera| {
                let (picture, times) = if reference.by_colour(scene, options) {
                    let (pixmap, times) = reference.picture(scene, &camera, options);
                    (TruthPicture::Colours(pixmap), times)
                } else {
                    let (ids, times) = reference.ids(scene, &camera);
                    (TruthPicture::Ids(ids), times)
                };
                TruthView {
                    camera,
                    picture,
                    times,
                }
            })
            .collect();
        Self {
            reference,
            options: *options,
            views,
        }
    }

    /// The reference the pictures are of.
    #[must_use]
    pub fn reference(&self) -> Reference {
        self.reference
    }

    /// How colour pictures are drawn for the comparison (the reference's and the method's).
    #[must_use]
    pub fn options(&self) -> &PaintOptions {
        &self.options
    }

    /// The pictures, one per camera in the order given.
    #[must_use]
    pub fn views(&self) -> &[TruthView] {
        &self.views
    }
}

/// The picture the BSP painter's coplanar rule defines. Polygons are grouped into classes
/// of polygons within the scene's tolerance of one plane (the test the build uses);
/// between classes the nearer wins, within a class polygons facing away from the eye come
/// before those facing it, and each group is in input order, the later on top.
#[must_use]
pub fn coplanar_rule(scene: &Scene, camera: &Camera) -> IdImage {
    let classes = coplanar_classes(scene);
    let mut frame = ProjectedFrame::new();
    let face_ids = PaintOptions::face_ids();
    let mut zbuffer = ZBuffer::new(camera.width(), camera.height(), DepthPrecision::F64);
    for (index, polygon) in scene.polygons().iter().enumerate() {
        frame.clear();
        project_fragments([polygon], scene, camera, &face_ids, &mut frame);
        let rank = coplanar_rank(polygon, index, camera);
        for p in frame.polygons() {
            zbuffer.draw_ranked(frame.vertices(p), p.face, p.colour, classes[index], rank);
        }
    }
    zbuffer.ids().clone()
}

/// The colours the BSP painter's coplanar rule defines for translucent polygons: the
/// A-buffer, with the fragments of one class of coplanar polygons (as in
/// [`coplanar_rule`]) composited in the rule's order, facing away first, then facing the
/// eye, each in input order, where depth alone would leave them to rounding.
#[must_use]
pub fn coplanar_rule_picture(scene: &Scene, camera: &Camera, options: &PaintOptions) -> Pixmap {
    let options = options.effective();
    let classes = coplanar_classes(scene);
    let mut abuffer = ABuffer::new(camera.width(), camera.height());
    abuffer.begin((camera.width(), camera.height()), &options);
    let mut frame = ProjectedFrame::new();
    for (index, polygon) in scene.polygons().iter().enumerate() {
        frame.clear();
        project_fragments([polygon], scene, camera, &options, &mut frame);
        let rank = coplanar_rank(polygon, index, camera);
        for p in frame.polygons() {
            abuffer.draw_ranked(&frame, p, classes[index], rank);
        }
    }
    abuffer.end();
    abuffer.picture().into_owned()
}

/// A polygon's place in the coplanar rule: facing the eye above facing away, then the
/// later in input order above the earlier.
fn coplanar_rank(polygon: &Polygon, index: usize, camera: &Camera) -> u32 {
    let facing_eye = u32::from(camera.viewpoint().side(polygon.plane()) > 0.0);
    facing_eye << 31 | index as u32
}

/// Each polygon's class: the index of the first polygon whose plane it lies in (within
/// the scene's tolerance), as the build classifies a polygon against a splitter.
fn coplanar_classes(scene: &Scene) -> Vec<u32> {
    let tolerance = scene.tolerance();
    let polygons = scene.polygons();
    let mut leaders: Vec<usize> = Vec::new();
    let mut classes = Vec::with_capacity(polygons.len());
    for (i, p) in polygons.iter().enumerate() {
        let coplanar = |l: &usize| {
            matches!(
                p.classify(polygons[*l].plane(), tolerance),
                Classification::Coplanar(_)
            )
        };
        let class = match leaders.iter().find(|l| coplanar(l)) {
            Some(&l) => l,
            None => {
                leaders.push(i);
                i
            }
        };
        classes.push(class as u32);
    }
    classes
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::scene::SceneOptions;

    #[test]
    fn the_rule_puts_the_later_coplanar_polygon_on_top() {
        let scene = crate::scene::load("coplanar:3", &SceneOptions::default()).unwrap();
        let camera = Camera::new(
            DVec3::new(0.8, 0.6, 3.0),
            DVec3::new(0.8, 0.6, 0.0),
            DVec3::Y,
            60.0,
            (100, 100),
            0.1,
            10.0,
        )
        .unwrap();
        let ids = coplanar_rule(&scene, &camera);
        // The quads start at x = 0, 1/3, 2/3: where all three overlap, the last wins.
        let (p, _) = camera.project_point(DVec3::new(0.9, 0.6, 0.0)).unwrap();
        assert_eq!(ids.face(p.x as u32, p.y as u32).map(|f| f.0), Some(2));
    }
}
