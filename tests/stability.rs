//! Stability where methods fail: the BSP painter is right on every hard case, the
//! baselines fail where they must, and nothing recurses per tree level.

use bspaint::bsp::Order;
use bspaint::lab::method::Method;
use bspaint::lab::stability::{Case, Methods, cases, run_case};
use bspaint::{BspTree, BuildOptions, Heuristic, SceneOptions};
use glam::DVec3;

/// The case with the look-ahead heuristics left out where its scene is large: they
/// build a tree per candidate, minutes over the teapot, the slivers and the soup in a
/// test build (`bspaint stability` runs them everywhere). Their trees are checked on every
/// small case, and any tree's order is right by the same traversal.
fn without_look_ahead_on_large_scenes(mut case: Case) -> Case {
    let scene = bspaint::scene::load(&case.scene, &SceneOptions::default())
        .unwrap_or_else(|e| panic!("{}: {e}", case.name));
    if scene.polygons().len() > 200 {
        let methods = match case.methods {
            Methods::All => Method::catalogue(),
            Methods::Only(methods) => methods,
        };
        let looks_ahead = |m: &Method| matches!(m, Method::Bsp(h) if h.looks_ahead());
        case.methods = Methods::Only(methods.into_iter().filter(|m| !looks_ahead(m)).collect());
    }
    case
}

#[test]
fn every_bsp_heuristic_is_right_on_every_hard_case() {
    for case in cases(true)
        .into_iter()
        .map(without_look_ahead_on_large_scenes)
    {
        let rows = run_case(&case, |_| {}).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        let exact = |r: &&_| {
            let r: &bspaint::lab::stability::StabilityRow = r;
            r.method.starts_with("bsp/") || r.method.starts_with("moving/")
        };
        for row in rows.iter().filter(exact) {
            assert_eq!(
                row.verdict, "right",
                "{} {}: {:?}",
                case.name, row.method, row
            );
        }
    }
}

#[test]
fn the_baselines_fail_where_they_must() {
    let find = |case: &str, method: &str| {
        let case = cases(true).into_iter().find(|c| c.name == case).unwrap();
        let rows = run_case(&case, |_| {}).unwrap();
        rows.into_iter().find(|r| r.method == method).unwrap()
    };
    // Piercing: no order of whole polygons is right.
    for method in ["centroid-sort", "farthest-sort", "newell"] {
        assert!(find("pierce-12", method).worst_interior > 0.1, "{method}");
    }
    // Objects straddling a plane: placed whole by their centres, they are misordered.
    assert!(find("straddle", "centre-placement/fewest-splits").worst_interior > 0.01);
    // A cycle defeats even Newell's repairs (without splitting).
    assert!(find("cyclic-3", "newell").worst_interior > 0.01);
    // Coplanar overlaps: a depth test cannot give the documented order.
    assert!(
        find("coplanar", "zbuffer/f32")
            .verdict
            .starts_with("z-fights")
    );
    // Nine orders of magnitude of depth: 32-bit depth loses faces of the far box.
    assert!(
        find("depth-range", "zbuffer/f32")
            .verdict
            .starts_with("depth precision")
    );
}

/// Runs `work` on a thread with a 256 KiB stack, far smaller than the trees are deep.
fn on_a_small_stack<T: Send + 'static>(work: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(work)
        .unwrap()
        .join()
        .expect("no stack overflow")
}

/// A staircase of `steps` steps, built in input order: a tree `2 * steps` levels deep.
fn staircase(steps: usize) -> (bspaint::Scene, BspTree) {
    let name = format!("staircase:{steps}");
    let scene = bspaint::scene::load(&name, &SceneOptions::default()).unwrap();
    // Without free planes, which would divide the steps evenly.
    let options = BuildOptions {
        separate: false,
        ..BuildOptions::for_scene(&scene).with_heuristic(Heuristic::First)
    };
    let tree = BspTree::build_scene(&scene, &options).unwrap();
    (scene, tree)
}

#[test]
fn a_tree_a_hundred_thousand_levels_deep_on_a_small_stack() {
    let (depth, drawn, dot_bytes, fragments) = on_a_small_stack(|| {
        let (scene, tree) = staircase(50_000);
        tree.validate_structure().unwrap();
        let stats = tree.stats();
        let drawn = tree
            .traverse(DVec3::new(-10.0, 5.0, 1.5), Order::FrontToBack)
            .count();
        let mut dot = Vec::new();
        tree.write_dot("staircase", &mut dot).unwrap();
        let report = bspaint::lab::report::TreeReport::new(&scene, &tree, 0, None);
        (stats.max_depth, drawn, dot.len(), report.tree.fragments)
        // The tree is dropped here, on the small stack.
    });
    assert_eq!(depth, 99_999);
    assert_eq!((drawn, fragments), (100_000, 100_000));
    assert!(dot_bytes > 100_000 * 50);
}

#[test]
fn the_full_validator_walks_a_twenty_thousand_level_tree_on_a_small_stack() {
    let depth = on_a_small_stack(|| {
        let (_, tree) = staircase(10_000);
        tree.validate().map(|()| tree.stats().max_depth)
    });
    assert_eq!(depth, Ok(19_999));
}
