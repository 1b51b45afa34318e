//! Baseline drawing orders without a tree: depth sorts of the scene's polygons.
//!
//! These are what painters without a BSP do, and where they fail is the point of
//! comparing them: no sort of whole polygons can order cyclic overlaps or polygons that
//! pierce each other.
//!
//! - [`SortKey::Centroid`]: by the distance from the eye to each polygon's centroid, as
//!   matplotlib's mplot3d and three.js's SVGRenderer do.
//! - [`SortKey::FarthestVertex`]: by the distance to each polygon's farthest vertex.
//! - [`newell_order`]: Newell, Newell and Sancha's sort (1972): a depth sort repaired by
//!   overlap tests, which moves a polygon that must come later behind the one it obscures.
//!   Like the original it works on the visible scene: each polygon is first clipped to the
//!   near plane and its projection to the image, so that unseen parts create no false
//!   conflicts; polygons with nothing left are not drawn. The original splits polygons to break cycles; this
//!   baseline does not split. Its tests
//!   are conservative (they can fail to prove an order that is right), so instead of the
//!   classic "moved twice means a cycle" each polygon may be moved a few times
//!   ([`NEWELL_MOVES`]); past that it is taken to be in a cycle and keeps its place.

use glam::{DVec2, DVec3};

use crate::camera::Camera;
use crate::geom::{Polygon, PolygonRef, Tolerance, Viewpoint, clip_convex};
use crate::raster::{OrderSource, SceneView};

/// What a plain depth sort sorts by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SortKey {
    /// Distance from the eye (depth along the view, orthographic) to the polygon's centroid.
    Centroid,
    /// Distance from the eye to the polygon's farthest vertex.
    FarthestVertex,
}

/// A baseline drawing order as an order source: a plain depth sort, or Newell's method
/// ([`newell_order`]). Back faces are drawn whatever `cull_back_faces` says.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Baseline {
    /// Whole polygons sorted by one depth each ([`depth_sorted`]).
    DepthSort(SortKey),
    /// Newell, Newell and Sancha's sort with overlap tests.
    Newell,
}

impl OrderSource for Baseline {
    fn order<'a>(&'a self, view: &SceneView<'a>, out: &mut Vec<PolygonRef<'a>>) {
        let polygons = view.scene.polygons();
        match *self {
            Baseline::DepthSort(key) => {
                let sorted = depth_sorted(polygons, view.camera.viewpoint(), key);
                out.extend(sorted.into_iter().map(PolygonRef::from));
            }
            Baseline::Newell => {
                let sorted = newell_order(polygons, &view.camera, view.scene.tolerance());
                out.extend(sorted.into_iter().map(PolygonRef::from));
            }
        }
    }
}

/// The polygons farthest first by `key` (ties keep scene order).
#[must_use]
pub fn depth_sorted(
    polygons: &[Polygon],
    viewpoint: impl Into<Viewpoint>,
    key: SortKey,
) -> Vec<&Polygon> {
    let viewpoint = viewpoint.into();
    let distance = |p: &Polygon| match key {
        SortKey::Centroid => viewpoint.distance_key(p.centroid()),
        SortKey::FarthestVertex => p
            .vertices()
            .iter()
            .map(|&v| viewpoint.distance_key(v))
            .fold(f64::NEG_INFINITY, f64::max),
    };
    let mut keyed: Vec<(f64, &Polygon)> = polygons.iter().map(|p| (distance(p), p)).collect();
    keyed.sort_by(|a, b| b.0.total_cmp(&a.0));
    keyed.into_iter().map(|(_, p)| p).collect()
}

/// A polygon as Newell's tests see it: the part of it beyond the near plane (the only part
/// that can be seen, and so the only one whose order matters), its depth range along the
/// view direction, and its screen polygon (clipped to the image) and bounding box.
struct Extent<'a> {
    polygon: &'a Polygon,
    visible: Vec<DVec3>,
    near: f64,
    far: f64,
    screen: Vec<DVec2>,
    lo: DVec2,
    hi: DVec2,
}

