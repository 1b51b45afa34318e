//! The painter's canvas: tiny-skia fills in drawing order, with seam-free anti-aliasing.
//!
//! Without anti-aliasing the canvas is the painter's algorithm itself: each polygon is
//! filled opaque over what is already drawn, back to front. Pixels are owned by the
//! polygon whose interior holds their centre, so abutting polygons leave no gaps.
//!
//! # Why anti-aliasing needs another method
//!
//! Filling abutting polygons one by one with anti-aliasing leaks whatever lies behind
//! through every shared edge: a pixel half covered by each of two polygons ends up
//! `0.5 * second + 0.25 * first + 0.25 * behind`, a seam in the colour of the background,
//! or of the mesh's hidden far side, along every edge ("conflation").
//!
//! With anti-aliasing on, the canvas therefore takes the fragments *front to back* (the
//! exact reverse of the painter's order, which the BSP tree gives for free) and
//! accumulates coverage per pixel, saturating at full: a fragment adds
//! `min(its coverage, coverage still free) * colour`, and whatever stays free at the end
//! shows the background. This is OpenGL's classic polygon anti-aliasing
//! (`glBlendFunc(GL_SRC_ALPHA_SATURATE, GL_ONE)` over front-to-back polygons). Two
//! polygons sharing an edge cover complementary parts of its pixels, so their coverages
//! add up to one and nothing behind shows through. Its limit: where a nearer fragment
//! partly covers a pixel and a farther one covers the *same* part, the farther one still
//! gets the free share, slightly over-weighting hidden surfaces on such edge pixels.
//!
//! Each fragment's coverage comes from tiny-skia's anti-aliased rasteriser, into a mask
//! region the size of the fragment's bounding box that is cleared again after use.

use tiny_skia::{FillRule, Mask, Paint, PathBuilder, Pixmap, Shader, Transform};

use super::project::{ProjectedFrame, ScreenVertex};

/// A tiny-skia pixmap that polygons are filled onto.
#[derive(Clone, Debug)]
pub struct Canvas {
    pixmap: Pixmap,
    background: [u8; 3],
    mode: Mode,
    scratch: Option<PathBuilder>,
    clipped: Vec<(f64, f64)>,
    clip_scratch: Vec<(f64, f64)>,
    accumulation: Accumulation,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    /// Back to front, opaque, no anti-aliasing.
    Over,
    /// Front to back, coverage accumulated and saturated.
    Saturate,
}

/// Per-pixel sums for [`Mode::Saturate`]: `coverage` used so far (0 to 255) and
/// `colour`, the sum of coverage times colour (at most 255 * 255, so `u16` holds it).
#[derive(Clone, Debug)]
struct Accumulation {
    coverage: Vec<u8>,
    colour: Vec<[u16; 3]>,
    mask: Mask,
}

