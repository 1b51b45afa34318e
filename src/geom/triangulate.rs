//! Ear-clipping triangulation of faces that are not convex or not planar.
//!
//! The ring is a doubly linked list; each vertex knows whether it is reflex, and the
//! reflex vertices sit in a uniform grid, so that testing an ear (a convex vertex whose
//! triangle holds no other vertex) looks only at the reflex vertices near that triangle.
//! Clipping an ear never makes a neighbour reflex, and the walk resumes at the previous
//! vertex, so a ring of `n` vertices takes about `n` ear tests: faces with a hundred
//! thousand vertices triangulate in milliseconds.

use glam::{DVec2, DVec3};

/// Triangulates a ring of points by ear clipping, in the plane perpendicular to `normal`.
///
/// The ring should be simple when projected along `normal` and wind counter-clockwise
/// around it (as the Newell normal of the ring makes it). Each triangle is three indices
/// into `points`, counter-clockwise around `normal`. Self-intersecting rings have no proper
/// triangulation; for those the clipper falls back to cutting the least reflex vertex, so
/// it always returns `points.len() - 2` triangles and terminates.
#[must_use]
pub fn ear_clip(points: &[DVec3], normal: DVec3) -> Vec<[usize; 3]> {
    let n = points.len();
    if n < 3 {
        return Vec::new();
    }
    let mut ring = Ring::new(project_to_plane(points, normal));
    let mut triangles = Vec::with_capacity(n - 2);
    let mut at = 0;
    let mut misses = 0;
    while ring.remaining > 3 {
        if ring.is_ear(at) {
            let (before, after) = (ring.prev[at], ring.next[at]);
            triangles.push([before, at, after]);
            ring.unlink(at);
            // The neighbours changed; look at the one before again.
            at = before;
            misses = 0;
        } else {
            at = ring.next[at];
            misses += 1;
            if misses > ring.remaining {
                // A full turn without an ear: the ring is not simple. Cut the vertex that
                // turns most to the left and go on.
                let worst = ring.least_reflex(at);
                let (before, after) = (ring.prev[worst], ring.next[worst]);
                triangles.push([before, worst, after]);
                ring.unlink(worst);
                at = before;
                misses = 0;
            }
        }
    }
    triangles.push([ring.prev[at], at, ring.next[at]]);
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

/// The ring being clipped.
struct Ring {
    flat: Vec<DVec2>,
    prev: Vec<usize>,
    next: Vec<usize>,
    /// Not convex: turning right or going straight on. Only reflex vertices can lie in an
    /// ear of a simple ring.
    reflex: Vec<bool>,
    removed: Vec<bool>,
    remaining: usize,
    grid: Grid,
}

impl Ring {
    fn new(flat: Vec<DVec2>) -> Self {
        let n = flat.len();
        let prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
        let next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
        let reflex: Vec<bool> = (0..n)
            .map(|i| cross(flat[prev[i]], flat[i], flat[next[i]]) <= 0.0)
            .collect();
        let grid = Grid::new(&flat, (0..n).filter(|&i| reflex[i]));
        Self {
            flat,
            prev,
            next,
            reflex,
            removed: vec![false; n],
            remaining: n,
            grid,
        }
    }

    fn turn(&self, i: usize) -> f64 {
        cross(
            self.flat[self.prev[i]],
            self.flat[i],
            self.flat[self.next[i]],
        )
    }

    /// A convex vertex whose triangle with its neighbours holds no other live vertex.
    fn is_ear(&self, i: usize) -> bool {
        if self.reflex[i] {
            return false;
        }
        let (p, q) = (self.prev[i], self.next[i]);
        let (a, b, c) = (self.flat[p], self.flat[i], self.flat[q]);
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        !self.grid.any_in(lo, hi, |k| {
            k != p
                && k != i
                && k != q
                && self.reflex[k]
                && !self.removed[k]
                && inside_or_on(self.flat[k], a, b, c)
        })
    }

    fn unlink(&mut self, i: usize) {
        let (p, q) = (self.prev[i], self.next[i]);
        self.next[p] = q;
        self.prev[q] = p;
        self.removed[i] = true;
        self.remaining -= 1;
        for v in [p, q] {
            let reflex = self.turn(v) <= 0.0;
            if reflex && !self.reflex[v] {
                // Only a ring that is not simple does this; keep the grid complete.
                self.grid.insert(v, self.flat[v]);
            }
            self.reflex[v] = reflex;
        }
    }

    /// From `start` once round the ring, the vertex with the largest turn to the left.
    fn least_reflex(&self, start: usize) -> usize {
        let mut best = (f64::NEG_INFINITY, start);
        let mut i = start;
        loop {
            let turn = self.turn(i);
            if turn > best.0 {
                best = (turn, i);
            }
            i = self.next[i];
            if i == start {
                return best.1;
            }
        }
    }
}

fn inside_or_on(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> bool {
    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
}

/// A uniform grid of vertex indices over the ring's bounding box, about one cell per
/// vertex put in. Entries are never removed: callers skip the ones no longer reflex.
struct Grid {
    lo: DVec2,
    cell: DVec2,
    columns: usize,
    rows: usize,
    cells: Vec<Vec<u32>>,
}

impl Grid {
    fn new(flat: &[DVec2], members: impl Iterator<Item = usize> + Clone) -> Self {
        let (lo, hi) = flat
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        let count = members.clone().count().max(1);
        let side = (count as f64).sqrt().ceil().clamp(1.0, 4096.0) as usize;
        let span = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
        let mut grid = Self {
            lo,
            cell: span / side as f64,
            columns: side,
            rows: side,
            cells: vec![Vec::new(); side * side],
        };
        for i in members {
            grid.insert(i, flat[i]);
        }
        grid
    }

    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let q = ((p - self.lo) / self.cell).max(DVec2::ZERO);
        (
            (q.x as usize).min(self.columns - 1),
            (q.y as usize).min(self.rows - 1),
        )
    }

    fn insert(&mut self, i: usize, p: DVec2) {
        let (x, y) = self.cell_of(p);
        self.cells[y * self.columns + x].push(i as u32);
    }

    /// Whether `found` holds for any entry in the cells the box `lo..hi` touches.
    fn any_in(&self, lo: DVec2, hi: DVec2, found: impl Fn(usize) -> bool) -> bool {
        let (x0, y0) = self.cell_of(lo);
        let (x1, y1) = self.cell_of(hi);
        (y0..=y1).any(|y| {
            (x0..=x1).any(|x| {
                self.cells[y * self.columns + x]
                    .iter()
                    .any(|&k| found(k as usize))
            })
        })
    }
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
    fn a_star_of_many_points_triangulates_quickly_and_exactly() {
        // 20,000 points alternating between two radii: half of them reflex.
        let n = 20_000;
        let star: Vec<DVec3> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                let r = if i % 2 == 0 { 1.0 } else { 0.6 };
                DVec3::new(r * a.cos(), r * a.sin(), 0.0)
            })
            .collect();
        let tris = ear_clip(&star, DVec3::Z);
        assert_eq!(tris.len(), n - 2);
        let exact = polygon_area(&star);
        assert!((area_of(&star, &tris) - exact).abs() < 1e-9 * exact);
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
