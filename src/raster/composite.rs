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
//! none missed. The samples a fragment covers are found by the row scan of
//! `sample_rows.rs`, the opaque masks' scan too: each sample sits on a row of its own, an
//! edge's crossing of a sample row is computed alike by both fragments that share it, and
//! exactly one of them takes a sample on it. Without anti-aliasing a pixel centre is
//! tested against the edge functions `a x + b y + c` instead, which the neighbour across an
//! edge sees exactly negated, and a centre exactly on an edge belongs to one side, by the
//! edge's direction.
//!
//! Most pixels never need samples: a fragment that covers a whole pixel blends it once.
//! A pixel gets its 16 samples (copies of its colour) when a fragment first covers part of
//! it, and the resolve writes their mean back. Without anti-aliasing there is one sample,
//! at the pixel centre.

use super::colour_sum::{ColourSum, Spread};
use super::project::{ScreenVertex, screen_bounds};
use super::rasterise::for_each_fan_piece;
use super::sample_rows::{RowVisitor, SampleRows};
#[cfg(target_arch = "x86_64")]
use super::samples::Avx2;
use super::samples::{MaskWord, Pattern, Portable, SIXTEEN, SampleTest};

/// Samples per pixel of a translucent frame with anti-aliasing.
const SAMPLES: usize = 16;

/// A set of one pixel's samples, a bit per sample. (As bits it stays in one register
/// between the edges that narrow it; a blend widens it to a lane per sample.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct SampleSet(u16);

impl SampleSet {
    /// Every sample of a pixel.
    const ALL: Self = Self(u16::MAX);

    /// A lane per sample: `value` for a sample in the set, 0 for one not in it.
    #[inline(always)]
    fn lanes(self, value: u16) -> [u16; SAMPLES] {
        std::array::from_fn(|i| if self.0 & (1 << i) != 0 { value } else { 0 })
    }

    /// The set of the samples for which `inside(i)` holds.
    #[cfg(test)]
    fn from_fn(inside: impl Fn(usize) -> bool) -> Self {
        Self((0..SAMPLES).fold(0, |bits, i| bits | (u16::from(inside(i)) << i)))
    }
}

/// The most edges one polygon is composited with at once (a bit each in a `u32`); larger
/// ones go as fans of pieces.
const MAX_EDGES: usize = 16;

/// The alpha byte of a compositing pixel without samples of its own. The pixmap being
/// composited is opaque, so its alpha bytes are free to say which pixels have samples:
/// a fragment over a whole pixel then reads only the pixel, not its slot as well.
const UNSAMPLED: u8 = 255;
/// The alpha byte of a pixel with samples (until [`Compositor::resolve`] makes it opaque
/// again).
const SAMPLED: u8 = 0;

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

/// One pixel's samples, channel by channel, so that the 16 lanes of a blend run as vectors.
#[derive(Clone, Copy, Debug)]
struct Samples {
    channels: [[u8; SAMPLES]; 3],
}

impl Samples {
    /// Every sample of this colour.
    fn uniform(colour: [u8; 3]) -> Self {
        Self {
            channels: colour.map(|c| [c; SAMPLES]),
        }
    }

    /// Composites the colour over the samples in `mask`: `over` on every lane, with the
    /// alpha 0 outside the mask (which leaves a value exactly as it is), so that the 16
    /// lanes run as vectors without a select.
    #[inline(always)]
    fn blend(&mut self, mask: SampleSet, colour: [u8; 3], alpha: u8) {
        let alpha = u16::from(alpha);
        let alphas = mask.lanes(alpha);
        for (channel, &c) in self.channels.iter_mut().zip(&colour) {
            let c = u16::from(c);
            for (v, &a) in channel.iter_mut().zip(&alphas) {
                // round((c a + v (255 - a)) / 255), as `div_255` computes it.
                let t = c * a + u16::from(*v) * (255 - a) + 128;
                *v = ((t + (t >> 8)) >> 8) as u8;
            }
        }
    }

    /// The mean of the samples, rounded.
    fn mean(&self) -> [u8; 3] {
        self.channels.map(|channel| {
            let sum: u32 = channel.iter().map(|&v| u32::from(v)).sum();
            ((sum + SAMPLES as u32 / 2) / SAMPLES as u32) as u8
        })
    }
}

