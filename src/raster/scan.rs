//! The pixels tiny-skia fills for a small closed polygon without anti-aliasing, found
//! without building a path, its edge list or a blitter.
//!
//! Filling a fragment of a few pixels through tiny-skia costs a path, a list of edges, a
//! raster pipeline and a mask to read back: about two microseconds, where the pixels
//! themselves take a few nanoseconds. Front to back, a fragment must cover exactly the
//! pixels the back-to-front painter's tiny-skia fill gives it (the pictures are compared
//! byte for byte), so this is the same scan conversion, step for step, for the one case
//! that matters here: a ring of straight edges whose bounds lie inside the clip. It is
//! tiny-skia 0.12's `scan::path::fill_path` with a non-zero fill rule (itself Skia's
//! `SkScan_Path`): edge ends in 26.6 fixed point, rows from the rounded ends, `x` in
//! 16.16 stepped by the slope from the first row's centre, and spans between edges of
//! non-zero winding, each end rounded to the nearest pixel edge. Everything else
//! (clipping, huge or non-finite coordinates) is left to tiny-skia: [`ring_spans`] says
//! so and the caller fills as before.

/// tiny-skia's margin for rounding a path's bounds outward (`CONSERVATIVE_ROUND_BIAS`).
const CONSERVATIVE_ROUND_BIAS: f64 = 0.5 + 1.5 / 64.0;

/// Coordinates beyond this are left to tiny-skia: well inside its own limits for fixed
/// point, and beyond any band's clip.
const MAX_COORDINATE: f32 = 8000.0;

/// The most edges handled here; longer rings are left to tiny-skia.
const MAX_EDGES: usize = 32;

/// What [`ring_spans`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Scan {
    /// The spans are in the list (none, if tiny-skia would fill nothing).
    Spans,
    /// Not a case handled here: fill with tiny-skia.
    Elsewhere,
}

/// One row's run of filled pixels: `y`, and `x` from `left` up to, not including, `right`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Span {
    pub(super) y: u32,
    pub(super) left: u32,
    pub(super) right: u32,
}

/// An edge as tiny-skia keeps it: `x` in 16.16 at its first row, the step per row, its
/// rows and its winding.
#[derive(Clone, Copy, Debug)]
struct Edge {
    x: i32,
    dx: i32,
    first_y: i32,
    last_y: i32,
    winding: i32,
}

/// The spans tiny-skia fills for the closed ring `points` (as a path's points, in pixels)
/// with the non-zero rule and no anti-aliasing, clipped to `width` x `height` pixels: into
/// `spans` (cleared first), or [`Scan::Elsewhere`] where the ring is not one handled here.
pub(super) fn ring_spans(
    points: &[(f32, f32)],
    (width, height): (u32, u32),
    spans: &mut Vec<Span>,
) -> Scan {
    spans.clear();
    if points.len() < 3 || points.len() > MAX_EDGES || width > 8191 || height > 8191 {
        return Scan::Elsewhere;
    }
    if points
        .iter()
        .any(|&(x, y)| !(x.abs() <= MAX_COORDINATE && y.abs() <= MAX_COORDINATE))
    {
        return Scan::Elsewhere;
    }
    let (mut left, mut top) = points[0];
    let (mut right, mut bottom) = points[0];
    for &(x, y) in points {
        (left, right) = (left.min(x), right.max(x));
        (top, bottom) = (top.min(y), bottom.max(y));
    }
    // tiny-skia's mask fill skips empty paths and horizontal or vertical lines.
    let nearly_zero = |v: f32| v.abs() <= 1.0 / 4096.0;
    if nearly_zero(right - left) || nearly_zero(bottom - top) {
        return Scan::Spans;
    }
    // The bounds rounded outward; a path with an empty such box fills nothing.
    let round_down = |v: f32| (f64::from(v) - CONSERVATIVE_ROUND_BIAS).ceil() as i32;
    let round_up = |v: f32| (f64::from(v) + CONSERVATIVE_ROUND_BIAS).floor() as i32;
    let (start_y, stop_y) = (round_down(top), round_up(bottom));
    let (box_left, box_right) = (round_down(left), round_up(right));
    if box_right <= box_left || stop_y <= start_y {
        return Scan::Spans;
    }
    // Only a path inside the clip skips the clipper: others are tiny-skia's.
    let inside =
        box_left >= 0 && start_y >= 0 && box_right <= width as i32 && stop_y <= height as i32;
    if !inside {
        return Scan::Elsewhere;
    }
    let mut edges = [Edge {
        x: 0,
        dx: 0,
        first_y: 0,
        last_y: 0,
        winding: 0,
    }; MAX_EDGES];
    let mut count = 0;
    for (i, &from) in points.iter().enumerate() {
        let to = points[(i + 1) % points.len()];
        if let Some(edge) = line_edge(from, to) {
            edges[count] = edge;
            count += 1;
        }
    }
    let edges = &edges[..count];
    if edges.len() < 2 {
        return Scan::Spans;
    }
    walk(edges, (start_y, stop_y), width, spans);
    Scan::Spans
}

