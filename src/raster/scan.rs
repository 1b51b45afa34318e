//! The pixels tiny-skia fills for a small closed polygon without anti-aliasing, found
//! without building a path, its edge list or a blitter.
//!
//! Filling a fragment of a few pixels through tiny-skia costs a path, a list of edges, a
//! raster pipeline and a mask to read back: about two microseconds, where the pixels
//! themselves take a few nanoseconds. Front to back, a fragment must cover exactly the
//! pixels the back-to-front painter's tiny-skia fill gives it (the pictures are compared
//! byte for byte), so this is the same scan conversion, step for step, for the one case
//! that matters here: a ring of straight edges, in or across the clip. It is
//! tiny-skia 0.12's `scan::path::fill_path` with a non-zero fill rule (itself Skia's
//! `SkScan_Path`): edge ends in 26.6 fixed point, rows from the rounded ends, `x` in
//! 16.16 stepped by the slope from the first row's centre, and spans between edges of
//! non-zero winding, each end rounded to the nearest pixel edge. A ring reaching past the
//! clip has its lines clipped as tiny-skia's edge clipper does (`line_clipper::clip`: cut
//! at the clip's top and bottom, the parts beside it turned into vertical lines along its
//! sides). What is left (huge or non-finite coordinates, rings of many points) goes to
//! tiny-skia: [`SpanScan::scan`] says so and the caller fills as before.

/// tiny-skia's margin for rounding a path's bounds outward (`CONSERVATIVE_ROUND_BIAS`).
const CONSERVATIVE_ROUND_BIAS: f64 = 0.5 + 1.5 / 64.0;

/// Coordinates beyond this are left to tiny-skia: well inside its own limits for fixed
/// point (26.6 in an `i32`, and 16.16 for a row's `x` within the clip).
const MAX_COORDINATE: f32 = 8000.0;

/// The most points of a ring handled here; longer rings are left to tiny-skia.
const MAX_POINTS: usize = 32;

/// The widest and tallest clip handled here (tiny-skia tiles larger pictures).
const MAX_CLIP: u32 = 8191;

/// What [`SpanScan::scan`] found.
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

/// A scan converter's buffers, kept from polygon to polygon: the spans found, the edges
/// they were found from and one row's crossings.
#[derive(Clone, Debug, Default)]
pub(super) struct SpanScan {
    spans: Vec<Span>,
    edges: Vec<Edge>,
    row: Vec<(i32, i32)>,
}

/// The clip as tiny-skia's edge clipper holds it: `0..width` x `0..height` in `f32`.
#[derive(Clone, Copy, Debug)]
struct Clip {
    right: f32,
    bottom: f32,
}

impl SpanScan {
    /// The spans the last [`scan`](Self::scan) found.
    pub(super) fn spans(&self) -> &[Span] {
        &self.spans
    }