/// The compositing state of one band of rows: samples of the pixels that have them, and
/// scratch space.
#[derive(Clone, Debug, Default)]
pub(super) struct Compositor {
    /// Per pixel of the band with samples (its alpha byte [`SAMPLED`]), their index in
    /// `samples`; the other pixels' entries mean nothing.
    slots: Vec<u32>,
    /// The samples of the pixels that have them.
    samples: Vec<Samples>,
    /// The band's pixels that have samples, for the resolve.
    sampled: Vec<u32>,
    /// A polygon's edges as edge functions, for the tests at pixel centres.
    edges: Vec<Edge>,
    /// A polygon's edges as its rows of samples see them (`sample_rows.rs`).
    sample_rows: SampleRows,
}

/// The pixels one band composites into: its rows of the canvas, RGBA8, opaque (alpha 255)
/// when compositing begins; a pixel's alpha byte then marks whether it has samples, until
/// the resolve.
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

    /// The pixel's colour and alpha byte ([`UNSAMPLED`] or [`SAMPLED`]).
    #[inline(always)]
    fn colour_and_flag(&self, pixel: usize) -> ([u8; 3], u8) {
        let p = &self.bytes[pixel * 4..pixel * 4 + 4];
        ([p[0], p[1], p[2]], p[3])
    }

    fn set_flag(&mut self, pixel: usize, flag: u8) {
        self.bytes[pixel * 4 + 3] = flag;
    }
}

