//! The references' rasteriser: convex screen polygons sampled at pixel centres
//! `(i + 0.5, j + 0.5)`, with the top-left fill rule so that a pixel on an edge shared by
//! two polygons belongs to exactly one. Vertex positions are snapped to 1/256 pixel and the
//! edge functions evaluated in exact integer arithmetic, stepped across each polygon's
//! bounding box; window depth (NDC `z` mapped to `[0, 1]`) is interpolated linearly in
//! screen space, which is perspective-correct because NDC `z` is affine in `1 / w`.
//!
//! The z-buffer and the A-buffer use it; the painter does not.

use super::project::ScreenVertex;

/// Sub-pixel precision of snapped vertex positions: 1/256 pixel.
const SUBPIXEL_BITS: u32 = 8;
const SUBPIXEL: f64 = (1u32 << SUBPIXEL_BITS) as f64;

/// Most vertices a clipped polygon can have: a triangle gains one per clip plane.
const MAX_EDGES: usize = 32;

/// Calls `f` with the set-up of each piece of a convex polygon: the polygon itself, or
/// for more than [`MAX_EDGES`] vertices a fan of pieces around its first vertex (which
/// share their edges exactly, so the top-left rule gives each pixel to one piece).
pub(super) fn for_each_piece(
    vertices: &[ScreenVertex],
    width: u32,
    height: u32,
    mut f: impl FnMut(&Setup),
) {
    for_each_fan_piece(vertices, MAX_EDGES, |piece| {
        if let Some(setup) = Setup::new(piece, width, height) {
            f(&setup);
        }
    });
}

/// Calls `f` with a convex polygon whole if it has at most `max_vertices` vertices, else
/// with each piece of a fan around its first vertex, each of at most `max_vertices`.
/// Neighbouring pieces share an edge exactly (the same two vertices).
pub(super) fn for_each_fan_piece<V: Copy>(
    vertices: &[V],
    max_vertices: usize,
    mut f: impl FnMut(&[V]),
) {
    if vertices.len() <= max_vertices {
        f(vertices);
        return;
    }
    let mut piece = Vec::with_capacity(max_vertices);
    let mut start = 1;
    while start + 1 < vertices.len() {
        let end = (start + max_vertices - 1).min(vertices.len());
        piece.clear();
        piece.push(vertices[0]);
        piece.extend_from_slice(&vertices[start..end]);
        f(&piece);
        start = end - 1;
    }
}

/// Rasterisation set-up for one polygon: integer edge functions, their steps, the fill
/// rule's bias, the bounding box and the depth plane.
pub(super) struct Setup {
    count: usize,
    edges_at_origin: [i64; MAX_EDGES],
    step_x: [i64; MAX_EDGES],
    step_y: [i64; MAX_EDGES],
    /// A pixel is inside when `E > bias`: bias -1 admits `E == 0` (top and left edges).
    bias: [i64; MAX_EDGES],
    x0: u32,
    x1: u32,
    y0: u32,
    y1: u32,
    /// Window depth `z = z0 + dz_dx * x + dz_dy * y` at pixel centres.
    z0: f64,
    dz_dx: f64,
    dz_dy: f64,
}