    /// Finds the spans tiny-skia fills for the closed ring `points` (as a path's points,
    /// in pixels) with the non-zero rule and no anti-aliasing, clipped to `width` x
    /// `height` pixels, on the rows `band.0..band.1` of them, or says [`Scan::Elsewhere`] where the ring is not one handled here (too
    /// many points, non-finite or huge coordinates, a huge clip).
    ///
    /// The rows of a band are those of the whole fill, not of a fill clipped to the band:
    /// cutting a line at a band's top would move its crossings below by a rounding error,
    /// and a picture would then depend on where its bands begin.
    pub(super) fn scan(
        &mut self,
        points: &[(f32, f32)],
        (width, height): (u32, u32),
        band: (u32, u32),
    ) -> Scan {
        self.spans.clear();
        self.edges.clear();
        if points.len() < 3 || points.len() > MAX_POINTS || width > MAX_CLIP || height > MAX_CLIP {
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
        let (mut start_y, mut stop_y) = (round_down(top), round_up(bottom));
        let (box_left, box_right) = (round_down(left), round_up(right));
        if box_right <= box_left || stop_y <= start_y {
            return Scan::Spans;
        }
        // A path inside the clip skips the clipper; the others have their lines clipped
        // and their rows limited to the clip's.
        let inside =
            box_left >= 0 && start_y >= 0 && box_right <= width as i32 && stop_y <= height as i32;
        let segments = points.iter().zip(points.iter().cycle().skip(1));
        if inside {
            self.edges
                .extend(segments.filter_map(|(&from, &to)| line_edge(from, to)));
        } else {
            let clip = Clip {
                right: width as f32,
                bottom: height as f32,
            };
            for (&from, &to) in segments {
                clip_line(from, to, clip, |a, b| {
                    self.edges.extend(line_edge(a, b));
                });
            }
            (start_y, stop_y) = (start_y.max(0), stop_y.min(height as i32));
        }
        (start_y, stop_y) = (
            start_y.max(band.0.min(MAX_CLIP) as i32),
            stop_y.min(band.1.min(MAX_CLIP) as i32),
        );
        if self.edges.len() < 2 || stop_y <= start_y {
            return Scan::Spans;
        }
        for edge in &mut self.edges {
            edge.begin_at(start_y);
        }
        let rows = (start_y, stop_y);
        if !walk_convex(&mut self.edges, rows, width, &mut self.spans) {
            self.spans.clear();
            walk(&self.edges, rows, width, &mut self.row, &mut self.spans);
        }
        Scan::Spans
    }
}

impl Edge {
    /// An edge that begins above row `y` (and reaches it) made to begin there, its `x`
    /// stepped on as tiny-skia steps it, once a row (`x` wraps as tiny-skia's does: `n`
    /// wrapping additions are one wrapping product).
    fn begin_at(&mut self, y: i32) {
        if self.first_y < y && y <= self.last_y {
            self.x = self
                .x
                .wrapping_add((y - self.first_y).wrapping_mul(self.dx));
            self.first_y = y;
        }
    }
}

/// tiny-skia's `line_clipper::clip` with no culling to the right: the part of the line
/// from `from` to `to` within the clip's rows, in up to three pieces, the parts beside
/// the clip turned into vertical lines along its left or right side, each piece handed
/// to `piece` in the line's direction.
fn clip_line(
    from: (f32, f32),
    to: (f32, f32),
    clip: Clip,
    mut piece: impl FnMut((f32, f32), (f32, f32)),
) {
    let src = [from, to];
    let (upper, lower) = if from.1 < to.1 { (0, 1) } else { (1, 0) };
    if src[lower].1 <= 0.0 || src[upper].1 >= clip.bottom {
        return;
    }
    // Chopped to the clip's rows.
    let mut tmp = src;
    if src[upper].1 < 0.0 {
        tmp[upper] = (sect_with_horizontal(src, 0.0), 0.0);
    }
    if tmp[lower].1 > clip.bottom {
        tmp[lower] = (sect_with_horizontal(src, clip.bottom), clip.bottom);
    }
    // Then into pieces within the clip's columns, from left to right.
    let (first, last, reverse) = if src[0].0 < src[1].0 {
        (0, 1, false)
    } else {
        (1, 0, true)
    };
    let mut result = [(0.0f32, 0.0f32); 4];
    let count;
    if tmp[last].0 <= 0.0 {
        // Wholly to the left: a vertical line along the left side, in the line's own
        // direction (tiny-skia does not reverse it).
        piece((0.0, tmp[0].1), (0.0, tmp[1].1));
        return;
    } else if tmp[first].0 >= clip.right {
        piece((clip.right, tmp[0].1), (clip.right, tmp[1].1));
        return;
    } else {
        let mut n = 0;
        if tmp[first].0 < 0.0 {
            result[n] = (0.0, tmp[first].1);
            n += 1;
            result[n] = (0.0, sect_clamp_with_vertical(tmp, 0.0));
        } else {
            result[n] = tmp[first];
        }
        n += 1;
        if tmp[last].0 > clip.right {
            result[n] = (clip.right, sect_clamp_with_vertical(tmp, clip.right));
            n += 1;
            result[n] = (clip.right, tmp[last].1);
        } else {
            result[n] = tmp[last];
        }
        count = n;
    }
    if reverse {
        for i in (0..count).rev() {
            piece(result[i + 1], result[i]);
        }
    } else {
        for i in 0..count {
            piece(result[i], result[i + 1]);
        }
    }
}

/// tiny-skia's `sect_with_horizontal`: the `x` where the line crosses row `y`, pinned
/// to the line's ends.
fn sect_with_horizontal(src: [(f32, f32); 2], y: f32) -> f32 {
    let dy = src[1].1 - src[0].1;
    if dy.abs() <= 1.0 / 4096.0 {
        (src[0].0 + src[1].0) * 0.5
    } else {
        let (x0, y0) = (f64::from(src[0].0), f64::from(src[0].1));
        let (x1, y1) = (f64::from(src[1].0), f64::from(src[1].1));
        let x = x0 + (f64::from(y) - y0) * (x1 - x0) / (y1 - y0);
        x.clamp(x0.min(x1), x0.max(x1)) as f32
    }
}

/// tiny-skia's `sect_clamp_with_vertical`: the `y` where the line crosses column `x`,
/// pinned to the line's ends.
fn sect_clamp_with_vertical(src: [(f32, f32); 2], x: f32) -> f32 {
    let dx = src[1].0 - src[0].0;
    let y = if dx.abs() <= 1.0 / 4096.0 {
        (src[0].1 + src[1].1) * 0.5
    } else {
        let (x0, y0) = (f64::from(src[0].0), f64::from(src[0].1));
        let (x1, y1) = (f64::from(src[1].0), f64::from(src[1].1));
        (y0 + (f64::from(x) - x0) * (y1 - y0) / (x1 - x0)) as f32
    };
    y.clamp(src[0].1.min(src[1].1), src[0].1.max(src[1].1))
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

/// [`walk`] for the usual ring, convex, whose every row meets exactly two edges: the
/// edges are taken in order of their first row, and between two rows where an edge
/// begins or ends the same two edges cross every row, so those rows need only the two
/// crossings stepped and one span each, rather than every row asking every edge. Each
/// crossing is the one [`walk`] finds (an edge's `x` at a row depends on the edge and the
/// row alone), and a row of two crossings makes the same span. Returns `false`, with the
/// spans unfinished, where a row meets one edge or more than two, or two winding the same
/// way (a ring that is not convex after rounding): [`walk`] then does it all. Puts the
/// edges in order of their first row and cuts their rows to the walk's, which [`walk`]
/// does not mind.
fn walk_convex(
    edges: &mut [Edge],
    (start_y, stop_y): (i32, i32),
    right_clip: u32,
    spans: &mut Vec<Span>,
) -> bool {
    // Each edge's rows cut to the walk's (its `x` stays that of its first row within
    // them, should it begin above the walk, as in [`walk`], which cutting does not
    // change), in order of their first row: an insertion sort, for a handful of edges.
    for i in 0..edges.len() {
        let mut edge = edges[i];
        (edge.first_y, edge.last_y) = (edge.first_y.max(start_y), edge.last_y.min(stop_y - 1));
        let mut j = i;
        while j > 0 && edges[j - 1].first_y > edge.first_y {
            edges[j] = edges[j - 1];
            j -= 1;
        }
        edges[j] = edge;
    }
    spans.reserve((stop_y - start_y).max(0) as usize);
    // The edges that cross some row, in order; the next to begin.
    let mut pending = edges.iter().filter(|edge| edge.first_y <= edge.last_y);
    let mut next = pending.next();
    // The edges crossing the current row.
    let mut active = [Crossing::default(); 2];
    let mut count = 0;
    let Some(first) = next else {
        return true;
    };
    let mut y = first.first_y;
    loop {
        // The edges that begin on this row join those still crossing it.
        while let Some(edge) = next.filter(|edge| edge.first_y == y) {
            if count == 2 {
                return false;
            }
            active[count] = Crossing::of(edge);
            count += 1;
            next = pending.next();
        }
        let next_first = next.map_or(stop_y, |edge| edge.first_y);
        match count {
            0 if next.is_none() => return true,
            0 => {
                y = next_first;
                continue;
            }
            // A lone crossing, or two winding the same way, cannot happen in a closed
            // ring (its rows' windings sum to zero, edge ends being shared), but should
            // rounding ever make one, [`walk`] runs such a row on to the clip's right
            // edge, as tiny-skia does.
            1 => return false,
            _ if active[0].winding + active[1].winding != 0 => return false,
            _ => {}
        }
        // Up to the row before the next edge begins or after the first of these ends.
        let last = active[0].last_y.min(active[1].last_y).min(next_first - 1);
        push_spans_between(&mut active, y..=last, right_clip, spans);
        y = last + 1;
        if y >= stop_y {
            return true;
        }
        // Those that ended leave.
        count = 0;
        for crossing in [active[0], active[1]] {
            if crossing.last_y >= y {
                active[count] = crossing;
                count += 1;
            }
        }
    }
}

/// An edge crossing the rows [`walk_convex`] is at: its `x` on the current row (16.16),
/// its step per row, its last row and its winding.
#[derive(Clone, Copy, Debug, Default)]
struct Crossing {
    x: i32,
    dx: i32,
    last_y: i32,
    winding: i32,
}

impl Crossing {
    fn of(edge: &Edge) -> Self {
        Self {
            x: edge.x,
            dx: edge.dx,
            last_y: edge.last_y,
            winding: edge.winding,
        }
    }
}

/// The span between two crossings on each of `rows`, each end rounded to the nearest
/// pixel edge and cut at `right_clip`, stepping both down a row after each.
#[inline]
fn push_spans_between(
    [a, b]: &mut [Crossing; 2],
    rows: std::ops::RangeInclusive<i32>,
    right_clip: u32,
    spans: &mut Vec<Span>,
) {
    let round = |x: i32| ((x + 0x8000) >> 16) as u32;
    for y in rows {
        let (left, right) = if a.x <= b.x {
            (round(a.x), round(b.x))
        } else {
            (round(b.x), round(a.x))
        };
        if right > left {
            spans.push(Span {
                y: y as u32,
                left: left.min(right_clip),
                right: right.min(right_clip),
            });
        }
        a.x = a.x.wrapping_add(a.dx);
        b.x = b.x.wrapping_add(b.dx);
    }
}

/// tiny-skia's `walk_edges` for the non-zero rule: each row's edges in order of `x`,
/// a span from where the winding leaves zero to where it returns. An edge's `x` steps by
/// its slope once per row after its first row (or after the walk's first row, should it
/// begin above it, as tiny-skia's list of active edges would have it). A row whose
/// winding does not return to zero runs on to the clip's right edge, `right_clip`, as
/// tiny-skia's does (a closed ring's rows always return). Edges at the same `x` may come
/// in either order: that splits a span or not, but fills the same pixels. (So tiny-skia's
/// joining of vertical edges, which keeps every row's windings at each `x`, is not
/// needed either.)
fn walk(
    edges: &[Edge],
    (start_y, stop_y): (i32, i32),
    right_clip: u32,
    row: &mut Vec<(i32, i32)>,
    spans: &mut Vec<Span>,
) {
    for y in start_y..stop_y {
        row.clear();
        for edge in edges {
            if edge.first_y <= y && y <= edge.last_y {
                let steps = y - edge.first_y.max(start_y);
                let x = edge.x.wrapping_add(steps.wrapping_mul(edge.dx));
                row.push((x, edge.winding));
            }
        }
        // Two edges, the usual row of a convex polygon, need one comparison.
        if let [a, b] = row.as_mut_slice() {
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
                // Within the clip (its lines are), unless a slope's rounding strays.
                spans.push(Span {
                    y: y as u32,
                    left: left.min(right_clip),
                    right: x.min(right_clip),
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

    /// Convex rings (points on an ellipse in order) of 3 to 9 points around a centre in
    /// `centre` and with radii up to `radius`; every tenth is a needle.
    fn rings(
        numbers: &mut Numbers,
        count: usize,
        centre: ((f32, f32), (f32, f32)),
        radius: f32,
    ) -> Vec<Vec<(f32, f32)>> {
        let ((x0, x1), (y0, y1)) = centre;
        (0..count)
            .map(|case| {
                let n = 3 + case % 7;
                let cx = x0 + numbers.next() * (x1 - x0);
                let cy = y0 + numbers.next() * (y1 - y0);
                let (rx, ry) = (numbers.next() * radius, numbers.next() * radius);
                let ry = if case % 10 == 0 { ry * 0.01 } else { ry };
                let turn = numbers.next() * std::f32::consts::TAU;
                (0..n)
                    .map(|k| {
                        let a = turn + k as f32 * std::f32::consts::TAU / n as f32;
                        (cx + rx * a.cos(), cy + ry * a.sin())
                    })
                    .collect()
            })
            .collect()
    }

    /// Scans every ring, checking its spans against tiny-skia's pixels; returns how many
    /// filled something and how many reached past the clip.
    fn check_rings(rings: &[Vec<(f32, f32)>], size: (u32, u32)) -> (usize, usize) {
        let mut scan = SpanScan::default();
        let (mut filled, mut clipped) = (0, 0);
        for (case, points) in rings.iter().enumerate() {
            let expected = tiny_skia_pixels(points, size);
            assert_eq!(
                scan.scan(points, size, (0, size.1)),
                Scan::Spans,
                "case {case}"
            );
            assert_eq!(
                span_pixels(scan.spans(), size),
                expected,
                "case {case}: {points:?}"
            );
            filled += usize::from(!scan.spans().is_empty());
            let outside =
                |&(x, y): &(f32, f32)| x < 0.0 || y < 0.0 || x > size.0 as f32 || y > size.1 as f32;
            clipped += usize::from(points.iter().any(outside));
        }
        (filled, clipped)
    }

    /// How many of the rings the convex walk leaves to the general one.
    fn declined_by_the_convex_walk(rings: &[Vec<(f32, f32)>], size: (u32, u32)) -> usize {
        let (mut scan, mut spans) = (SpanScan::default(), Vec::new());
        let rows = (0, size.1 as i32);
        rings
            .iter()
            .filter(|points| {
                scan.scan(points, size, (0, size.1));
                !walk_convex(&mut scan.edges, rows, size.0, &mut spans)
            })
            .count()
    }

    #[test]
    fn spans_are_the_pixels_tiny_skia_fills() {
        // From slivers to tens of pixels, about half of them crossing the clip's edges.
        let mut numbers = Numbers(0x9E37_79B9_7F4A_7C15);
        let size = (48, 40);
        let rings = rings(&mut numbers, 6000, ((-4.0, 52.0), (-4.0, 44.0)), 12.0);
        let (filled, clipped) = check_rings(&rings, size);
        assert!(
            filled > 4000 && clipped > 2000,
            "{filled} filled, {clipped} clipped"
        );
        // Convex rings, slivers and needles included, all take the convex walk.
        assert_eq!(declined_by_the_convex_walk(&rings, size), 0);
    }

    #[test]
    fn a_bands_spans_are_the_whole_fills_on_its_rows() {
        // Small rings and rings far past the clip, each scanned whole and band by band,
        // for bands beginning on every row: the same pixels, so a picture filled in bands
        // does not depend on where they begin.
        let mut numbers = Numbers(0x6A09_E667_F3BC_C908);
        let size = (40, 30);
        let mut rings = rings(&mut numbers, 400, ((-4.0, 44.0), (-4.0, 34.0)), 12.0);
        rings.extend(self::rings(
            &mut numbers,
            400,
            ((-200.0, 240.0), (-200.0, 230.0)),
            300.0,
        ));
        let (mut whole, mut banded) = (SpanScan::default(), SpanScan::default());
        let mut crossing = 0;
        for (case, points) in rings.iter().enumerate() {
            assert_eq!(whole.scan(points, size, (0, size.1)), Scan::Spans);
            for split in 1..size.1 {
                let mut pieces = Vec::new();
                for band in [(0, split), (split, size.1)] {
                    assert_eq!(banded.scan(points, size, band), Scan::Spans);
                    let rows = band.0..band.1;
                    assert!(banded.spans().iter().all(|span| rows.contains(&span.y)));
                    pieces.extend_from_slice(banded.spans());
                }
                assert_eq!(
                    span_pixels(&pieces, size),
                    span_pixels(whole.spans(), size),
                    "case {case}, split at row {split}: {points:?}"
                );
            }
            let rows = || whole.spans().iter().map(|span| span.y);
            crossing += usize::from(rows().min() < rows().max());
        }
        assert!(crossing > 400, "{crossing} rings over more than one row");
    }

    #[test]
    fn spans_of_rings_far_past_the_clip_are_tiny_skias() {
        // Hundreds of pixels across, as a fragment reaching into the guard band is.
        let mut numbers = Numbers(0x2545_F491_4F6C_DD1D);
        let size = (64, 24);
        let rings = rings(
            &mut numbers,
            6000,
            ((-300.0, 364.0), (-300.0, 324.0)),
            400.0,
        );
        let (filled, clipped) = check_rings(&rings, size);
        // Most miss the clip's few rows; over a fifth fill some of them.
        assert!(
            filled > 1200 && clipped > 5800,
            "{filled} filled, {clipped} clipped"
        );
    }

    #[test]
    fn rings_along_the_clips_sides_are_tiny_skias() {
        // Points on the clip's sides and corners and on pixel edges, where the clipper's
        // vertical lines meet the ring's own.
        let size = (16, 12);
        let (w, h) = (16.0, 12.0);
        let rings: Vec<Vec<(f32, f32)>> = vec![
            vec![(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)],
            vec![
                (-3.0, -3.0),
                (w + 3.0, -3.0),
                (w + 3.0, h + 3.0),
                (-3.0, h + 3.0),
            ],
            vec![(-5.0, 2.0), (0.0, 2.0), (0.0, 9.0), (-5.0, 9.0)],
            vec![(-5.0, 2.5), (3.0, 2.5), (3.0, 9.5), (-5.0, 9.5)],
            vec![(w - 2.0, -1.0), (w + 9.0, 4.0), (w - 2.0, h + 1.0)],
            vec![(-9.0, 6.0), (8.0, -20.0), (25.0, 6.0), (8.0, 30.0)],
            vec![(2.0, -0.5), (9.0, -0.5), (9.0, 0.5), (2.0, 0.5)],
            vec![(2.0, h - 0.25), (9.0, h - 0.25), (9.0, h + 7.0)],
            vec![(-1.0, -1.0), (0.0, -1.0), (0.0, h + 1.0), (-1.0, h + 1.0)],
            vec![(w, 3.0), (w + 1.0, 3.0), (w + 1.0, 8.0), (w, 8.0)],
            vec![(-4.0, 1.0), (w + 4.0, 1.3), (w + 4.0, 1.9), (-4.0, 1.6)],
        ];
        let (filled, _) = check_rings(&rings, size);
        assert!(filled >= 7, "{filled} filled");
    }

    #[test]
    fn rings_that_are_not_convex_are_tiny_skias_too() {
        // Random points in order: stars, bow ties, rings crossing themselves, where rows
        // meet more than two edges or two winding the same way and the convex walk gives up.
        let mut numbers = Numbers(0xD1B5_4A32_D192_ED03);
        let size = (40, 32);
        let rings: Vec<Vec<(f32, f32)>> = (0..3000)
            .map(|case| {
                let n = 3 + case % 8;
                (0..n)
                    .map(|_| (numbers.next() * 50.0 - 5.0, numbers.next() * 42.0 - 5.0))
                    .collect()
            })
            .collect();
        let (filled, _) = check_rings(&rings, size);
        let declined = declined_by_the_convex_walk(&rings, size);
        assert!(
            filled > 2500 && declined > 1000,
            "{filled} filled, {declined} declined"
        );
    }

    #[test]
    fn rings_not_handled_here_are_left_to_tiny_skia() {
        let mut scan = SpanScan::default();
        let huge = [(0.0, 0.0), (9000.0, 0.0), (0.0, 5.0)];
        assert_eq!(scan.scan(&huge, (16, 16), (0, 16)), Scan::Elsewhere);
        let not_a_number = [(0.0, 0.0), (f32::NAN, 0.0), (0.0, 5.0)];
        assert_eq!(scan.scan(&not_a_number, (16, 16), (0, 16)), Scan::Elsewhere);
        let many: Vec<(f32, f32)> = (0..40)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 40.0;
                (8.0 + 6.0 * a.cos(), 8.0 + 6.0 * a.sin())
            })
            .collect();
        assert_eq!(scan.scan(&many, (16, 16), (0, 16)), Scan::Elsewhere);
    }
}
