//! Splitter heuristics and split counts that can be worked out by hand, determinism, and
//! the report command's output.

mod common;

use std::process::Command;

use bspaint::lab::check::check_views;
use bspaint::raster::DepthPrecision;
use bspaint::scene::SceneBuilder;
use bspaint::{BspTree, BuildOptions, Heuristic, Scene, SceneOptions};
use common::{checked_tree, compare_bsp, scene};
use glam::DVec3;

fn build(scene: &Scene, options: BuildOptions) -> BspTree {
    let tree = BspTree::build_scene(scene, &options).expect("build");
    tree.assert_well_formed();
    tree.validate_coverage(scene.polygons()).expect("coverage");
    tree
}

#[test]
fn seed_needs_no_split_unless_the_third_wall_is_the_root() {
    let seed = scene("seed");
    let tree = build(&seed, BuildOptions::for_scene(&seed));
    assert_eq!(tree.splits(), 0);
    // Walls 0 and 1 as the root split nothing either; wall 2's line x = 2 crosses wall 0.
    for (root, splits) in [(0, 0), (1, 0), (2, 1)] {
        let options = BuildOptions {
            root_splitter: Some(root),
            ..BuildOptions::for_scene(&seed)
        };
        let tree = build(&seed, options);
        assert_eq!(tree.splits(), splits, "root wall {root}");
        assert_eq!(
            tree.node_fragments(tree.root().unwrap())
                .get(0)
                .map(|f| f.face().0),
            Some(root as u32)
        );
    }
}

/// A grid of unit cubes, `nx * ny * nz`, one unit apart.
fn cube_grid(nx: usize, ny: usize, nz: usize, gap: f64) -> SceneBuilder {
    let mut b = SceneBuilder::new("grid");
    let m = b.material("grey", [0.6, 0.6, 0.6]);
    let step = 1.0 + gap;
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                let centre = DVec3::new(i as f64, j as f64, k as f64) * step + DVec3::splat(0.5);
                b.cuboid(centre, [DVec3::X * 0.5, DVec3::Y * 0.5, DVec3::Z * 0.5], m);
            }
        }
    }
    b
}

#[test]
fn an_axis_aligned_grid_of_cubes_never_splits() {
    // Every face lies in a plane x, y or z = a whole number of steps (or one unit more),
    // and no cube reaches across such a plane: it touches it at a face or misses it. So no
    // plane any heuristic can pick splits anything: 0 splits, 6 fragments per cube.
    for gap in [1.0, 0.0] {
        let grid = cube_grid(3, 2, 2, gap)
            .finish(&SceneOptions::default())
            .unwrap();
        for heuristic in Heuristic::catalogue() {
            let tree = build(
                &grid,
                BuildOptions::for_scene(&grid).with_heuristic(heuristic),
            );
            assert_eq!(tree.splits(), 0, "{heuristic}, gap {gap}");
            assert_eq!(tree.fragments().len(), 6 * 12);
        }
    }
}

fn quad(b: &mut SceneBuilder, corners: [[f64; 3]; 4]) {
    let m = b.material("quad", [0.8, 0.4, 0.3]);
    b.face(corners.iter().map(|&c| DVec3::from(c)).collect(), m);
}

#[test]
fn two_crossing_quads_split_once() {
    // An X seen from above: whichever is the root cuts the other in two, and the two
    // halves are then alone on their sides. 1 split, 3 fragments, for every heuristic.
    let mut b = SceneBuilder::new("x");
    quad(
        &mut b,
        [[-1., 0., -1.], [1., 0., 1.], [1., 1., 1.], [-1., 1., -1.]],
    );
    quad(
        &mut b,
        [[-1., 0., 1.], [1., 0., -1.], [1., 1., -1.], [-1., 1., 1.]],
    );
    let x = b.finish(&SceneOptions::default()).unwrap();
    for heuristic in Heuristic::catalogue() {
        let tree = build(&x, BuildOptions::for_scene(&x).with_heuristic(heuristic));
        assert_eq!(
            (tree.splits(), tree.fragments().len()),
            (1, 3),
            "{heuristic}"
        );
    }
}

#[test]
fn three_mutually_piercing_rectangles_split_four_times() {
    // The root (any of the three, by symmetry) cuts the other two: 2 splits. On each side
    // a piece of each remains, and each piece's plane still cuts the other's piece: one
    // more split per side. 4 splits, 7 fragments, for every heuristic.
    let crossing = scene("crossing");
    for heuristic in Heuristic::catalogue() {
        let tree = build(
            &crossing,
            BuildOptions::for_scene(&crossing).with_heuristic(heuristic),
        );
        assert_eq!(
            (tree.splits(), tree.fragments().len()),
            (4, 7),
            "{heuristic}"
        );
    }
}

