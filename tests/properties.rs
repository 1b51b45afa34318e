//! Property tests on random polygon soups, eyes and tolerances: the tree validator holds,
//! area is conserved, the drawing order agrees with the pairwise occlusion oracle, and
//! nothing panics. Failures that proptest shrinks are kept below as regression tests,
//! named after what they caught.

mod common;

use bspaint::geom::{Aabb, FaceId, MaterialId, Plane, Polygon, Split, Tolerance};
use bspaint::scene::SceneBuilder;
use bspaint::{
    BspTree, BuildOptions, CameraSettings, Heuristic, PaintOptions, Scene, SceneOptions,
};
use common::first_violation_in_tree;
use glam::DVec3;
use proptest::prelude::*;

fn point() -> impl Strategy<Value = DVec3> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn triangles(max: usize) -> impl Strategy<Value = Vec<[DVec3; 3]>> {
    prop::collection::vec([point(), point(), point()], 1..max)
}

fn heuristic() -> impl Strategy<Value = Heuristic> {
    let all = Heuristic::catalogue();
    (0..all.len()).prop_map(move |i| all[i])
}

/// A scene from the triangles with a tolerance `10^exponent` of its diagonal, or `None`
/// if every triangle is degenerate at that tolerance.
fn soup(triangles: &[[DVec3; 3]], exponent: f64) -> Option<Scene> {
    let bounds = Aabb::from_points(triangles.iter().flatten().copied())?;
    let tolerance = Tolerance::try_relative(&bounds, 10f64.powf(exponent))?;
    let mut b = SceneBuilder::new("soup");
    let m = b.material("m", [0.5, 0.5, 0.5]);
    for t in triangles {
        b.face(t.to_vec(), m);
    }
    b.finish(&SceneOptions {
        tolerance: Some(tolerance),
    })
    .ok()
}

fn check_order(
    scene: &Scene,
    heuristic: Heuristic,
    seed: u64,
    eye: DVec3,
) -> Result<(), TestCaseError> {
    let options = BuildOptions {
        seed,
        ..BuildOptions::for_scene(scene).with_heuristic(heuristic)
    };
    let tree = BspTree::build_scene(scene, &options).unwrap();
    prop_assert_eq!(tree.validate(), Ok(()));
    prop_assert_eq!(tree.validate_coverage(scene.polygons()), Ok(()));
    prop_assert_eq!(tree.back_to_front(eye).count(), tree.fragments().len());
    // Sample strictly inside the fragments, by more than the tolerance.
    let margin = 2.0 * scene.tolerance().get();
    let violation = first_violation_in_tree(&tree, eye, margin);
    prop_assert!(
        violation.is_none(),
        "{:?} with {} from {}",
        violation,
        heuristic,
        eye
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn trees_over_random_soups_are_valid_and_ordered_right(
        triangles in triangles(10),
        exponent in -9.0f64..-3.0,
        heuristic in heuristic(),
        seed in any::<u64>(),
        eye in (-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0).prop_map(|(x, y, z)| DVec3::new(x, y, z)),
    ) {
        if let Some(scene) = soup(&triangles, exponent) {
            check_order(&scene, heuristic, seed, eye)?;
        }
    }

    #[test]
    fn splits_conserve_area_and_keep_sides(
        triangle in [point(), point(), point()],
        normal in point(),
        through in point(),
        exponent in -9.0f64..-2.0,
    ) {
        let tolerance = Tolerance::new(10f64.powf(exponent)).unwrap();
        let (Ok(polygon), Some(plane)) = (
            Polygon::new(triangle.to_vec(), FaceId(0), MaterialId(0), tolerance),
            Plane::from_point_normal(through, normal),
        ) else {
            return Ok(());
        };
        if let Split::Spanning { front, back } = polygon.split(&plane, tolerance) {
            let total = front.area() + back.area();
            prop_assert!((total - polygon.area()).abs() <= 1e-12 * polygon.area().max(1.0));
            prop_assert!(front.vertices().iter().all(|&v| plane.signed_distance(v) >= -tolerance.get() * 1.000_001));
            prop_assert!(back.vertices().iter().all(|&v| plane.signed_distance(v) <= tolerance.get() * 1.000_001));
        }
    }

    #[test]
    fn painting_random_soups_from_anywhere_never_panics(
        triangles in triangles(16),
        eye in (-4.0f64..4.0, -4.0f64..4.0, -4.0f64..4.0).prop_map(|(x, y, z)| DVec3::new(x, y, z)),
        target in point(),
        anti_alias in any::<bool>(),
    ) {
        if let Some(scene) = soup(&triangles, -6.0) {
            let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene)).unwrap();
            let settings = CameraSettings { eye: Some(eye), target: Some(target), size: Some((48, 32)), ..CameraSettings::default() };
            if let Ok(camera) = settings.resolve(scene.bounds()) {
                let options = PaintOptions { anti_alias, ..PaintOptions::default() };
                let picture = bspaint::raster::paint_bsp(&tree, &scene, &camera, &options);
                prop_assert_eq!((picture.width(), picture.height()), (48, 32));
                let c = bspaint::check::compare_bsp(&tree, &scene, &camera, bspaint::raster::DepthPrecision::F64);
                prop_assert_eq!(c.interior_differing, 0);
            }
        }
    }

    #[test]
    fn any_obj_text_loads_or_fails_cleanly(lines in prop::collection::vec(obj_line(), 0..40)) {
        let text = lines.join("\n");
        let _ = bspaint::scene::load_obj_str(&text, "random.obj", None, &SceneOptions::default());
    }
}

