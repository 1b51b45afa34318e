//! The fast build against a naive one: every optimisation of the splitter search
//! (bounding hierarchy, early outs, witnesses, carried-down scores, parallel scoring)
//! must choose exactly the planes a plain count would.

mod common;

use bspaint::geom::{Classification, Facing, Plane, Split};
use bspaint::{BspTree, BuildOptions, Heuristic, Polygon, Scene, Tolerance};
use common::scene;

/// A polygon with the input index of the face it came from (ties go to the lower).
#[derive(Clone)]
struct Item {
    polygon: Polygon,
    order: usize,
}

/// The cost pair a heuristic minimises, from plain counts.
fn cost(heuristic: Heuristic, splits: usize, front: usize, back: usize) -> (f64, f64) {
    let (s, imbalance) = (splits as f64, front.abs_diff(back) as f64);
    match heuristic {
        Heuristic::Balanced => (imbalance, s),
        Heuristic::Weighted { weight } => (weight * s + imbalance, 0.0),
        _ => (s, imbalance),
    }
}

fn naive_choice(items: &[Item], heuristic: Heuristic, tolerance: Tolerance) -> Plane {
    let mut best: Option<((f64, f64), usize, Plane)> = None;
    for candidate in items {
        let plane = *candidate.polygon.plane();
        let (mut splits, mut front, mut back) = (0, 0, 0);
        for item in items {
            match item.polygon.classify(&plane, tolerance) {
                Classification::Front => front += 1,
                Classification::Back => back += 1,
                Classification::Coplanar(_) => {}
                Classification::Spanning => {
                    splits += 1;
                    front += 1;
                    back += 1;
                }
            }
        }
        let key = (cost(heuristic, splits, front, back), candidate.order);
        if best.as_ref().is_none_or(|(c, o, _)| key < (*c, *o)) {
            best = Some((key.0, key.1, plane));
        }
    }
    best.expect("a node has polygons").2
}

/// The planes of a naive build in the fast build's node order (depth first, front
/// subtree first), and its fragment count.
fn naive_build(scene: &Scene, heuristic: Heuristic) -> (Vec<Plane>, usize) {
    let tolerance = scene.tolerance();
    let items: Vec<Item> = scene
        .polygons()
        .iter()
        .enumerate()
        .map(|(order, p)| Item {
            polygon: p.clone(),
            order,
        })
        .collect();
    let (mut planes, mut fragments) = (Vec::new(), 0);
    let mut stack = vec![items];
    while let Some(items) = stack.pop() {
        let plane = naive_choice(&items, heuristic, tolerance);
        planes.push(plane);
        let (mut front, mut back) = (Vec::new(), Vec::new());
        for item in items {
            match item.polygon.split(&plane, tolerance) {
                Split::Front => front.push(item),
                Split::Back => back.push(item),
                Split::Coplanar(Facing::Same | Facing::Opposite) => fragments += 1,
                Split::Spanning { front: f, back: b } => {
                    front.push(Item {
                        polygon: f,
                        order: item.order,
                    });
                    back.push(Item {
                        polygon: b,
                        order: item.order,
                    });
                }
            }
        }
        for side in [back, front] {
            if !side.is_empty() {
                stack.push(side);
            }
        }
    }
    (planes, fragments)
}

#[test]
fn the_fast_build_chooses_the_planes_a_plain_count_does() {
    let heuristics = [
        Heuristic::FewestSplits,
        Heuristic::Weighted { weight: 8.0 },
        Heuristic::Balanced,
    ];
    for name in [
        "soup:40:3",
        "soup:60:9",
        "sphere:2",
        "crossing",
        "cyclic",
        "terrain:6",
        "staircase:30",
    ] {
        let scene = scene(name);
        for heuristic in heuristics {
            // The plain count is an auto-partition: no free planes.
            let options = BuildOptions {
                separate: false,
                ..BuildOptions::for_scene(&scene).with_heuristic(heuristic)
            };
            let fast = BspTree::build_scene(&scene, &options).unwrap();
            let (planes, fragments) = naive_build(&scene, heuristic);
            let fast_planes: Vec<Plane> = fast.node_planes().copied().collect();
            assert_eq!(fast.fragments().len(), fragments, "{name} {heuristic}");
            assert_eq!(fast_planes, planes, "{name} {heuristic}");
        }
    }
}

#[test]
fn scoring_on_both_cores_chooses_the_same_planes() {
    // Big enough (1,500 polygons, 2.25 million plane-polygon pairs at the root) for the
    // top nodes to be scored in parallel.
    let scene = scene("soup:1500:5");
    let heuristic = Heuristic::FewestSplits;
    let options = BuildOptions {
        separate: false,
        ..BuildOptions::for_scene(&scene)
    };
    let fast = BspTree::build_scene(&scene, &options).unwrap();
    let (planes, fragments) = naive_build(&scene, heuristic);
    let fast_planes: Vec<Plane> = fast.node_planes().copied().collect();
    assert_eq!(fast.fragments().len(), fragments);
    assert_eq!(fast_planes, planes);
}
