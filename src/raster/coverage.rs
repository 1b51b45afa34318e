//! Exact-area pixel coverage of small polygons, for the anti-aliased canvas.
//!
//! Each pixel gets the area of the polygon inside it (0 to 1). Edges deposit signed area
//! into an accumulation buffer, row by row; a running sum along each row then turns the
//! deposits into coverage. This is the signed-area accumulation of font rasterisers
//! (Raph Levien's font-rs, after libart and stb_truetype), here for the painter's
//! fragments, which are small convex polygons.
//!
//! Why not tiny-skia's own anti-aliased rasteriser: it supersamples and carries a fixed
//! cost per path (edge building, clipping, a mask pipeline) that dominated the frame. The
//! bunny's 9,345 fragments cover about 30 pixels each at 1280x720, and the per-path cost
//! made the anti-aliased fill 2.8 times the opaque one. Exact area also has the property
//! the canvas needs: two polygons sharing an edge get complementary coverage on every
//! pixel of it, up to rounding.

/// Reusable scratch space for [`Coverage::fill`]. One per thread (band).
#[derive(Clone, Debug, Default)]
pub(super) struct Coverage {
    /// Signed area deposits, `width + 2` per row.
    deposits: Vec<f32>,
    /// One row of coverage values.
    values: Vec<u8>,
}

impl Coverage {
    /// Rasterises the polygon `points`, in coordinates local to a `width` x `height`
    /// region (every point within `[0, width] x [0, height]`), and hands each row's
    /// coverage (0 to 255 per pixel) to `row`. Winding does not matter.
    pub(super) fn fill(
        &mut self,
        points: &[(f32, f32)],
        width: usize,
        height: usize,
        mut row: impl FnMut(usize, &[u8]),
    ) {
        let stride = width + 2;
        self.deposits.clear();
        self.deposits.resize(stride * height, 0.0);
        for (i, &from) in points.iter().enumerate() {
            let to = points[(i + 1) % points.len()];
            self.deposit_edge(from, to, stride, height);
        }
        self.values.resize(width, 0);
        for (y, deposits) in self.deposits.chunks_exact(stride).enumerate() {
            let mut sum = 0.0f32;
            for (value, &deposit) in self.values.iter_mut().zip(deposits) {
                sum += deposit;
                *value = (sum.abs().min(1.0) * 255.0 + 0.5) as u8;
            }
            row(y, &self.values[..width]);
        }
    }

    /// Deposits the signed area the edge `from -> to` contributes to the pixels it crosses.
    fn deposit_edge(&mut self, from: (f32, f32), to: (f32, f32), stride: usize, height: usize) {
        if from.1 == to.1 {
            return;
        }
        let (sign, top, bottom) = if from.1 < to.1 {
            (1.0, from, to)
        } else {
            (-1.0, to, from)
        };
        let dx_dy = (bottom.0 - top.0) / (bottom.1 - top.1);
        let mut x = top.0;
        let first_row = top.1.floor() as usize;
        let end_row = (bottom.1.ceil() as usize).min(height);
        for y in first_row..end_row {
            let row_top = (y as f32).max(top.1);
            let row_bottom = ((y + 1) as f32).min(bottom.1);
            let dy = row_bottom - row_top;
            let x_next = x + dx_dy * dy;
            let row = &mut self.deposits[y * stride..(y + 1) * stride];
            deposit_span(row, x, x_next, sign * dy);
            x = x_next;
        }
    }
}

