//! The z-buffer reference on its own, and the BSP painter checked against it.

mod common;

use bspaint::bsp::NodeId;
use bspaint::lab::check::{Comparison, check_views};
use bspaint::raster::{DepthPrecision, IdImage};
use bspaint::scene::SceneBuilder;
use bspaint::{BspTree, Camera, FaceId, Heuristic, PolygonRef, SceneOptions};
use common::{checked_tree, compare_bsp, ids_in_order, reference_ids, scene, test_scenes};
use glam::{DVec2, DVec3};

const CHECK_SIZE: (u32, u32) = (480, 360);

/// Every view's comparison for a scene and heuristic; asserts the two figures the issue
/// asks for and returns the worst (interior, total) seen.
fn check_scene(name: &str, heuristic: Heuristic, views: usize) -> (f64, f64) {
    let scene = scene(name);
    let tree = checked_tree(&scene, heuristic);
    let planes: Vec<_> = tree.node_planes().copied().collect();
    let views = check_views(&scene, &planes, views, CHECK_SIZE);
    assert!(views.len() >= 20, "{name}: only {} views", views.len());
    let mut worst = (0.0f64, 0.0f64);
    for (i, view) in views.iter().enumerate() {
        let c = compare_bsp(&tree, &scene, &view.camera, DepthPrecision::F32);
        assert_eq!(
            c.interior_differing, 0,
            "{name} ({heuristic}), view {i} ({:?}): {} interior pixels differ; camera {:?}",
            view.kind, c.interior_differing, view.camera
        );
        assert!(
            c.total_mismatch() < 0.01,
            "{name}, view {i} ({:?}): total mismatch {}",
            view.kind,
            c.total_mismatch()
        );
        worst = (
            worst.0.max(c.interior_mismatch()),
            worst.1.max(c.total_mismatch()),
        );
    }
    worst
}

#[test]
fn the_bsp_painter_matches_the_reference_on_every_builtin_scene() {
    for name in test_scenes() {
        let (interior, total) = check_scene(name, Heuristic::FewestSplits, 25);
        println!("{name}: worst interior {interior}, worst total {total:.5}");
    }
}

#[test]
fn the_shared_scenes_from_disk_match_too() {
    // The same meshes as the built-ins, loaded as files (as `../shared/scenes` has them).
    for file in ["data/teapot.obj", "data/bunny.obj"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        let scene = bspaint::scene::load_obj(&path, &SceneOptions::default()).unwrap();
        let tree = checked_tree(&scene, Heuristic::FewestSplits);
        for view in check_views(&scene, &[], 20, CHECK_SIZE) {
            let c = compare_bsp(&tree, &scene, &view.camera, DepthPrecision::F32);
            assert_eq!(c.interior_differing, 0, "{file} {:?}", view.kind);
        }
    }
}

/// The painter's order over one subtree, written out recursively (test trees are shallow
/// enough), with near and far swapped at the nodes where `wrong(depth)` says so.
fn order_with_swaps<'a>(
    tree: &'a BspTree,
    id: NodeId,
    eye: DVec3,
    wrong: &dyn Fn(u32) -> bool,
    out: &mut Vec<PolygonRef<'a>>,
) {
    let node = tree.node(id);
    let eye_in_front = tree.node_plane(id).signed_distance(eye) >= -tree.tolerance().get();
    let (mut near, mut far) = if eye_in_front {
        (node.front(), node.back())
    } else {
        (node.back(), node.front())
    };
    if wrong(node.depth()) {
        std::mem::swap(&mut near, &mut far);
    }
    if let Some(far) = far {
        order_with_swaps(tree, far, eye, wrong, out);
    }
    out.extend(tree.node_fragments(id));
    if let Some(near) = near {
        order_with_swaps(tree, near, eye, wrong, out);
    }
}

#[test]
fn the_check_catches_a_wrong_drawing_order() {
    let scene = scene("teapot");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    let camera = Camera::new(
        DVec3::new(18.0, 14.0, 28.0),
        DVec3::ZERO,
        DVec3::Y,
        45.0,
        CHECK_SIZE,
        1.0,
        100.0,
    )
    .unwrap();
    let reference = reference_ids(&scene, &camera, DepthPrecision::F32);
    let root = tree.root().unwrap();
    let order = |wrong: &dyn Fn(u32) -> bool| {
        let mut out = Vec::new();
        order_with_swaps(&tree, root, camera.eye(), wrong, &mut out);
        Comparison::new(&ids_in_order(out, &scene, &camera), &reference)
    };
    // The helper itself, with no swaps, is the right order.
    assert_eq!(order(&|_| false).interior_differing, 0);
    // Front to back: the far side of the teapot ends up on top almost everywhere.
    let front_to_back = ids_in_order(tree.front_to_back(camera.eye()), &scene, &camera);
    let wrong = Comparison::new(&front_to_back, &reference);
    assert!(
        wrong.interior_mismatch() > 0.3,
        "front to back: {}",
        wrong.interior_mismatch()
    );
    // Near and far swapped at the nodes three levels down: a few reversed subtrees. (At the
    // root of this tree one side holds little that overlaps the other from this eye.)
    let wrong = order(&|depth| depth == 3);
    assert!(
        wrong.interior_mismatch() > 0.01,
        "reversed subtrees: {}",
        wrong.interior_mismatch()
    );
    // Even the root's alone is caught: any interior pixel differing fails the check.
    assert!(order(&|depth| depth == 0).interior_differing > 0);
}

