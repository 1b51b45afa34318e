//! Ear-clipping triangulation of faces that are not convex or not planar.

use glam::{DVec2, DVec3};

/// Triangulates a ring of points by ear clipping, in the plane perpendicular to `normal`.
///
/// The ring should be simple when projected along `normal` and wind counter-clockwise
/// around it (as the Newell normal of the ring makes it). Each triangle is three indices
/// into `points`, counter-clockwise around `normal`. Self-intersecting rings have no proper
/// triangulation; for those the clipper falls back to cutting the least-reflex vertex, so it
/// always returns `points.len() - 2` triangles and terminates.
#[must_use]
pub fn ear_clip(points: &[DVec3], normal: DVec3) -> Vec<[usize; 3]> {
    if points.len() < 3 {
        return Vec::new();
    }
    let flat = project_to_plane(points, normal);
    let mut ring: Vec<usize> = (0..points.len()).collect();
    let mut triangles = Vec::with_capacity(points.len() - 2);
    while ring.len() > 3 {
        let at = find_ear(&flat, &ring).unwrap_or_else(|| least_reflex(&flat, &ring));
        let n = ring.len();
        triangles.push([ring[(at + n - 1) % n], ring[at], ring[(at + 1) % n]]);
        ring.remove(at);
    }
    triangles.push([ring[0], ring[1], ring[2]]);
    triangles
}

/// 2D coordinates of the points in an orthonormal basis `(u, v)` of the plane with
/// `u × v = normal`, so counter-clockwise around `normal` stays counter-clockwise.
fn project_to_plane(points: &[DVec3], normal: DVec3) -> Vec<DVec2> {
    let n = normal.normalize_or(DVec3::Z);
    let u = n.any_orthonormal_vector();
    let v = n.cross(u);
    points
        .iter()
        .map(|p| DVec2::new(p.dot(u), p.dot(v)))
        .collect()
}

fn cross(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a - o).perp_dot(b - o)
}

/// The position in `ring` of a vertex whose triangle with its neighbours is convex and
/// holds no other vertex of the ring.
fn find_ear(flat: &[DVec2], ring: &[usize]) -> Option<usize> {
    let n = ring.len();
    (0..n).find(|&i| {
        let (a, b, c) = (
            flat[ring[(i + n - 1) % n]],
            flat[ring[i]],
            flat[ring[(i + 1) % n]],
        );
        cross(a, b, c) > 0.0
            && ring.iter().enumerate().all(|(j, &k)| {
                let is_corner = j == i || j == (i + 1) % n || j == (i + n - 1) % n;
                is_corner || !inside_or_on(flat[k], a, b, c)
            })
    })
}

fn inside_or_on(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> bool {
    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
}

/// Fallback for rings with no ear: the vertex with the largest turn to the left.
fn least_reflex(flat: &[DVec2], ring: &[usize]) -> usize {
    let n = ring.len();
    let turn = |i: usize| {
        cross(
            flat[ring[(i + n - 1) % n]],
            flat[ring[i]],
            flat[ring[(i + 1) % n]],
        )
    };
    (0..n)
        .max_by(|&i, &j| turn(i).total_cmp(&turn(j)))
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::polygon_area;

    fn area_of(points: &[DVec3], triangles: &[[usize; 3]]) -> f64 {
        triangles
            .iter()
            .map(|t| polygon_area(&[points[t[0]], points[t[1]], points[t[2]]]))
            .sum()
    }

    #[test]
    fn concave_l_shape_keeps_its_area() {
        let l: Vec<DVec3> = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ]
        .iter()
        .map(|&[x, y]| DVec3::new(x, y, 0.0))
        .collect();
        let tris = ear_clip(&l, DVec3::Z);
        assert_eq!(tris.len(), 4);
        assert!((area_of(&l, &tris) - 3.0).abs() < 1e-12);
        // Every triangle winds counter-clockwise around +z.
        for t in &tris {
            let n = (l[t[1]] - l[t[0]]).cross(l[t[2]] - l[t[0]]);
            assert!(n.z > 0.0);
        }
    }

    #[test]
    fn self_intersecting_ring_still_terminates() {
        let bowtie = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        assert_eq!(ear_clip(&bowtie, DVec3::Z).len(), 2);
    }
}