impl Canvas {
    /// A canvas of the given size; `None` if a side is zero or too large for tiny-skia.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Option<Self> {
        let pixels = width as usize * height as usize;
        Some(Self {
            pixmap: Pixmap::new(width, height)?,
            background: [255; 3],
            mode: Mode::Over,
            scratch: Some(PathBuilder::new()),
            clipped: Vec::new(),
            clip_scratch: Vec::new(),
            accumulation: Accumulation {
                coverage: vec![0; pixels],
                colour: vec![[0; 3]; pixels],
                mask: Mask::new(width, height)?,
            },
        })
    }

    /// The canvas width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.pixmap.width()
    }

    /// The canvas height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.pixmap.height()
    }

    /// Starts a picture. Without anti-aliasing, [`fill`](Self::fill) then takes polygons
    /// back to front (painter's order); with it, front to back (see the module docs).
    pub fn begin(&mut self, anti_alias: bool, background: [u8; 3]) {
        self.background = background;
        let [r, g, b] = background;
        self.pixmap.fill(tiny_skia::Color::from_rgba8(r, g, b, 255));
        self.mode = if anti_alias {
            self.accumulation.coverage.fill(0);
            self.accumulation.colour.fill([0; 3]);
            Mode::Saturate
        } else {
            Mode::Over
        };
    }

    /// Whether the current picture wants polygons front to back.
    #[must_use]
    pub fn wants_front_to_back(&self) -> bool {
        self.mode == Mode::Saturate
    }

    /// Fills one polygon with an opaque colour: over what is drawn (no anti-aliasing,
    /// back to front) or into the free coverage (anti-aliasing, front to back).
    pub fn fill(&mut self, vertices: &[ScreenVertex], colour: [u8; 3]) {
        match self.mode {
            Mode::Over => self.fill_over(vertices, colour),
            Mode::Saturate => self.fill_saturate(vertices, colour),
        }
    }

    /// Fills every polygon of a frame, whose polygons are in painter's order (back to
    /// front): forwards, or reversed when anti-aliasing.
    pub fn fill_frame(&mut self, frame: &ProjectedFrame) {
        let polygons = frame.polygons();
        if self.wants_front_to_back() {
            for p in polygons.iter().rev() {
                self.fill(frame.vertices(p), p.colour);
            }
        } else {
            for p in polygons {
                self.fill(frame.vertices(p), p.colour);
            }
        }
    }

    /// Outlines a polygon on the finished picture (to show one fragment in the viewer).
    pub fn outline(&mut self, vertices: &[ScreenVertex], colour: [u8; 3], width: f32) {
        let mut builder = PathBuilder::new();
        push_ring(
            &mut builder,
            vertices.iter().map(|v| (v.x, v.y)),
            (0.0, 0.0),
        );
        if let Some(path) = builder.finish() {
            let stroke = tiny_skia::Stroke {
                width,
                ..Default::default()
            };
            let paint = solid_paint(colour, true);
            self.pixmap
                .stroke_path(&path, &paint, &stroke, Transform::identity(), None);
        }
    }

    /// Finishes the picture: with anti-aliasing, composites the accumulated coverage over
    /// the background. Returns the pixmap.
    pub fn finish(&mut self) -> &Pixmap {
        if self.mode == Mode::Saturate {
            self.resolve();
            self.mode = Mode::Over;
        }
        &self.pixmap
    }

    /// The pixmap as drawn so far.
    #[must_use]
    pub fn pixmap(&self) -> &Pixmap {
        &self.pixmap
    }

    /// The finished picture, by value.
    #[must_use]
    pub fn into_pixmap(mut self) -> Pixmap {
        self.finish();
        self.pixmap
    }

    fn fill_over(&mut self, vertices: &[ScreenVertex], colour: [u8; 3]) {
        let mut builder = self.scratch.take().unwrap_or_default();
        push_ring(
            &mut builder,
            vertices.iter().map(|v| (v.x, v.y)),
            (0.0, 0.0),
        );
        self.fill_path(builder, colour);
    }

    /// Fills the path built so far, opaque and without anti-aliasing, and keeps the
    /// builder's allocation for the next path.
    fn fill_path(&mut self, builder: PathBuilder, colour: [u8; 3]) {
        if let Some(path) = builder.finish() {
            let paint = solid_paint(colour, false);
            self.pixmap.fill_path(
                &path,
                &paint,
                FillRule::Winding,
                Transform::identity(),
                None,
            );
            self.scratch = Some(path.clear());
        }
    }

    fn fill_saturate(&mut self, vertices: &[ScreenVertex], colour: [u8; 3]) {
        let (width, height) = (self.pixmap.width(), self.pixmap.height());
        // Clip to the canvas: coverage inside it is unchanged (its edges are pixel
        // boundaries) and the mask region below then bounds everything drawn.
        clip_to_rect(
            vertices,
            (f64::from(width), f64::from(height)),
            &mut self.clipped,
            &mut self.clip_scratch,
        );
        let Some(region) = Region::around(&self.clipped, width, height) else {
            return;
        };
        if self.accumulation.saturated(&region, width) {
            // Everything it could touch is already fully covered by nearer fragments.
            return;
        }
        let mut builder = self.scratch.take().unwrap_or_default();
        let origin = (f64::from(region.x0), f64::from(region.y0));
        push_ring(&mut builder, self.clipped.iter().copied(), origin);
        let Some(path) = builder.finish() else {
            return;
        };
        let acc = &mut self.accumulation;
        acc.mask
            .fill_path(&path, FillRule::Winding, true, Transform::identity());
        self.scratch = Some(path.clear());
        let mask_width = acc.mask.width() as usize;
        let colour = colour.map(u16::from);
        let mask = acc.mask.data_mut();
        for row in 0..region.height() {
            let mask_row = &mut mask[row * mask_width..row * mask_width + region.width()];
            let first = (region.y0 as usize + row) * width as usize + region.x0 as usize;
            let used = &mut acc.coverage[first..first + region.width()];
            let sums = &mut acc.colour[first..first + region.width()];
            for ((m, used), sum) in mask_row.iter_mut().zip(used).zip(sums) {
                let share = (*m).min(255 - *used);
                *m = 0;
                if share > 0 {
                    *used += share;
                    let share = u16::from(share);
                    for c in 0..3 {
                        sum[c] += share * colour[c];
                    }
                }
            }
        }
    }

    fn resolve(&mut self) {
        let background = self.background.map(u32::from);
        let acc = &self.accumulation;
        // The pixmap is opaque RGBA8, so premultiplied bytes are plain colour bytes.
        let bytes = self.pixmap.data_mut();
        for ((pixel, &used), sum) in bytes
            .chunks_exact_mut(4)
            .zip(&acc.coverage)
            .zip(&acc.colour)
        {
            let free = 255 - u32::from(used);
            for c in 0..3 {
                pixel[c] = div_255(u32::from(sum[c]) + free * background[c]);
            }
            pixel[3] = 255;
        }
    }
}