impl Compositor {
    /// Composites one polygon over the band: with anti-aliasing by 16-sample masks, else
    /// at pixel centres. A polygon of more than [`MAX_EDGES`] edges goes as a fan of
    /// pieces around its first vertex, which share their edges exactly and so composite
    /// as the whole would.
    ///
    /// The sixteen lanes of a sample test and of a blend are two AVX2 vectors or four SSE2
    /// ones: where the processor has AVX2, the same code is compiled for it (integer lanes,
    /// and IEEE arithmetic without fused operations, so the same picture).
    pub(super) fn fill(
        &mut self,
        pixels: &mut BandPixels<'_>,
        vertices: &[ScreenVertex],
        colour: [u8; 3],
        alpha: u8,
        anti_alias: bool,
    ) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, checked just above.
            unsafe { self.fill_avx2(pixels, vertices, (colour, alpha), anti_alias) };
            return;
        }
        self.fill_portable(pixels, vertices, (colour, alpha), anti_alias, Portable);
    }

    /// [`fill_portable`](Self::fill_portable) compiled for AVX2: to be called only where
    /// the processor has it (which is why calling it takes `unsafe`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn fill_avx2(
        &mut self,
        pixels: &mut BandPixels<'_>,
        vertices: &[ScreenVertex],
        paint: ([u8; 3], u8),
        anti_alias: bool,
    ) {
        // SAFETY: this is compiled for AVX2 and called only where the processor has it.
        let test = unsafe { Avx2::new_unchecked() };
        self.fill_portable(pixels, vertices, paint, anti_alias, test);
    }

    #[inline(always)]
    fn fill_portable(
        &mut self,
        pixels: &mut BandPixels<'_>,
        vertices: &[ScreenVertex],
        (colour, alpha): ([u8; 3], u8),
        anti_alias: bool,
        test: impl SampleTest,
    ) {
        if vertices.len() <= MAX_EDGES {
            // The common case, called directly so that it is compiled into the caller.
            self.fill_convex(pixels, vertices, (colour, alpha), anti_alias, test);
        } else {
            for_each_fan_piece(vertices, MAX_EDGES, |piece| {
                self.fill_convex(pixels, piece, (colour, alpha), anti_alias, test);
            });
        }
    }

    #[inline(always)]
    fn fill_convex(
        &mut self,
        pixels: &mut BandPixels<'_>,
        vertices: &[ScreenVertex],
        paint: ([u8; 3], u8),
        anti_alias: bool,
        test: impl SampleTest,
    ) {
        let rows = BandRows {
            width: pixels.width,
            y0: pixels.y0,
            y1: pixels.y1,
        };
        let Some(counter_clockwise) = winding(vertices) else {
            return;
        };
        let Some(bounds) = pixel_box(vertices, &rows) else {
            return;
        };
        if anti_alias {
            let band_pixels = pixels.width as usize * (pixels.y1 - pixels.y0) as usize;
            if self.slots.len() != band_pixels {
                self.slots = vec![0; band_pixels];
            }
            let points = vertices.iter().map(|v| (v.x, v.y));
            self.sample_rows.set_up(points, counter_clockwise);
            self.fill_masked(pixels, bounds, paint, test);
        } else {
            self.set_up_edges(vertices, counter_clockwise);
            self.fill_centres(pixels, bounds, paint);
        }
    }

    /// The polygon's edges as edge functions, for the tests at pixel centres.
    fn set_up_edges(&mut self, vertices: &[ScreenVertex], counter_clockwise: bool) {
        // A positive shoelace sum has the inside to the left of each edge, where the edge
        // function is positive; a negative one is walked the other way round.
        let n = vertices.len();
        let point = |i: usize| (vertices[i].x, vertices[i].y);
        self.edges.clear();
        for i in 0..n {
            let (p, q) = (point(i), point((i + 1) % n));
            let (p, q) = if counter_clockwise { (p, q) } else { (q, p) };
            self.edges.push(Edge::new(p, q));
        }
    }

    /// One sample per pixel, at its centre.
    fn fill_centres(
        &self,
        pixels: &mut BandPixels<'_>,
        (x0, x1, y0, y1): (u32, u32, u32, u32),
        (colour, alpha): ([u8; 3], u8),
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

    /// Sixteen samples per pixel, found by the row scan (`sample_rows.rs`) of the polygon
    /// set up in `sample_rows`: whole pixels blended at once, partly covered ones by their
    /// samples.
    #[inline(always)]
    fn fill_masked(
        &mut self,
        pixels: &mut BandPixels<'_>,
        bounds: (u32, u32, u32, u32),
        paint: ([u8; 3], u8),
        test: impl SampleTest,
    ) {
        let (width, band_y0) = (pixels.width as usize, pixels.y0);
        let Self {
            slots,
            samples,
            sampled,
            sample_rows,
            ..
        } = self;
        let mut blend = Blend {
            slots,
            samples,
            sampled,
            pixels,
            paint,
        };
        sample_rows.scan(&SIXTEEN, (width, band_y0), bounds, &mut blend, test);
    }

    /// Accumulates an opaque polygon front to back into per-pixel sample masks of the
    /// `N` samples of `pattern`, kept in words `W`: it takes the samples of its own no
    /// nearer polygon took (`covered`), adding its colour once per sample to `sums`; a
    /// pixel whose samples are all taken is skipped. Its samples are found row of
    /// samples by row of samples (`sample_rows.rs`), as a translucent polygon's are. A
    /// polygon of more than [`MAX_EDGES`] edges goes
    /// as a fan of pieces. Resolved by `masks::resolve_mask`. Returns the pixels of the
    /// band its bounding box touches (columns `x0..x1`, rows `y0..y1`), which hold every
    /// sample it took; `None` if it misses the band.
    ///
    /// As [`fill`](Self::fill), compiled a second time for AVX2 (and POPCNT, for the
    /// samples a pixel takes) where the processor has them: the same picture.
    pub(super) fn accumulate<W: MaskWord, const N: usize>(
        &mut self,
        target: (&mut [W], &mut [ColourSum]),
        band: (u32, u32, u32),
        polygon: (&[ScreenVertex], [u8; 3]),
        pattern: &Pattern<N>,
    ) -> Option<(u32, u32, u32, u32)> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("popcnt")
        {
            // SAFETY: the processor has AVX2 and POPCNT, checked just above.
            return unsafe { self.accumulate_avx2(target, band, polygon, pattern) };
        }
        self.accumulate_portable(target, band, polygon, pattern, Portable)
    }

    /// [`accumulate_portable`](Self::accumulate_portable) compiled for AVX2 and POPCNT:
    /// to be called only where the processor has them.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,popcnt")]
    fn accumulate_avx2<W: MaskWord, const N: usize>(
        &mut self,
        target: (&mut [W], &mut [ColourSum]),
        band: (u32, u32, u32),
        polygon: (&[ScreenVertex], [u8; 3]),
        pattern: &Pattern<N>,
    ) -> Option<(u32, u32, u32, u32)> {
        // SAFETY: this is compiled for AVX2 and called only where the processor has it.
        let test = unsafe { Avx2::new_unchecked() };
        self.accumulate_portable(target, band, polygon, pattern, test)
    }

    #[inline(always)]
    fn accumulate_portable<W: MaskWord, const N: usize>(
        &mut self,
        (covered, sums): (&mut [W], &mut [ColourSum]),
        (width, y0, y1): (u32, u32, u32),
        (vertices, colour): (&[ScreenVertex], [u8; 3]),
        pattern: &Pattern<N>,
        test: impl SampleTest,
    ) -> Option<(u32, u32, u32, u32)> {
        const { assert!(W::SAMPLES == N, "a mask word of another sample count") };
        let mut accumulate = Accumulate {
            covered,
            sums,
            colour: Spread::new(colour),
        };
        let rows = BandRows { width, y0, y1 };
        let bounds = pixel_box(vertices, &rows)?;
        if vertices.len() <= MAX_EDGES {
            // The common case, called directly so that it is compiled into the caller.
            self.accumulate_convex(vertices, &rows, bounds, pattern, &mut accumulate, test);
        } else {
            for_each_fan_piece(vertices, MAX_EDGES, |piece| {
                if let Some(bounds) = pixel_box(piece, &rows) {
                    self.accumulate_convex(piece, &rows, bounds, pattern, &mut accumulate, test);
                }
            });
        }
        Some(bounds)
    }

    #[inline(always)]
    fn accumulate_convex<W: MaskWord, const N: usize>(
        &mut self,
        vertices: &[ScreenVertex],
        rows: &BandRows,
        bounds: (u32, u32, u32, u32),
        pattern: &Pattern<N>,
        accumulate: &mut Accumulate<'_, W>,
        test: impl SampleTest,
    ) {
        let Some(counter_clockwise) = winding(vertices) else {
            return;
        };
        let points = vertices.iter().map(|v| (v.x, v.y));
        self.sample_rows.set_up(points, counter_clockwise);
        self.sample_rows.scan(
            pattern,
            (rows.width as usize, rows.y0),
            bounds,
            accumulate,
            test,
        );
    }

    /// Writes the mean of each sampled pixel's samples back to the pixel, and forgets the
    /// samples for the next picture.
    pub(super) fn resolve(&mut self, pixels: &mut BandPixels<'_>) {
        for &pixel in &self.sampled {
            let slot = self.slots[pixel as usize] as usize;
            pixels.set(pixel as usize, self.samples[slot].mean());
            pixels.set_flag(pixel as usize, UNSAMPLED);
        }
        self.sampled.clear();
        self.samples.clear();
    }
}

