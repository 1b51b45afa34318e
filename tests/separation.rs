//! Free planes between separate parts of a scene: a height field is never split, parts
//! apart do not split each other, a one-piece mesh builds as it did without them, and
//! separated builds are valid, ordered right, and the same on any number of threads.

mod common;

use std::ops::ControlFlow;

use bspaint::bsp::BuildError;
use bspaint::{BspTree, BuildOptions, Heuristic, Scene};
use common::{first_order_violation, scene};
use glam::DVec3;

/// Builds with or without separation, checks the tree is well formed and covers every
/// face, and returns it.
fn built(scene: &Scene, heuristic: Heuristic, separate: bool) -> BspTree {
    let options = BuildOptions {
        separate,
        ..BuildOptions::for_scene(scene).with_heuristic(heuristic)
    };
    let tree = BspTree::build_scene(scene, &options).expect("build");
    tree.assert_well_formed();
    tree.validate_coverage(scene.polygons())
        .unwrap_or_else(|e| panic!("{} with {heuristic}: {e}", scene.name()));
    tree
}

#[test]
fn a_height_field_is_never_split_whatever_the_heuristic() {
    let terrain = scene("terrain:20");
    for heuristic in Heuristic::catalogue() {
        let tree = built(&terrain, heuristic, true);
        let stats = tree.stats();
        assert_eq!(stats.splits, 0, "{heuristic}");
        // One free plane between every two cells at least: 400 cells.
        assert!(stats.free_planes >= 399, "{heuristic}: {stats:?}");
        // The gaps are taken evenly, so the tree is about log2(800) deep, not a list.
        assert!(stats.max_depth <= 16, "{heuristic}: {stats:?}");
    }
    // Without the free planes the classic heuristic splits the same terrain.
    let classic = built(&terrain, Heuristic::FewestSplits, false);
    assert!(classic.splits() > 100, "{} splits", classic.splits());
    assert_eq!(classic.stats().free_planes, 0);
}

#[test]
fn free_planes_divide_a_staircase_evenly_even_under_a_list_making_rule() {
    // Taking the first polygon each time makes a list of the 600 quads (depth 599).
    let stairs = scene("staircase:300");
    let list = built(&stairs, Heuristic::First, false);
    assert_eq!(list.stats().max_depth, 599);
    let divided = built(&stairs, Heuristic::First, true);
    assert_eq!(divided.splits(), 0);
    assert!(divided.stats().max_depth <= 20, "{:?}", divided.stats());
}

#[test]
fn parts_apart_are_not_split_by_each_others_planes() {
    // The teapot's body, lid, spout and handle are separate meshes.
    let teapot = scene("teapot");
    let separated = built(&teapot, Heuristic::FewestSplits, true);
    let classic = built(&teapot, Heuristic::FewestSplits, false);
    assert!(separated.stats().free_planes > 0);
    assert!(
        separated.fragments().len() < classic.fragments().len(),
        "{} fragments separated, {} without",
        separated.fragments().len(),
        classic.fragments().len()
    );
}

#[test]
fn a_one_piece_mesh_builds_as_it_did_without_free_planes() {
    let sphere = scene("sphere:2");
    for heuristic in [Heuristic::FewestSplits, Heuristic::Sampled { k: 8 }] {
        let separated = built(&sphere, heuristic, true);
        let classic = built(&sphere, heuristic, false);
        assert_eq!(separated.stats().free_planes, 0, "{heuristic}");
        assert_eq!(separated.nodes(), classic.nodes(), "{heuristic}");
        assert_eq!(separated.fragments(), classic.fragments(), "{heuristic}");
    }
}

#[test]
fn separated_builds_are_the_same_on_one_thread_and_on_two() {
    let on = |threads: usize, scene: &Scene, heuristic: Heuristic| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        pool.install(|| built(scene, heuristic, true))
    };
    for (name, heuristic) in [
        ("terrain:16", Heuristic::Sampled { k: 8 }),
        ("city:2", Heuristic::Random),
        ("city:2", Heuristic::FewestSplits),
        ("teapot", Heuristic::Weighted { weight: 8.0 }),
    ] {
        let scene = scene(name);
        let (one, two) = (on(1, &scene, heuristic), on(2, &scene, heuristic));
        assert!(one.stats().free_planes > 0, "{name} falls apart");
        assert_eq!(one.nodes(), two.nodes(), "{name} with {heuristic}");
        assert_eq!(one.fragments(), two.fragments(), "{name} with {heuristic}");
    }
}

#[test]
fn the_order_is_right_from_eyes_around_and_inside_separated_scenes() {
    for name in ["terrain:6", "city:1", "seed", "teapot"] {
        let scene = scene(name);
        let tree = built(&scene, Heuristic::FewestSplits, true);
        assert!(tree.stats().free_planes > 0, "{name} falls apart");
        let (c, r) = (scene.bounds().center(), scene.bounds().diagonal());
        let margin = 1e-7 * r;
        let eyes = [
            c + DVec3::new(1.0, 0.7, 0.4) * r,
            c + DVec3::new(-0.9, 0.3, -1.1) * r,
            c + DVec3::new(0.1, -0.05, 0.07) * r,
            c + DVec3::new(-0.2, 0.15, 0.3) * r,
        ];
        for eye in eyes {
            let order: Vec<_> = tree.back_to_front(eye).collect();
            if let Some((a, b)) = first_order_violation(&order, eye, margin) {
                panic!(
                    "{name}, eye {eye}: face {} drawn before face {} but can hide it",
                    order[a].face().0,
                    order[b].face().0
                );
            }
        }
    }
}

#[test]
fn separated_builds_stop_at_the_fragment_limit_and_when_cancelled() {
    // The teapot's parts are split within themselves.
    let teapot = scene("teapot");
    let unlimited = built(&teapot, Heuristic::FewestSplits, true);
    assert!(unlimited.stats().free_planes > 0 && unlimited.splits() > 0);
    let options = BuildOptions {
        max_fragments: unlimited.fragments().len() - 1,
        ..BuildOptions::for_scene(&teapot)
    };
    let limited = BspTree::build_scene(&teapot, &options);
    assert!(
        matches!(limited, Err(BuildError::TooManyFragments { .. })),
        "{limited:?}"
    );
    let cancelled = BspTree::build_with_control(
        teapot.polygons().to_vec(),
        &BuildOptions::for_scene(&teapot),
        |_| ControlFlow::Break(()),
    );
    assert!(matches!(cancelled, Err(BuildError::Cancelled)));
}
