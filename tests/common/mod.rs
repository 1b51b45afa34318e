//! Helpers shared by the integration tests: scene loading, pictures through the library's
//! one drawing path, a brute-force occlusion oracle, and running the binary.
#![allow(dead_code)]

#[cfg(feature = "cli")]
pub mod cli;

use bspaint::lab::check::{Comparison, Reference};
use bspaint::raster::{DepthPrecision, GivenOrder, IdImage, OrderSource};
use bspaint::{
    BspTree, BuildOptions, Camera, Heuristic, PaintOptions, Painter, Polygon, PolygonRef, Scene,
    SceneOptions,
};
use glam::DVec3;
use tiny_skia::Pixmap;

/// The built-in scenes' names, then a few generated ones of every kind the tests cover.
pub fn test_scenes() -> Vec<&'static str> {
    let builtin = bspaint::scene::BUILTIN_SCENES.iter().map(|(name, _)| *name);
    builtin
        .chain(["sphere:2", "terrain:12", "soup:60", "city:2"])
        .collect()
}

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

/// A camera at `eye` looking at `target` with y up: a vertical field of view in degrees,
/// an image size and the near and far distances.
pub fn camera(
    eye: [f64; 3],
    target: [f64; 3],
    fov: f64,
    size: (u32, u32),
    (near, far): (f64, f64),
) -> Camera {
    Camera::new(eye.into(), target.into(), DVec3::Y, fov, size, near, far).expect("a valid camera")
}

/// Paints any order source's order with the painter.
pub fn paint(
    source: &dyn OrderSource,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
) -> Pixmap {
    Painter::new().paint(source, scene, camera, options).clone()
}

/// The naive anti-aliased painter: each fragment back to front filled by tiny-skia with its
/// own coverage and alpha, over white; what conflation at shared edges looks like.
pub fn naive_paint(
    tree: &BspTree,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
) -> Pixmap {
    let mut frame = bspaint::raster::ProjectedFrame::new();
    bspaint::raster::project_fragments(
        tree.back_to_front(camera.eye()),
        scene,
        camera,
        options,
        &mut frame,
    );
    let mut pixmap = Pixmap::new(camera.width(), camera.height()).unwrap();
    pixmap.fill(tiny_skia::Color::WHITE);
    for p in frame.polygons() {
        let mut path = tiny_skia::PathBuilder::new();
        for (i, v) in frame.vertices(p).iter().enumerate() {
            if i == 0 {
                path.move_to(v.x as f32, v.y as f32);
            } else {
                path.line_to(v.x as f32, v.y as f32);
            }
        }
        path.close();
        let Some(path) = path.finish() else { continue };
        let mut paint = tiny_skia::Paint::default();
        paint.set_color_rgba8(p.colour[0], p.colour[1], p.colour[2], p.alpha);
        paint.anti_alias = true;
        let (rule, identity) = (
            tiny_skia::FillRule::Winding,
            tiny_skia::Transform::identity(),
        );
        pixmap.fill_path(&path, &paint, rule, identity, None);
    }
    pixmap
}

/// The painter's face-id image of any order source's order.
pub fn ids_of(source: &dyn OrderSource, scene: &Scene, camera: &Camera) -> IdImage {
    IdImage::from_pixmap(&paint(source, scene, camera, &PaintOptions::face_ids()))
}

/// The painter's face-id image for polygons in a given drawing order.
pub fn ids_in_order<'a, P: Into<PolygonRef<'a>>>(
    order: impl IntoIterator<Item = P>,
    scene: &Scene,
    camera: &Camera,
) -> IdImage {
    ids_of(&order.into_iter().collect::<GivenOrder>(), scene, camera)
}

/// The z-buffer reference's face-id image.
pub fn reference_ids(scene: &Scene, camera: &Camera, precision: DepthPrecision) -> IdImage {
    Reference::ZBuffer(precision).ids(scene, camera).0
}

/// The BSP painter's face-id image against the z-buffer's.
pub fn compare_bsp(
    tree: &BspTree,
    scene: &Scene,
    camera: &Camera,
    precision: DepthPrecision,
) -> Comparison {
    Comparison::new(
        &ids_of(tree, scene, camera),
        &reference_ids(scene, camera, precision),
    )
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

/// Lines of sight on which `a` comes clearly before `b` (so `a` can hide part of `b`):
/// each as the point on `a` and the point on `b`, found through sample points of both.
fn hits<'p>(
    a: &'p Polygon,
    b: &'p Polygon,
    a_samples: &'p [DVec3],
    b_samples: &'p [DVec3],
    eye: DVec3,
    margin: f64,
) -> impl Iterator<Item = (DVec3, DVec3)> + 'p {
    const CLEARLY: f64 = 1e-6;
    let through_b = b_samples.iter().filter_map(move |&q| {
        let t = hit(a, eye, q, margin)?;
        (t > CLEARLY && t < 1.0 - CLEARLY).then(|| (eye + (q - eye) * t, q))
    });
    let through_a = a_samples.iter().filter_map(move |&p| {
        let t = hit(b, eye, p, margin)?;
        (t > 1.0 + CLEARLY).then(|| (p, eye + (p - eye) * t))
    });
    through_b.chain(through_a)
}

