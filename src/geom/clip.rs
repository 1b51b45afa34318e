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
            output.push(a + (b - a) * t);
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
}
