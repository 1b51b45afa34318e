//! The painter's canvas: a tiny-skia pixmap filled in drawing order, with seam-free
//! anti-aliasing.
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
//! Each fragment's coverage is its exact area per pixel over its bounding box (see
//! `coverage.rs`, and why not tiny-skia's supersampling rasteriser there); without
//! anti-aliasing, the fragments' spans are tiny-skia's (`scan.rs`).
//!
//! Sample masks, the default ([`AaMethod::Masks`]), remove that limit: each pixel keeps
//! which of its 4, 16 or 64 samples are taken, and a fragment takes only the free ones
//! inside it (see `masks.rs`). [`AaMethod::TinySkia`] is the naive painter kept for
//! comparison: tiny-skia's anti-aliased fill over what is drawn, back to front, seams and
//! all.

use std::borrow::Cow;
use std::time::Duration;

use glam::DVec2;
use rayon::prelude::*;
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, PixmapMut, Shader, Transform};

use super::backdrop::{DrawnColumns, KnownPixmap};
use super::balance::{BandBalance, even_rows};
use super::colour_sum::{ColourSum, Spread};
use super::composite::{BandPixels, Compositor, div_255};
use super::coverage::Coverage;
use super::edges::{EdgeStyle, with_outline_quads};
use super::finished::FinishedTiles;
use super::frame::{CullingBand, CullingSink, FrameSink, RasterSink};
use super::ids::IdImage;
use super::masks::{MaskPlane, MaskRows, resolve_pixels, resolve_rows};
use super::project::{ProjectedFrame, ScreenVertex, screen_bounds};
use super::samples::SampleCount;
use super::scan::{Scan, Span, SpanScan};
use super::{AaMethod, PaintOptions};
use crate::geom::clip_convex;

/// From this many pixels on, [`Canvas::fill_frame`] fills [`PARALLEL_BANDS`] horizontal
/// bands of rows on rayon's threads. Each band sees every polygon and owns its rows
/// outright. A hard-edged fill is found in the whole picture and the band keeps its rows
/// of it (`scan.rs`), and sample masks are in picture coordinates, so those pictures do
/// not depend on the bands at all; tiny-skia's anti-aliased fill and the saturating
/// coverage clip a polygon to its band, which can move an edge by a rounding error (a
/// handful of pixels next to the boundaries). Front-to-back pictures of the first kind
/// are drawn in bands balanced by the last one's walk times instead (see `balance.rs`).
const PARALLEL_MIN_PIXELS: usize = 200_000;
/// The number of bands of a picture not balanced: fixed, not the machine's core count, so
/// that every machine draws the same picture where bands can move a pixel.
const PARALLEL_BANDS: u32 = 4;
/// The number of strips of rows a translucent frame is composited in, from
/// [`PARALLEL_MIN_PIXELS`] on: finer than the bands, because compositing fills every
/// fragment, and with four bands the two threads of this machine wait on the band that
/// holds most of the scene. Unlike tiny-skia's fills, the compositor's pictures do not
/// depend on where a strip begins (its edge functions are in picture coordinates, see
/// `composite.rs`), so the strips cost no pixel.
const COMPOSITE_STRIPS: u32 = 16;

/// A tiny-skia pixmap that polygons are filled onto.
#[derive(Clone, Debug)]
pub struct Canvas {
    /// The picture, with where the last resolve of sample masks left the background.
    pixmap: KnownPixmap,
    background: [u8; 3],
    mode: Mode,
    /// Coverage used so far per pixel (0 to 255), for [`Mode::Saturate`].
    coverage: Vec<u8>,
    /// Per pixel, the sum of coverage times colour (at most 255 * 255, so `u16` holds it);
    /// for [`Mode::Masks`], of the taken samples' colours (at most 64 * 255).
    colour: Vec<ColourSum>,
    /// The samples taken per pixel, a bit each, for [`Mode::Masks`] (see `masks.rs`).
    masks: MaskPlane,
    /// The bands of the picture being drawn: [`even_bands`](Self::even_bands), or
    /// balanced ones (see `balance.rs`).
    bands: Vec<Band>,
    /// The rows of the bands of a picture not balanced, even ones.
    even_bands: Vec<(u32, u32)>,
    /// For a canvas drawn in parallel: where the last front-to-back picture's bands began
    /// and how long their walks took, from which the next one's bands are balanced.
    /// Only for the pictures that do not depend on where their bands begin, front to
    /// back without anti-aliasing or with sample masks (tiny-skia's anti-aliased fills
    /// and the saturating coverage clip a polygon to its band, which can move an edge by
    /// a rounding error).
    balance: Option<BandBalance>,
    /// The rows in which a translucent frame is composited, each on its own.
    strips: Vec<Strip>,
    /// The outline style of the picture being drawn, if edges are drawn.
    edges: Option<EdgeStyle>,
    /// The frame with outline quads after each polygon (scratch, kept between frames).
    outlined: ProjectedFrame,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    /// Back to front, opaque: without anti-aliasing; or with tiny-skia's own, each
    /// polygon blended over what is drawn by its coverage (conflation at shared edges).
    Over {
        /// tiny-skia's anti-aliased fill.
        anti_alias: bool,
    },
    /// Front to back, opaque, no anti-aliasing: each pixel written once, by the nearest
    /// polygon that covers it as [`Mode::Over`] without anti-aliasing would (see
    /// `Band::fill_once`).
    Once,
    /// Front to back, coverage accumulated and saturated.
    Saturate,
    /// Front to back, coverage masks of the plane's sample count (see `masks.rs`).
    Masks,
    /// Back to front, translucent, composited sample by sample (see `composite.rs`).
    Composite {
        /// Sixteen samples per pixel, or one at its centre.
        anti_alias: bool,
    },
}

/// A run of whole rows `y0..y1` with the scratch space to fill polygons into it.
#[derive(Clone, Debug)]
struct Band {
    y0: u32,
    y1: u32,
    /// The picture's rows: hard-edged fills are found in the whole picture, and the band
    /// keeps its rows of them.
    height: u32,
    scratch: Option<PathBuilder>,
    clipped: Vec<DVec2>,
    clip_scratch: Vec<DVec2>,
    /// The clipped polygon relative to its region, for [`Coverage`]; in the hard-edged
    /// modes, the polygon in picture pixels, for its spans.
    local: Vec<(f32, f32)>,
    coverage: Coverage,
    /// For [`Mode::Masks`]: the sample-mask accumulation.
    compositor: Compositor,
    /// Pixels written since the picture began, in [`Mode::Once`].
    writes: u64,
    /// For [`Mode::Once`]: the band's pixels one polygon covers, cleared after each.
    mask: Option<tiny_skia::Mask>,
    /// For the hard-edged modes ([`Mode::Over`], [`Mode::Once`]): one polygon's spans,
    /// where they are found without tiny-skia.
    spans: SpanScan,
    /// What [`covered`](Band::covered) remembers of the finished pixels.
    finished: FinishedTiles,
    /// For [`Mode::Masks`]: where in the picture the band's fragments may have taken
    /// samples, for the resolve.
    drawn: DrawnColumns,
}

/// A run of whole rows `y0..y1` that translucent frames composite on their own, with its
/// samples (see `composite.rs`).
#[derive(Clone, Debug, Default)]
struct Strip {
    y0: u32,
    y1: u32,
    compositor: Compositor,
    /// The indices of the frame's polygons that reach the strip's rows, in frame order
    /// (sorted out once per frame, not by every strip for every polygon).
    polygons: Vec<u32>,
}

/// The pixels one band draws into: its rows of the pixmap, or of the accumulation.
enum Target<'a> {
    Over {
        pixmap: PixmapMut<'a>,
        anti_alias: bool,
    },
    Saturate {
        coverage: &'a mut [u8],
        colour: &'a mut [ColourSum],
    },
    /// The band's rows of the pixmap and of the coverage (255 where written).
    Once {
        bytes: &'a mut [u8],
        coverage: &'a mut [u8],
    },
    /// The band's sample masks and colour sums, its first row, and one past its last.
    Masks {
        masks: MaskRows<'a>,
        colour: &'a mut [ColourSum],
        rows: (u32, u32),
    },
}

