//! Which samples of each pixel a convex polygon covers, found row of samples by row of
//! samples: the scan of the opaque sample masks (`masks.rs`) and of translucent
//! compositing (`composite.rs`).
//!
//! Every sample pattern puts each of a pixel's `N` samples on a row of its own
//! (`samples.rs`), so each pixel row holds `N` rows of samples, and a convex polygon
//! covers one interval of each: from the rightmost of its left edges to the leftmost of
//! its right edges. So each pixel row costs one evaluation of each edge per sample row,
//! the columns it covers follow from the intervals, and a pixel is then `N` comparisons
//! of its samples against its row's intervals, without asking each edge about each pixel
//! (an edge-function scan does, and most of a small fragment's box is outside it or, for
//! an opaque one, already taken).
//!
//! A sample on an edge two polygons share goes to exactly one of them: an edge's crossing
//! of a sample row is computed from its two ends taken in a fixed order (the upper end
//! first), so both polygons compute the same crossing, bit for bit; a left edge takes a
//! sample at its crossing (`x >= t`) and a right edge does not (`x < t`), and the shared
//! edge is a left edge of one polygon and a right edge of the other. A horizontal edge
//! decides a whole sample row by the same rule (below it inclusive, above exclusive).

use super::samples::{Pattern, SampleTest};

/// An edge's slope beyond which it is taken as horizontal: its crossings would be
/// beyond any coordinate `f32` compares safely. Both polygons sharing the edge compute
/// the same slope and so decide alike.
const HORIZONTAL_SLOPE: f64 = 1e15;

/// How an edge of a polygon bounds its sample rows.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Bound {
    /// Inside where `x >= t(y)`.
    Left,
    /// Inside where `x < t(y)`.
    Right,
    /// A horizontal edge at `y = at`: inside on the rows `y >= at`.
    Above(f32),
    /// A horizontal edge at `y = at`: inside on the rows `y < at`.
    Below(f32),
}

/// One edge of a polygon as its sample rows see it: the line `x = x0 + (y - y0) slope`
/// and which side of it is inside.
#[derive(Clone, Copy, Debug)]
struct RowEdge {
    x0: f32,
    y0: f32,
    slope: f32,
    bound: Bound,
}

impl RowEdge {
    /// The edge from `p` to `q` of a polygon whose inside lies to the left of its edges
    /// (as `composite.rs` winds them: `a x + b y + c > 0` with `a = p.y - q.y`).
    fn new(p: (f64, f64), q: (f64, f64)) -> Self {
        // The same two ends in the same order for both polygons sharing the edge.
        let (upper, lower) = if (p.1, p.0) <= (q.1, q.0) {
            (p, q)
        } else {
            (q, p)
        };
        let slope = (lower.0 - upper.0) / (lower.1 - upper.1);
        let bound = if slope.is_finite() && slope.abs() <= HORIZONTAL_SLOPE {
            // `a > 0` (the edge goes up the screen): a left edge.
            if p.1 > q.1 { Bound::Left } else { Bound::Right }
        } else {
            // `E = b (y - y0)` with `b = q.x - p.x`: inside below for `b > 0`, inclusive.
            let at = upper.1 as f32;
            if q.0 > p.0 {
                Bound::Above(at)
            } else {
                Bound::Below(at)
            }
        };
        Self {
            x0: upper.0 as f32,
            y0: upper.1 as f32,
            slope: if matches!(bound, Bound::Left | Bound::Right) {
                slope as f32
            } else {
                0.0
            },
            bound,
        }
    }

    /// Narrows the intervals `left..right` of the sample rows at `ys` to this edge's
    /// inside (an empty row gets `left = +inf`).
    #[inline(always)]
    fn narrow<const N: usize>(&self, ys: &[f32; N], left: &mut [f32; N], right: &mut [f32; N]) {
        match self.bound {
            // Plain comparisons rather than `f32::max` and `min`, whose care for NaN (none
            // arises: the crossings are finite) costs instructions.
            Bound::Left => {
                for i in 0..N {
                    let t = self.x0 + (ys[i] - self.y0) * self.slope;
                    left[i] = if t > left[i] { t } else { left[i] };
                }
            }
            Bound::Right => {
                for i in 0..N {
                    let t = self.x0 + (ys[i] - self.y0) * self.slope;
                    right[i] = if t < right[i] { t } else { right[i] };
                }
            }
            Bound::Above(at) => {
                for i in 0..N {
                    if ys[i] < at {
                        left[i] = f32::INFINITY;
                    }
                }
            }
            Bound::Below(at) => {
                for i in 0..N {
                    if ys[i] >= at {
                        left[i] = f32::INFINITY;
                    }
                }
            }
        }
    }
}

/// What a row scan does with the pixels a polygon covers.
pub(super) trait RowVisitor {
    /// Whether to pass over the pixel (its samples all taken already).
    fn skip(&self, pixel: usize) -> bool;
    /// A pixel, with the samples the polygon covers as bits (not none).
    fn visit(&mut self, pixel: usize, mask: u64);
}