impl Accumulation {
    /// Whether every pixel of the region is already fully covered.
    fn saturated(&self, region: &Region, width: u32) -> bool {
        (region.y0..region.y1).all(|y| {
            let first = y as usize * width as usize + region.x0 as usize;
            self.coverage[first..first + region.width()]
                .iter()
                .all(|&c| c == 255)
        })
    }
}

/// `round(v / 255)` for `v <= 255 * 255`, without a division.
#[inline]
fn div_255(v: u32) -> u8 {
    let v = v + 128;
    ((v + (v >> 8)) >> 8) as u8
}

/// The whole pixels a clipped polygon touches, as a rectangle within the canvas.
#[derive(Clone, Copy, Debug)]
struct Region {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

impl Region {
    fn around(points: &[(f64, f64)], width: u32, height: u32) -> Option<Self> {
        if points.len() < 3 {
            return None;
        }
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for &(x, y) in points {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        let clamp = |v: f64, max: u32| v.clamp(0.0, f64::from(max)) as u32;
        let region = Self {
            x0: clamp(lo.0.floor(), width),
            y0: clamp(lo.1.floor(), height),
            x1: clamp(hi.0.ceil(), width),
            y1: clamp(hi.1.ceil(), height),
        };
        (region.x1 > region.x0 && region.y1 > region.y0).then_some(region)
    }

    fn width(&self) -> usize {
        (self.x1 - self.x0) as usize
    }

    fn height(&self) -> usize {
        (self.y1 - self.y0) as usize
    }
}

/// Clips a convex screen polygon to `[0, width] x [0, height]`.
fn clip_to_rect(
    vertices: &[ScreenVertex],
    (width, height): (f64, f64),
    out: &mut Vec<(f64, f64)>,
    scratch: &mut Vec<(f64, f64)>,
) {
    out.clear();
    out.extend(vertices.iter().map(|v| (v.x, v.y)));
    let sides: [&dyn Fn((f64, f64)) -> f64; 4] =
        [&|p| p.0, &|p| width - p.0, &|p| p.1, &|p| height - p.1];
    for inside in sides {
        scratch.clear();
        let n = out.len();
        for i in 0..n {
            let (a, b) = (out[i], out[(i + 1) % n]);
            let (da, db) = (inside(a), inside(b));
            if da >= 0.0 {
                scratch.push(a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                let t = da / (da - db);
                scratch.push((a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t));
            }
        }
        std::mem::swap(out, scratch);
        if out.len() < 3 {
            out.clear();
            return;
        }
    }
}

fn solid_paint(colour: [u8; 3], anti_alias: bool) -> Paint<'static> {
    let [r, g, b] = colour;
    Paint {
        shader: Shader::SolidColor(tiny_skia::Color::from_rgba8(r, g, b, 255)),
        anti_alias,
        ..Paint::default()
    }
}

/// Appends the points, shifted by `-origin`, as one closed subpath.
fn push_ring(
    builder: &mut PathBuilder,
    points: impl Iterator<Item = (f64, f64)>,
    origin: (f64, f64),
) {
    let mut points = points.map(|(x, y)| ((x - origin.0) as f32, (y - origin.1) as f32));
    let Some((x, y)) = points.next() else {
        return;
    };
    builder.move_to(x, y);
    for (x, y) in points {
        builder.line_to(x, y);
    }
    builder.close();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn div_255_rounds_like_division() {
        for v in 0..=(255 * 255) {
            assert_eq!(u32::from(div_255(v)), (v + 127) / 255, "{v}");
        }
    }
}