impl Canvas {
    /// A canvas of the given size; `None` if a side is zero or too large for tiny-skia.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Option<Self> {
        let pixels = width as usize * height as usize;
        if pixels >= PARALLEL_MIN_PIXELS {
            let mut canvas = Self::with_bands(width, height, PARALLEL_BANDS, COMPOSITE_STRIPS)?;
            canvas.balance = Some(BandBalance::default());
            Some(canvas)
        } else {
            Self::with_bands(width, height, 1, 1)
        }
    }

    /// A canvas filled in `bands` bands of rows and composited in `strips` strips (each at
    /// least one, at most one per row), its front-to-back bands not balanced.
    fn with_bands(width: u32, height: u32, bands: u32, strips: u32) -> Option<Self> {
        let pixels = width as usize * height as usize;
        let even_bands = even_rows(height, bands);
        let bands = even_bands
            .iter()
            .map(|&(y0, y1)| Band::new(y0, y1, height))
            .collect();
        let strips = even_rows(height, strips)
            .into_iter()
            .map(|(y0, y1)| Strip {
                y0,
                y1,
                ..Strip::default()
            })
            .collect();
        Some(Self {
            pixmap: KnownPixmap::new(Pixmap::new(width, height)?),
            background: [255; 3],
            mode: Mode::Over { anti_alias: false },
            coverage: vec![0; pixels],
            colour: vec![ColourSum::ZERO; pixels],
            masks: MaskPlane::new(SampleCount::default(), pixels),
            bands,
            even_bands,
            balance: None,
            strips,
            edges: None,
            outlined: ProjectedFrame::new(),
        })
    }

    /// The canvas width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.pixmap.pixmap().width()
    }

    /// The canvas height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.pixmap.pixmap().height()
    }

    /// A 1x1 canvas, for a painter that has drawn nothing yet.
    #[must_use]
    pub fn blank() -> Self {
        Self::new(1, 1).unwrap_or_else(|| unreachable!("tiny-skia makes a 1x1 pixmap"))
    }

    /// Starts a picture. Without anti-aliasing, [`fill`](Self::fill) then takes polygons
    /// back to front (painter's order); with it, front to back (see the module docs).
    pub fn start(&mut self, anti_alias: bool, background: [u8; 3]) {
        let aa = anti_alias.then_some(AaMethod::Saturate);
        self.begin_with(aa, false, background);
    }

    /// Starts a picture anti-aliased by `aa`, or without anti-aliasing (`None`): then with
    /// `once`, front to back writing each pixel once ([`Mode::Once`]).
    fn begin_with(&mut self, aa: Option<AaMethod>, once: bool, background: [u8; 3]) {
        self.background = background;
        match self.mode {
            // A picture begun and never finished: its accumulation is still there.
            Mode::Saturate | Mode::Masks | Mode::Once => {
                self.coverage.fill(0);
                self.colour.fill(ColourSum::ZERO);
                self.masks.clear();
            }
            Mode::Composite { .. } => self.resolve_composite(),
            Mode::Over { .. } => {}
        }
        self.mode = match aa {
            // The pixmap is left as the last picture left it: the resolve writes only
            // where this one draws and where that one left other than the background
            // (see `backdrop.rs`).
            Some(AaMethod::Masks(count)) => {
                if self.masks.count() != count {
                    self.masks = MaskPlane::new(count, self.coverage.len());
                }
                Mode::Masks
            }
            // The accumulation is all zero (see `resolve`), and `finish` writes every
            // pixel, so there is nothing to clear.
            Some(AaMethod::Saturate) => Mode::Saturate,
            // The coverage is all zero (see `finish_once`); the pixels no polygon writes
            // keep the background, filled at memory speed.
            None if once => {
                self.fill_with_background();
                Mode::Once
            }
            Some(AaMethod::TinySkia) | None => {
                self.fill_with_background();
                Mode::Over {
                    anti_alias: aa.is_some(),
                }
            }
        };
        self.lay_out_bands();
        let width = self.width();
        for band in &mut self.bands {
            band.begin(width);
        }
    }

    /// Fills the whole pixmap with the background.
    fn fill_with_background(&mut self) {
        let [r, g, b] = self.background;
        self.pixmap
            .pixmap_mut()
            .fill(tiny_skia::Color::from_rgba8(r, g, b, 255));
    }

    /// Sets the bands for the picture begun: balanced ones, one per thread, for a
    /// front-to-back picture that does not depend on where they begin, when the canvas
    /// is drawn in parallel; else the even ones.
    fn lay_out_bands(&mut self) {
        let height = self.height();
        let rows = match &self.balance {
            Some(balance) if matches!(self.mode, Mode::Once | Mode::Masks) => {
                balance.rows(height, rayon::current_num_threads() as u32)
            }
            _ => self.even_bands.clone(),
        };
        if self
            .bands
            .iter()
            .map(|band| (band.y0, band.y1))
            .eq(rows.iter().copied())
        {
            return;
        }
        self.bands.truncate(rows.len());
        self.bands
            .resize_with(rows.len(), || Band::new(0, 0, height));
        for (band, (y0, y1)) in self.bands.iter_mut().zip(rows) {
            (band.y0, band.y1) = (y0, y1);
        }
    }

    /// Whether the current picture wants polygons front to back.
    #[must_use]
    pub fn wants_front_to_back(&self) -> bool {
        matches!(self.mode, Mode::Saturate | Mode::Masks | Mode::Once)
    }

    /// Whether every pixel a polygon within the rectangle `x0..x1` x `y0..y1` (pixel
    /// coordinates, clamped to the canvas) can write is finished in a front-to-back
    /// picture: fully covered by what is drawn, so that nothing drawn later can show
    /// there. Without anti-aliasing those are the pixels whose centres lie in the
    /// rectangle, give or take a rounding margin; with it, every pixel the rectangle
    /// reaches. Always false when back to front. Tiles found finished are remembered for
    /// the rest of the picture, so that asking about large rectangles stays cheap.
    pub fn covered(&mut self, rect: (f64, f64, f64, f64)) -> bool {
        if !self.wants_front_to_back() {
            return false;
        }
        let width = self.width();
        let (bands, targets) = self.bands_and_targets();
        bands
            .iter_mut()
            .zip(&targets)
            .all(|(band, target)| band.covered(target, width, rect))
    }

    /// How many times a pixel was written since the picture began, when each pixel is
    /// written once (no anti-aliasing, front to back); 0 otherwise.
    #[must_use]
    pub fn pixel_writes(&self) -> u64 {
        self.bands.iter().map(|band| band.writes).sum()
    }

    /// Fills one polygon with an opaque colour: over what is drawn (no anti-aliasing,
    /// back to front) or into the free coverage (anti-aliasing, front to back).
    pub fn fill(&mut self, vertices: &[ScreenVertex], colour: [u8; 3]) {
        if let Mode::Composite { anti_alias } = self.mode {
            self.for_each_strip(|strip, pixels| {
                strip.composite(pixels, vertices, (colour, 255), anti_alias);
            });
            return;
        }
        let width = self.width();
        let (bands, targets) = self.bands_and_targets();
        for (band, mut target) in bands.iter_mut().zip(targets) {
            band.fill(&mut target, width, vertices, colour);
        }
    }

    /// Fills every polygon of a frame, whose polygons are in painter's order (back to
    /// front): forwards, or reversed when anti-aliasing an opaque frame. A frame with a
    /// translucent polygon is composited back to front, sample by sample, and must come in
    /// one call. Bands of rows fill in parallel.
    pub fn fill_frame(&mut self, frame: &ProjectedFrame) {
        if !frame.is_opaque() {
            self.enter_composite();
        }
        let reversed = self.wants_front_to_back();
        self.fill_polygons(frame, reversed);
    }

    /// Fills the polygons of an opaque frame that come nearest first, in their order, into
    /// a front-to-back picture, bands in parallel. (The frame drawer's walk fills each band
    /// on its own instead, polygon by polygon; see [`CullingSink`].)
    pub fn fill_nearest_first(&mut self, frame: &ProjectedFrame) {
        debug_assert!(self.wants_front_to_back() && frame.is_opaque());
        self.fill_polygons(frame, false);
    }

    /// Fills every polygon of the frame, in its order or reversed, bands in parallel.
    fn fill_polygons(&mut self, frame: &ProjectedFrame, reversed: bool) {
        if let Mode::Composite { anti_alias } = self.mode {
            debug_assert!(!reversed, "compositing is back to front");
            self.sort_into_strips(frame);
            self.for_each_strip(|strip, pixels| {
                for &i in &strip.polygons {
                    let p = &frame.polygons()[i as usize];
                    let vertices = frame.vertices(p);
                    strip
                        .compositor
                        .fill(pixels, vertices, p.colour, p.alpha, anti_alias);
                }
                // The frame is whole (see `fill_frame`): the strip's samples are resolved
                // while they are still in this core's cache.
                strip.compositor.resolve(pixels);
            });
            return;
        }
        let width = self.width();
        let (bands, targets) = self.bands_and_targets();
        let fill_band = |(band, mut target): (&mut Band, Target<'_>)| {
            let polygons = frame.polygons();
            let mut fill = |p: &super::ProjectedPolygon| {
                band.fill(&mut target, width, frame.vertices(p), p.colour);
            };
            if reversed {
                polygons.iter().rev().for_each(&mut fill);
            } else {
                polygons.iter().for_each(&mut fill);
            }
        };
        if bands.len() > 1 {
            bands.par_iter_mut().zip(targets).for_each(fill_band);
        } else {
            bands.iter_mut().zip(targets).for_each(fill_band);
        }
    }

    /// Switches the picture to compositing: with anti-aliasing the pixmap starts as the
    /// background (the saturating accumulation, still empty, is left alone).
    fn enter_composite(&mut self) {
        self.mode = match self.mode {
            Mode::Saturate | Mode::Masks => {
                self.fill_with_background();
                Mode::Composite { anti_alias: true }
            }
            Mode::Once => {
                // What was written is dropped: a translucent frame is one whole call.
                self.coverage.fill(0);
                self.fill_with_background();
                Mode::Composite { anti_alias: false }
            }
            Mode::Over { anti_alias } => Mode::Composite { anti_alias },
            composite @ Mode::Composite { .. } => composite,
        };
    }

    /// Lists for every strip the frame's polygons that reach its rows.
    fn sort_into_strips(&mut self, frame: &ProjectedFrame) {
        for strip in &mut self.strips {
            strip.polygons.clear();
        }
        for (i, p) in frame.polygons().iter().enumerate() {
            let vertices = frame.vertices(p);
            if vertices.len() < 3 {
                continue;
            }
            let (lo, hi) = row_range(vertices);
            let reached = self
                .strips
                .iter_mut()
                .skip_while(|strip| f64::from(strip.y1) < lo)
                .take_while(|strip| f64::from(strip.y0) <= hi);
            for strip in reached {
                strip.polygons.push(i as u32);
            }
        }
    }

    /// Writes every strip's sampled pixels back and forgets their samples.
    fn resolve_composite(&mut self) {
        self.for_each_strip(|strip, pixels| strip.compositor.resolve(pixels));
    }

    /// Runs `work` on every compositing strip with its rows of the pixmap, strips in
    /// parallel.
    fn for_each_strip(&mut self, work: impl Fn(&mut Strip, &mut BandPixels<'_>) + Sync) {
        let width = self.width();
        let mut rest = self.pixmap.pixmap_mut().data_mut();
        let mut jobs = Vec::with_capacity(self.strips.len());
        for strip in &mut self.strips {
            let rows = (strip.y1 - strip.y0) as usize;
            let (mine, others) = rest.split_at_mut(rows * width as usize * 4);
            rest = others;
            let pixels = BandPixels {
                bytes: mine,
                width,
                y0: strip.y0,
                y1: strip.y1,
            };
            jobs.push((strip, pixels));
        }
        let run = |(strip, mut pixels): (&mut Strip, BandPixels<'_>)| work(strip, &mut pixels);
        if jobs.len() > 1 {
            jobs.into_par_iter().for_each(run);
        } else {
            jobs.into_iter().for_each(run);
        }
    }

    /// The bands, each with the rows it draws into.
    fn bands_and_targets(&mut self) -> (&mut [Band], Vec<Target<'_>>) {
        let width = self.width() as usize;
        let mut targets = Vec::with_capacity(self.bands.len());
        match self.mode {
            // Composited by strips instead (see `for_each_strip`).
            Mode::Composite { .. } => {}
            Mode::Over { anti_alias } => {
                let mut rest = self.pixmap.pixmap_mut().data_mut();
                for band in &self.bands {
                    let rows = (band.y1 - band.y0) as usize;
                    let (mine, others) = rest.split_at_mut(rows * width * 4);
                    rest = others;
                    if let Some(pixmap) = PixmapMut::from_bytes(mine, width as u32, rows as u32) {
                        targets.push(Target::Over { pixmap, anti_alias });
                    }
                }
            }
            Mode::Once => {
                let (mut bytes, mut coverage) =
                    (self.pixmap.pixmap_mut().data_mut(), &mut self.coverage[..]);
                for band in &self.bands {
                    let n = (band.y1 - band.y0) as usize * width;
                    let (b, rest_b) = bytes.split_at_mut(n * 4);
                    let (c, rest_c) = coverage.split_at_mut(n);
                    (bytes, coverage) = (rest_b, rest_c);
                    targets.push(Target::Once {
                        bytes: b,
                        coverage: c,
                    });
                }
            }
            Mode::Masks => {
                let (mut masks, mut colour) = (self.masks.rows(), &mut self.colour[..]);
                for band in &self.bands {
                    let n = (band.y1 - band.y0) as usize * width;
                    let (m, rest_m) = masks.split_at(n);
                    let (s, rest_s) = colour.split_at_mut(n);
                    (masks, colour) = (rest_m, rest_s);
                    targets.push(Target::Masks {
                        masks: m,
                        colour: s,
                        rows: (band.y0, band.y1),
                    });
                }
            }
            Mode::Saturate => {
                let (mut coverage, mut colour) = (&mut self.coverage[..], &mut self.colour[..]);
                for band in &self.bands {
                    let n = (band.y1 - band.y0) as usize * width;
                    let (c, rest_c) = coverage.split_at_mut(n);
                    let (s, rest_s) = colour.split_at_mut(n);
                    (coverage, colour) = (rest_c, rest_s);
                    targets.push(Target::Saturate {
                        coverage: c,
                        colour: s,
                    });
                }
            }
        }
        (&mut self.bands, targets)
    }

    /// Outlines a polygon on the finished picture (to show one fragment in the viewer).
    pub fn outline(&mut self, vertices: &[ScreenVertex], colour: [u8; 3], width: f32) {
        let mut builder = PathBuilder::new();
        push_points(
            &mut builder,
            vertices.iter().map(|v| (v.x as f32, v.y as f32)),
        );
        if let Some(path) = builder.finish() {
            let stroke = tiny_skia::Stroke {
                width,
                ..Default::default()
            };
            let paint = solid_paint(colour, true);
            self.pixmap.pixmap_mut().stroke_path(
                &path,
                &paint,
                &stroke,
                Transform::identity(),
                None,
            );
        }
    }

    /// Finishes the picture: with anti-aliasing, composites the accumulated coverage over
    /// the background. Returns the pixmap.
    pub fn finish(&mut self) -> &Pixmap {
        self.finish_counting();
        self.pixmap.pixmap()
    }

    /// [`finish`](Self::finish), returning how many pixels a polygon wrote when the
    /// picture wrote each pixel once (0 for any other kind of picture).
    pub fn finish_counting(&mut self) -> u64 {
        let mut covered = 0;
        match self.mode {
            Mode::Saturate => self.resolve(),
            Mode::Masks => self.resolve_masks(),
            Mode::Once => covered = self.finish_once(),
            Mode::Composite { .. } => self.resolve_composite(),
            Mode::Over { .. } => {}
        }
        self.mode = Mode::Over { anti_alias: false };
        covered
    }

    /// The pixmap as drawn so far.
    #[must_use]
    pub fn pixmap(&self) -> &Pixmap {
        self.pixmap.pixmap()
    }

    /// The finished picture, by value.
    #[must_use]
    pub fn into_pixmap(mut self) -> Pixmap {
        self.finish();
        self.pixmap.into_pixmap()
    }

    /// Composites the accumulation over the background and zeroes it again for the next
    /// picture, in one pass over the pixels, in parallel by rows.
    fn resolve(&mut self) {
        let background = self.background.map(u32::from);
        resolve_rows(
            self.pixmap.pixmap_mut(),
            &mut self.coverage,
            &mut self.colour,
            |_, bytes, coverage, sums| {
                resolve_pixels(bytes, coverage, sums, |used, sum| {
                    let free = 255 - u32::from(used);
                    std::array::from_fn(|c| div_255(u32::from(sum[c]) + free * background[c]))
                });
            },
        );
    }

    /// Counts the pixels a polygon wrote (independently of the bands' count of writes, so
    /// that the two can be compared) and clears the coverage for the next picture. The
    /// other pixels hold the background since the picture began.
    fn finish_once(&mut self) -> u64 {
        const BLOCK: usize = 1 << 16;
        let count_and_clear = |block: &mut [u8]| {
            // Eight pixels at a time: a written pixel's coverage is 255, so its low bit
            // alone counts it, and the product's top byte sums the eight low bits.
            let (words, rest) = block.as_chunks_mut::<8>();
            let mut written = 0;
            for word in words {
                let ones = u64::from_ne_bytes(*word) & 0x0101_0101_0101_0101;
                written += ones.wrapping_mul(0x0101_0101_0101_0101) >> 56;
                *word = [0; 8];
            }
            written += rest.iter().filter(|&&c| c != 0).count() as u64;
            rest.fill(0);
            written
        };
        if self.bands.len() > 1 {
            self.coverage
                .par_chunks_mut(BLOCK)
                .map(count_and_clear)
                .sum()
        } else {
            count_and_clear(&mut self.coverage)
        }
    }

    /// Writes each pixel's sample masks resolved over the background and zeroes them for
    /// the next picture, in parallel by rows.
    fn resolve_masks(&mut self) {
        let mut drawn = DrawnColumns::default();
        drawn.reset(self.height());
        for band in &self.bands {
            drawn.join(&band.drawn);
        }
        let (masks, sums) = (&mut self.masks, &mut self.colour[..]);
        self.pixmap
            .resolve_within(drawn, self.background, |pixmap, columns| {
                masks.resolve(pixmap, sums, self.background, columns);
            });
    }
}

/// The painter's sink: opaque fills back to front, or exact-area coverage front to back.
impl FrameSink for Canvas {
    /// Starts a picture, on a new canvas if the size changed. A size tiny-skia refuses
    /// (which no valid [`Camera`](crate::Camera) has) keeps the old canvas.
    fn begin(&mut self, (width, height): (u32, u32), options: &PaintOptions) {
        if (self.width(), self.height()) != (width, height)
            && let Some(canvas) = Canvas::new(width, height)
        {
            *self = canvas;
        }
        let aa = options.anti_alias.then_some(options.aa_method);
        self.begin_with(aa, options.culls(), options.background);
        self.edges = options.edges;
    }

    /// Fills the frame's polygons; with edges, each followed by its outline as quads.
    fn draw(&mut self, frame: &ProjectedFrame) {
        match self.edges {
            Some(style) => {
                let mut outlined = std::mem::take(&mut self.outlined);
                with_outline_quads(frame, &style, &mut outlined);
                self.fill_frame(&outlined);
                self.outlined = outlined;
            }
            None => self.fill_frame(frame),
        }
    }

    fn end(&mut self) {
        self.finish();
    }

    fn culling(&mut self) -> Option<&mut dyn CullingSink> {
        if self.wants_front_to_back() {
            Some(self)
        } else {
            None
        }
    }
}

/// The canvas of a front-to-back picture: its bands, each filled nearest first by a walk of
/// its own.
impl CullingSink for Canvas {
    fn bands(&mut self) -> Vec<Box<dyn CullingBand + Send + '_>> {
        let width = self.width();
        let (bands, targets) = self.bands_and_targets();
        bands
            .iter_mut()
            .zip(targets)
            .map(|(band, target)| {
                Box::new(CanvasBand {
                    band,
                    target,
                    width,
                }) as Box<dyn CullingBand + Send + '_>
            })
            .collect()
    }

    fn walked(&mut self, times: &[Duration]) {
        if let Some(balance) = &mut self.balance
            && matches!(self.mode, Mode::Once | Mode::Masks)
        {
            balance.record(self.bands.iter().map(|band| (band.y0, band.y1)), times);
        }
    }

    fn finish_counting(&mut self) -> u64 {
        Canvas::finish_counting(self)
    }

    fn pixel_writes(&self) -> u64 {
        Canvas::pixel_writes(self)
    }
}