/// Deposits the area of a segment crossing one row from `x_a` to `x_b` with signed height
/// `d`: each pixel left of it receives nothing, the pixels it crosses the part of `d`
/// lying to their right, and the pixel after it the rest, so that the running sum is `d`
/// from there on.
fn deposit_span(row: &mut [f32], x_a: f32, x_b: f32, d: f32) {
    let (x0, x1) = if x_a < x_b { (x_a, x_b) } else { (x_b, x_a) };
    let x0_floor = x0.floor();
    let i0 = x0_floor as usize;
    let x1_ceil = x1.ceil();
    let i1 = x1_ceil as usize;
    if i1 <= i0 + 1 {
        // Within one pixel column: its share is the part right of the segment's middle.
        let middle = 0.5 * (x_a + x_b) - x0_floor;
        row[i0] += d * (1.0 - middle);
        row[i0 + 1] += d * middle;
        return;
    }
    // Across several columns: the area right of the segment grows quadratically in the
    // first and last pixel and linearly in between.
    let slope = (x1 - x0).recip();
    let f0 = x0 - x0_floor;
    let a0 = 0.5 * slope * (1.0 - f0) * (1.0 - f0);
    let f1 = x1 - x1_ceil + 1.0;
    let am = 0.5 * slope * f1 * f1;
    row[i0] += d * a0;
    if i1 == i0 + 2 {
        row[i0 + 1] += d * (1.0 - a0 - am);
    } else {
        let a1 = slope * (1.5 - f0);
        row[i0 + 1] += d * (a1 - a0);
        for cell in &mut row[i0 + 2..i1 - 1] {
            *cell += d * slope;
        }
        let a2 = a1 + (i1 - i0 - 3) as f32 * slope;
        row[i1 - 1] += d * (1.0 - a2 - am);
    }
    row[i1] += d * am;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coverage image of a polygon in a `w` x `h` region.
    fn image(points: &[(f32, f32)], w: usize, h: usize) -> Vec<Vec<u8>> {
        let mut rows = vec![Vec::new(); h];
        Coverage::default().fill(points, w, h, |y, values| rows[y] = values.to_vec());
        rows
    }

    /// The polygon's area from the shoelace formula.
    fn area(points: &[(f32, f32)]) -> f32 {
        let n = points.len();
        let twice: f32 = (0..n)
            .map(|i| {
                let (a, b) = (points[i], points[(i + 1) % n]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum();
        twice.abs() / 2.0
    }

    #[test]
    fn a_pixel_aligned_rectangle_covers_its_pixels_fully_and_nothing_else() {
        let rows = image(&[(1.0, 1.0), (3.0, 1.0), (3.0, 2.0), (1.0, 2.0)], 4, 3);
        assert_eq!(rows, vec![vec![0; 4], vec![0, 255, 255, 0], vec![0; 4]]);
    }

    #[test]
    fn half_pixel_edges_cover_half_and_winding_does_not_matter() {
        let clockwise = [(0.5, 0.0), (0.5, 2.0), (2.5, 2.0), (2.5, 0.0)];
        let counter: Vec<_> = clockwise.iter().rev().copied().collect();
        let expected = vec![vec![128, 255, 128]; 2];
        assert_eq!(image(&clockwise, 3, 2), expected);
        assert_eq!(image(&counter, 3, 2), expected);
    }

    #[test]
    fn a_diagonal_halves_each_pixel_it_crosses() {
        // The triangle below the diagonal of a 2x2 square: 1/2 on the diagonal's pixels,
        // the whole pixel below it, none above.
        let rows = image(&[(0.0, 0.0), (2.0, 2.0), (0.0, 2.0)], 2, 2);
        assert_eq!(rows, vec![vec![128, 0], vec![255, 128]]);
    }

    #[test]
    fn total_coverage_is_the_area() {
        let triangles: [[(f32, f32); 3]; 3] = [
            [(0.3, 0.2), (9.7, 3.1), (2.2, 6.9)],
            [(7.9, 0.0), (8.1, 7.0), (0.0, 4.4)],
            [(0.1, 0.1), (0.4, 6.8), (0.2, 3.0)],
        ];
        for t in triangles {
            let total: u32 = image(&t, 10, 7)
                .iter()
                .flatten()
                .map(|&c| u32::from(c))
                .sum();
            let expected = area(&t) * 255.0;
            // Each pixel rounds by at most half a level.
            let pixels_touched = 10.0 * 7.0;
            assert!(
                (total as f32 - expected).abs() <= 0.5 * pixels_touched,
                "{t:?}: {total} vs {expected}"
            );
        }
    }

    #[test]
    fn polygons_sharing_an_edge_cover_complementary_parts() {
        let (a, b, c, d) = ((0.2, 0.1), (7.6, 0.4), (6.9, 5.8), (0.5, 5.5));
        let first = image(&[a, b, c], 8, 6);
        let second = image(&[a, c, d], 8, 6);
        let whole = image(&[a, b, c, d], 8, 6);
        for y in 0..6 {
            for x in 0..8 {
                let sum = i32::from(first[y][x]) + i32::from(second[y][x]);
                assert!(
                    (sum - i32::from(whole[y][x])).abs() <= 1,
                    "pixel ({x}, {y}): {sum} vs {}",
                    whole[y][x]
                );
            }
        }
    }
}
