//! The BSP tree: validity after every build, deep trees without recursion, and the
//! traversal order checked against a brute-force occlusion oracle.

mod common;

use bspaint::bsp::BuildError;
use bspaint::bsp::Order;
use bspaint::{BspTree, BuildOptions, Heuristic, Scene};
use common::{checked_tree, first_order_violation, scene, test_scenes};
use glam::DVec3;

#[test]
fn every_scene_builds_a_well_formed_tree_covering_each_face() {
    for name in test_scenes() {
        let scene = scene(name);
        let tree = checked_tree(&scene, Heuristic::FewestSplits);
        assert!(tree.fragments().len() >= scene.polygons().len(), "{name}");
        assert_eq!(tree.input_polygons(), scene.polygons().len());
    }
}

#[test]
fn a_tree_holds_at_most_120_bytes_a_fragment() {
    // Nodes of 28 bytes, fragments of 16 with 4-byte corners, every distinct vertex and
    // plane once. A height field is the hardest case: about 1.5 nodes a fragment (its
    // free planes) and a plane of its own for each triangle.
    for (name, heuristic) in [
        ("terrain:60", Heuristic::Sampled { k: 8 }),
        ("city:4", Heuristic::Sampled { k: 8 }),
        ("bunny", Heuristic::Weighted { weight: 11.0 }),
        ("teapot", Heuristic::FewestSplits),
    ] {
        let scene = scene(name);
        let options = BuildOptions::for_scene(&scene).with_heuristic(heuristic);
        let tree = BspTree::build_scene(&scene, &options).expect("build");
        let per_fragment = tree.memory_bytes() as f64 / tree.fragment_count() as f64;
        assert!(
            per_fragment <= 120.0,
            "{name}: {per_fragment:.1} bytes a fragment"
        );
        assert!(
            tree.vertex_pool().len() < tree.fragment_count() * 3,
            "{name}"
        );
    }
}

#[test]
fn subtrees_built_on_other_threads_make_the_tree_one_thread_makes() {
    // The bunny's weighted and balanced trees split the root about evenly, so the back
    // side is handed to another thread. Inside a one-thread pool nothing forks: the trees
    // must agree node for node and fragment for fragment.
    let bunny = scene("bunny");
    for heuristic in [Heuristic::Weighted { weight: 11.0 }, Heuristic::Balanced] {
        let options = BuildOptions::for_scene(&bunny).with_heuristic(heuristic);
        let forks_before = bspaint::bsp::forks_started();
        let forked = BspTree::build_scene(&bunny, &options).unwrap();
        assert!(
            bspaint::bsp::forks_started() > forks_before,
            "{heuristic}: nothing forked"
        );
        forked.assert_well_formed();
        let one_thread = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| BspTree::build_scene(&bunny, &options).unwrap());
        assert_eq!(forked.nodes(), one_thread.nodes(), "{heuristic}");
        assert_eq!(forked.fragments(), one_thread.fragments(), "{heuristic}");
    }
}

#[test]
fn a_forked_build_stops_when_cancelled_or_over_its_limit() {
    let bunny = scene("bunny");
    let options =
        BuildOptions::for_scene(&bunny).with_heuristic(Heuristic::Weighted { weight: 11.0 });
    // The root forks at once; the cancel comes while the fork is building.
    let mut calls = 0;
    let cancelled = BspTree::build_with_control(bunny.polygons().to_vec(), &options, |_| {
        calls += 1;
        if calls > 50 {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    });
    assert_eq!(cancelled.err(), Some(BuildError::Cancelled));
    // The weighted tree has 5,823 fragments.
    let limited = BuildOptions {
        max_fragments: 5_000,
        ..options
    };
    assert_eq!(
        BspTree::build_scene(&bunny, &limited).err(),
        Some(BuildError::TooManyFragments { limit: 5_000 })
    );
}

#[test]
fn builds_are_deterministic() {
    let scene = scene("teapot");
    let a = checked_tree(&scene, Heuristic::FewestSplits);
    let b = checked_tree(&scene, Heuristic::FewestSplits);
    assert_eq!(a.nodes(), b.nodes());
    assert_eq!(a.fragments(), b.fragments());
}

#[test]
fn fragments_keep_their_face_ids_and_materials() {
    let scene = scene("crossing");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    // Three rectangles piercing each other: every fragment belongs to one of them.
    assert!(tree.splits() > 0);
    for fragment in tree.fragments() {
        let source = &scene.polygons()[fragment.face().0 as usize];
        assert_eq!(fragment.material(), source.material());
        assert_eq!(fragment.plane(), source.plane());
    }
}

/// Builds, walks, validates and drops a tree in a thread with a small stack: any
/// recursion per tree level would overflow it.
fn on_small_stack(name: &str, heuristic: Heuristic, expected_depth: u32) {
    let scene = scene(name);
    let handle = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || {
            // Without free planes, which would divide the steps evenly.
            let options = BuildOptions {
                separate: false,
                ..BuildOptions::for_scene(&scene).with_heuristic(heuristic)
            };
            let tree = BspTree::build_scene(&scene, &options).expect("build");
            tree.assert_well_formed();
            let stats = tree.stats();
            let drawn = tree.back_to_front(DVec3::new(0.0, 0.0, 1.0)).count();
            assert_eq!(drawn, tree.fragments().len());
            (stats.max_depth, tree.fragments().len())
            // The tree is dropped here, on the small stack.
        })
        .expect("spawn");
    let (depth, fragments) = handle.join().expect("no stack overflow or panic");
    assert_eq!(depth, expected_depth, "{name}");
    assert!(fragments > 0);
}