impl Setup {
    pub(super) fn new(vertices: &[ScreenVertex], width: u32, height: u32) -> Option<Self> {
        let n = vertices.len();
        if !(3..=MAX_EDGES).contains(&n) {
            return None;
        }
        let snap = |v: f64| (v * SUBPIXEL).round() as i64;
        // On the stack: a set-up is made for every polygon of every frame.
        let mut points = [(0i64, 0i64); MAX_EDGES];
        for (point, v) in points.iter_mut().zip(vertices) {
            *point = (snap(v.x), snap(v.y));
        }
        let points = &points[..n];
        let doubled_area: i64 = (0..n)
            .map(|i| {
                let (a, b) = (points[i], points[(i + 1) % n]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum();
        if doubled_area == 0 {
            return None;
        }
        // Orient so the interior is where every edge function is positive.
        let orient = doubled_area.signum();
        let (min_x, max_x) = min_max(points.iter().map(|p| p.0));
        let (min_y, max_y) = min_max(points.iter().map(|p| p.1));
        let x0 = pixel_floor(min_x).clamp(0, i64::from(width)) as u32;
        let x1 = (pixel_floor(max_x) + 1).clamp(0, i64::from(width)) as u32;
        let y0 = pixel_floor(min_y).clamp(0, i64::from(height)) as u32;
        let y1 = (pixel_floor(max_y) + 1).clamp(0, i64::from(height)) as u32;
        if x0 >= x1 || y0 >= y1 {
            return None;
        }
        let half = (SUBPIXEL as i64) / 2;
        let (origin_x, origin_y) = (
            i64::from(x0) * SUBPIXEL as i64 + half,
            i64::from(y0) * SUBPIXEL as i64 + half,
        );
        let mut s = Setup {
            count: n,
            edges_at_origin: [0; MAX_EDGES],
            step_x: [0; MAX_EDGES],
            step_y: [0; MAX_EDGES],
            bias: [0; MAX_EDGES],
            x0,
            x1,
            y0,
            y1,
            z0: 0.0,
            dz_dx: 0.0,
            dz_dy: 0.0,
        };
        let one = SUBPIXEL as i64;
        for k in 0..n {
            let (a, b) = if orient > 0 {
                (points[k], points[(k + 1) % n])
            } else {
                (points[(k + 1) % n], points[k])
            };
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            // E(p) = dx * (p.y - a.y) - dy * (p.x - a.x), positive inside.
            s.edges_at_origin[k] = dx * (origin_y - a.1) - dy * (origin_x - a.0);
            s.step_x[k] = -dy * one;
            s.step_y[k] = dx * one;
            // With y down and this orientation, left edges go up (dy < 0) and top edges
            // run horizontally to the right (dy == 0, dx > 0).
            let top_left = dy < 0 || (dy == 0 && dx > 0);
            s.bias[k] = if top_left { -1 } else { 0 };
        }
        s.set_depth_plane(vertices)?;
        Some(s)
    }

    /// Fits window depth as a plane over screen space through the polygon's projected
    /// vertices, using the three that span the largest triangle (the best conditioned).
    fn set_depth_plane(&mut self, vertices: &[ScreenVertex]) -> Option<()> {
        let n = vertices.len();
        let window_z = |v: &ScreenVertex| v.z * 0.5 + 0.5;
        let mut best = (0.0, 0, 1, 2);
        for j in 1..n - 1 {
            for k in j + 1..n {
                let (a, b, c) = (vertices[0], vertices[j], vertices[k]);
                let area = ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y)).abs();
                if area > best.0 {
                    best = (area, 0, j, k);
                }
            }
        }
        let (_, i, j, k) = best;
        let (a, b, c) = (vertices[i], vertices[j], vertices[k]);
        let det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let (za, zb, zc) = (window_z(&a), window_z(&b), window_z(&c));
        self.dz_dx = ((zb - za) * (c.y - a.y) - (zc - za) * (b.y - a.y)) / det;
        self.dz_dy = ((zc - za) * (b.x - a.x) - (zb - za) * (c.x - a.x)) / det;
        self.z0 = za - self.dz_dx * a.x - self.dz_dy * a.y;
        Some(())
    }

    /// Calls `f` with the index (in a buffer `width` wide) and the window depth of every
    /// pixel whose centre is inside the polygon, row by row, stepping the edge functions
    /// exactly in integers.
    pub(super) fn for_each_pixel(&self, width: u32, mut f: impl FnMut(usize, f64)) {
        let width = width as usize;
        let mut row_start = self.edges_at_origin;
        for y in self.y0..self.y1 {
            let mut e = row_start;
            let mut entered = false;
            let mut z = self.depth_at(self.x0, y);
            for x in self.x0..self.x1 {
                let inside = (0..self.count).all(|k| e[k] > self.bias[k]);
                if inside {
                    entered = true;
                    f(y as usize * width + x as usize, z);
                } else if entered {
                    break; // Convex: once out of the span, out for the rest of the row.
                }
                for (e, step) in e[..self.count].iter_mut().zip(&self.step_x) {
                    *e += step;
                }
                z += self.dz_dx;
            }
            for (e, step) in row_start[..self.count].iter_mut().zip(&self.step_y) {
                *e += step;
            }
        }
    }

    /// Window depth at the centre of pixel `(x, y)`.
    fn depth_at(&self, x: u32, y: u32) -> f64 {
        self.z0 + self.dz_dx * (f64::from(x) + 0.5) + self.dz_dy * (f64::from(y) + 0.5)
    }
}

fn min_max(values: impl Iterator<Item = i64>) -> (i64, i64) {
    values.fold((i64::MAX, i64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)))
}

/// The pixel index containing a snapped coordinate.
fn pixel_floor(v: i64) -> i64 {
    v.div_euclid(SUBPIXEL as i64)
}
