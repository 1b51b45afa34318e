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
        ..SceneOptions::default()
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
    fn trees_over_soups_in_parts_apart_have_free_planes_and_are_ordered_right(
        parts in prop::collection::vec(triangles(6), 2..5),
        offsets in prop::collection::vec((0usize..3, 0.5f64..3.0), 4),
        heuristic in heuristic(),
        seed in any::<u64>(),
        eye in (-6.0f64..6.0, -6.0f64..6.0, -6.0f64..6.0).prop_map(|(x, y, z)| DVec3::new(x, y, z)),
    ) {
        // Each part a soup in a unit cube, moved along an axis past the last part's box by
        // a gap: the parts lie apart, and so there are free planes between them, while
        // each part's triangles may still pierce one another.
        let mut triangles = Vec::new();
        let mut shift = DVec3::ZERO;
        for (part, &(axis, gap)) in parts.iter().zip(&offsets) {
            for t in part {
                triangles.push(t.map(|v| v + shift));
            }
            shift[axis] += 2.0 + gap;
        }
        if let Some(scene) = soup(&triangles, -9.0) {
            check_order(&scene, heuristic, seed, eye)?;
            let options = BuildOptions {
                seed,
                ..BuildOptions::for_scene(&scene).with_heuristic(heuristic)
            };
            let tree = BspTree::build_scene(&scene, &options).unwrap();
            // The last part lies beyond all the others along its axis (unless a
            // degenerate triangle was dropped and took a part with it).
            if scene.polygons().len() == triangles.len() {
                prop_assert!(tree.stats().free_planes >= 1, "{:?}", tree.stats());
            }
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
                let picture = common::paint(&tree, &scene, &camera, &options);
                prop_assert_eq!((picture.width(), picture.height()), (48, 32));
                let c = common::compare_bsp(&tree, &scene, &camera, bspaint::raster::DepthPrecision::F64);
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
    fn a_subtree_is_the_tree_its_polygons_build_afresh(
        triangles in prop::collection::vec([point(), point(), point()], 2..30),
        weight in 0.0f64..20.0,
        which in 0..4usize,
    ) {
        // What lets a pilot carry rollout counts down: the deterministic rules choose from
        // a node's polygons alone, whatever tree they sit in. (`sampled` and `random` draw
        // by position in the build, so they are left out.)
        let heuristic = [
            Heuristic::FewestSplits,
            Heuristic::Weighted { weight },
            Heuristic::Balanced,
            Heuristic::First,
        ][which];
        if let Some(scene) = soup(&triangles, -6.0) {
            // Every node a polygon's plane: no free planes.
            let options = BuildOptions {
                separate: false,
                ..BuildOptions::for_scene(&scene).with_heuristic(heuristic)
            };
            let tree = BspTree::build_scene(&scene, &options).unwrap();
            prop_assert_eq!(splits_below_the_root_built_afresh(&scene, &tree, &options), tree.splits(), "{}", heuristic);
        }
    }

    #[test]
    fn look_ahead_trees_are_valid_ordered_and_never_larger_than_weighted_ones(
        triangles in prop::collection::vec([point(), point(), point()], 17..36),
        weight in 0.0f64..20.0,
        fast in any::<bool>(),
        eye in (-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0).prop_map(|(x, y, z)| DVec3::new(x, y, z)),
    ) {
        // `fast-pilot:W` keeps the guarantee where the rollouts' ties (to input order)
        // are the builder's: where no two polygons share a plane, as here.
        let look_ahead = if fast {
            Heuristic::FastPilot { weight }
        } else {
            Heuristic::Pilot { weight }
        };
        if let Some(scene) = soup(&triangles, -6.0) {
            check_order(&scene, look_ahead, 0, eye)?;
            let fragments = |heuristic| {
                let options = BuildOptions::for_scene(&scene).with_heuristic(heuristic);
                BspTree::build_scene(&scene, &options).unwrap().fragments().len()
            };
            let (looked_ahead, weighted) = (
                fragments(look_ahead),
                fragments(Heuristic::Weighted { weight }),
            );
            prop_assert!(looked_ahead <= weighted, "{} {} > weighted {}", look_ahead, looked_ahead, weighted);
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
    let order: Vec<_> = tree.back_to_front(DVec3::ZERO).collect();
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

/// Caught by the pilot property test (shrunk): 22 random triangles where the weighted
/// rule's count for a child, carried down from its parent's rollout, disagreed with a
/// recount (a debug assertion in `pilot`).
#[test]
fn regression_a_carried_rollout_count_matches_a_recount() {
    let triangles = regression_triangles();
    let scene = soup(&triangles, -6.0).unwrap();
    let weight = 0.8538002963816955;
    let fragments = |heuristic| {
        let options = BuildOptions::for_scene(&scene).with_heuristic(heuristic);
        let tree = BspTree::build_scene(&scene, &options).unwrap();
        tree.assert_well_formed();
        tree.fragments().len()
    };
    let weighted = fragments(Heuristic::Weighted { weight });
    assert!(fragments(Heuristic::Pilot { weight }) <= weighted);
    assert!(fragments(Heuristic::FastPilot { weight }) <= weighted);
}

/// The cause of the regression above: with a weight like 0.85, `best / weight` rounded just
/// below a whole number of splits that a tying candidate reached exactly, so the early out
/// dropped it in one build and kept it in another. A subtree of a weighted tree must be
/// the tree the same rule builds from that subtree's polygons.
#[test]
fn regression_a_weighted_subtree_is_the_weighted_tree_of_its_polygons() {
    let scene = soup(&regression_triangles(), -6.0).unwrap();
    let options = BuildOptions::for_scene(&scene).with_heuristic(Heuristic::Weighted {
        weight: 0.8538002963816955,
    });
    let whole = BspTree::build_scene(&scene, &options).unwrap();
    assert_eq!(
        splits_below_the_root_built_afresh(&scene, &whole, &options),
        whole.splits()
    );
}

/// The splits of `tree`'s root plane on the scene's polygons, plus those of building each
/// side afresh with the same options: the tree's own count, if the rule depends only on a
/// node's polygons.
fn splits_below_the_root_built_afresh(
    scene: &Scene,
    tree: &BspTree,
    options: &BuildOptions,
) -> usize {
    let Some(root) = tree.root() else {
        return 0;
    };
    let root = *tree.node_plane(root);
    let (mut sides, mut splits) = ([Vec::new(), Vec::new()], 0);
    for polygon in scene.polygons() {
        match polygon.split(&root, scene.tolerance()) {
            Split::Front => sides[0].push(polygon.clone()),
            Split::Back => sides[1].push(polygon.clone()),
            Split::Coplanar(_) => {}
            Split::Spanning { front, back } => {
                splits += 1;
                sides[0].push(front);
                sides[1].push(back);
            }
        }
    }
    for side in sides.into_iter().filter(|s| !s.is_empty()) {
        splits += BspTree::build(side, options).unwrap().splits();
    }
    splits
}

/// The 22 triangles of the two regressions above.
fn regression_triangles() -> Vec<[DVec3; 3]> {
    vec![
        [
            DVec3::new(
                0.7545634456572813,
                -0.08130345184464058,
                -0.22548555812982193,
            ),
            DVec3::new(-0.06991332817981703, -0.5020337327239391, 0.378234969846622),
            DVec3::new(0.8443092008232211, -0.06142314178258654, -0.809659063489834),
        ],
        [
            DVec3::new(0.0, 0.34760641563512706, 0.0),
            DVec3::new(-0.9008819049555948, 0.8019649600444294, 0.0),
            DVec3::new(0.8498628399354692, -0.1407067310127027, -0.7747767079078516),
        ],
        [
            DVec3::new(0.0, -0.9126773957950934, 0.0),
            DVec3::new(0.4714303628299495, -0.3620047541800769, -0.4143672472917357),
            DVec3::new(0.8701328584525417, 0.0, 0.8061416613958379),
        ],
        [
            DVec3::new(-0.15923335731365953, 0.12332766703943053, 0.0),
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, -0.9252255887276462),
        ],
        [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 0.8819652412921198),
            DVec3::new(0.0, 0.861108054013261, 0.0),
        ],
        [
            DVec3::new(0.8283525220637641, 0.0, 0.0),
            DVec3::new(-0.5402349638035587, 0.6064767965619349, -0.4728343817171222),
            DVec3::new(0.0, -0.14290614360750145, 0.801193241221914),
        ],
        [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, -0.7684128520675777),
            DVec3::new(-0.2926341436385041, -0.46000326164088295, 0.0),
        ],
        [
            DVec3::new(0.0, 0.12015523292518043, 0.0),
            DVec3::new(-0.598494533972618, 0.2855578028343882, -0.6044894141157363),
            DVec3::new(0.4195195671693212, 0.11580340741933325, 0.9056642561799837),
        ],
        [
            DVec3::new(0.0, 0.0, 0.4984176576975311),
            DVec3::new(0.0, 0.9498847193260107, 0.0),
            DVec3::new(-0.6298546639166352, 0.14280449280375704, 0.0),
        ],
        [
            DVec3::new(0.0, -0.886904404994683, 0.0),
            DVec3::new(0.1901043032593544, 0.0, 0.0),
            DVec3::new(0.0, -0.46622557582269636, -0.8024813535730365),
        ],
        [
            DVec3::new(
                -0.21159501775585923,
                -0.01067124217033517,
                0.33409686539987593,
            ),
            DVec3::new(-0.2725637007316592, 0.8953206464689549, 0.5265643423078599),
            DVec3::new(
                -0.03088414706826445,
                -0.5174994921054179,
                -0.003537745012195106,
            ),
        ],
        [
            DVec3::new(
                -0.13589183857074527,
                0.7321242277688137,
                -0.26484509791774036,
            ),
            DVec3::new(0.8952164153633733, -0.6861522316338794, 0.26470271005048956),
            DVec3::new(
                -0.29997380442285365,
                -0.21876308119668966,
                -0.20221264642020526,
            ),
        ],
        [
            DVec3::new(0.5020182574557825, -0.6870542131581556, -0.45951515982299),
            DVec3::new(-0.6738178319775604, -0.855098227983503, -0.4748116260880151),
            DVec3::new(
                -0.36942918584751683,
                0.17421668950790722,
                0.6806424781249245,
            ),
        ],
        [
            DVec3::new(-0.9650381922391479, -0.4445314059133553, 0.8494692885855787),
            DVec3::new(
                -0.15427257967422145,
                -0.44267717040377846,
                -0.0789707147746995,
            ),
            DVec3::new(
                -0.035198262621672846,
                -0.25774990798485614,
                -0.7578030748141295,
            ),
        ],
        [
            DVec3::new(0.5323050422352306, -0.5604822928659168, 0.510631142293225),
            DVec3::new(-0.7748922367444399, 0.3647396345431414, 0.6610348880997571),
            DVec3::new(
                0.14541912654970998,
                0.5828922957600259,
                -0.06917869175342983,
            ),
        ],
        [
            DVec3::new(
                -0.48266676794700974,
                -0.5643151719263164,
                -0.7120630183439863,
            ),
            DVec3::new(
                -0.27432687471078315,
                0.5085929074627877,
                0.25564261797263527,
            ),
            DVec3::new(-0.7393556190337712, -0.4110987430559472, 0.993258231555114),
        ],
        [
            DVec3::new(0.927411484144726, 0.10126882403216257, 0.4402236238244148),
            DVec3::new(
                0.03699178288898041,
                -0.5431890397162983,
                -0.34025665900046914,
            ),
            DVec3::new(
                -0.02662132286915244,
                -0.6433907142310703,
                -0.3429357609236285,
            ),
        ],
        [
            DVec3::new(0.7253920491687518, -0.04188819210234554, 0.4017481255410366),
            DVec3::new(0.8072887846227397, 0.5636257765363718, -0.5137968761667455),
            DVec3::new(
                -0.9879783614654092,
                0.21419315086758686,
                -0.5398435332129033,
            ),
        ],
        [
            DVec3::new(0.8173602848472284, -0.5038779296062226, 0.9268578917016983),
            DVec3::new(
                -0.7722233044288839,
                -0.7419108049198687,
                -0.6624016594959027,
            ),
            DVec3::new(0.23614967368510048, 0.8314338676368705, 0.5571694289220142),
        ],
        [
            DVec3::new(-0.8105730988860811, 0.6564519726332436, 0.17785080285721225),
            DVec3::new(
                0.5347340462007619,
                -0.03628567119629002,
                -0.9917802724931454,
            ),
            DVec3::new(
                -0.3369491707641056,
                -0.574057827733291,
                -0.07644712923233081,
            ),
        ],
        [
            DVec3::new(
                0.3783247741987265,
                0.08841480328245548,
                -0.07862457071866727,
            ),
            DVec3::new(
                0.9752817934795139,
                0.04926117199952429,
                0.002886881758131403,
            ),
            DVec3::new(-0.2006840525679366, 0.4862849717135062, 0.3577647409416487),
        ],
        [
            DVec3::new(-0.19450628686163363, 0.530695681618237, 0.963745255506481),
            DVec3::new(-0.1295919191615468, -0.2565825678867167, 0.6719286741792447),
            DVec3::new(-0.6569698535487247, 0.4351371528152162, 0.05340202884778654),
        ],
    ]
}