/// Whether a polygon's shoelace sum is positive (its inside to the left of each edge as
/// it is walked); `None` for fewer than three points, no area or a sum that is not
/// finite.
fn winding(vertices: &[ScreenVertex]) -> Option<bool> {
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
    (doubled_area != 0.0 && doubled_area.is_finite()).then_some(doubled_area > 0.0)
}

/// The pixels of the band a polygon's bounding box touches (columns `x0..x1`, rows
/// `y0..y1`); `None` if it misses the band.
fn pixel_box(vertices: &[ScreenVertex], pixels: &BandRows) -> Option<(u32, u32, u32, u32)> {
    let (lo, hi) = screen_bounds(vertices);
    let clamp = |v: f64, min: u32, max: u32| v.clamp(f64::from(min), f64::from(max)) as u32;
    let x0 = clamp(lo.0.floor(), 0, pixels.width);
    let x1 = clamp(hi.0.ceil(), 0, pixels.width);
    let y0 = clamp(lo.1.floor(), pixels.y0, pixels.y1);
    let y1 = clamp(hi.1.ceil(), pixels.y0, pixels.y1);
    (x0 < x1 && y0 < y1).then_some((x0, x1, y0, y1))
}

/// The rows a polygon is clipped to: the band's, in a canvas `width` wide.
pub(super) struct BandRows {
    /// The canvas width.
    pub width: u32,
    /// The band's first row.
    pub y0: u32,
    /// One past its last row.
    pub y1: u32,
}

/// Compositing a translucent polygon's colour over a band (see [`apply`]).
struct Blend<'c, 'p, 'b> {
    slots: &'c mut [u32],
    samples: &'c mut Vec<Samples>,
    sampled: &'c mut Vec<u32>,
    pixels: &'p mut BandPixels<'b>,
    /// The colour and its alpha.
    paint: ([u8; 3], u8),
}