impl<'a> Extent<'a> {
    /// `None` when no part of the polygon is beyond the near plane and inside the image.
    fn new(polygon: &'a Polygon, camera: &Camera) -> Option<Self> {
        let (eye, forward) = (camera.eye(), camera.forward());
        let depth = |v: DVec3| (v - eye).dot(forward);
        let mut visible = Vec::with_capacity(polygon.vertices().len() + 1);
        clip_convex(polygon.vertices(), &mut visible, |v| {
            depth(v) - camera.near()
        });
        if visible.len() < 3 {
            return None;
        }
        let (near, far) = visible
            .iter()
            .map(|&v| depth(v))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(n, f), d| {
                (n.min(d), f.max(d))
            });
        let projected: Vec<DVec2> = visible
            .iter()
            .filter_map(|&v| camera.project_point(v).map(|(p, _)| p))
            .collect();
        if projected.len() != visible.len() {
            return None;
        }
        // Only the part inside the image can overlap anything that shows.
        let (w, h) = (f64::from(camera.width()), f64::from(camera.height()));
        let mut screen = projected;
        for (axis, limit) in [
            (DVec2::X, 0.0),
            (-DVec2::X, -w),
            (DVec2::Y, 0.0),
            (-DVec2::Y, -h),
        ] {
            let mut clipped = Vec::with_capacity(screen.len() + 1);
            clip_convex(&screen, &mut clipped, |p| p.dot(axis) - limit);
            screen = clipped;
        }
        if screen.len() < 3 {
            return None;
        }
        let (lo, hi) = screen
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        Some(Self {
            polygon,
            visible,
            near,
            far,
            screen,
            lo,
            hi,
        })
    }
}

/// How many times [`newell_order`] may move one polygon to the head of the list.
pub const NEWELL_MOVES: u8 = 4;

/// Newell, Newell and Sancha's order for the camera: farthest first, repaired by the
/// overlap tests; no polygon is split.
#[must_use]
pub fn newell_order<'a>(
    polygons: &'a [Polygon],
    camera: &Camera,
    tolerance: Tolerance,
) -> Vec<&'a Polygon> {
    // Polygons wholly nearer than the near plane or outside the image are not drawn at
    // all: leave them out.
    let mut list: Vec<Extent<'a>> = polygons
        .iter()
        .filter_map(|p| Extent::new(p, camera))
        .collect();
    // Farthest first by each polygon's farthest point.
    list.sort_by(|a, b| b.far.total_cmp(&a.far));
    let mut moves = vec![0u8; list.len()];
    let mut out = Vec::with_capacity(list.len());
    let mut head = 0;
    while head < list.len() {
        let mut swapped = false;
        let mut k = head + 1;
        // Ahead of the head are first the polygons moved there (in no depth order), then
        // the rest, still sorted by farthest point. Only polygons whose depth range
        // reaches beyond the head's nearest point matter, so in the sorted part the first
        // that does not ends the search.
        while k < list.len() {
            if list[k].far <= list[head].near {
                if moves[k] == 0 {
                    break;
                }
                k += 1;
                continue;
            }
            let (p, q) = (&list[head], &list[k]);
            if !may_obscure(p, q, camera.viewpoint(), tolerance) {
                k += 1;
                continue;
            }
            // P may hide part of Q. If Q can go first, move it to the head. A polygon
            // moved too often is taken to be in a cycle, which only splitting could
            // break: it stays where it is.
            if moves[k] < NEWELL_MOVES && !may_obscure(q, p, camera.viewpoint(), tolerance) {
                let q = list.remove(k);
                let count = moves.remove(k);
                list.insert(head, q);
                moves.insert(head, count + 1);
                swapped = true;
                break;
            }
            k += 1;
        }
        if !swapped {
            out.push(list[head].polygon);
            head += 1;
        }
    }
    out
}