/// One band of a front-to-back picture with the rows it draws into, handed to a walk of
/// its own.
struct CanvasBand<'a> {
    band: &'a mut Band,
    target: Target<'a>,
    width: u32,
}

impl CullingBand for CanvasBand<'_> {
    fn rows(&self) -> (u32, u32) {
        (self.band.y0, self.band.y1)
    }

    fn covered(&mut self, rect: (f64, f64, f64, f64)) -> bool {
        self.band.covered(&self.target, self.width, rect)
    }

    fn fill(&mut self, vertices: &[ScreenVertex], colour: [u8; 3]) {
        self.band
            .fill(&mut self.target, self.width, vertices, colour);
    }
}

impl RasterSink for Canvas {
    fn picture(&self) -> Cow<'_, Pixmap> {
        Cow::Borrowed(self.pixmap.pixmap())
    }

    fn id_image(&self) -> IdImage {
        IdImage::from_pixmap(self.pixmap.pixmap())
    }
}

impl Band {
    fn new(y0: u32, y1: u32, height: u32) -> Self {
        Self {
            y0,
            y1,
            height,
            scratch: Some(PathBuilder::new()),
            clipped: Vec::new(),
            clip_scratch: Vec::new(),
            local: Vec::new(),
            coverage: Coverage::default(),
            compositor: Compositor::default(),
            writes: 0,
            mask: None,
            spans: SpanScan::default(),
            finished: FinishedTiles::default(),
            drawn: DrawnColumns::default(),
        }
    }