impl RowVisitor for Blend<'_, '_, '_> {
    /// Every pixel a translucent polygon covers is composited, whatever is under it.
    #[inline(always)]
    fn skip(&self, _: usize) -> bool {
        false
    }

    #[inline(always)]
    fn visit(&mut self, pixel: usize, mask: u64) {
        apply(
            self.slots,
            self.samples,
            self.sampled,
            self.pixels,
            pixel,
            SampleSet(mask as u16),
            self.paint,
        );
    }
}

/// Accumulating an opaque polygon front to back into sample masks: it takes the samples
/// of its own no nearer polygon took (`covered`), adding its colour once per sample to
/// `sums`.
struct Accumulate<'a, W> {
    covered: &'a mut [W],
    sums: &'a mut [ColourSum],
    colour: Spread,
}

impl<W: MaskWord> RowVisitor for Accumulate<'_, W> {
    #[inline(always)]
    fn skip(&self, pixel: usize) -> bool {
        self.covered[pixel] == W::ALL
    }

    #[inline(always)]
    fn visit(&mut self, pixel: usize, mask: u64) {
        let taken = self.covered[pixel].bits();
        let new = mask & !taken;
        if new != 0 {
            self.covered[pixel] = W::from_bits(taken | new);
            // At most 64 samples of 255 each: the sum stays within `u16`.
            let n = new.count_ones() as u16;
            self.sums[pixel].add(self.colour, n);
        }
    }
}