/// tiny-skia's `LineEdge::new` (no shift): `None` for an edge that crosses no row centre.
fn line_edge(from: (f32, f32), to: (f32, f32)) -> Option<Edge> {
    // 26.6 fixed point, truncated as tiny-skia truncates.
    let mut x0 = (from.0 * 64.0) as i32;
    let mut y0 = (from.1 * 64.0) as i32;
    let mut x1 = (to.0 * 64.0) as i32;
    let mut y1 = (to.1 * 64.0) as i32;
    let mut winding = 1;
    if y0 > y1 {
        (x0, x1) = (x1, x0);
        (y0, y1) = (y1, y0);
        winding = -1;
    }
    let top = (y0 + 32) >> 6;
    let bottom = (y1 + 32) >> 6;
    if top == bottom {
        return None;
    }
    let slope = fdot6_div(x1 - x0, y1 - y0);
    // From the first end to the centre of the first row, in 26.6.
    let dy = ((top as u32) << 6) as i32 + 32 - y0;
    let x = x0 + ((i64::from(slope) * i64::from(dy)) >> 16) as i32;
    Some(Edge {
        x: ((x as u32) << 10) as i32,
        dx: slope,
        first_y: top,
        last_y: bottom - 1,
        winding,
    })
}

/// tiny-skia's `fdot6::div`: a 26.6 quotient in 16.16.
fn fdot6_div(a: i32, b: i32) -> i32 {
    if i16::try_from(a).is_ok() {
        ((a as u32) << 16) as i32 / b
    } else {
        let v = (i64::from(a) << 16) / i64::from(b);
        v.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
    }
}