#[test]
fn a_floor_through_a_row_of_cubes_splits_their_walls() {
    // Three separated unit cubes in a row and a big horizontal quad at half their height,
    // forced as the root. The quad's plane cuts the four vertical faces of each cube:
    // 3 x 4 = 12 splits. Below the root no plane cuts anything: the cubes are separated
    // along x, their z-faces are coplanar, and the remaining pieces only touch the planes.
    let mut b = cube_grid(3, 1, 1, 1.0);
    quad(
        &mut b,
        [
            [-1., 0.5, -1.],
            [-1., 0.5, 2.],
            [6., 0.5, 2.],
            [6., 0.5, -1.],
        ],
    );
    let scene = b.finish(&SceneOptions::default()).unwrap();
    let floor = scene.polygons().len() - 1;
    for heuristic in Heuristic::catalogue() {
        let options = BuildOptions {
            root_splitter: Some(floor),
            ..BuildOptions::for_scene(&scene).with_heuristic(heuristic)
        };
        let tree = build(&scene, options);
        assert_eq!(tree.splits(), 12, "{heuristic}");
    }
}

#[test]
fn same_inputs_give_the_same_tree_whatever_the_thread_count() {
    let bunny = scene("bunny");
    for heuristic in [
        Heuristic::FewestSplits,
        Heuristic::Sampled { k: 32 },
        Heuristic::Weighted { weight: 11.0 },
    ] {
        let options = BuildOptions::for_scene(&bunny).with_heuristic(heuristic);
        let parallel = BspTree::build_scene(&bunny, &options).unwrap();
        let again = BspTree::build_scene(&bunny, &options).unwrap();
        let one_thread = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| BspTree::build_scene(&bunny, &options).unwrap());
        for other in [&again, &one_thread] {
            assert_eq!(parallel.nodes(), other.nodes(), "{heuristic}");
            assert_eq!(parallel.fragments(), other.fragments(), "{heuristic}");
        }
    }
}

#[test]
fn look_ahead_trees_improve_on_weighted_ones_and_do_not_depend_on_threads() {
    // Rollouts judge the weighted rule's own choice among others, so a pilot tree is
    // never larger than the weighted tree; on a small terrain (128 triangles, which the
    // weighted rule cuts needlessly near the root) looking ahead pays. Rollouts cost a
    // build per candidate: the teapot and the bunny are left to the benches.
    // Without free planes: with them, a terrain is never split at all.
    let terrain = scene("terrain:8");
    let build = |heuristic| {
        let options = BuildOptions {
            separate: false,
            ..BuildOptions::for_scene(&terrain).with_heuristic(heuristic)
        };
        BspTree::build_scene(&terrain, &options).unwrap()
    };
    let weighted = build(Heuristic::Weighted { weight: 8.0 });
    for heuristic in [
        Heuristic::Pilot { weight: 8.0 },
        Heuristic::FastPilot { weight: 8.0 },
    ] {
        let looked_ahead = build(heuristic);
        assert!(
            looked_ahead.fragments().len() < weighted.fragments().len(),
            "{heuristic}: {} >= {}",
            looked_ahead.fragments().len(),
            weighted.fragments().len()
        );
        let one_thread = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| build(heuristic));
        assert_eq!(looked_ahead.nodes(), one_thread.nodes(), "{heuristic}");
        assert_eq!(
            looked_ahead.fragments(),
            one_thread.fragments(),
            "{heuristic}"
        );
    }
}

#[test]
fn seeds_change_random_trees_and_only_them() {
    let teapot = scene("teapot");
    let build_with = |heuristic, seed| {
        let options = BuildOptions {
            seed,
            ..BuildOptions::for_scene(&teapot).with_heuristic(heuristic)
        };
        BspTree::build_scene(&teapot, &options)
            .unwrap()
            .fragments()
            .len()
    };
    assert_ne!(
        build_with(Heuristic::Random, 1),
        build_with(Heuristic::Random, 2)
    );
    assert_eq!(
        build_with(Heuristic::Random, 5),
        build_with(Heuristic::Random, 5)
    );
    assert_eq!(
        build_with(Heuristic::FewestSplits, 1),
        build_with(Heuristic::FewestSplits, 2)
    );
}