    /// Starts a picture `width` pixels wide: no tile finished, no pixel written.
    fn begin(&mut self, width: u32) {
        self.writes = 0;
        self.finished.begin(width, self.y1 - self.y0);
        self.drawn.reset(self.height);
    }

    /// Whether every pixel of the band that a polygon within the rectangle `x0..x1` x
    /// `y0..y1` (picture coordinates) can write is finished; see [`Canvas::covered`]
    /// and [`reach`]. True when the rectangle reaches none of the band's pixels.
    fn covered(&mut self, target: &Target<'_>, width: u32, rect: (f64, f64, f64, f64)) -> bool {
        let (x0, y0, x1, y1) = reach(target, rect);
        let (x0, x1) = (pixel_floor(x0, 0, width), pixel_ceil(x1, 0, width));
        let (y0, y1) = (
            pixel_floor(y0, self.y0, self.y1),
            pixel_ceil(y1, self.y0, self.y1),
        );
        // Band rows from here on.
        let area = (x0, y0 - self.y0, x1, y1 - self.y0);
        self.finished
            .covered(area, |area| first_open(target, width, area))
    }

    /// Whether the polygon's rows miss this band altogether.
    fn misses(&self, vertices: &[ScreenVertex]) -> bool {
        misses_rows(vertices, self.y0, self.y1)
    }

    /// Fills one opaque polygon (translucent frames are composited by strips instead).
    fn fill(
        &mut self,
        target: &mut Target<'_>,
        width: u32,
        vertices: &[ScreenVertex],
        colour: [u8; 3],
    ) {
        if vertices.len() < 3 || self.misses(vertices) {
            return;
        }
        match target {
            Target::Over { pixmap, anti_alias } => {
                self.fill_over(pixmap, vertices, colour, *anti_alias);
            }
            Target::Saturate {
                coverage,
                colour: sums,
            } => {
                self.fill_saturate(coverage, sums, width, vertices, colour);
            }
            Target::Masks {
                masks,
                colour: sums,
                rows: (y0, y1),
            } => {
                let band = (width, *y0, *y1);
                let reached =
                    masks.accumulate(&mut self.compositor, sums, band, (vertices, colour));
                if let Some((x0, x1, y0, y1)) = reached {
                    self.drawn.note((x0, x1), (y0, y1));
                }
            }
            Target::Once { bytes, coverage } => {
                self.writes += self.fill_once(bytes, coverage, width, vertices, colour);
            }
        }
    }

    /// Fills one polygon over what is drawn: hard-edged, or by tiny-skia's anti-aliased
    /// fill (`anti_alias`).
    fn fill_over(
        &mut self,
        pixmap: &mut PixmapMut<'_>,
        vertices: &[ScreenVertex],
        colour: [u8; 3],
        anti_alias: bool,
    ) {
        // A hard-edged polygon: the band's rows of the spans tiny-skia fills in the whole
        // picture.
        let width = pixmap.width();
        if !anti_alias {
            self.ring_points(vertices);
            let data = pixmap.data_mut();
            if self.scan_spans(width) == Scan::Spans {
                paint_spans(self.spans.spans(), data, (width, self.y0), colour);
            } else {
                let (pixels, _) = data.as_chunks_mut::<4>();
                self.fill_mask_rows(width, |row, x0, inside| {
                    let start = row as usize * width as usize + x0;
                    let pixels = &mut pixels[start..start + inside.len()];
                    for (pixel, inside) in pixels.iter_mut().zip(inside) {
                        if *inside != 0 {
                            *pixel = [colour[0], colour[1], colour[2], 255];
                        }
                    }
                });
            }
            return;
        }
        // Anti-aliased, tiny-skia's fill of the band, relative to it (which a band's
        // beginning moves by a rounding error; see `PARALLEL_BANDS`).
        let mut builder = self.scratch.take().unwrap_or_default();
        let top = f64::from(self.y0);
        push_points(
            &mut builder,
            vertices.iter().map(|v| (v.x as f32, (v.y - top) as f32)),
        );
        if let Some(path) = builder.finish() {
            let paint = solid_paint(colour, anti_alias);
            pixmap.fill_path(
                &path,
                &paint,
                FillRule::Winding,
                Transform::identity(),
                None,
            );
            self.scratch = Some(path.clear());
        }
    }

    /// The polygon's points in picture pixels as `f32`, into `local`: the spans are found
    /// from them, and the path tiny-skia fills where they are not is made of them.
    fn ring_points(&mut self, vertices: &[ScreenVertex]) {
        self.local.clear();
        self.local
            .extend(vertices.iter().map(|v| (v.x as f32, v.y as f32)));
    }

    /// The band's rows of the spans tiny-skia fills for the ring in `local` in the whole
    /// picture (`width` x `self.height`), each span's `y` a picture row; see
    /// [`SpanScan::scan`].
    fn scan_spans(&mut self, width: u32) -> Scan {
        let picture = (width, self.height);
        self.spans.scan(&self.local, picture, (self.y0, self.y1))
    }