/// tiny-skia's `walk_edges` for the non-zero rule: each row's edges in order of `x`,
/// a span from where the winding leaves zero to where it returns. An edge's `x` steps by
/// its slope once per row after its first row (or after the walk's first row, should it
/// begin above it, as tiny-skia's list of active edges would have it). A row whose
/// winding does not return to zero runs on to the clip's right edge, `right_clip`, as
/// tiny-skia's does (a closed ring's rows always return).
fn walk(edges: &[Edge], (start_y, stop_y): (i32, i32), right_clip: u32, spans: &mut Vec<Span>) {
    let mut row: [(i32, i32); MAX_EDGES] = [(0, 0); MAX_EDGES];
    for y in start_y..stop_y {
        let mut active = 0;
        for edge in edges {
            if edge.first_y <= y && y <= edge.last_y {
                let steps = y - edge.first_y.max(start_y);
                let x = edge.x.wrapping_add(steps.wrapping_mul(edge.dx));
                row[active] = (x, edge.winding);
                active += 1;
            }
        }
        let row = &mut row[..active];
        // Two edges, the usual row of a convex polygon, need one comparison.
        if let [a, b] = row {
            if b.0 < a.0 {
                std::mem::swap(a, b);
            }
        } else {
            row.sort_unstable_by_key(|&(x, _)| x);
        }
        let (mut winding, mut left) = (0, 0);
        for &(x, edge_winding) in row.iter() {
            // 16.16 to the nearest pixel edge.
            let x = ((x + 0x8000) >> 16) as u32;
            if winding == 0 {
                left = x;
            }
            winding += edge_winding;
            if winding == 0 && x > left {
                spans.push(Span {
                    y: y as u32,
                    left,
                    right: x,
                });
            }
        }
        if winding != 0 && right_clip > left {
            spans.push(Span {
                y: y as u32,
                left,
                right: right_clip,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tiny_skia::{Color, FillRule, Mask, Paint, PathBuilder, Pixmap, Transform};

    /// The pixels tiny-skia's mask fill sets for `points`, checked to be the pixels its
    /// fill of a pixmap paints, opaque and unblended, in an opaque colour.
    fn tiny_skia_pixels(points: &[(f32, f32)], (width, height): (u32, u32)) -> Vec<bool> {
        let mut mask = Mask::new(width, height).expect("mask");
        let mut pixmap = Pixmap::new(width, height).expect("pixmap");
        let mut builder = PathBuilder::new();
        builder.move_to(points[0].0, points[0].1);
        for &(x, y) in &points[1..] {
            builder.line_to(x, y);
        }
        builder.close();
        let colour = [200, 17, 90];
        if let Some(path) = builder.finish() {
            mask.fill_path(&path, FillRule::Winding, false, Transform::identity());
            let paint = Paint {
                shader: tiny_skia::Shader::SolidColor(Color::from_rgba8(200, 17, 90, 255)),
                anti_alias: false,
                ..Paint::default()
            };
            pixmap.fill_path(
                &path,
                &paint,
                FillRule::Winding,
                Transform::identity(),
                None,
            );
        }
        let pixels: Vec<bool> = mask.data().iter().map(|&m| m != 0).collect();
        for (pixel, &inside) in pixmap.data().chunks_exact(4).zip(&pixels) {
            let expected = if inside {
                [colour[0], colour[1], colour[2], 255]
            } else {
                [0; 4]
            };
            assert_eq!(pixel, expected);
        }
        pixels
    }

    fn span_pixels(spans: &[Span], (width, height): (u32, u32)) -> Vec<bool> {
        let mut pixels = vec![false; (width * height) as usize];
        for span in spans {
            for x in span.left..span.right {
                pixels[(span.y * width + x) as usize] = true;
            }
        }
        pixels
    }

    /// A small generator (xorshift), so that the cases are the same on every run.
    struct Numbers(u64);

    impl Numbers {
        fn next(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    #[test]
    fn spans_are_the_pixels_tiny_skia_fills() {
        let size = (48, 40);
        let mut numbers = Numbers(0x9E37_79B9_7F4A_7C15);
        let mut spans = Vec::new();
        let (mut handled, mut filled) = (0, 0);
        for case in 0..6000 {
            // Convex rings (points on an ellipse in order) of 3 to 9 points, from slivers
            // to tens of pixels, some crossing the clip's edges; every tenth is a needle.
            let n = 3 + case % 7;
            let (cx, cy) = (numbers.next() * 56.0 - 4.0, numbers.next() * 48.0 - 4.0);
            let (rx, ry) = (numbers.next() * 12.0, numbers.next() * 12.0);
            let ry = if case % 10 == 0 { ry * 0.01 } else { ry };
            let turn = numbers.next() * std::f32::consts::TAU;
            let points: Vec<(f32, f32)> = (0..n)
                .map(|k| {
                    let a = turn + k as f32 * std::f32::consts::TAU / n as f32;
                    (cx + rx * a.cos(), cy + ry * a.sin())
                })
                .collect();
            let expected = tiny_skia_pixels(&points, size);
            match ring_spans(&points, size, &mut spans) {
                Scan::Spans => {
                    handled += 1;
                    filled += usize::from(!spans.is_empty());
                    assert_eq!(
                        span_pixels(&spans, size),
                        expected,
                        "case {case}: {points:?}"
                    );
                }
                Scan::Elsewhere => {}
            }
        }
        // About half the cases lie inside the clip and are handled here (the rest reach
        // past it), and most of those fill something.
        assert!(
            handled > 2500 && filled > 2000,
            "{handled} handled, {filled} filled"
        );
    }

    #[test]
    fn rings_that_reach_past_the_clip_are_left_to_tiny_skia() {
        let mut spans = Vec::new();
        let across = [(-2.0, 1.0), (5.0, 1.0), (5.0, 6.0)];
        assert_eq!(ring_spans(&across, (16, 16), &mut spans), Scan::Elsewhere);
        let huge = [(0.0, 0.0), (9000.0, 0.0), (0.0, 5.0)];
        assert_eq!(ring_spans(&huge, (16, 16), &mut spans), Scan::Elsewhere);
        let not_a_number = [(0.0, 0.0), (f32::NAN, 0.0), (0.0, 5.0)];
        assert_eq!(
            ring_spans(&not_a_number, (16, 16), &mut spans),
            Scan::Elsewhere
        );
    }
}