#[test]
fn every_heuristic_is_valid_and_matches_the_reference_on_every_builtin_scene() {
    // The look-ahead heuristics build a tree per candidate: minutes on the real meshes in
    // a test build, so they are checked on the small scenes only.
    for name in [
        "teapot",
        "bunny",
        "cube",
        "cyclic",
        "crossing",
        "seed",
        "terrain:8",
    ] {
        let scene = scene(name);
        let small = scene.polygons().len() <= 200;
        for heuristic in Heuristic::catalogue() {
            if heuristic.looks_ahead() && !small {
                continue;
            }
            let tree = checked_tree(&scene, heuristic);
            for view in check_views(&scene, &[], 6, (240, 180)) {
                let c = compare_bsp(&tree, &scene, &view.camera, DepthPrecision::F32);
                assert_eq!(
                    c.interior_differing, 0,
                    "{name} {heuristic} {:?}",
                    view.kind
                );
            }
        }
    }
}

fn report(args: &[&str], threads: Option<&str>) -> String {
    let mut command = Command::new(env!("CARGO_BIN_EXE_bspaint"));
    command.arg("report").args(args);
    if let Some(n) = threads {
        command.env("RAYON_NUM_THREADS", n);
    }
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn json_is_byte_identical_run_to_run_and_has_the_stable_keys() {
    // Without free planes, so that the terrain's heuristics differ.
    let args = [
        "terrain:8",
        "seed",
        "--all-heuristics",
        "--format",
        "json",
        "--no-timing",
        "--no-separation",
    ];
    let first = report(&args, None);
    assert_eq!(first, report(&args, None));
    assert_eq!(first, report(&args, Some("1")));
    let rows: serde_json::Value = serde_json::from_str(&first).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 2 * Heuristic::catalogue().len());
    for key in [
        "scene",
        "heuristic",
        "input_polygons",
        "dropped",
        "fragments",
        "splits",
        "nodes",
        "max_depth",
        "mean_depth",
        "balance",
        "build_ms",
        "tolerance",
        "leaves",
        "memory_bytes",
        "free_planes",
        "peak_bytes",
    ] {
        assert!(rows[0].get(key).is_some(), "missing {key}");
    }
    assert!(
        rows.iter()
            .all(|r| r["free_planes"] == 0 && r["peak_bytes"].is_null())
    );
    // Sorted by fragments within each scene (the terrain's heuristics differ).
    let terrain: Vec<u64> = rows
        .iter()
        .filter(|r| r["scene"] == "terrain:8")
        .map(|r| r["fragments"].as_u64().unwrap())
        .collect();
    assert!(terrain.windows(2).all(|w| w[0] <= w[1]));
    assert!(terrain.first() < terrain.last(), "{terrain:?}");
}

#[test]
fn text_and_csv_reports_and_dot() {
    let text = report(&["seed", "--all-heuristics"], None);
    assert!(text.contains("best: fragments"));
    assert!(text.lines().last().unwrap().starts_with("best_fragments="));
    let csv = report(&["seed", "crossing", "--format", "csv"], None);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3);
    assert!(
        lines[0]
            .starts_with("scene,heuristic,seed,tolerance,input_polygons,dropped,fragments,splits")
    );
    assert!(lines[2].starts_with("crossing,fewest-splits,0,"));
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("report-dot");
    std::fs::create_dir_all(&dir).unwrap();
    let dot = dir.join("seed.dot");
    // The textbook tree: every plane a polygon's own.
    report(
        &["seed", "--dot", dot.to_str().unwrap(), "--no-separation"],
        None,
    );
    let dot = std::fs::read_to_string(dot).unwrap();
    assert!(dot.starts_with("digraph bsp {"));
    assert_eq!(
        dot.matches(" -> ").count(),
        2,
        "three nodes, two edges:\n{dot}"
    );
    assert!(
        dot.contains("label=\"front\"") && dot.contains("z -5.000 = 0") || dot.contains("z -5.000")
    );
}

#[test]
fn the_peak_memory_of_a_build_covers_its_tree() {
    // A process of its own, so no other test moves the high-water mark.
    let json = report(&["terrain:64", "--format", "json"], None);
    let rows: serde_json::Value = serde_json::from_str(&json).unwrap();
    let row = &rows.as_array().unwrap()[0];
    let tree = row["memory_bytes"].as_u64().unwrap();
    assert!(row["free_planes"].as_u64().unwrap() > 0, "{row}");
    match row["peak_bytes"].as_u64() {
        // The scene's polygons and the tree were both resident at the build's end.
        Some(peak) => assert!(peak > 2 * tree, "peak {peak}, tree {tree}"),
        None => assert!(
            !std::path::Path::new("/proc/self/clear_refs").exists(),
            "{row}"
        ),
    }
}