fn square(b: &mut SceneBuilder, lo: (f64, f64), hi: (f64, f64), z: f64) -> FaceId {
    let m = b.material("m", [0.5, 0.5, 0.5]);
    let v = |x, y| DVec3::new(x, y, z);
    b.face(
        vec![v(lo.0, lo.1), v(hi.0, lo.1), v(hi.0, hi.1), v(lo.0, hi.1)],
        m,
    )
}

fn pixel_of(camera: &Camera, p: DVec3) -> (u32, u32) {
    let (px, _) = camera.project_point(p).unwrap();
    (px.x as u32, px.y as u32)
}

#[test]
fn the_nearer_of_two_overlapping_squares_is_visible() {
    for nearer_first in [true, false] {
        let mut b = SceneBuilder::new("squares");
        let (far, near) = if nearer_first {
            let near = square(&mut b, (0.0, 0.0), (2.0, 2.0), 0.5);
            (square(&mut b, (-1.0, -1.0), (1.0, 1.0), 0.0), near)
        } else {
            let far = square(&mut b, (-1.0, -1.0), (1.0, 1.0), 0.0);
            (far, square(&mut b, (0.0, 0.0), (2.0, 2.0), 0.5))
        };
        let scene = b.finish(&SceneOptions::default()).unwrap();
        let camera = common::camera([0.0, 0.0, 6.0], [0.0; 3], 60.0, (200, 200), (1.0, 20.0));
        for precision in [DepthPrecision::F32, DepthPrecision::F64] {
            let ids = reference_ids(&scene, &camera, precision);
            let at = |x: f64, y: f64, z: f64| {
                let (i, j) = pixel_of(&camera, DVec3::new(x, y, z));
                ids.face(i, j)
            };
            assert_eq!(at(0.5, 0.5, 0.5), Some(near), "overlap");
            assert_eq!(at(-0.5, -0.5, 0.0), Some(far), "far square alone");
            assert_eq!(at(1.5, 1.5, 0.5), Some(near), "near square alone");
            assert_eq!(at(-1.5, 1.5, 0.0), None, "background");
        }
    }
}

#[test]
fn a_triangle_crossing_the_near_plane_is_cut_exactly_there() {
    // Eye at the origin looking down -z, near plane at z = -1. The triangle reaches from
    // z = -0.5 (in front of the eye but before the near plane) to z = -3.
    let mut b = SceneBuilder::new("crossing-near");
    let m = b.material("m", [0.5, 0.5, 0.5]);
    let corners = [
        DVec3::new(-1.0, -1.0, -0.5),
        DVec3::new(1.0, -1.0, -0.5),
        DVec3::new(0.0, 1.0, -3.0),
    ];
    b.face(corners.to_vec(), m);
    let scene = b.finish(&SceneOptions::default()).unwrap();
    let near = 1.0;
    let camera = common::camera([0.0; 3], [0.0, 0.0, -1.0], 90.0, (160, 160), (near, 10.0));
    let ids = reference_ids(&scene, &camera, DepthPrecision::F64);
    let polygon = &scene.polygons()[0];
    let plane = polygon.plane();
    let (mut checked, mut visible) = (0, 0);
    for j in 0..160 {
        for i in 0..160 {
            // The ray through the pixel centre, in view space = world space here.
            let ndc = DVec2::new((i as f64 + 0.5) / 80.0 - 1.0, 1.0 - (j as f64 + 0.5) / 80.0);
            let direction = DVec3::new(ndc.x, ndc.y, -1.0); // tan(45 deg) = 1
            let t = -plane.d() / plane.normal().dot(direction);
            let hit = direction * t;
            // Signed distances (positive inside) to the triangle's edge lines.
            let inward = (0..3).map(|k| {
                let (a, c) = (corners[k], corners[(k + 1) % 3]);
                plane.normal().cross(c - a).normalize().dot(hit - a)
            });
            let edge_margin = inward.fold(f64::INFINITY, f64::min);
            let inside = edge_margin > 0.0;
            let in_front_of_near = -hit.z > near;
            let ambiguous = (hit.z + near).abs() < 2e-3 || edge_margin.abs() < 2e-3;
            if t <= 0.0 || ambiguous {
                continue;
            }
            let expected = inside && in_front_of_near;
            assert_eq!(ids.face(i, j).is_some(), expected, "pixel ({i}, {j})");
            checked += 1;
            visible += usize::from(expected);
        }
    }
    assert!(
        checked > 20_000 && visible > 1_000,
        "{checked} checked, {visible} visible"
    );
}

#[test]
fn f32_depth_fails_where_f64_does_not() {
    // Two parallel squares 1e-6 apart, far from the eye with a near plane close to it:
    // 32-bit window depth cannot tell them apart there; 64-bit can.
    let mut b = SceneBuilder::new("close-planes");
    let back = square(&mut b, (-50.0, -50.0), (50.0, 50.0), -1000.0);
    let front = square(&mut b, (-50.0, -50.0), (50.0, 50.0), -1000.0 + 1e-6);
    let _ = back;
    let scene = b.finish(&SceneOptions::default()).unwrap();
    let camera = common::camera([0.0; 3], [0.0, 0.0, -1.0], 5.0, (64, 64), (0.01, 2000.0));
    let precise = reference_ids(&scene, &camera, DepthPrecision::F64);
    let coarse = reference_ids(&scene, &camera, DepthPrecision::F32);
    let count = |ids: &IdImage| ids.raw().iter().filter(|&&v| v == front.0 + 1).count();
    assert_eq!(
        count(&precise),
        64 * 64,
        "f64 sees the front square everywhere"
    );
    assert!(
        count(&coarse) < 64 * 64,
        "f32 z-fights (or keeps the first drawn)"
    );
}