/// Composites the colour over the masked samples of one pixel: over the pixel itself
/// while it has no samples and the mask is whole, else over its samples (made from its
/// colour the first time).
#[inline(always)]
fn apply(
    slots: &mut [u32],
    samples: &mut Vec<Samples>,
    sampled: &mut Vec<u32>,
    pixels: &mut BandPixels<'_>,
    pixel: usize,
    mask: SampleSet,
    (colour, alpha): ([u8; 3], u8),
) {
    let (under, flag) = pixels.colour_and_flag(pixel);
    let slot = if flag == UNSAMPLED {
        if mask == SampleSet::ALL {
            pixels.set(pixel, over(under, colour, alpha));
            return;
        }
        let slot = samples.len() as u32;
        samples.push(Samples::uniform(under));
        slots[pixel] = slot;
        sampled.push(pixel as u32);
        pixels.set_flag(pixel, SAMPLED);
        slot
    } else {
        slots[pixel]
    };
    samples[slot as usize].blend(mask, colour, alpha);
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
    fn a_sample_blend_is_over_on_the_masked_lanes_only() {
        let mut samples = Samples::uniform([200, 100, 0]);
        samples.blend(SampleSet::from_fn(|i| i == 0 || i == 2), [0, 50, 255], 77);
        let blended = over([200, 100, 0], [0, 50, 255], 77);
        for i in 0..SAMPLES {
            let got = [0, 1, 2].map(|c| samples.channels[c][i]);
            let want = if i == 0 || i == 2 {
                blended
            } else {
                [200, 100, 0]
            };
            assert_eq!(got, want, "sample {i}");
        }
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
    fn pieces_cut_exactly_through_samples_composite_as_the_whole_would() {
        // Cuts on the sample column 1 of every pixel (x = 2 + 3/32) and on a sample row
        // (y = 3 + 5/32): each sample on a cut must go to exactly one of the two pieces,
        // or the pixels along it get the colour twice or not at all.
        let (x, y) = (2.0 + 3.0 / 32.0, 3.0 + 5.0 / 32.0);
        assert!(SIXTEEN.x.contains(&(x - 2.0)) && SIXTEEN.y.contains(&(y - 3.0)));
        let (left, top, right, bottom) = (0.25, 0.5, 5.75, 5.5);
        let quad =
            |x0: f64, y0: f64, x1: f64, y1: f64| [v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)];
        let whole = composite(6, 6, &[(&quad(left, top, right, bottom), 128)], true);
        let (west, east) = (quad(left, top, x, bottom), quad(x, top, right, bottom));
        let by_column = composite(6, 6, &[(&west, 128), (&east, 128)], true);
        assert_eq!(whole, by_column, "cut on a sample column");
        let (north, south) = (quad(left, top, right, y), quad(left, y, right, bottom));
        let by_row = composite(6, 6, &[(&north, 128), (&south, 128)], true);
        assert_eq!(whole, by_row, "cut on a sample row");
        // The other winding of the pieces decides the same samples.
        let reversed: Vec<ScreenVertex> = east.iter().rev().copied().collect();
        let mixed = composite(6, 6, &[(&west, 128), (&reversed, 128)], true);
        assert_eq!(whole, mixed, "one piece wound the other way");
    }

    #[test]
    fn a_polygon_of_many_edges_composites_as_its_fan_of_pieces_would() {
        // A 40-gon: more than one piece; its pieces share edges, so no seam.
        let ring: Vec<ScreenVertex> = (0..40)
            .map(|i| {
                let a = std::f64::consts::TAU * f64::from(i) / 40.0;
                v(6.0 + 5.3 * a.cos(), 6.0 + 5.3 * a.sin())
            })
            .collect();
        let pixels = composite(12, 12, &[(&ring, 128)], true);
        let centre = &pixels[(6 * 12 + 6) * 4..(6 * 12 + 6) * 4 + 3];
        assert_eq!(centre, over([255; 3], [0, 0, 200], 128));
        // Every pixel well inside is the one colour: no seam along the fan's diagonals.
        for y in 2..10 {
            for x in 2..10 {
                let (dx, dy) = (f64::from(x) + 0.5 - 6.0, f64::from(y) + 0.5 - 6.0);
                if (dx * dx + dy * dy).sqrt() < 4.0 {
                    let at = ((y * 12 + x) * 4) as usize;
                    assert_eq!(&pixels[at..at + 3], centre, "({x}, {y})");
                }
            }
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

    /// Random convex polygons (triangles and quads) within a `w` x `h` band.
    fn random_polygons(count: usize, (w, h): (f64, f64)) -> Vec<Vec<ScreenVertex>> {
        let mut rng = crate::rng::SplitMix64::new(7);
        (0..count)
            .map(|_| {
                let (cx, cy) = (rng.unit() * w, rng.unit() * h);
                let radius = 0.3 + rng.unit() * 4.0;
                let sides = 3 + (rng.unit() * 2.0) as usize;
                let start = rng.unit() * std::f64::consts::TAU;
                (0..sides)
                    .map(|i| {
                        let angle = start + std::f64::consts::TAU * i as f64 / sides as f64;
                        v(cx + radius * angle.cos(), cy + radius * angle.sin())
                    })
                    .collect()
            })
            .collect()
    }

    /// The masks and sums of the polygons accumulated front to back, by `accumulate`.
    fn accumulated<W: MaskWord, const N: usize>(
        polygons: &[Vec<ScreenVertex>],
        pattern: &Pattern<N>,
        vector: bool,
    ) -> (Vec<W>, Vec<ColourSum>) {
        let (w, h) = (40u32, 30u32);
        let mut masks = vec![W::default(); (w * h) as usize];
        let mut sums = vec![ColourSum::ZERO; (w * h) as usize];
        let mut compositor = Compositor::default();
        for (i, polygon) in polygons.iter().enumerate() {
            let colour = [(i * 37 % 256) as u8, (i * 11 % 256) as u8, 200];
            let target = (&mut masks[..], &mut sums[..]);
            if vector {
                compositor.accumulate(target, (w, 0, h), (polygon, colour), pattern);
            } else {
                compositor.accumulate_portable(
                    target,
                    (w, 0, h),
                    (polygon, colour),
                    pattern,
                    Portable,
                );
            }
        }
        (masks, sums)
    }

    #[test]
    fn the_vector_build_of_the_mask_accumulation_takes_the_portable_ones_samples() {
        let polygons = random_polygons(120, (40.0, 30.0));
        let four = accumulated::<u8, 4>(&polygons, &crate::raster::samples::FOUR, true);
        assert_eq!(
            four,
            accumulated(&polygons, &crate::raster::samples::FOUR, false)
        );
        let sixteen = accumulated::<u16, 16>(&polygons, &SIXTEEN, true);
        assert_eq!(sixteen, accumulated(&polygons, &SIXTEEN, false));
        let sixty_four =
            accumulated::<u64, 64>(&polygons, &crate::raster::samples::SIXTY_FOUR, true);
        assert_eq!(
            sixty_four,
            accumulated(&polygons, &crate::raster::samples::SIXTY_FOUR, false)
        );
        // The polygons overlap and leave gaps: neither nothing nor everything is taken.
        let taken: u32 = sixteen.0.iter().map(|m| m.count_ones()).sum();
        assert!(
            taken > 1_200 * 16 / 4 && taken < 1_200 * 16 * 3 / 4,
            "{taken}"
        );
    }
}
