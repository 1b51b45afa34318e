//! The supersampled z-buffer: what an anti-aliased picture should converge to.
//!
//! Each pixel is `S x S` samples of a depth-tested picture (the frame's screen coordinates
//! scaled by `S`, exactly what a camera `S` times the size would project), box-filtered to
//! one colour by averaging the samples' 8-bit sRGB-encoded values, the way the painter's
//! coverage blends them. A pixel whose samples show more than one face (or a face and the
//! background) is an *edge pixel*: where anti-aliasing methods differ.

use std::borrow::Cow;

use tiny_skia::Pixmap;

use super::frame::{FrameSink, RasterSink};
use super::ids::{IdImage, pixmap_from_colours};
use super::project::{ProjectedFrame, ScreenVertex};
use super::zbuffer::{DepthPrecision, ZBuffer};
use super::{PaintOptions, Shading};

/// The most samples per side.
pub const MAX_SUPERSAMPLE: u32 = 16;

/// The most samples in one picture (64 Mi, about a gigabyte of buffers): a larger picture
/// gets fewer samples per side (see [`SupersampledZBuffer::factor_for`]).
pub const MAX_SAMPLES: u64 = 1 << 26;

/// A z-buffer of `S x S` samples per pixel, resolved by a box filter.
#[derive(Clone, Debug)]
pub struct SupersampledZBuffer {
    samples: ZBuffer,
    factor: u32,
    /// The samples per side of the picture being drawn.
    active: u32,
    size: (u32, u32),
    picture: Option<Pixmap>,
    edges: Vec<bool>,
    ids: IdImage,
    scaled: Vec<ScreenVertex>,
    shading: Shading,
    background: [u8; 3],
}

impl SupersampledZBuffer {
    /// A buffer of `factor x factor` samples per pixel (clamped to 1 to
    /// [`MAX_SUPERSAMPLE`]), 64-bit depth.
    #[must_use]
    pub fn new(factor: u32) -> Self {
        Self {
            samples: ZBuffer::new(1, 1, DepthPrecision::F64),
            factor: factor.clamp(1, MAX_SUPERSAMPLE),
            active: 1,
            size: (1, 1),
            picture: None,
            edges: Vec::new(),
            ids: IdImage::new(1, 1),
            scaled: Vec::new(),
            shading: Shading::Flat,
            background: [255; 3],
        }
    }

    /// Samples per side of a pixel, as asked for.
    #[must_use]
    pub fn factor(&self) -> u32 {
        self.factor
    }

    /// The samples per side a picture of `size` gets: the factor asked for, or the largest
    /// that keeps it within [`MAX_SAMPLES`].
    #[must_use]
    pub fn factor_for(&self, (width, height): (u32, u32)) -> u32 {
        let pixels = u64::from(width.max(1)) * u64::from(height.max(1));
        (1..=self.factor)
            .rev()
            .find(|&f| pixels * u64::from(f * f) <= MAX_SAMPLES)
            .unwrap_or(1)
    }

    /// Per pixel, row by row: whether its samples show more than one face (or a face and
    /// the background).
    #[must_use]
    pub fn edge_pixels(&self) -> &[bool] {
        &self.edges
    }

    /// Box-filters the samples into the picture, and finds the edge pixels and the face
    /// at each pixel's middle sample.
    fn resolve(&mut self) {
        let (w, h) = self.size;
        let f = self.active as usize;
        let big_width = w as usize * f;
        let colours = self.samples.colour_pixmap(self.background);
        let data = colours.data();
        let big_ids = self.samples.ids().raw();
        let mut out = Vec::with_capacity(w as usize * h as usize);
        let mut edges = Vec::with_capacity(out.capacity());
        let mut middle = IdImage::new(w, h);
        for y in 0..h as usize {
            for x in 0..w as usize {
                let (mut sum, mut first, mut mixed) = ([0u32; 3], None, false);
                for sy in 0..f {
                    for sx in 0..f {
                        let at = (y * f + sy) * big_width + x * f + sx;
                        for (c, s) in sum.iter_mut().enumerate() {
                            *s += u32::from(data[at * 4 + c]);
                        }
                        let id = big_ids[at];
                        mixed |= first.is_some_and(|first| first != id);
                        first.get_or_insert(id);
                    }
                }
                let n = (f * f) as u32;
                out.push(sum.map(|s| ((s + n / 2) / n) as u8));
                edges.push(mixed);
                middle.ids[y * w as usize + x] =
                    big_ids[(y * f + f / 2) * big_width + x * f + f / 2];
            }
        }
        self.ids = middle;
        self.edges = edges;
        self.picture = Some(pixmap_from_colours(w, h, out.into_iter()));
    }
}

impl FrameSink for SupersampledZBuffer {
    /// Starts a picture; its samples per side are [`factor_for`](Self::factor_for) its size.
    fn begin(&mut self, size: (u32, u32), options: &PaintOptions) {
        self.size = size;
        self.active = self.factor_for(size);
        self.shading = options.shading;
        self.background = options.background;
        let big = (size.0 * self.active, size.1 * self.active);
        self.samples.begin(big, options);
    }

    /// Each polygon with its screen coordinates scaled by the factor.
    fn draw(&mut self, frame: &ProjectedFrame) {
        let scale = f64::from(self.active);
        for polygon in frame.polygons() {
            self.scaled.clear();
            self.scaled
                .extend(frame.vertices(polygon).iter().map(|v| ScreenVertex {
                    x: v.x * scale,
                    y: v.y * scale,
                    ..*v
                }));
            self.samples
                .draw_polygon(&self.scaled, polygon.face, polygon.colour);
        }
    }

    fn end(&mut self) {
        self.resolve();
    }
}

impl RasterSink for SupersampledZBuffer {
    /// The box-filtered picture (for face-id shading, the face at each pixel's middle
    /// sample).
    fn picture(&self) -> Cow<'_, Pixmap> {
        match (&self.picture, self.shading) {
            (_, Shading::FaceId) => Cow::Owned(self.ids.to_pixmap()),
            (Some(picture), _) => Cow::Borrowed(picture),
            (None, _) => Cow::Owned(self.ids.to_pixmap()),
        }
    }

    /// The face at each pixel's middle sample.
    fn id_image(&self) -> IdImage {
        self.ids.clone()
    }
}
