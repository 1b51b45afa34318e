//! Clipping a convex ring against a plane: the one Sutherland–Hodgman step that the
//! projection (near plane, far plane, guard band), the canvas (its bands of rows) and the
//! baselines (the visible part of a polygon) all use.

use std::ops::{Add, Mul, Sub};

/// The part of the convex ring `input` where `inside` is non-negative, into `output`
/// (cleared first). New vertices interpolate linearly between the two on either side,
/// which is exact when `inside` is linear in the space the points are in (any plane is).
pub fn clip_convex<P>(input: &[P], output: &mut Vec<P>, inside: impl Fn(P) -> f64)
where
    P: Copy + Add<Output = P> + Sub<Output = P> + Mul<f64, Output = P>,
{
    clip_convex_by(input, output, inside, |a, b, t, _| a + (b - a) * t);
}

/// Which edge a new vertex of [`clip_convex_by`] starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cut {
    /// Where the ring comes back inside: the vertex starts the rest of the edge it is on.
    Entering,
    /// Where the ring leaves: the vertex starts an edge along the clipping plane.
    Leaving,
}

/// As [`clip_convex`], for vertices that carry more than a position: `cut(a, b, t, kind)`
/// makes the vertex at `a + (b - a) t` on the edge from `a` to `b`. A vertex that tags the
/// edge it starts (as an outline flag does) keeps `a`'s tag where the cut is
/// [`Cut::Entering`] and takes the clipping plane's where it is [`Cut::Leaving`].
pub fn clip_convex_by<P: Copy>(
    input: &[P],
    output: &mut Vec<P>,
    inside: impl Fn(P) -> f64,
    cut: impl Fn(P, P, f64, Cut) -> P,
) {
    output.clear();
    let n = input.len();
    for i in 0..n {
        let (a, b) = (input[i], input[(i + 1) % n]);
        let (da, db) = (inside(a), inside(b));
        if da >= 0.0 {
            output.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let t = da / (da - db);
            let kind = if da >= 0.0 {
                Cut::Leaving
            } else {
                Cut::Entering
            };
            output.push(cut(a, b, t, kind));
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;

    #[test]
    fn a_square_cut_through_its_middle_keeps_the_inside_half() {
        let square = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        let mut out = Vec::new();
        clip_convex(&square, &mut out, |p| 1.0 - p.x);
        assert_eq!(
            out,
            [
                DVec2::new(0.0, 0.0),
                DVec2::new(1.0, 0.0),
                DVec2::new(1.0, 2.0),
                DVec2::new(0.0, 2.0)
            ]
        );
        clip_convex(&square, &mut out, |p| p.x - 5.0);
        assert!(out.is_empty(), "wholly outside");
        clip_convex(&square, &mut out, |p| p.y + 1.0);
        assert_eq!(out, square, "wholly inside");
    }

    #[test]
    fn a_tag_on_the_edge_a_vertex_starts_survives_the_cut() {
        // Edges tagged 0, 1, 2, 3 from each corner; cut at x = 1.
        let square = [
            (DVec2::new(0.0, 0.0), 0),
            (DVec2::new(2.0, 0.0), 1),
            (DVec2::new(2.0, 2.0), 2),
            (DVec2::new(0.0, 2.0), 3),
        ];
        let mut out = Vec::new();
        let cut = |(a, tag): (DVec2, u8), (b, _): (DVec2, u8), t: f64, kind: Cut| {
            let tag = if kind == Cut::Entering { tag } else { 9 };
            (a + (b - a) * t, tag)
        };
        clip_convex_by(&square, &mut out, |(p, _)| 1.0 - p.x, cut);
        let tags: Vec<u8> = out.iter().map(|&(_, tag)| tag).collect();
        // The bottom edge keeps 0, the cut runs up the plane (9), the top edge's rest is
        // still 2, and the left edge 3.
        assert_eq!(tags, [0, 9, 2, 3]);
    }
}
