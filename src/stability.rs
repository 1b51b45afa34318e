//! Where each hidden-surface method breaks: hard cases against every method.
//!
//! Each [`Case`] pairs a scene with the views that stress it and a reference that is
//! valid there. Mostly that is the z-buffer with 64-bit depth. Where no z-buffer is a
//! valid reference, because the polygons overlap in one plane (or lie within the
//! tolerance of one), correctness is the BSP painter's documented order for coplanar
//! polygons instead ([`Reference::CoplanarRule`]): polygons facing away from the eye
//! first, then those facing it, and within each group the later polygon (in input order)
//! on top.

use std::time::{Duration, Instant};

use glam::DVec3;
use serde::Serialize;

use crate::bsp::{BspTree, BuildOptions, Heuristic};
use crate::camera::{Camera, CameraSettings};
use crate::check::{Comparison, ViewKind, check_views};
use crate::depth_sort::SortKey;
use crate::experiment::ExperimentError;
use crate::geom::Classification;
use crate::method::{Method, Renderer};
use crate::raster::{
    DepthPrecision, IdImage, PaintOptions, ProjectedFrame, ReferenceRenderer, Shading, ZBuffer,
    project_fragments,
};
use crate::scene::{Scene, SceneOptions};

/// What a case's pictures are checked against.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reference {
    /// The z-buffer with 64-bit depth.
    ZBuffer64,
    /// The BSP painter's documented order for coplanar polygons, drawn by a 64-bit
    /// z-buffer in that order with ties going to the later polygon.
    CoplanarRule,
}

/// Which cameras a case looks through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Views {
    /// The first `n` deterministic check views ([`check_views`]).
    Check(usize),
    /// Only the check views of one kind, `n` of them.
    Kind(ViewKind, usize),
    /// Eyes exactly on splitting planes of the default tree, looking across the scene.
    OnRootPlanes(usize),
    /// Eyes at the centre of the scene, looking in `n` directions.
    FromCentre(usize),
    /// One camera: the eye at the origin looking down -z, near 1e-3 and far 1e6.
    DepthRange,
}

/// Which methods a case runs.
#[derive(Clone, Debug, PartialEq)]
pub enum Methods {
    /// Every method of [`Method::catalogue`].
    All,
    /// Only these.
    Only(Vec<Method>),
}

/// One hard case.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// A short name for tables.
    pub name: &'static str,
    /// The scene (built-in or generated name).
    pub scene: String,
    /// The views.
    pub views: Views,
    /// The reference.
    pub reference: Reference,
    /// The methods.
    pub methods: Methods,
    /// What the case is about.
    pub about: &'static str,
}

/// The hard cases, in table order. `quick` leaves out the 100,000-level staircase (its
/// build alone takes seconds).
#[must_use]
pub fn cases(quick: bool) -> Vec<Case> {
    let case = |name, scene: &str, views, reference, about| Case {
        name,
        scene: scene.to_owned(),
        views,
        reference,
        methods: Methods::All,
        about,
    };
    use Reference::{CoplanarRule, ZBuffer64};
    let mut cases = vec![
        case(
            "cyclic-3",
            "cyclic",
            Views::Check(10),
            ZBuffer64,
            "three bars overlapping in a cycle",
        ),
        case(
            "cyclic-7",
            "cyclic:7",
            Views::Check(10),
            ZBuffer64,
            "seven bars overlapping in a cycle",
        ),
        case(
            "pierce-12",
            "pierce:12",
            Views::Check(10),
            ZBuffer64,
            "twelve quads piercing each other",
        ),
        case(
            "coplanar",
            "coplanar:6",
            Views::Check(10),
            CoplanarRule,
            "six overlapping quads in one plane",
        ),
        case(
            "slivers",
            "slivers:300",
            Views::Check(10),
            ZBuffer64,
            "300 needles, 1e-5 to 1e-2 wide",
        ),
        case(
            "near-coplanar-1e-3",
            "near-coplanar:3",
            Views::Check(10),
            ZBuffer64,
            "quads crossing at 1e-3 rad",
        ),
        case(
            "near-coplanar-1e-6",
            "near-coplanar:6",
            Views::Check(10),
            CoplanarRule,
            "quads crossing at 1e-6 rad: within tolerance",
        ),
        case(
            "near-coplanar-1e-9",
            "near-coplanar:9",
            Views::Check(10),
            CoplanarRule,
            "quads crossing at 1e-9 rad: within tolerance",
        ),
        case(
            "offset-1e6",
            "far:6",
            Views::Check(10),
            ZBuffer64,
            "crossing rectangles 1e6 from the origin",
        ),
        case(
            "offset-1e9",
            "far:9",
            Views::Check(10),
            ZBuffer64,
            "crossing rectangles 1e9 from the origin",
        ),
        case(
            "depth-range",
            "depth-range",
            Views::DepthRange,
            ZBuffer64,
            "near 1e-3, far 1e6",
        ),
        case(
            "eye-on-plane",
            "crossing",
            Views::OnRootPlanes(6),
            ZBuffer64,
            "the eye exactly on splitting planes",
        ),
        case(
            "eye-inside",
            "sphere:3",
            Views::FromCentre(6),
            ZBuffer64,
            "the eye inside a closed mesh",
        ),
        case(
            "near-crossing",
            "teapot",
            Views::Kind(ViewKind::NearCrossing, 6),
            ZBuffer64,
            "polygons crossing the near plane",
        ),
        case(
            "soup",
            "soup:300",
            Views::Check(10),
            ZBuffer64,
            "300 random triangles piercing each other",
        ),
    ];
    if !quick {
        cases.push(Case {
            name: "staircase-100k",
            scene: "staircase:50000".into(),
            views: Views::Kind(ViewKind::Orbit, 2),
            reference: ZBuffer64,
            methods: Methods::Only(vec![
                Method::Bsp(Heuristic::First),
                Method::DepthSort(SortKey::Centroid),
                Method::ZBuffer(DepthPrecision::F32),
            ]),
            about: "100,000 quads built in input order: a tree 100,000 levels deep",
        });
    }
    cases
}