proptest! {
    // Rollouts only run in nodes of more than 16 polygons: these soups have more, and
    // cross so much that every level splits something.
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn pilot_trees_are_valid_ordered_and_never_larger_than_weighted_ones(
        triangles in prop::collection::vec([point(), point(), point()], 17..36),
        weight in 0.0f64..20.0,
        eye in (-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0).prop_map(|(x, y, z)| DVec3::new(x, y, z)),
    ) {
        if let Some(scene) = soup(&triangles, -6.0) {
            check_order(&scene, Heuristic::Pilot { weight }, 0, eye)?;
            let fragments = |heuristic| {
                let options = BuildOptions::for_scene(&scene).with_heuristic(heuristic);
                BspTree::build_scene(&scene, &options).unwrap().fragments().len()
            };
            let (pilot, weighted) = (
                fragments(Heuristic::Pilot { weight }),
                fragments(Heuristic::Weighted { weight }),
            );
            prop_assert!(pilot <= weighted, "pilot:{} {} > weighted {}", weight, pilot, weighted);
        }
    }
}

/// A line of OBJ-like text: keywords, indices (also bad ones) and numbers (also bad ones).
fn obj_line() -> impl Strategy<Value = String> {
    let number = prop_oneof![
        (-10.0f64..10.0).prop_map(|v| v.to_string()),
        Just("nan".to_owned()),
        Just("-inf".to_owned()),
        Just("1e309".to_owned()),
        Just("x".to_owned()),
    ];
    let index = prop_oneof![
        (-6i64..8).prop_map(|i| i.to_string()),
        (1i64..5, 1i64..5).prop_map(|(a, b)| format!("{a}/{b}")),
        (1i64..5).prop_map(|a| format!("{a}//1")),
        Just("/".to_owned()),
        Just("1/2/3/4".to_owned()),
    ];
    prop_oneof![
        prop::collection::vec(number.clone(), 0..5).prop_map(|n| format!("v {}", n.join(" "))),
        prop::collection::vec(number.clone(), 0..4).prop_map(|n| format!("vt {}", n.join(" "))),
        prop::collection::vec(number, 0..4).prop_map(|n| format!("vn {}", n.join(" "))),
        prop::collection::vec(index.clone(), 0..7).prop_map(|i| format!("f {}", i.join(" "))),
        prop::collection::vec(index, 0..4).prop_map(|i| format!("l {}", i.join(" "))),
        Just("g group".to_owned()),
        Just("o".to_owned()),
        Just("usemtl nothing".to_owned()),
        Just("mtllib none.mtl".to_owned()),
        Just("# comment".to_owned()),
        "[ -~]{0,20}".prop_map(|s| s),
    ]
}