/// A convex polygon set up for [`SampleRows::scan`]: its edges, kept between polygons.
#[derive(Clone, Debug, Default)]
pub(super) struct SampleRows {
    edges: Vec<RowEdge>,
}

impl SampleRows {
    /// Sets up the convex polygon `points` (in pixels, either winding, with area).
    pub(super) fn set_up(
        &mut self,
        points: impl Iterator<Item = (f64, f64)> + Clone,
        counter_clockwise: bool,
    ) {
        self.edges.clear();
        let next = points.clone().cycle().skip(1);
        for (p, q) in points.zip(next) {
            // A repeated point is no edge: it bounds nothing.
            if p == q {
                continue;
            }
            let (p, q) = if counter_clockwise { (p, q) } else { (q, p) };
            self.edges.push(RowEdge::new(p, q));
        }
    }

    /// Visits the pixels of columns `x0..x1` and rows `y0..y1` (of a band `width` wide
    /// from row `band_y0`) that the polygon covers a sample of, with those samples,
    /// passing over the pixels `visitor` skips.
    #[inline(always)]
    pub(super) fn scan<const N: usize>(
        &self,
        pattern: &Pattern<N>,
        (width, band_y0): (usize, u32),
        (x0, x1, y0, y1): (u32, u32, u32, u32),
        visitor: &mut impl RowVisitor,
        test: impl SampleTest,
    ) {
        for y in y0..y1 {
            let ys: [f32; N] = std::array::from_fn(|i| y as f32 + pattern.y32[i]);
            let mut left = [f32::NEG_INFINITY; N];
            let mut right = [f32::INFINITY; N];
            for edge in &self.edges {
                edge.narrow(&ys, &mut left, &mut right);
            }
            // The columns that can hold a covered sample: a sample `i` of column `x` is
            // covered when `left[i] <= x + offset[i] < right[i]`. One column of margin on
            // each side for the rounding of `x + offset`; the pixels tested there
            // exactly cover nothing.
            let (lo, hi) = test.reach::<N>(&pattern.x32, &left, &right);
            if lo > hi {
                continue;
            }
            let first = (lo.floor() - 1.0).max(x0 as f32) as u32;
            let last = ((hi.ceil() + 1.0).min(x1 as f32) as u32).max(first);
            let row = (y - band_y0) as usize * width;
            for x in first..last {
                let pixel = row + x as usize;
                if visitor.skip(pixel) {
                    continue;
                }
                let mask = test.within::<N>(x as f32, &pattern.x32, &left, &right);
                if mask != 0 {
                    visitor.visit(pixel, mask);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::samples::{Portable, SIXTEEN, SIXTY_FOUR, samples_within};
    use crate::rng::SplitMix64;

    /// The masks a scan gives, per pixel of a `size` x `size` picture.
    struct Masks {
        masks: Vec<u64>,
    }

    impl RowVisitor for Masks {
        fn skip(&self, _: usize) -> bool {
            false
        }
        fn visit(&mut self, pixel: usize, mask: u64) {
            self.masks[pixel] |= mask;
        }
    }

    const SIZE: u32 = 24;

    /// The masks of the convex polygon `points` (either winding) in a `SIZE` x `SIZE`
    /// picture, added to `into`; how many samples were taken twice.
    fn scan<const N: usize>(points: &[(f64, f64)], pattern: &Pattern<N>, into: &mut Masks) -> u32 {
        let mut twice = 0;
        let doubled_area: f64 = (0..points.len())
            .map(|i| {
                let (p, q) = (points[i], points[(i + 1) % points.len()]);
                p.0 * q.1 - q.0 * p.1
            })
            .sum();
        let mut rows = SampleRows::default();
        rows.set_up(points.iter().copied(), doubled_area > 0.0);
        let mut mine = Masks {
            masks: vec![0; (SIZE * SIZE) as usize],
        };
        rows.scan(
            pattern,
            (SIZE as usize, 0),
            (0, SIZE, 0, SIZE),
            &mut mine,
            Portable,
        );
        for (all, new) in into.masks.iter_mut().zip(&mine.masks) {
            twice += (*all & new).count_ones();
            *all |= new;
        }
        twice
    }

    /// Whether the sample at `(x, y)` lies inside the convex polygon, by more than
    /// `margin` from every edge (`Some`), or within `margin` of one (`None`).
    fn clearly_inside(points: &[(f64, f64)], (x, y): (f64, f64), margin: f64) -> Option<bool> {
        let n = points.len();
        let sign: f64 = (0..n)
            .map(|i| {
                let (p, q) = (points[i], points[(i + 1) % n]);
                p.0 * q.1 - q.0 * p.1
            })
            .sum::<f64>()
            .signum();
        let mut inside = true;
        for i in 0..n {
            let (p, q) = (points[i], points[(i + 1) % n]);
            let (dx, dy) = (q.0 - p.0, q.1 - p.1);
            let distance = sign * (dx * (y - p.1) - dy * (x - p.0)) / dx.hypot(dy);
            if distance.abs() <= margin {
                return None;
            }
            inside &= distance > 0.0;
        }
        Some(inside)
    }

    fn random_point(random: &mut SplitMix64) -> (f64, f64) {
        let mut unit = || (random.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        (unit() * f64::from(SIZE), unit() * f64::from(SIZE))
    }

    #[test]
    fn a_triangle_takes_the_samples_inside_it() {
        let mut random = SplitMix64::new(11);
        let (mut checked, mut inside) = (0, 0);
        for _ in 0..200 {
            let triangle = [(); 3].map(|()| random_point(&mut random));
            let mut masks = Masks {
                masks: vec![0; (SIZE * SIZE) as usize],
            };
            scan(&triangle, &SIXTEEN, &mut masks);
            for pixel in 0..(SIZE * SIZE) as usize {
                let (px, py) = ((pixel as u32 % SIZE) as f64, (pixel as u32 / SIZE) as f64);
                for i in 0..16 {
                    let sample = (px + SIXTEEN.x[i], py + SIXTEEN.y[i]);
                    if let Some(want) = clearly_inside(&triangle, sample, 1e-3) {
                        let got = masks.masks[pixel] >> i & 1 == 1;
                        assert_eq!(got, want, "{triangle:?}, pixel {pixel}, sample {i}");
                        checked += 1;
                        inside += usize::from(want);
                    }
                }
            }
        }
        assert!(
            inside > 10_000 && checked > inside * 2,
            "{inside} of {checked}"
        );
    }

    #[test]
    fn polygons_around_a_point_take_every_sample_once() {
        // A fan of triangles around a centre, its spokes drawn through sample positions
        // (where only the tie rules decide), or its corners on whole pixels (horizontal
        // and vertical edges among them): no sample is taken twice, and the pieces take
        // what the fan's outline takes. (A sample exactly on a corner where several
        // edges meet is another matter: each edge's crossing there is rounded on its
        // own, so such a sample may go to two pieces or none; a corner lands on a
        // sample only by construction, and the test keeps its corners off them.)
        let mut random = SplitMix64::new(5);
        for case in 0..90 {
            let centre = match case % 3 {
                0 => (12.0, 11.0),
                _ => random_point(&mut random),
            };
            let sides = 5 + case % 7;
            let ring: Vec<(f64, f64)> = (0..sides)
                .map(|k| {
                    let angle = std::f64::consts::TAU * k as f64 / sides as f64 + case as f64;
                    let (s, c) = angle.sin_cos();
                    let point = (centre.0 + 9.0 * c, centre.1 + 9.0 * s);
                    match case % 3 {
                        // Whole pixels: edges through pixel corners, some horizontal.
                        0 => (point.0.round(), point.1.round()),
                        // The spoke through the sample nearest the point, twice as far.
                        1 => {
                            let (px, py) = (point.0.floor(), point.1.floor());
                            let (sx, sy) = (px + SIXTEEN.x[k % 16], py + SIXTEEN.y[k % 16]);
                            (2.0 * sx - centre.0, 2.0 * sy - centre.1)
                        }
                        _ => point,
                    }
                })
                .collect();
            let mut masks = Masks {
                masks: vec![0; (SIZE * SIZE) as usize],
            };
            let mut twice = 0;
            for k in 0..sides {
                let piece = [centre, ring[k], ring[(k + 1) % sides]];
                twice += scan(&piece, &SIXTEEN, &mut masks);
            }
            assert_eq!(twice, 0, "case {case}: samples taken twice");
            let mut outline = Masks {
                masks: vec![0; (SIZE * SIZE) as usize],
            };
            scan(&ring, &SIXTEEN, &mut outline);
            assert!(masks.masks == outline.masks, "case {case}: a sample missed");
        }
    }

    #[test]
    fn the_avx2_row_tests_give_the_portable_answers() {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            use crate::raster::samples::{Avx2, sample_reach};
            // SAFETY: the processor has AVX2, checked just above.
            let avx2 = unsafe { Avx2::new_unchecked() };
            let mut random = SplitMix64::new(3);
            let mut value = || (random.next_u64() >> 40) as f32 / 1024.0 - 4.0;
            let offsets = SIXTY_FOUR.x32;
            for case in 0..500 {
                let mut left: [f32; 64] = std::array::from_fn(|_| value());
                let right: [f32; 64] = std::array::from_fn(|i| left[i] + value());
                if case % 5 == 0 {
                    left = [f32::INFINITY; 64];
                }
                let x = value().round();
                assert_eq!(
                    avx2.within(x, &offsets, &left, &right),
                    samples_within(x, &offsets, &left, &right)
                );
                assert_eq!(
                    avx2.reach(&offsets, &left, &right),
                    sample_reach(&offsets, &left, &right)
                );
            }
        }
    }
}
