//! Translucent fragments composited back to front, with per-pixel sample masks.
//!
//! Source-over blending depends on order, so translucent fragments go back to front, the
//! painter's order, each over what is drawn: `out = c * a + out * (1 - a)` on 8-bit
//! sRGB-encoded values, rounded at every step (see [`over`]).
//!
//! # Why sample masks
//!
//! Anti-aliasing by coverage does not work here: where two pieces of one translucent
//! surface share an edge (the pieces of a split polygon, two triangles of a mesh), a pixel
//! half covered by each would get `0.5 a` of the colour twice, `1 - (1 - a/2)^2` in all
//! instead of `a`, and the edge would show ("conflation"). So each pixel is 16 samples
//! (one in each row and column of a 16x16 grid), a fragment covers a set of them (its
//! mask), and each sample is composited on its own. Pieces of one surface cover disjoint
//! samples that together make the pixel, so they composite exactly as the unsplit surface
//! would, and the resolve averages the samples.
//!
//! Two fragments that share an edge must split its samples exactly, none counted twice and
//! none missed. Each edge's function `a x + b y + c` is therefore evaluated afresh at every
//! point (never stepped incrementally), so the neighbour across the edge, whose function
//! is exactly the negation, sees exactly the negated value; a sample exactly on an edge
//! belongs to one side, by the edge's direction.
//!
//! Most pixels never need samples: a fragment that covers a whole pixel blends it once.
//! A pixel gets its 16 samples (copies of its colour) when a fragment first covers part of
//! it, and the resolve writes their mean back. Without anti-aliasing there is one sample,
//! at the pixel centre.

use super::project::ScreenVertex;

/// Samples per pixel with anti-aliasing.
pub(super) const SAMPLES: usize = 16;

/// Every sample of a pixel.
const ALL_SAMPLES: u16 = u16::MAX;

/// Where the samples sit in a pixel, as fractions of its side: one in each row and column
/// of a 16x16 grid (n-rooks), so that edges of every slope sweep through 16 coverage steps.
const SAMPLE_X: [f64; SAMPLES] = sample_positions(1);
const SAMPLE_Y: [f64; SAMPLES] = sample_positions(7);

/// The centres of the 16 columns of a 16x16 grid, the `i`-th sample in column
/// `(i * step + 3) mod 16` (for a step coprime to 16, a permutation).
const fn sample_positions(step: usize) -> [f64; SAMPLES] {
    let mut out = [0.0; SAMPLES];
    let mut i = 0;
    while i < SAMPLES {
        out[i] = (((i * step + 3) % SAMPLES) as f64 + 0.5) / SAMPLES as f64;
        i += 1;
    }
    out
}

/// A pixel without samples of its own.
const NO_SLOT: u32 = u32::MAX;

/// `out = c * a + out * (1 - a)` per channel on 8-bit values, rounded to the nearest: the
/// one source-over step of the painter and of the A-buffer reference alike.
#[inline]
#[must_use]
pub(super) fn over(out: [u8; 3], colour: [u8; 3], alpha: u8) -> [u8; 3] {
    let (a, rest) = (u32::from(alpha), 255 - u32::from(alpha));
    std::array::from_fn(|c| div_255(u32::from(colour[c]) * a + u32::from(out[c]) * rest))
}

/// `round(v / 255)` for `v <= 255 * 255`, without a division.
#[inline]
pub(super) fn div_255(v: u32) -> u8 {
    let v = v + 128;
    ((v + (v >> 8)) >> 8) as u8
}

/// One edge of a convex screen polygon: `a x + b y + c` is positive inside.
#[derive(Clone, Copy, Debug)]
struct Edge {
    a: f64,
    b: f64,
    c: f64,
    /// Whether a point exactly on the edge is inside: fixed by the edge's direction, so
    /// that of two polygons sharing the edge (in opposite directions) exactly one has it.
    inclusive: bool,
}

impl Edge {
    /// The edge from `p` to `q`, for a polygon wound so that its inside is on the left
    /// (where `E > 0`).
    fn new(p: (f64, f64), q: (f64, f64)) -> Self {
        // E(x, y) = (p.y - q.y) x + (q.x - p.x) y + (p.x q.y - q.x p.y): the edge in the other
        // direction has exactly the negated coefficients.
        let (a, b) = (p.1 - q.1, q.0 - p.0);
        let c = p.0 * q.1 - q.0 * p.1;
        Self {
            a,
            b,
            c,
            inclusive: a > 0.0 || (a == 0.0 && b > 0.0),
        }
    }