/// The brute-force oracle: whether some line of sight meets `a` clearly before `b`.
pub fn can_hide(
    a: &Polygon,
    b: &Polygon,
    a_samples: &[DVec3],
    b_samples: &[DVec3],
    eye: DVec3,
    margin: f64,
) -> bool {
    hits(a, b, a_samples, b_samples, eye, margin)
        .next()
        .is_some()
}

/// Checks a drawing order (painter's: later on top) against the oracle; returns the first
/// pair drawn the wrong way round, as positions in the order.
pub fn first_order_violation<'p, P: Copy + Into<PolygonRef<'p>>>(
    order: &[P],
    eye: DVec3,
    margin: f64,
) -> Option<(usize, usize)> {
    let owned = owned(order);
    let order: Vec<&Polygon> = owned.iter().collect();
    first_violation_where(&order, eye, margin, |_| true, |_, _, _, _| false)
}

/// Owned copies of polygons, whether borrowed from a scene or from a tree.
pub fn owned<'p, P: Copy + Into<PolygonRef<'p>>>(polygons: &[P]) -> Vec<Polygon> {
    polygons.iter().map(|&p| p.into().to_polygon()).collect()
}

/// As [`first_order_violation`], but only for what a camera can see: points (on both
/// polygons) nearer than the near plane or outside the image do not count.
pub fn first_visible_violation<'p, P: Copy + Into<PolygonRef<'p>>>(
    order: &[P],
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
    let visible = move |p: DVec3| (p - eye).dot(forward) > near && in_image(p);
    let owned = owned(order);
    let order: Vec<&Polygon> = owned.iter().collect();
    first_violation_where(&order, eye, margin, visible, |_, _, _, _| false)
}

/// The tree's own guarantee, checked: fragments come out of the walk in an order that is
/// right for everything except what the tolerance allows. For two fragments, let `H` be
/// the plane of the node where their paths through the tree part. A fragment reaches the
/// wrong side of an ancestor's plane only within the tolerance, so a line of sight on which
/// the earlier-drawn one is in front is excused exactly when its point on that one is on
/// the later one's side of `H`, or its point on the later one on the earlier one's side,
/// within the tolerance. Any other such line of sight is an error.
pub fn first_violation_in_tree(tree: &BspTree, eye: DVec3, margin: f64) -> Option<(usize, usize)> {
    use bspaint::bsp::{NodeId, Order};
    let walk: Vec<(NodeId, Polygon)> = tree
        .traverse(eye, Order::BackToFront)
        .map(|(id, p)| (id, p.to_polygon()))
        .collect();
    let mut parent = vec![None; tree.nodes().len()];
    for (i, node) in tree.nodes().iter().enumerate() {
        for child in [node.front(), node.back()].into_iter().flatten() {
            parent[child.0 as usize] = Some(NodeId(i as u32));
        }
    }
    let separating = |mut u: NodeId, mut v: NodeId| {
        while u != v {
            if tree.node(u).depth() >= tree.node(v).depth() {
                u = parent[u.0 as usize].unwrap_or(u);
            } else {
                v = parent[v.0 as usize].unwrap_or(v);
            }
        }
        *tree.node_plane(u)
    };
    let eps = tree.tolerance().get();
    let slack = eps * (1.0 + 1e-9) + 1e-12;
    let order: Vec<&Polygon> = walk.iter().map(|(_, p)| p).collect();
    let excused = |earlier: usize, later: usize, on_earlier: DVec3, on_later: DVec3| {
        let plane = separating(walk[earlier].0, walk[later].0);
        // The side of the plane the later-drawn fragment is on (it is the eye's).
        let side = if plane.signed_distance(eye) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let a = plane.signed_distance(on_earlier) * side;
        let b = plane.signed_distance(on_later) * side;
        (a >= 0.0 && a <= slack) || (b <= 0.0 && b >= -slack)
    };
    first_violation_where(&order, eye, margin, |_| true, excused)
}

fn first_violation_where(
    order: &[&Polygon],
    eye: DVec3,
    margin: f64,
    visible: impl Fn(DVec3) -> bool,
    excused: impl Fn(usize, usize, DVec3, DVec3) -> bool,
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
            // The earlier-drawn one must not hide the later one.
            let mut wrong = hits(
                order[earlier],
                order[later],
                &samples[earlier],
                &samples[later],
                eye,
                margin,
            )
            .filter(|&(on_earlier, on_later)| visible(on_earlier) && visible(on_later))
            .filter(|&(on_earlier, on_later)| !excused(earlier, later, on_earlier, on_later));
            if wrong.next().is_some() {
                return Some((earlier, later));
            }
        }
    }
    None
}