/// One method on one case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StabilityRow {
    /// The case's name.
    pub case: String,
    /// The method.
    pub method: String,
    /// What the pictures were checked against.
    pub reference: Reference,
    /// The worst interior mismatch over the views.
    pub worst_interior: f64,
    /// The worst share of all pixels that differ.
    pub worst_total: f64,
    /// Fragments drawn (for the BSP painter, the tree's; else the scene's polygons).
    pub fragments: usize,
    /// The tree's depth, for the BSP painter.
    pub max_depth: Option<u32>,
    /// Build time in milliseconds, for the BSP painter.
    pub build_ms: Option<f64>,
    /// The median frame time over the views, milliseconds.
    pub frame_ms: f64,
    /// What happened, in a word or two.
    pub verdict: String,
}

/// Runs every method of a case; `progress` is called after each method.
pub fn run_case(
    case: &Case,
    mut progress: impl FnMut(&StabilityRow),
) -> Result<Vec<StabilityRow>, ExperimentError> {
    let scene = crate::scene::load(&case.scene, &SceneOptions::default())?;
    let cameras = cameras(case, &scene)?;
    let truths: Vec<IdImage> = cameras
        .iter()
        .map(|c| reference(case.reference, &scene, c))
        .collect();
    let methods = match &case.methods {
        Methods::All => Method::catalogue(),
        Methods::Only(list) => list.clone(),
    };
    let mut rows = Vec::with_capacity(methods.len());
    for method in methods {
        let start = Instant::now();
        let mut renderer = Renderer::new(method, &scene, &BuildOptions::for_scene(&scene))?;
        let build = start.elapsed();
        let (mut worst_interior, mut worst_total, mut times) = (0.0f64, 0.0f64, Vec::new());
        for (camera, truth) in cameras.iter().zip(&truths) {
            let c = Comparison::new(&renderer.ids(&scene, camera), truth);
            worst_interior = worst_interior.max(c.interior_mismatch());
            worst_total = worst_total.max(c.total_mismatch());
            let hard = PaintOptions {
                anti_alias: false,
                ..PaintOptions::default()
            };
            times.push(renderer.time_frame(&scene, camera, &hard).total());
        }
        times.sort_unstable();
        let tree = renderer.tree();
        let row = StabilityRow {
            case: case.name.to_owned(),
            method: method.to_string(),
            reference: case.reference,
            worst_interior,
            worst_total,
            fragments: tree.map_or(scene.polygons().len(), |t| t.fragments().len()),
            max_depth: tree.map(|t| t.stats().max_depth),
            build_ms: tree.map(|_| ms(build)),
            frame_ms: times.get(times.len() / 2).map_or(0.0, |t| ms(*t)),
            verdict: verdict(method, case.reference, worst_interior),
        };
        progress(&row);
        rows.push(row);
    }
    Ok(rows)
}