    #[inline]
    fn at(&self, x: f64, y: f64) -> f64 {
        self.a * x + self.b * y + self.c
    }

    #[inline]
    fn holds(&self, value: f64) -> bool {
        value > 0.0 || (value == 0.0 && self.inclusive)
    }
}

/// The compositing state of one band of rows: samples of the pixels that have them, and
/// scratch space.
#[derive(Clone, Debug, Default)]
pub(super) struct Compositor {
    /// Per pixel of the band: [`NO_SLOT`], or the first of its samples in `samples`.
    slots: Vec<u32>,
    /// Sample colours, [`SAMPLES`] per pixel that has them.
    samples: Vec<[u8; 3]>,
    /// The band's pixels that have samples, for the resolve.
    sampled: Vec<u32>,
    edges: Vec<Edge>,
    /// Edge values at the lattice points of the rows above and below a pixel row.
    top: Vec<f64>,
    bottom: Vec<f64>,
}

/// The pixels one band composites into: its rows of the canvas, RGBA8.
pub(super) struct BandPixels<'a> {
    /// The bytes of rows `y0..y1`.
    pub bytes: &'a mut [u8],
    /// The canvas width.
    pub width: u32,
    /// The band's first row.
    pub y0: u32,
    /// One past the band's last row.
    pub y1: u32,
}

impl BandPixels<'_> {
    fn colour(&self, pixel: usize) -> [u8; 3] {
        let p = &self.bytes[pixel * 4..pixel * 4 + 3];
        [p[0], p[1], p[2]]
    }

    fn set(&mut self, pixel: usize, colour: [u8; 3]) {
        self.bytes[pixel * 4..pixel * 4 + 3].copy_from_slice(&colour);
    }
}

impl Compositor {
    /// Composites one polygon over the band: with anti-aliasing by 16-sample masks, else
    /// at pixel centres.
    pub(super) fn fill(
        &mut self,
        pixels: &mut BandPixels<'_>,
        vertices: &[ScreenVertex],
        colour: [u8; 3],
        alpha: u8,
        anti_alias: bool,
    ) {
        let Some((x0, x1, y0, y1)) = self.set_up(vertices, pixels) else {
            return;
        };
        if anti_alias {
            let band_pixels = pixels.width as usize * (pixels.y1 - pixels.y0) as usize;
            if self.slots.len() != band_pixels {
                self.slots = vec![NO_SLOT; band_pixels];
            }
            self.fill_masked(pixels, (x0, x1, y0, y1), colour, alpha);
        } else {
            self.fill_centres(pixels, (x0, x1, y0, y1), colour, alpha);
        }
    }

    /// The polygon's edges, and the pixels of the band its bounding box touches (columns
    /// `x0..x1`, rows `y0..y1`); `None` if it has no area or misses the band.
    fn set_up(
        &mut self,
        vertices: &[ScreenVertex],
        pixels: &BandPixels<'_>,
    ) -> Option<(u32, u32, u32, u32)> {
        let n = vertices.len();
        if n < 3 {
            return None;
        }
        let doubled_area: f64 = (0..n)
            .map(|i| {
                let (p, q) = (vertices[i], vertices[(i + 1) % n]);
                p.x * q.y - q.x * p.y
            })
            .sum();
        if doubled_area == 0.0 || !doubled_area.is_finite() {
            return None;
        }
        // A positive shoelace sum has the inside to the left of each edge, where the edge
        // function is positive; a negative one is walked the other way round.
        let point = |i: usize| (vertices[i].x, vertices[i].y);
        self.edges.clear();
        for i in 0..n {
            let (p, q) = (point(i), point((i + 1) % n));
            let (p, q) = if doubled_area > 0.0 { (p, q) } else { (q, p) };
            self.edges.push(Edge::new(p, q));
        }
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for v in vertices {
            lo = (lo.0.min(v.x), lo.1.min(v.y));
            hi = (hi.0.max(v.x), hi.1.max(v.y));
        }
        let clamp = |v: f64, min: u32, max: u32| v.clamp(f64::from(min), f64::from(max)) as u32;
        let x0 = clamp(lo.0.floor(), 0, pixels.width);
        let x1 = clamp(hi.0.ceil(), 0, pixels.width);
        let y0 = clamp(lo.1.floor(), pixels.y0, pixels.y1);
        let y1 = clamp(hi.1.ceil(), pixels.y0, pixels.y1);
        (x0 < x1 && y0 < y1).then_some((x0, x1, y0, y1))
    }

