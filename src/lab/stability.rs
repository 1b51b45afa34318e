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

use super::baselines::SortKey;
use super::check::{Reference, Timing, Truth, ViewKind, check_views, evaluate};
use super::experiment::ExperimentError;
use super::method::{Method, Renderer};
use crate::bsp::{BspTree, BuildOptions, Heuristic};
use crate::camera::{Camera, CameraSettings};
use crate::raster::{DepthPrecision, PaintOptions};
use crate::scene::{Opacity, Scene, SceneOptions};

/// The z-buffer with 64-bit depth: the reference wherever a depth test is one.
const ZBUFFER64: Reference = Reference::ZBuffer(DepthPrecision::F64);

/// Which cameras a case looks through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraPlan {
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
    /// The cameras.
    pub cameras: CameraPlan,
    /// The reference.
    pub reference: Reference,
    /// The methods.
    pub methods: Methods,
    /// Every material's opacity replaced by this one, for translucent cases.
    pub opacity: Option<Opacity>,
    /// What the case is about.
    pub about: &'static str,
}

/// The hard cases, in table order. `quick` leaves out the 100,000-level staircase (its
/// build alone takes seconds).
#[must_use]
pub fn cases(quick: bool) -> Vec<Case> {
    let case = |name, scene: &str, cameras, reference, about| Case {
        name,
        scene: scene.to_owned(),
        cameras,
        reference,
        methods: Methods::All,
        opacity: None,
        about,
    };
    // A translucent case: the methods that draw translucency, against the A-buffer (or
    // the coplanar rule composited) by colour.
    let glass = |name, scene: &str, cameras, reference, opacity: Option<f32>, about| Case {
        name,
        scene: scene.to_owned(),
        cameras,
        reference,
        methods: Methods::Only(Method::translucent_catalogue()),
        opacity: opacity.and_then(Opacity::new),
        about,
    };
    use Reference::CoplanarRule;
    let mut cases = vec![
        case(
            "cyclic-3",
            "cyclic",
            CameraPlan::Check(10),
            ZBUFFER64,
            "three bars overlapping in a cycle",
        ),
        case(
            "cyclic-7",
            "cyclic:7",
            CameraPlan::Check(10),
            ZBUFFER64,
            "seven bars overlapping in a cycle",
        ),
        case(
            "pierce-12",
            "pierce:12",
            CameraPlan::Check(10),
            ZBUFFER64,
            "twelve quads piercing each other",
        ),
        Case {
            methods: Methods::Only(vec![
                Method::Moving(Heuristic::default()),
                Method::CentrePlacement(Heuristic::default()),
                Method::Bsp(Heuristic::default()),
                Method::DepthSort(SortKey::Centroid),
                Method::ZBuffer(DepthPrecision::F32),
            ]),
            ..case(
                "straddle",
                "straddle",
                CameraPlan::Check(10),
                ZBUFFER64,
                "moving bars straddling a wall and each other: placed by their centres, they \
                 misorder",
            )
        },
        case(
            "coplanar",
            "coplanar:6",
            CameraPlan::Check(10),
            CoplanarRule,
            "six overlapping quads in one plane",
        ),
        case(
            "slivers",
            "slivers:300",
            CameraPlan::Check(10),
            ZBUFFER64,
            "300 needles, 1e-5 to 1e-2 wide",
        ),
        case(
            "near-coplanar-1e-3",
            "near-coplanar:3",
            CameraPlan::Check(10),
            ZBUFFER64,
            "quads crossing at 1e-3 rad",
        ),
        case(
            "near-coplanar-1e-6",
            "near-coplanar:6",
            CameraPlan::Check(10),
            CoplanarRule,
            "quads crossing at 1e-6 rad: within tolerance",
        ),
        case(
            "near-coplanar-1e-9",
            "near-coplanar:9",
            CameraPlan::Check(10),
            CoplanarRule,
            "quads crossing at 1e-9 rad: within tolerance",
        ),
        case(
            "offset-1e6",
            "far:6",
            CameraPlan::Check(10),
            ZBUFFER64,
            "crossing rectangles 1e6 from the origin",
        ),
        case(
            "offset-1e9",
            "far:9",
            CameraPlan::Check(10),
            ZBUFFER64,
            "crossing rectangles 1e9 from the origin",
        ),
        case(
            "depth-range",
            "depth-range",
            CameraPlan::DepthRange,
            ZBUFFER64,
            "near 1e-3, far 1e6",
        ),
        case(
            "eye-on-plane",
            "crossing",
            CameraPlan::OnRootPlanes(6),
            ZBUFFER64,
            "the eye exactly on splitting planes",
        ),
        case(
            "eye-inside",
            "sphere:3",
            CameraPlan::FromCentre(6),
            ZBUFFER64,
            "the eye inside a closed mesh",
        ),
        case(
            "near-crossing",
            "teapot",
            CameraPlan::Kind(ViewKind::NearCrossing, 6),
            ZBUFFER64,
            "polygons crossing the near plane",
        ),
        case(
            "soup",
            "soup:300",
            CameraPlan::Check(10),
            ZBUFFER64,
            "300 random triangles piercing each other",
        ),
        glass(
            "glass-pierce",
            "glass",
            CameraPlan::Check(10),
            Reference::ABuffer,
            Some(0.5),
            "three translucent quads piercing each other, over an opaque wall",
        ),
        glass(
            "glass-cyclic",
            "glass-cyclic",
            CameraPlan::Check(10),
            Reference::ABuffer,
            Some(0.5),
            "three translucent bars overlapping in a cycle, over an opaque floor",
        ),
        glass(
            "glass-coplanar",
            "coplanar:6",
            CameraPlan::Check(10),
            Reference::CoplanarRule,
            Some(0.5),
            "six overlapping translucent quads in one plane",
        ),
        glass(
            "glass-near-coplanar",
            "near-coplanar:6",
            CameraPlan::Check(10),
            Reference::CoplanarRule,
            Some(0.5),
            "translucent quads crossing at 1e-6 rad: within tolerance",
        ),
        glass(
            "glass-inside",
            "sphere:3",
            CameraPlan::FromCentre(6),
            Reference::ABuffer,
            Some(0.5),
            "inside a closed translucent mesh",
        ),
        glass(
            "teapot-in-glass",
            "teapot-in-glass",
            CameraPlan::Check(10),
            Reference::ABuffer,
            None,
            "the opaque teapot in a translucent box",
        ),
    ];
    if !quick {
        cases.push(Case {
            name: "staircase-100k",
            scene: "staircase:50000".into(),
            cameras: CameraPlan::Kind(ViewKind::Orbit, 2),
            reference: ZBUFFER64,
            methods: Methods::Only(vec![
                Method::Bsp(Heuristic::First),
                Method::DepthSort(SortKey::Centroid),
                Method::ZBuffer(DepthPrecision::F32),
            ]),
            opacity: None,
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
    /// For colour comparisons (translucent cases), the largest channel error on an
    /// interior pixel, in 1/255 steps.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_error: Option<u8>,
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
    let animated =
        crate::scene::load_animated(&case.scene, &SceneOptions::default()).transpose()?;
    let colours = PaintOptions {
        opacity: case.opacity,
        ..Reference::COLOUR_OPTIONS
    };
    let truth = Truth::with_options(case.reference, &scene, cameras(case, &scene)?, &colours);
    let timing = Timing {
        frames: 1,
        options: PaintOptions {
            opacity: case.opacity,
            ..PaintOptions::HARD_EDGES
        },
    };
    let methods = match &case.methods {
        Methods::All => Method::catalogue(),
        Methods::Only(list) => list.clone(),
    };
    let mut rows = Vec::with_capacity(methods.len());
    for method in methods {
        let start = Instant::now();
        let options = BuildOptions::for_scene(&scene);
        let mut renderer = match &animated {
            Some(animated) => Renderer::for_animated(method, animated, 0.0, &options)?,
            None => Renderer::new(method, &scene, &options)?,
        };
        let build = start.elapsed();
        let evaluation = evaluate(&mut renderer, &scene, &truth, timing, |_| {});
        let tree = renderer.tree();
        let row = StabilityRow {
            case: case.name.to_owned(),
            method: method.to_string(),
            reference: case.reference,
            worst_interior: evaluation.worst_interior(),
            worst_total: evaluation.worst_total(),
            max_error: evaluation.max_error(),
            fragments: match (tree, renderer.update_stats()) {
                (Some(tree), _) => tree.fragments().len(),
                (None, Some(update)) => update.fragments,
                (None, None) => scene.polygons().len(),
            },
            max_depth: tree.map(|t| t.stats().max_depth),
            build_ms: tree.map(|_| ms(build)),
            frame_ms: ms(evaluation.median_frame_time()),
            verdict: verdict(method, case.reference, evaluation.worst_interior()),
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
        (Method::ZBuffer(p), Reference::ZBuffer(q)) if p == q => "reference".into(),
        (Method::ABuffer, Reference::ABuffer) => "reference".into(),
        _ if worst == 0.0 => "right".into(),
        (Method::Bsp(_) | Method::Moving(_), _) => format!("WRONG {percent}"),
        (Method::CentrePlacement(_), _) => format!("misplaced {percent}"),
        (Method::ZBuffer(_), Reference::CoplanarRule) => format!("z-fights {percent}"),
        (Method::ZBuffer(_), Reference::ZBuffer(_)) => format!("depth precision {percent}"),
        (Method::ZBuffer(_), Reference::ABuffer) => format!("one surface per pixel {percent}"),
        _ => format!("fails {percent}"),
    }
}

/// The case's cameras.
fn cameras(case: &Case, scene: &Scene) -> Result<Vec<Camera>, ExperimentError> {
    const SIZE: (u32, u32) = (320, 240);
    let bounds = scene.bounds();
    let centre = bounds.center();
    Ok(match case.cameras {
        CameraPlan::Check(n) => check_views(scene, &[], n, SIZE)
            .into_iter()
            .map(|v| v.camera)
            .collect(),
        CameraPlan::Kind(kind, n) => check_views(scene, &[], n * 5, SIZE)
            .into_iter()
            .filter(|v| v.kind == kind)
            .take(n)
            .map(|v| v.camera)
            .collect(),
        CameraPlan::OnRootPlanes(n) => {
            let tree = BspTree::build_scene(scene, &BuildOptions::for_scene(scene))?;
            tree.node_planes()
                .take(n)
                .filter_map(|plane| {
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
        CameraPlan::FromCentre(n) => (0..n)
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
        CameraPlan::DepthRange => {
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

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}