    /// Where [`scan_spans`](Self::scan_spans) leaves a ring to tiny-skia (huge coordinates,
    /// many points): tiny-skia fills it into a mask of the whole picture, the same clip
    /// as the spans', so that the band's rows do not depend on where the band begins.
    /// Hands `row` each band row (counted from the band's first) of what the fill can
    /// have touched, with its first column and the mask's bytes from there (not zero
    /// inside), and leaves the mask clear.
    fn fill_mask_rows(&mut self, width: u32, mut row: impl FnMut(u32, usize, &mut [u8])) {
        let height = self.height;
        if self.mask.as_ref().map(|m| (m.width(), m.height())) != Some((width, height)) {
            self.mask = tiny_skia::Mask::new(width, height);
        }
        let Some(mask) = self.mask.as_mut() else {
            return;
        };
        let mut builder = self.scratch.take().unwrap_or_default();
        push_points(&mut builder, self.local.iter().copied());
        let Some(path) = builder.finish() else {
            self.scratch = Some(PathBuilder::new());
            return;
        };
        mask.fill_path(&path, FillRule::Winding, false, Transform::identity());
        // Everything the fill can have touched: tiny-skia rounds span ends and first and
        // last rows to the nearest pixel edge, so a pixel's margin beyond the bounds holds
        // them, and the mask is all clear again afterwards (tested).
        let bounds = path.bounds();
        let clamp = |v: f32, max: u32| (v.max(0.0) as u32).min(max);
        let (x0, x1) = (
            clamp(bounds.left() - 1.0, width) as usize,
            clamp(bounds.right() + 2.0, width) as usize,
        );
        let (y0, y1) = (
            clamp(bounds.top() - 1.0, height),
            clamp(bounds.bottom() + 2.0, height),
        );
        let data = mask.data_mut();
        for y in y0..y1 {
            let start = y as usize * width as usize;
            let inside = &mut data[start + x0..start + x1];
            if (self.y0..self.y1).contains(&y) {
                row(y - self.y0, x0, inside);
            }
            inside.fill(0);
        }
        self.scratch = Some(path.clear());
    }

    /// Fills one polygon front to back, writing only the pixels no nearer polygon wrote.
    /// The pixels it covers are the ones [`fill_over`](Self::fill_over) fills: the band's
    /// rows of the spans tiny-skia's scan conversion finds in the whole picture (see
    /// `scan.rs`), and where that is not done here (huge coordinates, many points) of
    /// tiny-skia's own fill of the picture (see [`fill_mask_rows`](Self::fill_mask_rows)).
    /// Painting back to front, the last polygon over a pixel shows; here the first does,
    /// and the walk is the exact reverse, so the pictures are the same. Returns the
    /// pixels written.
    fn fill_once(
        &mut self,
        bytes: &mut [u8],
        coverage: &mut [u8],
        width: u32,
        vertices: &[ScreenVertex],
        colour: [u8; 3],
    ) -> u64 {
        self.ring_points(vertices);
        if self.scan_spans(width) == Scan::Spans {
            let band = (width, self.y0);
            return write_spans(self.spans.spans(), (bytes, coverage), band, colour);
        }
        let mut writes = 0;
        let (pixels, _) = bytes.as_chunks_mut::<4>();
        self.fill_mask_rows(width, |row, x0, inside| {
            let start = row as usize * width as usize + x0;
            let run = start..start + inside.len();
            writes += write_masked(inside, &mut coverage[run.clone()], &mut pixels[run], colour);
        });
        writes
    }