    /// One sample per pixel, at its centre.
    fn fill_centres(
        &self,
        pixels: &mut BandPixels<'_>,
        (x0, x1, y0, y1): (u32, u32, u32, u32),
        colour: [u8; 3],
        alpha: u8,
    ) {
        let width = pixels.width as usize;
        for y in y0..y1 {
            let cy = f64::from(y) + 0.5;
            let row = (y - pixels.y0) as usize * width;
            for x in x0..x1 {
                let cx = f64::from(x) + 0.5;
                if self.edges.iter().all(|e| e.holds(e.at(cx, cy))) {
                    let pixel = row + x as usize;
                    pixels.set(pixel, over(pixels.colour(pixel), colour, alpha));
                }
            }
        }
    }

    /// Sixteen samples per pixel: whole pixels blended at once, partly covered ones by
    /// their samples.
    fn fill_masked(
        &mut self,
        pixels: &mut BandPixels<'_>,
        (x0, x1, y0, y1): (u32, u32, u32, u32),
        colour: [u8; 3],
        alpha: u8,
    ) {
        let columns = (x1 - x0) as usize;
        let stride = columns + 1;
        let lattice = self.edges.len() * stride;
        self.top.resize(lattice, 0.0);
        self.bottom.resize(lattice, 0.0);
        fill_lattice_row(&self.edges, &mut self.top, x0, stride, f64::from(y0));
        let width = pixels.width as usize;
        for y in y0..y1 {
            fill_lattice_row(&self.edges, &mut self.bottom, x0, stride, f64::from(y + 1));
            let row = (y - pixels.y0) as usize * width;
            for i in 0..columns {
                let x = x0 + i as u32;
                let mask = match self.corner_class(i, stride) {
                    Coverage::None => continue,
                    Coverage::Whole => ALL_SAMPLES,
                    Coverage::Part => self.sample_mask(f64::from(x), f64::from(y)),
                };
                if mask != 0 {
                    self.apply(pixels, row + x as usize, mask, colour, alpha);
                }
            }
            std::mem::swap(&mut self.top, &mut self.bottom);
        }
    }

    /// Whether the polygon covers the whole of pixel `i` of the row, none of it, or part:
    /// from the edge values at its four corners.
    fn corner_class(&self, i: usize, stride: usize) -> Coverage {
        let mut whole = true;
        for k in 0..self.edges.len() {
            let at = k * stride + i;
            let corners = [
                self.top[at],
                self.top[at + 1],
                self.bottom[at],
                self.bottom[at + 1],
            ];
            let (min, max) = corners
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            if max < 0.0 {
                return Coverage::None;
            }
            whole &= min > 0.0;
        }
        if whole {
            Coverage::Whole
        } else {
            Coverage::Part
        }
    }

    /// Which of pixel `(x, y)`'s samples the polygon covers.
    fn sample_mask(&self, x: f64, y: f64) -> u16 {
        let mut inside = [true; SAMPLES];
        for edge in &self.edges {
            for (i, inside) in inside.iter_mut().enumerate() {
                *inside &= edge.holds(edge.at(x + SAMPLE_X[i], y + SAMPLE_Y[i]));
            }
        }
        inside
            .iter()
            .enumerate()
            .fold(0u16, |mask, (i, &inside)| mask | (u16::from(inside) << i))
    }

    /// Composites the colour over the masked samples of one pixel.
    fn apply(
        &mut self,
        pixels: &mut BandPixels<'_>,
        pixel: usize,
        mask: u16,
        colour: [u8; 3],
        alpha: u8,
    ) {
        let mut slot = self.slots[pixel];
        if slot == NO_SLOT {
            let under = pixels.colour(pixel);
            if mask == ALL_SAMPLES {
                pixels.set(pixel, over(under, colour, alpha));
                return;
            }
            slot = self.samples.len() as u32;
            self.samples.extend([under; SAMPLES]);
            self.slots[pixel] = slot;
            self.sampled.push(pixel as u32);
        }
        let samples = &mut self.samples[slot as usize..slot as usize + SAMPLES];
        for (i, sample) in samples.iter_mut().enumerate() {
            if mask & (1 << i) != 0 {
                *sample = over(*sample, colour, alpha);
            }
        }
    }