/// Whether `p` may be in front of `q` where they overlap on screen, which would make
/// drawing `p` before `q` wrong. `false` as soon as one of Newell's tests proves that
/// drawing `p` first is safe.
fn may_obscure(p: &Extent<'_>, q: &Extent<'_>, viewpoint: Viewpoint, tolerance: Tolerance) -> bool {
    // 1. P entirely farther than Q.
    if p.near >= q.far {
        return false;
    }
    // 2, 3. Screen boxes apart.
    if p.hi.x <= q.lo.x || q.hi.x <= p.lo.x || p.hi.y <= q.lo.y || q.hi.y <= p.lo.y {
        return false;
    }
    // 4. P wholly on the far side of Q's plane from the eye.
    let eps = tolerance.get();
    let q_plane = q.polygon.plane();
    let eye_side = viewpoint.side(q_plane).signum();
    if p.visible
        .iter()
        .all(|&v| q_plane.signed_distance(v) * eye_side <= eps)
    {
        return false;
    }
    // 5. Q wholly on the eye's side of P's plane.
    let p_plane = p.polygon.plane();
    let eye_side = viewpoint.side(p_plane).signum();
    if q.visible
        .iter()
        .all(|&v| p_plane.signed_distance(v) * eye_side >= -eps)
    {
        return false;
    }
    // 6. Screen projections apart.
    convex_overlap(&p.screen, &q.screen)
}

/// Whether two convex screen polygons overlap in their interiors (separating axes).
fn convex_overlap(a: &[DVec2], b: &[DVec2]) -> bool {
    let separated_by_edges_of = |poly: &[DVec2], other: &[DVec2]| {
        (0..poly.len()).any(|i| {
            let edge = poly[(i + 1) % poly.len()] - poly[i];
            let axis = edge.perp();
            let project = |points: &[DVec2]| {
                points
                    .iter()
                    .map(|p| p.dot(axis))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                        (lo.min(d), hi.max(d))
                    })
            };
            let (a0, a1) = project(poly);
            let (b0, b1) = project(other);
            a1 <= b0 || b1 <= a0
        })
    };
    !(separated_by_edges_of(a, b) || separated_by_edges_of(b, a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{SceneOptions, load};

    #[test]
    fn sorts_farthest_first() {
        let scene = load("seed", &SceneOptions::default()).unwrap();
        let eye = DVec3::new(2.0, 1.0, -6.0);
        for key in [SortKey::Centroid, SortKey::FarthestVertex] {
            let order: Vec<u32> = depth_sorted(scene.polygons(), eye, key)
                .iter()
                .map(|p| p.face().0)
                .collect();
            assert_eq!(order, [1, 2, 0], "{key:?}");
        }
    }

    #[test]
    fn newell_keeps_every_polygon_once() {
        let scene = load("cyclic", &SceneOptions::default()).unwrap();
        let camera = crate::camera::CameraSettings::default()
            .resolve(scene.bounds())
            .unwrap();
        let order = newell_order(scene.polygons(), &camera, scene.tolerance());
        assert_eq!(order.len(), scene.polygons().len());
        let mut faces: Vec<u32> = order.iter().map(|p| p.face().0).collect();
        faces.sort_unstable();
        faces.dedup();
        assert_eq!(faces.len(), scene.polygons().len());
    }

    #[test]
    fn convex_overlap_sees_separation() {
        let square = |x: f64| {
            vec![
                DVec2::new(x, 0.0),
                DVec2::new(x + 1.0, 0.0),
                DVec2::new(x + 1.0, 1.0),
                DVec2::new(x, 1.0),
            ]
        };
        assert!(convex_overlap(&square(0.0), &square(0.5)));
        assert!(!convex_overlap(&square(0.0), &square(1.0)));
        let diamond = vec![
            DVec2::new(2.0, 0.5),
            DVec2::new(2.6, 1.1),
            DVec2::new(2.0, 1.7),
            DVec2::new(1.4, 1.1),
        ];
        assert!(!convex_overlap(&square(0.0), &diamond));
    }
}