    fn fill_saturate(
        &mut self,
        coverage: &mut [u8],
        sums: &mut [ColourSum],
        width: u32,
        vertices: &[ScreenVertex],
        colour: [u8; 3],
    ) {
        // Clip to the band: coverage inside it is unchanged (its edges are pixel
        // boundaries) and the mask region below then bounds everything drawn.
        let bounds = (
            0.0,
            f64::from(self.y0),
            f64::from(width),
            f64::from(self.y1),
        );
        clip_to_rect(vertices, bounds, &mut self.clipped, &mut self.clip_scratch);
        let Some(region) = Region::around(&self.clipped, width, self.y0, self.y1) else {
            return;
        };
        let row_start = |y: u32| (y - self.y0) as usize * width as usize + region.x0 as usize;
        let saturated = (region.y0..region.y1).all(|y| {
            let first = row_start(y);
            coverage[first..first + region.width()]
                .iter()
                .all(|&c| c == 255)
        });
        if saturated {
            // Everything it could touch is already fully covered by nearer fragments.
            return;
        }
        let origin = (f64::from(region.x0), f64::from(region.y0));
        self.local.clear();
        self.local.extend(
            self.clipped
                .iter()
                .map(|p| ((p.x - origin.0) as f32, (p.y - origin.1) as f32)),
        );
        let colour = Spread::new(colour);
        let first_row = (region.y0 - self.y0) as usize;
        self.coverage.fill(
            &self.local,
            region.width(),
            region.height(),
            |row, shares| {
                let first = (first_row + row) * width as usize + region.x0 as usize;
                let used = &mut coverage[first..first + shares.len()];
                let sums = &mut sums[first..first + shares.len()];
                for ((&share, used), sum) in shares.iter().zip(used).zip(sums) {
                    let share = share.min(255 - *used);
                    if share > 0 {
                        *used += share;
                        sum.add(colour, u16::from(share));
                    }
                }
            },
        );
    }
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
    /// The pixels touched within columns `0..width` and rows `y0..y1`.
    fn around(points: &[DVec2], width: u32, y0: u32, y1: u32) -> Option<Self> {
        if points.len() < 3 {
            return None;
        }
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for &DVec2 { x, y } in points {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        let clamp = |v: f64, min: u32, max: u32| v.clamp(f64::from(min), f64::from(max)) as u32;
        let region = Self {
            x0: clamp(lo.0.floor(), 0, width),
            y0: clamp(lo.1.floor(), y0, y1),
            x1: clamp(hi.0.ceil(), 0, width),
            y1: clamp(hi.1.ceil(), y0, y1),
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

/// Clips a convex screen polygon to the rectangle `[x0, x1] x [y0, y1]`.
/// The least and the greatest `y` of a polygon's vertices.
fn row_range(vertices: &[ScreenVertex]) -> (f64, f64) {
    let ((_, lo), (_, hi)) = screen_bounds(vertices);
    (lo, hi)
}

/// Whether a polygon lies wholly above row `y0` or below row `y1`.
fn misses_rows(vertices: &[ScreenVertex], y0: u32, y1: u32) -> bool {
    let (lo, hi) = row_range(vertices);
    hi < f64::from(y0) || lo > f64::from(y1)
}

impl Strip {
    /// Composites one polygon (colour and alpha) over the strip's rows.
    fn composite(
        &mut self,
        pixels: &mut BandPixels<'_>,
        vertices: &[ScreenVertex],
        (colour, alpha): ([u8; 3], u8),
        anti_alias: bool,
    ) {
        if vertices.len() >= 3 && !misses_rows(vertices, self.y0, self.y1) {
            self.compositor
                .fill(pixels, vertices, colour, alpha, anti_alias);
        }
    }
}

fn clip_to_rect(
    vertices: &[ScreenVertex],
    (x0, y0, x1, y1): (f64, f64, f64, f64),
    out: &mut Vec<DVec2>,
    scratch: &mut Vec<DVec2>,
) {
    out.clear();
    out.extend(vertices.iter().map(|v| DVec2::new(v.x, v.y)));
    let inside = |p: &DVec2| p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1;
    if out.iter().all(inside) {
        return;
    }
    let sides: [&dyn Fn(DVec2) -> f64; 4] =
        [&|p| p.x - x0, &|p| x1 - p.x, &|p| p.y - y0, &|p| y1 - p.y];
    for inside in sides {
        clip_convex(out, scratch, inside);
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

/// Paints `colour`, opaque, over every pixel of `spans` (picture rows) in a band whose
/// first row is `first_row`: what tiny-skia's fill of the same polygon writes without
/// anti-aliasing.
fn paint_spans(spans: &[Span], bytes: &mut [u8], (width, first_row): (u32, u32), colour: [u8; 3]) {
    let [r, g, b] = colour;
    let (pixels, _) = bytes.as_chunks_mut::<4>();
    for span in spans {
        let row = (span.y - first_row) as usize * width as usize;
        pixels[row + span.left as usize..row + span.right as usize].fill([r, g, b, 255]);
    }
}

/// Writes `colour` to the pixels of a row inside a polygon (`inside` not 0) that no
/// nearer polygon wrote (`coverage` 0), marking them written, and clears `inside`.
/// Returns the pixels written. Eight pixels at a time where all eight are outside, or
/// inside and all taken or all free, as most of a large polygon's are.
fn write_masked(
    inside: &mut [u8],
    coverage: &mut [u8],
    pixels: &mut [[u8; 4]],
    [r, g, b]: [u8; 3],
) -> u64 {
    let one_by_one = |inside: &mut [u8], coverage: &mut [u8], pixels: &mut [[u8; 4]]| {
        let mut writes = 0;
        for ((inside, written), pixel) in inside.iter_mut().zip(coverage).zip(pixels) {
            if *inside != 0 {
                *inside = 0;
                if *written == 0 {
                    *written = 255;
                    *pixel = [r, g, b, 255];
                    writes += 1;
                }
            }
        }
        writes
    };
    let (inside_eights, inside_rest) = inside.as_chunks_mut::<8>();
    let (coverage_eights, coverage_rest) = coverage.as_chunks_mut::<8>();
    let (pixel_eights, pixel_rest) = pixels.as_chunks_mut::<8>();
    let mut writes = 0;
    for ((inside, written), pixels) in inside_eights
        .iter_mut()
        .zip(coverage_eights)
        .zip(pixel_eights)
    {
        match (u64::from_ne_bytes(*inside), u64::from_ne_bytes(*written)) {
            (0, _) => {}
            (u64::MAX, u64::MAX) => *inside = [0; 8],
            (u64::MAX, 0) => {
                *inside = [0; 8];
                *written = [255; 8];
                *pixels = [[r, g, b, 255]; 8];
                writes += 8;
            }
            _ => writes += one_by_one(inside, written, pixels),
        }
    }
    writes + one_by_one(inside_rest, coverage_rest, pixel_rest)
}

/// Writes `colour` to the pixels of `spans` (picture rows) that no nearer polygon wrote
/// (`coverage` 0) in a band whose first row is `first_row`, marking them written. Returns
/// the pixels written.
fn write_spans(
    spans: &[Span],
    (bytes, coverage): (&mut [u8], &mut [u8]),
    (width, first_row): (u32, u32),
    colour: [u8; 3],
) -> u64 {
    let [r, g, b] = colour;
    let (pixels, _) = bytes.as_chunks_mut::<4>();
    let mut writes = 0;
    let write = |pixels: &mut [[u8; 4]], coverage: &mut [u8]| {
        let mut writes = 0;
        for (pixel, written) in pixels.iter_mut().zip(coverage) {
            if *written == 0 {
                *pixel = [r, g, b, 255];
                *written = 255;
                writes += 1;
            }
        }
        writes
    };
    for span in spans {
        let row = (span.y - first_row) as usize * width as usize;
        let run = row + span.left as usize..row + span.right as usize;
        // Eight pixels at a time: most of a hidden fragment's pixels are written already
        // (coverage 255, the only other value), which one word says for all eight.
        let (pixels, coverage) = (&mut pixels[run.clone()], &mut coverage[run]);
        let (eights, rest) = coverage.as_chunks_mut::<8>();
        let (pixel_eights, rest_pixels) = pixels.as_chunks_mut::<8>();
        for (pixels, coverage) in pixel_eights.iter_mut().zip(eights) {
            match u64::from_ne_bytes(*coverage) {
                u64::MAX => {}
                // All eight free, as most of a fragment's pixels are where nothing nearer
                // was drawn: written at once.
                0 => {
                    *pixels = [[r, g, b, 255]; 8];
                    *coverage = [255; 8];
                    writes += 8;
                }
                _ => writes += write(pixels, coverage),
            }
        }
        writes += write(rest_pixels, rest);
    }
    writes
}

/// The first pixel of band columns `x0..x1`, band rows `y0..y1` of the target, row by
/// row, that is not finished (fully covered without anti-aliasing or with saturating
/// coverage, every sample taken with masks); `None` if they all are. In a back-to-front
/// picture no pixel is ever finished.
fn first_open(
    target: &Target<'_>,
    width: u32,
    area @ (x0, y0, x1, y1): (u32, u32, u32, u32),
) -> Option<(u32, u32)> {
    if x0 >= x1 {
        return None;
    }
    let width = width as usize;
    match target {
        Target::Once { coverage, .. } | Target::Saturate { coverage, .. } => {
            first_not_full(coverage, width, area)
        }
        Target::Masks { masks, .. } => (y0..y1).find_map(|y| {
            let row = y as usize * width;
            let open = masks.first_free(row + x0 as usize..row + x1 as usize);
            open.map(|i| (x0 + i as u32, y))
        }),
        Target::Over { .. } => Some((x0, y0)),
    }
}

/// [`first_open`] on a coverage plane (full at 255). A run of at most eight pixels, as
/// the questions about one tile's part ask, is read as one word per row.
fn first_not_full(
    coverage: &[u8],
    width: usize,
    (x0, y0, x1, y1): (u32, u32, u32, u32),
) -> Option<(u32, u32)> {
    let run = (x1 - x0) as usize;
    if run <= 8 {
        // The run's bytes in the low end of a word (little-endian), the rest ignored.
        let kept = u64::MAX >> (64 - 8 * run);
        return (y0..y1).find_map(|y| {
            let start = y as usize * width + x0 as usize;
            let word = match coverage
                .get(start..)
                .and_then(|rest| rest.first_chunk::<8>())
            {
                Some(bytes) => u64::from_le_bytes(*bytes),
                // Near the end of the plane: the run alone, the rest as if full.
                None => {
                    let mut bytes = [255; 8];
                    bytes[..run].copy_from_slice(&coverage[start..start + run]);
                    u64::from_le_bytes(bytes)
                }
            };
            let open = !word & kept;
            (open != 0).then(|| (x0 + open.trailing_zeros() / 8, y))
        });
    }
    (y0..y1).find_map(|y| {
        let row = y as usize * width;
        let coverage = &coverage[row + x0 as usize..row + x1 as usize];
        if all_full(coverage) {
            return None;
        }
        let open = coverage.iter().position(|&c| c != 255);
        open.map(|i| (x0 + i as u32, y))
    })
}

/// How far beyond a polygon's screen box the centre of a pixel its hard-edged fill
/// writes can lie. tiny-skia's scan conversion without anti-aliasing (which `scan.rs`
/// follows) fills the pixels whose centres the polygon holds once its points are
/// truncated to 1/64 of a pixel and its edges stepped row by row in 16.16 fixed point:
/// less than 1/64 of a pixel beyond, which this bounds eight times over (tested).
const CENTRE_MARGIN: f64 = 0.125;

/// The rectangle whose pixels (each pixel the rectangle reaches, as [`pixel_floor`] and
/// [`pixel_ceil`] take it) are all a polygon within `rect` can write to `target`.
///
/// Without anti-aliasing that is the pixels whose centres lie within [`CENTRE_MARGIN`]
/// of `rect`: half a pixel less on each side than the pixels `rect` reaches, which
/// matters because a box question most often fails on a pixel just across a polygon's
/// edge (city:24 from the air: a quarter fewer fragments filled, the same picture).
/// With anti-aliasing any pixel `rect` reaches, since a sample anywhere in it may be
/// inside.
fn reach(target: &Target<'_>, rect: (f64, f64, f64, f64)) -> (f64, f64, f64, f64) {
    let (x0, y0, x1, y1) = rect;
    match target {
        Target::Once { .. } => {
            let inset = 0.5 - CENTRE_MARGIN;
            (x0 + inset, y0 + inset, x1 - inset, y1 - inset)
        }
        Target::Over { .. } | Target::Saturate { .. } | Target::Masks { .. } => rect,
    }
}

/// The pixel row or column a coordinate lies in, clamped to `min..=max`: its floor, which
/// for a value at least 0 is the truncation (the baseline x86-64 target has no rounding
/// instruction, so `f64::floor` is a library call). NaN gives `min`.
fn pixel_floor(v: f64, min: u32, max: u32) -> u32 {
    (v.clamp(f64::from(min), f64::from(max)) as u32).max(min)
}

/// As [`pixel_floor`], rounding up: the first row or column past a coordinate.
fn pixel_ceil(v: f64, min: u32, max: u32) -> u32 {
    let clamped = v.clamp(f64::from(min), f64::from(max));
    let down = (clamped as u32).max(min);
    if f64::from(down) < clamped {
        down + 1
    } else {
        down
    }
}

/// Whether every coverage value is full (255), eight at a time.
fn all_full(coverage: &[u8]) -> bool {
    let (words, rest) = coverage.as_chunks::<8>();
    words
        .iter()
        .all(|&word| u64::from_ne_bytes(word) == u64::MAX)
        && rest.iter().all(|&c| c == 255)
}

/// Appends the points as one closed subpath.
fn push_points(builder: &mut PathBuilder, points: impl IntoIterator<Item = (f32, f32)>) {
    let mut points = points.into_iter();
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

    /// A canvas of three bands and strips, and the options of a front-to-back picture
    /// without anti-aliasing (each pixel written once).
    fn hard_edged_front_to_back(width: u32, height: u32) -> (Canvas, PaintOptions) {
        let canvas = Canvas::with_bands(width, height, 3, 3).expect("canvas");
        let options = PaintOptions {
            order: super::super::PaintOrder::FrontToBack,
            ..PaintOptions::HARD_EDGES
        };
        (canvas, options)
    }

    #[test]
    fn front_to_back_fills_leave_every_band_mask_clear() {
        // Many small polygons at fractional positions, across band boundaries and the
        // canvas's edges: after each, the mask it was filled into must be clear again.
        let (mut canvas, options) = hard_edged_front_to_back(97, 61);
        canvas.begin((97, 61), &options);
        let vertex = |x: f64, y: f64| ScreenVertex {
            x,
            y,
            z: 0.0,
            inv_w: 1.0,
        };
        for i in 0..400u32 {
            let (x, y) = (
                f64::from(i % 23) * 4.37 - 3.1,
                f64::from(i / 23) * 3.91 - 2.3,
            );
            let size = 0.3 + f64::from(i % 7) * 1.7;
            let triangle = [
                vertex(x, y),
                vertex(x + size, y + 0.4),
                vertex(x + 0.2, y + size),
            ];
            let mut one = ProjectedFrame::new();
            one.push(&triangle, crate::geom::FaceId(i), [i as u8, 0, 0], 255);
            canvas.fill_nearest_first(&one);
            for band in &canvas.bands {
                let clear = band
                    .mask
                    .as_ref()
                    .is_none_or(|m| m.data().iter().all(|&v| v == 0));
                assert!(clear, "triangle {i} left its mask set");
            }
        }
        assert!(canvas.pixel_writes() > 0, "something was drawn");
    }

    #[test]
    fn hard_edged_fills_write_no_pixel_centre_beyond_the_margin() {
        // What lets the walk ask about pixel centres only (`reach`): a front-to-back fill
        // without anti-aliasing writes no pixel whose centre lies farther than a quarter
        // of `CENTRE_MARGIN` beyond the polygon's box. Triangles, quads, slivers and
        // many-sided polygons at fractional positions, some far past the canvas, over band
        // boundaries; each on a fresh picture, so that what is written is its own.
        let (width, height) = (97u32, 61u32);
        let (mut canvas, options) = hard_edged_front_to_back(width, height);
        let mut rng = crate::rng::SplitMix64::new(2_024);
        let mut next = move |lo: f64, hi: f64| rng.range(lo, hi);
        let (mut worst, mut written) = (f64::NEG_INFINITY, 0u64);
        for i in 0..3_000u32 {
            // The last reach and side count pass `scan.rs`'s limits (8,000 pixels, 32
            // points), where tiny-skia fills the polygon into a mask instead.
            let reach = [6.0, 40.0, 400.0, 20_000.0][i as usize % 4];
            let (cx, cy) = (next(-10.0, 107.0), next(-10.0, 71.0));
            let sides = [3, 4, 3, 40][i as usize / 4 % 4];
            let (rx, ry) = (next(0.05, reach), next(0.05, reach));
            let turn = next(0.0, std::f64::consts::TAU);
            let polygon: Vec<ScreenVertex> = (0..sides)
                .map(|k| {
                    let t = turn + std::f64::consts::TAU * f64::from(k) / f64::from(sides);
                    ScreenVertex {
                        x: cx + rx * t.cos(),
                        y: cy + ry * t.sin(),
                        z: 0.0,
                        inv_w: 1.0,
                    }
                })
                .collect();
            // Every fifth: a box whose sides each stop just short of a row or column of
            // pixel centres, where the rounding of its points decides whether those
            // centres are filled.
            let polygon = if i % 5 == 4 {
                let (x0, y0) = (cx.floor() + 0.5, cy.floor() + 0.5);
                let (x1, y1) = (x0 + next(1.0, 9.0).floor(), y0 + next(1.0, 9.0).floor());
                let (dx, dy) = (next(-0.02, 0.02), next(-0.02, 0.02));
                let (x0, y0, x1, y1) = (x0 + dx, y0 + dy, x1 - dx, y1 - dy);
                [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
                    .map(|(x, y)| ScreenVertex {
                        x,
                        y,
                        z: 0.0,
                        inv_w: 1.0,
                    })
                    .to_vec()
            } else {
                polygon
            };
            let (lo, hi) = screen_bounds(&polygon);
            canvas.begin((width, height), &options);
            let mut one = ProjectedFrame::new();
            one.push(&polygon, crate::geom::FaceId(i), [1, 2, 3], 255);
            canvas.fill_nearest_first(&one);
            for y in 0..height {
                for x in 0..width {
                    if canvas.coverage[(y * width + x) as usize] == 0 {
                        continue;
                    }
                    let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                    let beyond = (lo.0 - px).max(px - hi.0).max(lo.1 - py).max(py - hi.1);
                    worst = worst.max(beyond);
                    written += 1;
                }
            }
            canvas.finish_counting();
        }
        assert!(written > 100_000, "{written} pixels written");
        // Truncating points to 1/64 of a pixel moves an edge by less than that: slivers
        // here get pixel centres about 0.011 beyond their box filled (so a margin of 0
        // would be wrong), never more than a quarter of the margin.
        assert!(
            worst > 0.0,
            "no centre beyond a box: the rounding went untested"
        );
        assert!(
            worst <= CENTRE_MARGIN / 4.0,
            "a pixel centre {worst} beyond its polygon's box"
        );
    }

    #[test]
    fn covered_says_what_the_pixels_say_while_tiles_and_the_open_pixel_are_remembered() {
        // 601 pixels wide: 76 tiles a row, two words of tile bits. Triangles fill the
        // canvas front to back; between fills, rectangles are asked about (each twice, so
        // that remembered tiles and the remembered open pixel answer the second time) and
        // compared with the coverage itself.
        let (width, height) = (601u32, 61u32);
        let (mut canvas, options) = hard_edged_front_to_back(width, height);
        canvas.begin((width, height), &options);
        let mut rng = crate::rng::SplitMix64::new(12_345);
        let mut next = move |range: f64| rng.range(0.0, range);
        let vertex = |x: f64, y: f64| ScreenVertex {
            x,
            y,
            z: 0.0,
            inv_w: 1.0,
        };
        let (mut covered_seen, mut open_seen) = (0, 0);
        for i in 0..300u32 {
            let (x, y, size) = (next(640.0) - 20.0, next(80.0) - 10.0, 2.0 + next(60.0));
            let triangle = [
                vertex(x, y),
                vertex(x + size, y + next(9.0)),
                vertex(x, y + size),
            ];
            let mut one = ProjectedFrame::new();
            one.push(&triangle, crate::geom::FaceId(i), [1, 2, 3], 255);
            canvas.fill_nearest_first(&one);
            for _ in 0..20 {
                let (x0, y0) = (next(640.0) - 20.0, next(80.0) - 10.0);
                let rect = (x0, y0, x0 + next(40.0), y0 + next(20.0));
                // Without anti-aliasing, the pixels asked about are those whose centres
                // lie within the margin of the rectangle.
                let near = |centre: f64, lo: f64, hi: f64| {
                    (lo - CENTRE_MARGIN..=hi + CENTRE_MARGIN).contains(&centre)
                };
                let truth = (0..height as usize).all(|y| {
                    (0..width as usize).all(|x| {
                        let reached = near(x as f64 + 0.5, rect.0, rect.2)
                            && near(y as f64 + 0.5, rect.1, rect.3);
                        !reached || canvas.coverage[y * width as usize + x] == 255
                    })
                });
                for _ in 0..2 {
                    assert_eq!(canvas.covered(rect), truth, "after {i} fills, {rect:?}");
                }
                (covered_seen, open_seen) = if truth {
                    (covered_seen + 1, open_seen)
                } else {
                    (covered_seen, open_seen + 1)
                };
            }
        }
        assert!(
            covered_seen > 100 && open_seen > 100,
            "{covered_seen} / {open_seen}"
        );
    }

    #[test]
    fn a_masked_row_is_written_eight_at_a_time_as_pixel_by_pixel() {
        let mut rng = crate::rng::SplitMix64::new(99);
        let mut next = move || rng.next_u64() as u32;
        for _ in 0..200 {
            let length = (next() % 40) as usize;
            // Runs of inside and outside, taken and free, so that whole eights occur.
            let mut run = |chance: u32| {
                let mut value = 0u8;
                (0..length)
                    .map(|_| {
                        if next() % chance == 0 {
                            value = if value == 0 { 255 } else { 0 };
                        }
                        value
                    })
                    .collect::<Vec<u8>>()
            };
            let (inside, coverage) = (run(9), run(7));
            let pixels = vec![[7u8, 7, 7, 255]; length];
            let (mut fast, mut slow) = (
                (inside.clone(), coverage.clone(), pixels.clone()),
                (inside.clone(), coverage.clone(), pixels),
            );
            let writes = write_masked(&mut fast.0, &mut fast.1, &mut fast.2, [1, 2, 3]);
            let mut expected = 0;
            for ((inside, written), pixel) in slow.0.iter_mut().zip(&mut slow.1).zip(&mut slow.2) {
                if *inside != 0 && *written == 0 {
                    (*written, *pixel) = (255, [1, 2, 3, 255]);
                    expected += 1;
                }
                *inside = 0;
            }
            assert_eq!((writes, &fast), (expected, &slow));
        }
    }

    #[test]
    fn pixel_bounds_round_like_floor_and_ceil_within_their_clamp() {
        for (v, floor, ceil) in [(3.0, 3, 3), (3.2, 3, 4), (-1.5, 2, 2), (99.0, 10, 10)] {
            assert_eq!(pixel_floor(v, 2, 10), floor, "{v}");
            assert_eq!(pixel_ceil(v, 2, 10), ceil, "{v}");
        }
        assert_eq!(
            (pixel_floor(f64::NAN, 2, 10), pixel_ceil(f64::NAN, 2, 10)),
            (2, 2)
        );
    }

    /// The bunny's default tree, back to front from its default camera, projected at
    /// 301 x 203 (an odd size, so that bands and strips differ in height).
    fn bunny_frame(options: &PaintOptions) -> ProjectedFrame {
        bunny_frame_seen(options, None)
    }

    /// [`bunny_frame`] with the default camera's field of view, or this many degrees.
    fn bunny_frame_seen(options: &PaintOptions, fov_y_degrees: Option<f64>) -> ProjectedFrame {
        let scene = crate::scene::builtin("bunny", &crate::SceneOptions::default())
            .expect("built in")
            .expect("loads");
        let tree = crate::BspTree::build_scene(&scene, &crate::BuildOptions::for_scene(&scene))
            .expect("builds");
        let camera = crate::CameraSettings {
            size: Some((301, 203)),
            fov_y_degrees,
            ..Default::default()
        }
        .resolve(scene.bounds())
        .expect("camera");
        let mut frame = ProjectedFrame::new();
        super::super::project_fragments(
            tree.back_to_front(camera.viewpoint()),
            &scene,
            &camera,
            options,
            &mut frame,
        );
        frame
    }

    /// The picture, checked to show the bunny on white (most pixels not white).
    fn showing_the_bunny(picture: Pixmap) -> Pixmap {
        let background = picture.pixels().iter().filter(|p| p.red() == 255).count();
        assert!(
            background < picture.pixels().len() * 9 / 10,
            "the bunny is drawn"
        );
        picture
    }

    /// The frame painted on white at 301 x 203 in `(bands, strips)`, checked to show the
    /// bunny.
    fn paint_on_white(frame: &ProjectedFrame, anti_alias: bool, rows: (u32, u32)) -> Pixmap {
        let mut canvas = Canvas::with_bands(301, 203, rows.0, rows.1).expect("canvas");
        canvas.start(anti_alias, [255, 255, 255]);
        canvas.fill_frame(frame);
        showing_the_bunny(canvas.into_pixmap())
    }

    #[test]
    fn translucent_frames_are_the_same_whatever_the_strips() {
        // The compositor's edge functions are in picture coordinates, so where the strips
        // begin changes no pixel (unlike the bands of tiny-skia's anti-aliased fills).
        let frame = bunny_frame(&PaintOptions {
            opacity: crate::scene::Opacity::new(0.5),
            ..PaintOptions::DEFAULT
        });
        assert!(!frame.is_opaque());
        for anti_alias in [false, true] {
            let paint = |strips: u32| paint_on_white(&frame, anti_alias, (1, strips));
            let one = paint(1);
            for strips in [2, 7, 16, 203] {
                assert!(paint(strips) == one, "{strips} strips, aa {anti_alias}");
            }
        }
    }

    /// The frame drawn with `options` on white at 301 x 203 in bands of the given rows,
    /// checked to show the bunny.
    fn paint_in_bands(
        frame: &ProjectedFrame,
        options: &PaintOptions,
        bands: &[(u32, u32)],
    ) -> Pixmap {
        let mut canvas = Canvas::with_bands(301, 203, 1, 1).expect("canvas");
        canvas.even_bands = bands.to_vec();
        let options = PaintOptions {
            background: [255; 3],
            ..*options
        };
        FrameSink::begin(&mut canvas, (301, 203), &options);
        assert!(
            canvas
                .bands
                .iter()
                .map(|b| (b.y0, b.y1))
                .eq(bands.iter().copied())
        );
        canvas.fill_frame(frame);
        showing_the_bunny(canvas.into_pixmap())
    }

    #[test]
    fn hard_edged_and_sample_mask_pictures_are_the_same_wherever_their_bands_begin() {
        // Hard-edged fills are found in the whole picture and sample masks are in picture
        // coordinates, so bands anywhere, one row high or all of the picture, change no
        // pixel: the front-to-back walks' bands may follow the work (`balance.rs`).
        let frame = bunny_frame(&PaintOptions::DEFAULT);
        let layouts = [
            vec![(0, 203)],
            vec![(0, 101), (101, 203)],
            vec![(0, 1), (1, 77), (77, 78), (78, 203)],
            even_rows(203, 7),
        ];
        let masks = |count| PaintOptions {
            aa_method: AaMethod::Masks(count),
            ..PaintOptions::DEFAULT
        };
        let cases = [
            (
                "hard-edged, back to front",
                PaintOptions {
                    order: super::super::PaintOrder::BackToFront,
                    ..PaintOptions::HARD_EDGES
                },
            ),
            ("hard-edged, front to back", PaintOptions::HARD_EDGES),
            ("4 masks", masks(SampleCount::Four)),
            ("16 masks", masks(SampleCount::Sixteen)),
            ("64 masks", masks(SampleCount::SixtyFour)),
        ];
        for (name, options) in cases {
            let one = paint_in_bands(&frame, &options, &layouts[0]);
            for layout in &layouts[1..] {
                let other = paint_in_bands(&frame, &options, layout);
                assert!(other == one, "{name}, bands {layout:?}");
            }
        }
    }

    #[test]
    fn pictures_one_after_another_on_a_canvas_are_those_of_new_canvases() {
        // A resolve of sample masks writes only the columns drawn in it or left other
        // than the background by the last one (`backdrop.rs`): the bunny seen large,
        // then small, must leave nothing of the large one, and a picture of another
        // kind or background in between must not be taken for what the last resolve
        // left.
        let large = bunny_frame_seen(&PaintOptions::DEFAULT, Some(25.0));
        let small = bunny_frame_seen(&PaintOptions::DEFAULT, Some(90.0));
        let bands = [(0, 90), (90, 203)];
        let paint = |canvas: &mut Canvas, frame: &ProjectedFrame, options: &PaintOptions| {
            canvas.even_bands = bands.to_vec();
            FrameSink::begin(canvas, (301, 203), options);
            canvas.fill_frame(frame);
            canvas.finish().clone()
        };
        let grey = PaintOptions {
            background: [90, 100, 110],
            ..PaintOptions::DEFAULT
        };
        let sequence = [
            (&large, PaintOptions::DEFAULT),
            (&small, PaintOptions::DEFAULT),
            (&small, PaintOptions::DEFAULT),
            (&large, PaintOptions::HARD_EDGES),
            (&small, PaintOptions::DEFAULT),
            (&small, grey),
            (&large, grey),
            (&small, grey),
        ];
        let mut canvas = Canvas::with_bands(301, 203, 1, 1).expect("canvas");
        let mut last: Option<Pixmap> = None;
        for (step, (frame, options)) in sequence.iter().enumerate() {
            let picture = paint(&mut canvas, frame, options);
            let fresh = paint(
                &mut Canvas::with_bands(301, 203, 1, 1).expect("canvas"),
                frame,
                options,
            );
            assert!(picture == fresh, "picture {step}");
            // Each picture differs from the one before, except where the same is drawn
            // twice: a stale pixel would show.
            if step != 2 {
                assert!(last.as_ref() != Some(&picture), "picture {step}");
            }
            last = Some(picture);
        }
    }

    #[test]
    fn saturated_coverage_bands_paint_what_one_band_paints_but_at_their_boundaries() {
        let frame = bunny_frame(&PaintOptions::DEFAULT);
        let paint = |bands: u32| paint_on_white(&frame, true, (bands, bands));
        let one = paint(1);
        for bands in [2, 3, 7] {
            let other = paint(bands);
            // Where a polygon crosses a band boundary, the saturating coverage clips it
            // to the band, which can move an edge by a rounding error. Nowhere else may
            // differ.
            let boundaries: Vec<u32> = (1..bands).map(|i| 203 * i / bands).collect();
            let differing: Vec<u32> = one
                .pixels()
                .iter()
                .zip(other.pixels())
                .enumerate()
                .filter(|(_, (a, b))| a != b)
                .map(|(i, _)| i as u32 / 301)
                .collect();
            assert!(differing.len() <= 10, "{bands} bands: {differing:?}");
            for row in differing {
                let near = boundaries.iter().any(|&b| row.abs_diff(b) <= 2);
                assert!(near, "{bands} bands: row {row} differs");
            }
        }
    }

    #[test]
    fn balanced_bands_follow_the_walk_times_for_front_to_back_pictures_only() {
        // A canvas drawn in parallel takes as many bands as rayon has threads for a
        // front-to-back picture, placed by the last one's walk times; any other picture
        // is drawn in the even bands.
        let mut canvas = Canvas::new(640, 400).expect("canvas");
        assert!(canvas.balance.is_some());
        let threads = rayon::current_num_threads() as u32;
        let rows = |canvas: &Canvas| {
            canvas
                .bands
                .iter()
                .map(|b| (b.y0, b.y1))
                .collect::<Vec<_>>()
        };
        FrameSink::begin(&mut canvas, (640, 400), &PaintOptions::HARD_EDGES);
        assert_eq!(rows(&canvas), even_rows(400, threads));
        let times: Vec<Duration> = (0..threads)
            .map(|i| Duration::from_millis(u64::from(1 + 3 * i)))
            .collect();
        CullingSink::walked(&mut canvas, &times);
        canvas.finish();
        let mut expected = BandBalance::default();
        expected.record(even_rows(400, threads), &times);
        FrameSink::begin(&mut canvas, (640, 400), &PaintOptions::DEFAULT);
        assert_eq!(rows(&canvas), expected.rows(400, threads));
        canvas.finish();
        let back_to_front = PaintOptions {
            order: super::super::PaintOrder::BackToFront,
            ..PaintOptions::HARD_EDGES
        };
        FrameSink::begin(&mut canvas, (640, 400), &back_to_front);
        assert_eq!(rows(&canvas), even_rows(400, PARALLEL_BANDS));
    }
}