    /// Writes the mean of each sampled pixel's samples back to the pixel, and forgets the
    /// samples for the next picture.
    pub(super) fn resolve(&mut self, pixels: &mut BandPixels<'_>) {
        for &pixel in &self.sampled {
            let slot = self.slots[pixel as usize] as usize;
            let samples = &self.samples[slot..slot + SAMPLES];
            let mean: [u8; 3] = std::array::from_fn(|c| {
                let sum: u32 = samples.iter().map(|s| u32::from(s[c])).sum();
                ((sum + SAMPLES as u32 / 2) / SAMPLES as u32) as u8
            });
            pixels.set(pixel as usize, mean);
            self.slots[pixel as usize] = NO_SLOT;
        }
        self.sampled.clear();
        self.samples.clear();
    }
}

/// How much of a pixel a polygon covers, by its corners.
enum Coverage {
    None,
    Whole,
    Part,
}

/// Every edge's value at the lattice points `(x0 + i, y)`, `i` in `0..stride`.
fn fill_lattice_row(edges: &[Edge], out: &mut [f64], x0: u32, stride: usize, y: f64) {
    for (k, edge) in edges.iter().enumerate() {
        for (i, value) in out[k * stride..(k + 1) * stride].iter_mut().enumerate() {
            *value = edge.at(f64::from(x0) + i as f64, y);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> ScreenVertex {
        ScreenVertex {
            x,
            y,
            z: 0.0,
            inv_w: 1.0,
        }
    }

    /// A `w` x `h` white band with the polygons composited over it.
    fn composite(w: u32, h: u32, polygons: &[(&[ScreenVertex], u8)], anti_alias: bool) -> Vec<u8> {
        let mut bytes = vec![255u8; (w * h * 4) as usize];
        let mut compositor = Compositor::default();
        let mut pixels = BandPixels {
            bytes: &mut bytes,
            width: w,
            y0: 0,
            y1: h,
        };
        for (vertices, alpha) in polygons {
            compositor.fill(&mut pixels, vertices, [0, 0, 200], *alpha, anti_alias);
        }
        compositor.resolve(&mut pixels);
        bytes
    }

    #[test]
    fn div_255_rounds_like_division() {
        for v in 0..=(255 * 255) {
            assert_eq!(u32::from(div_255(v)), (v + 127) / 255, "{v}");
        }
    }

    #[test]
    fn samples_are_n_rooks() {
        let column = |xs: &[f64; SAMPLES]| {
            let mut seen: Vec<usize> = xs.iter().map(|x| (x * 16.0) as usize).collect();
            seen.sort_unstable();
            seen
        };
        let all: Vec<usize> = (0..SAMPLES).collect();
        assert_eq!(column(&SAMPLE_X), all);
        assert_eq!(column(&SAMPLE_Y), all);
    }

    #[test]
    fn over_is_source_over_rounded() {
        assert_eq!(over([255, 255, 255], [0, 0, 0], 255), [0, 0, 0]);
        assert_eq!(over([255, 255, 255], [0, 0, 0], 0), [255, 255, 255]);
        // 0.5 of black over white: 255 * 127 / 255 = 127 (alpha 128 leaves 127 of 255).
        assert_eq!(over([255, 255, 255], [0, 0, 0], 128), [127, 127, 127]);
        assert_eq!(over([100, 0, 0], [200, 0, 0], 51), [120, 0, 0]);
    }

    #[test]
    fn pieces_sharing_an_edge_composite_as_the_whole_would() {
        // A quad and the same quad cut along a slanted line through pixel interiors.
        let (a, b, c, d) = (v(0.3, 0.2), v(7.7, 0.6), v(7.2, 5.9), v(0.6, 5.4));
        for anti_alias in [true, false] {
            let whole = composite(8, 6, &[(&[a, b, c, d], 128)], anti_alias);
            let split = composite(8, 6, &[(&[a, b, c], 128), (&[a, c, d], 128)], anti_alias);
            assert_eq!(whole, split, "anti-aliasing {anti_alias}");
        }
    }

    #[test]
    fn a_pixel_half_covered_gets_half_the_blend() {
        // x in [0, 0.5] of one pixel: 8 of 16 samples, half of alpha 255's full change.
        let half = composite(
            1,
            1,
            &[(&[v(0., 0.), v(0.5, 0.), v(0.5, 1.), v(0., 1.)], 255)],
            true,
        );
        assert_eq!(&half[..3], &[128, 128, 228]);
        let none = composite(
            1,
            1,
            &[(&[v(0., 0.), v(0.5, 0.), v(0.5, 1.), v(0., 1.)], 255)],
            false,
        );
        assert_eq!(&none[..3], &[255, 255, 255], "the centre is not covered");
    }
}