/// A word on the outcome: right, or how it went wrong and why that is expected.
fn verdict(method: Method, reference: Reference, worst: f64) -> String {
    let percent = format!("{:.2}%", worst * 100.0);
    match (method, reference) {
        (Method::ZBuffer(DepthPrecision::F64), Reference::ZBuffer64) => "reference".into(),
        _ if worst == 0.0 => "right".into(),
        (Method::Bsp(_), _) => format!("WRONG {percent}"),
        (Method::ZBuffer(_), Reference::CoplanarRule) => format!("z-fights {percent}"),
        (Method::ZBuffer(_), Reference::ZBuffer64) => format!("depth precision {percent}"),
        _ => format!("fails {percent}"),
    }
}

/// The case's cameras.
fn cameras(case: &Case, scene: &Scene) -> Result<Vec<Camera>, ExperimentError> {
    const SIZE: (u32, u32) = (320, 240);
    let bounds = scene.bounds();
    let centre = bounds.center();
    Ok(match case.views {
        Views::Check(n) => check_views(scene, &[], n, SIZE)
            .into_iter()
            .map(|v| v.camera)
            .collect(),
        Views::Kind(kind, n) => check_views(scene, &[], n * 5, SIZE)
            .into_iter()
            .filter(|v| v.kind == kind)
            .take(n)
            .map(|v| v.camera)
            .collect(),
        Views::OnRootPlanes(n) => {
            let tree = BspTree::build_scene(scene, &BuildOptions::for_scene(scene))?;
            tree.nodes()
                .iter()
                .take(n)
                .filter_map(|node| {
                    let plane = node.plane();
                    // A point well off the scene, projected onto the plane.
                    let away = centre + (bounds.max() - bounds.min()) * 0.8;
                    let eye = away - plane.normal() * plane.signed_distance(away);
                    let settings = CameraSettings {
                        eye: Some(eye),
                        target: Some(centre),
                        size: Some(SIZE),
                        ..CameraSettings::default()
                    };
                    settings.resolve(bounds).ok()
                })
                .collect()
        }
        Views::FromCentre(n) => (0..n)
            .filter_map(|i| {
                let a = i as f64 * std::f64::consts::TAU / n as f64;
                let settings = CameraSettings {
                    eye: Some(centre),
                    target: Some(centre + DVec3::new(a.cos(), 0.3, a.sin())),
                    size: Some(SIZE),
                    fov_y_degrees: Some(70.0),
                    ..CameraSettings::default()
                };
                settings.resolve(bounds).ok()
            })
            .collect(),
        Views::DepthRange => {
            let c = Camera::new(
                DVec3::ZERO,
                DVec3::new(0.0, 0.0, -1.0),
                DVec3::Y,
                50.0,
                SIZE,
                1e-3,
                1e6,
            );
            c.into_iter().collect()
        }
    })
}

/// The reference face-id image for a camera.
fn reference(kind: Reference, scene: &Scene, camera: &Camera) -> IdImage {
    match kind {
        Reference::ZBuffer64 => ReferenceRenderer::new(DepthPrecision::F64)
            .render(scene, camera, Shading::FaceId)
            .ids()
            .clone(),
        Reference::CoplanarRule => coplanar_rule(scene, camera),
    }
}

/// The picture the BSP painter's coplanar rule defines. Polygons are grouped into classes
/// of polygons within the scene's tolerance of one plane (the test the build uses);
/// between classes the nearer wins, within a class polygons facing away from the eye come
/// before those facing it, and each group is in input order, the later on top.
#[must_use]
pub fn coplanar_rule(scene: &Scene, camera: &Camera) -> IdImage {
    let classes = coplanar_classes(scene);
    let eye = camera.eye();
    let mut frame = ProjectedFrame::new();
    let mut zbuffer = ZBuffer::new(camera.width(), camera.height(), DepthPrecision::F64);
    for (index, polygon) in scene.polygons().iter().enumerate() {
        frame.clear();
        project_fragments([polygon], scene, camera, Shading::FaceId, &mut frame);
        let facing_eye = u32::from(polygon.plane().signed_distance(eye) > 0.0);
        let rank = facing_eye << 31 | index as u32;
        for p in frame.polygons() {
            zbuffer.draw_ranked(frame.vertices(p), p.face, p.colour, classes[index], rank);
        }
    }
    zbuffer.ids().clone()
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

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

#[cfg(test)]
mod tests {
    use super::*;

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