/// Caught by the property test (shrunk): with a tolerance of a thousandth of the scene, a
/// split triangle keeps a vertex 0.0005 in front of the splitting plane (within the
/// 0.0026 tolerance, so "on" it), and that sliver can hide a strip of the splitter along
/// the cut from an eye at the origin. The plain oracle calls this a wrong order; the tree's
/// guarantee (everything but what the tolerance allows) holds.
#[test]
fn regression_a_split_vertex_within_tolerance_leaves_a_sliver_the_guarantee_excuses() {
    let v = DVec3::new;
    let triangles = [
        [
            v(0.5679698007363636, -0.5074458561768385, 0.6971284551706003),
            v(0.05541789687731983, 0.6449979650358424, 0.2850129769819072),
            v(0.1767575125524687, -0.7858989273677038, -0.7786560166697207),
        ],
        [
            v(-0.5014957908680638, 0.0, -0.994843770972451),
            v(0.42057685009837914, 0.10809022999118628, 0.8167317250830886),
            v(
                0.3954428797599098,
                -0.8530999655386581,
                -0.17551036403728704,
            ),
        ],
    ];
    let scene = soup(&triangles, -3.0).unwrap();
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene)).unwrap();
    tree.assert_well_formed();
    let margin = 2.0 * scene.tolerance().get();
    let order: Vec<&Polygon> = tree.back_to_front(DVec3::ZERO).collect();
    assert!(common::first_order_violation(&order, DVec3::ZERO, margin).is_some());
    assert_eq!(first_violation_in_tree(&tree, DVec3::ZERO, margin), None);
}

/// Caught by the property test (shrunk): four triangles under a tolerance of about 5e-4
/// of the scene, seen from (0, 0, -2.01): the same kind of sliver, at a grazing angle, so
/// that along the line of sight it spans more than the tolerance. Excused by the plane
/// test, not by any distance along the ray.
#[test]
fn regression_a_grazing_sliver_is_excused_by_its_distance_to_the_plane() {
    let v = DVec3::new;
    let triangles = [
        [
            v(-0.6561408249266705, 0.5462900032575985, -0.8996353366309292),
            v(
                -0.9670022083407809,
                -0.09132480802323528,
                0.6164958655919667,
            ),
            v(
                0.8627717046901174,
                -0.25161692380616935,
                -0.22990890661241806,
            ),
        ],
        [
            v(0.4130795374264287, 0.5722316953938469, -0.34039336531554004),
            v(
                -0.17055293502007687,
                0.22991213128767182,
                0.9398729900420973,
            ),
            v(
                -0.22971958978666301,
                -0.14018291847017247,
                -0.9676712883677541,
            ),
        ],
        [
            v(-0.6603007295524934, 0.4848630028801909, 0.35648461685396543),
            v(0.0, -0.7585188237004301, -0.47295925940379313),
            v(
                0.15190305883229294,
                -0.34786553077727805,
                -0.29982191430985655,
            ),
        ],
        [
            v(0.3553251780279998, -0.14670971949770087, 0.8862166874590749),
            v(0.6531582576318167, -0.789861960305888, 0.0),
            v(
                -0.36842614229991233,
                0.04544303803126747,
                -0.20115135193248374,
            ),
        ],
    ];
    let scene = soup(&triangles, -3.3230491786953222).unwrap();
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene)).unwrap();
    tree.assert_well_formed();
    let eye = v(0.0, 0.0, -2.010992548389834);
    assert_eq!(
        first_violation_in_tree(&tree, eye, 2.0 * scene.tolerance().get()),
        None
    );
}
