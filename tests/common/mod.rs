//! Helpers shared by the integration tests: scene loading, a brute-force occlusion oracle.
#![allow(dead_code)]

use bspaint::{BspTree, BuildOptions, Heuristic, Polygon, Scene, SceneOptions};
use glam::DVec3;

/// Loads a built-in or generated scene, panicking with its error.
pub fn scene(name: &str) -> Scene {
    bspaint::scene::load(name, &SceneOptions::default())
        .unwrap_or_else(|e| panic!("loading {name}: {e}"))
}

/// Builds with the scene's defaults and a heuristic, checks the tree, returns it.
pub fn checked_tree(scene: &Scene, heuristic: Heuristic) -> BspTree {
    let options = BuildOptions::for_scene(scene).with_heuristic(heuristic);
    let tree = BspTree::build_scene(scene, &options).expect("build");
    tree.assert_well_formed();
    tree.validate_coverage(scene.polygons())
        .unwrap_or_else(|e| panic!("{}: {e}", scene.name()));
    tree
}

/// Points on a convex polygon, pulled 2% towards its centroid so none lies on an edge:
/// the centroid, shrunk vertices and edge midpoints, and `extra` pseudo-random points.
pub fn samples(polygon: &Polygon, extra: usize, seed: u64) -> Vec<DVec3> {
    let vs = polygon.vertices();
    let c = polygon.centroid();
    let shrink = |p: DVec3| c + (p - c) * 0.98;
    let mut out = vec![c];
    for (i, &v) in vs.iter().enumerate() {
        let w = vs[(i + 1) % vs.len()];
        out.push(shrink(v));
        out.push(shrink((v + w) * 0.5));
    }
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut unit = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..extra {
        // A random point of a random fan triangle.
        let k = 1 + ((unit() * (vs.len() - 2) as f64) as usize).min(vs.len() - 3);
        let (mut u, mut v) = (unit(), unit());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        out.push(shrink(
            vs[0] + (vs[k] - vs[0]) * u + (vs[k + 1] - vs[0]) * v,
        ));
    }
    out
}

/// Whether `p` lies inside the convex polygon by more than `margin` from every edge.
pub fn strictly_inside(polygon: &Polygon, p: DVec3, margin: f64) -> bool {
    let n = polygon.plane().normal();
    let vs = polygon.vertices();
    (0..vs.len()).all(|i| {
        let (a, b) = (vs[i], vs[(i + 1) % vs.len()]);
        let edge = b - a;
        edge.cross(p - a).dot(n) > margin * edge.length()
    })
}

/// The ray parameter where `eye + t (q - eye)` meets the polygon's plane, if it does
/// inside the polygon (by `margin`).
fn hit(polygon: &Polygon, eye: DVec3, q: DVec3, margin: f64) -> Option<f64> {
    let plane = polygon.plane();
    let direction = q - eye;
    let denominator = plane.normal().dot(direction);
    if denominator.abs() < 1e-12 {
        return None;
    }
    let t = -plane.signed_distance(eye) / denominator;
    let point = eye + direction * t;
    strictly_inside(polygon, point, margin).then_some(t)
}

/// The brute-force oracle: whether some ray from the eye meets `a` clearly before `b`
/// (so `a` can hide part of `b`), tried through sample points of both polygons.
pub fn can_hide(
    a: &Polygon,
    b: &Polygon,
    a_samples: &[DVec3],
    b_samples: &[DVec3],
    eye: DVec3,
    margin: f64,
) -> bool {
    can_hide_where(a, b, a_samples, b_samples, eye, margin, &|_| true)
}

/// As [`can_hide`], counting only hits on `a` where `visible` holds (samples are assumed
/// filtered already).
fn can_hide_where(
    a: &Polygon,
    b: &Polygon,
    a_samples: &[DVec3],
    b_samples: &[DVec3],
    eye: DVec3,
    margin: f64,
    visible: &dyn Fn(DVec3) -> bool,
) -> bool {
    const CLEARLY: f64 = 1e-6;
    let through_b = b_samples.iter().any(|&q| {
        hit(a, eye, q, margin)
            .is_some_and(|t| t > CLEARLY && t < 1.0 - CLEARLY && visible(eye + (q - eye) * t))
    });
    through_b
        || a_samples
            .iter()
            .any(|&p| hit(b, eye, p, margin).is_some_and(|t| t > 1.0 + CLEARLY))
}

/// Checks a drawing order (painter's: later on top) against the oracle; returns the first
/// pair drawn the wrong way round, as positions in the order.
pub fn first_order_violation(
    order: &[&Polygon],
    eye: DVec3,
    margin: f64,
) -> Option<(usize, usize)> {
    first_violation_where(order, eye, margin, |_| true)
}

/// As [`first_order_violation`], but only for what a camera can see: points (on both
/// polygons) nearer than the near plane or outside the image do not count.
pub fn first_visible_violation(
    order: &[&Polygon],
    camera: &bspaint::Camera,
    margin: f64,
) -> Option<(usize, usize)> {
    let (eye, forward, near) = (camera.eye(), camera.forward(), camera.near());
    let (w, h) = (f64::from(camera.width()), f64::from(camera.height()));
    let in_image = move |p: DVec3| {
        camera
            .project_point(p)
            .is_some_and(|(s, _)| s.x >= 0.0 && s.x <= w && s.y >= 0.0 && s.y <= h)
    };
    first_violation_where(order, eye, margin, move |p| {
        (p - eye).dot(forward) > near && in_image(p)
    })
}

fn first_violation_where(
    order: &[&Polygon],
    eye: DVec3,
    margin: f64,
    visible: impl Fn(DVec3) -> bool,
) -> Option<(usize, usize)> {
    let samples: Vec<Vec<DVec3>> = order
        .iter()
        .enumerate()
        .map(|(i, p)| {
            samples(p, 24, i as u64 + 1)
                .into_iter()
                .filter(|&q| visible(q))
                .collect()
        })
        .collect();
    for later in 0..order.len() {
        for earlier in 0..later {
            // The earlier-drawn one must not be able to hide the later one.
            if can_hide_where(
                order[earlier],
                order[later],
                &samples[earlier],
                &samples[later],
                eye,
                margin,
                &visible,
            ) {
                return Some((earlier, later));
            }
        }
    }
    None
}
