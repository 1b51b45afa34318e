//! The fewest fragments of any auto-partition, by branch and bound: equal to an unpruned
//! search on tiny scenes, never more than any heuristic's tree, and exact on known cases.

use bspaint::bsp::optimal::fewest_fragments;
use bspaint::geom::{Polygon, Split, Tolerance};
use bspaint::lab::optimal::{gap_rows, patch};
use bspaint::{Heuristic, SceneOptions};

/// Every auto-partition tried, nothing pruned: the fewest fragments.
fn exhaustive(region: &[Polygon], tolerance: Tolerance) -> usize {
    if region.len() <= 1 {
        return region.len();
    }
    let mut best = usize::MAX;
    for splitter in region {
        let (mut in_plane, mut front, mut back) = (0, Vec::new(), Vec::new());
        for p in region {
            match p.split(splitter.plane(), tolerance) {
                Split::Coplanar(_) => in_plane += 1,
                Split::Front => front.push(p.clone()),
                Split::Back => back.push(p.clone()),
                Split::Spanning { front: f, back: b } => {
                    front.push(f);
                    back.push(b);
                }
            }
        }
        best = best.min(in_plane + exhaustive(&front, tolerance) + exhaustive(&back, tolerance));
    }
    best
}

fn scene(name: &str) -> bspaint::Scene {
    bspaint::scene::load(name, &SceneOptions::default()).unwrap()
}

#[test]
fn branch_and_bound_finds_what_an_unpruned_search_finds() {
    for (name, n) in [("crossing", 3), ("seed", 3), ("cube", 6), ("pierce:3", 3)] {
        let s = scene(name);
        assert_eq!(s.polygons().len(), n, "{name}");
        let tolerance = s.tolerance();
        let optimum = fewest_fragments(s.polygons(), tolerance, None, 1_000_000).unwrap();
        assert_eq!(
            optimum.fragments,
            exhaustive(s.polygons(), tolerance),
            "{name}"
        );
    }
    for seed in 1..=3 {
        let polygons = patch(&scene("teapot"), 6, seed);
        let tolerance = scene("teapot").tolerance();
        let optimum = fewest_fragments(&polygons, tolerance, None, 1_000_000).unwrap();
        assert_eq!(
            optimum.fragments,
            exhaustive(&polygons, tolerance),
            "patch {seed}"
        );
    }
}

#[test]
fn known_optima() {
    let optimum = |name: &str| {
        let s = scene(name);
        fewest_fragments(s.polygons(), s.tolerance(), None, 1_000_000)
            .unwrap()
            .fragments
    };
    // The seed's third wall forces a split only as the root: the best tree has none.
    assert_eq!(optimum("seed"), 3);
    // A convex solid never needs one.
    assert_eq!(optimum("cube"), 6);
    // Three rectangles crossing at one point, each pair along a line: whichever is the
    // root cuts the other two in half, and on each side the two halves still cross, so one
    // more cut each: 1 + 2 * (1 + 2) = 7.
    assert_eq!(optimum("crossing"), 7);
}

#[test]
fn no_heuristic_beats_the_optimum() {
    let heuristics = [
        Heuristic::FewestSplits,
        Heuristic::Sampled { k: 8 },
        Heuristic::Weighted { weight: 11.0 },
        Heuristic::Pilot { weight: 11.0 },
        Heuristic::FastPilot { weight: 11.0 },
        Heuristic::Balanced,
        Heuristic::First,
    ];
    let rows = gap_rows(&heuristics, |_| {}).unwrap();
    assert!(rows.len() >= heuristics.len() * 10);
    for row in &rows {
        assert!(row.fragments >= row.optimal, "{row:?}");
        assert!(row.optimal >= row.polygons, "{row:?}");
    }
    // And the search is not trivially the heuristics' own answer: somewhere a heuristic
    // is beaten.
    assert!(
        rows.iter().any(|r| r.fragments > r.optimal),
        "no gap anywhere"
    );
}