#[test]
fn a_staircase_thousands_of_levels_deep_needs_no_deep_stack() {
    // In input order every quad has all later ones on one side: a list of 6000 quads.
    on_small_stack("staircase:3000", Heuristic::First, 5999);
}

#[test]
fn fewest_splits_balances_the_staircase() {
    let scene = scene("staircase:200");
    // The heuristic's own balance, without free planes.
    let options = BuildOptions {
        separate: false,
        ..BuildOptions::for_scene(&scene)
    };
    let tree = BspTree::build_scene(&scene, &options).expect("build");
    tree.assert_well_formed();
    let stats = tree.stats();
    assert_eq!(stats.splits, 0);
    // 400 quads: a balanced tree is about log2(400) = 8.6 levels deep, a list 399.
    assert!(stats.max_depth <= 20, "depth {}", stats.max_depth);
}

fn violation(tree: &BspTree, eye: DVec3, margin: f64) -> Option<String> {
    let order: Vec<_> = tree.back_to_front(eye).collect();
    first_order_violation(&order, eye, margin).map(|(a, b)| {
        format!(
            "face {} drawn before face {} but can hide it",
            order[a].face().0,
            order[b].face().0
        )
    })
}

fn eyes_for(scene: &Scene, seed: u64) -> Vec<DVec3> {
    let b = scene.bounds();
    let c = b.center();
    let r = b.diagonal();
    let mut s = seed;
    let mut unit = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut eyes = Vec::new();
    for k in 0..3 {
        // Outside the box, and two inside it.
        let scale = if k == 0 { 2.0 * r } else { 0.8 * r };
        eyes.push(c + DVec3::new(unit(), unit(), unit()) * scale);
    }
    eyes
}

#[test]
fn order_agrees_with_the_occlusion_oracle_on_random_soups() {
    let mut checked_pairs = 0;
    for seed in 1..=40u64 {
        let scene = scene(&format!("soup:14:{seed}"));
        let tree = checked_tree(&scene, Heuristic::FewestSplits);
        let margin = 1e-7 * scene.bounds().diagonal();
        for eye in eyes_for(&scene, seed) {
            if let Some(v) = violation(&tree, eye, margin) {
                panic!("soup seed {seed}, eye {eye}: {v}");
            }
            checked_pairs += tree.fragments().len().pow(2) / 2;
        }
    }
    assert!(checked_pairs > 10_000);
}

#[test]
fn order_agrees_with_the_oracle_on_built_in_scenes_and_every_heuristic() {
    for name in ["cyclic", "crossing", "seed", "cube"] {
        let scene = scene(name);
        let margin = 1e-7 * scene.bounds().diagonal();
        for heuristic in Heuristic::catalogue() {
            let tree = checked_tree(&scene, heuristic);
            for eye in eyes_for(&scene, 7) {
                if let Some(v) = violation(&tree, eye, margin) {
                    panic!("{name} with {heuristic}, eye {eye}: {v}");
                }
            }
        }
    }
}

#[test]
fn an_eye_on_a_splitting_plane_still_gets_a_right_order() {
    let scene = scene("crossing");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    // A point on the root plane, off the polygons, looking across the scene.
    let plane = tree.node_plane(tree.root().unwrap());
    let eye = DVec3::new(3.0, 2.5, 2.0);
    let on_plane = eye - plane.normal() * plane.signed_distance(eye);
    assert!(plane.signed_distance(on_plane).abs() <= tree.tolerance().get());
    let margin = 1e-7 * scene.bounds().diagonal();
    assert_eq!(violation(&tree, on_plane, margin), None);
}

#[test]
fn the_oracle_catches_a_wrong_order() {
    // Front to back is the wrong order for a painter: the oracle must object.
    let scene = scene("crossing");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    let eye = DVec3::new(3.0, 2.5, 2.0);
    let order: Vec<_> = tree.front_to_back(eye).collect();
    assert!(first_order_violation(&order, eye, 1e-9).is_some());
}

#[test]
fn front_to_back_is_the_exact_reverse_of_back_to_front() {
    let scene = scene("teapot");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    for eye in eyes_for(&scene, 3) {
        let forward: Vec<_> = tree.traverse(eye, Order::BackToFront).collect();
        let mut backward: Vec<_> = tree.traverse(eye, Order::FrontToBack).collect();
        backward.reverse();
        assert_eq!(forward.len(), tree.fragments().len());
        assert!(
            forward
                .iter()
                .zip(&backward)
                .all(|(a, b)| a.0 == b.0 && same_fragment(a.1, b.1))
        );
    }
}

#[test]
fn culling_skips_exactly_the_fragments_facing_away() {
    let scene = scene("cube");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    let eye = DVec3::new(3.0, 4.0, 5.0);
    let kept: Vec<_> = tree
        .traverse(eye, Order::BackToFront)
        .cull_back_faces(true)
        .map(|(_, p)| p.face())
        .collect();
    // From (3, 4, 5) the +x, +y and +z faces of the cube face the eye.
    assert_eq!(kept.len(), 3);
    for (_, p) in tree.traverse(eye, Order::BackToFront) {
        let facing = p.plane().signed_distance(eye) > 0.0;
        assert_eq!(kept.contains(&p.face()), facing);
    }
}

/// Whether two fragments of one tree are the same fragment (not merely equal ones): their
/// corner lists are the same slice of the tree.
fn same_fragment(a: bspaint::PolygonRef<'_>, b: bspaint::PolygonRef<'_>) -> bool {
    let corners = |f: bspaint::PolygonRef<'_>| f.pooled_corners().map(|(_, c)| c.as_ptr());
    corners(a) == corners(b)
}
