//! The reference renderer: a software z-buffer, independent of the BSP tree.
//!
//! It shares the scene, the camera, the clipping and projection ([`Projector`]) and the
//! shading with the painter, and nothing else. Polygons are rasterised with edge functions
//! at pixel centres `(i + 0.5, j + 0.5)`, with the top-left fill rule so that a pixel on an
//! edge shared by two polygons belongs to exactly one. Vertex positions are snapped to
//! 1/256 pixel and the edge functions evaluated in exact integer arithmetic, stepped
//! incrementally across each polygon's bounding box.
//!
//! Depth is NDC `z` mapped to `[0, 1]` (OpenGL's window depth). NDC `z` is an affine
//! function of `1 / w`, and `1 / w` is linear across the screen, so interpolating window
//! depth linearly in screen space is perspective-correct. The buffer stores it as `f32`
//! (like a 32-bit float depth buffer) or, as an option, `f64`; the depth test is "less",
//! so among polygons at equal depth the one drawn first (earlier in the scene) stays.
//!
//! [`Projector`]: super::Projector

use std::borrow::Cow;

use tiny_skia::Pixmap;

use super::frame::{FrameSink, RasterSink};
use super::ids::{IdImage, pixmap_from_colours};
use super::project::{ProjectedFrame, ScreenVertex};
use super::rasterise::{Setup, for_each_piece};
use super::{PaintOptions, Shading};
use crate::geom::FaceId;

/// The precision of stored depth values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum DepthPrecision {
    /// 32-bit floats, as a typical GPU depth buffer.
    #[default]
    F32,
    /// 64-bit floats.
    F64,
}

/// The z-buffer renderer's state: depth, colour and face per pixel.
#[derive(Clone, Debug)]
pub struct ZBuffer {
    width: u32,
    height: u32,
    precision: DepthPrecision,
    depth32: Vec<f32>,
    depth64: Vec<f64>,
    colour: Vec<[u8; 3]>,
    ids: IdImage,
    /// Per pixel, the coplanar class and rank of what is shown ([`ZBuffer::draw_ranked`]).
    ranks: Vec<(u32, u32)>,
    /// What [`RasterSink::picture`] shows: the colours over this background, or the ids.
    background: [u8; 3],
    shading: Shading,
}

impl ZBuffer {
    /// A cleared buffer of the given size.
    #[must_use]
    pub fn new(width: u32, height: u32, precision: DepthPrecision) -> Self {
        let pixels = width as usize * height as usize;
        let (depth32, depth64) = match precision {
            DepthPrecision::F32 => (vec![f32::INFINITY; pixels], Vec::new()),
            DepthPrecision::F64 => (Vec::new(), vec![f64::INFINITY; pixels]),
        };
        Self {
            width,
            height,
            precision,
            depth32,
            depth64,
            colour: vec![[0; 3]; pixels],
            ids: IdImage::new(width, height),
            ranks: Vec::new(),
            background: [0; 3],
            shading: Shading::FaceId,
        }
    }

    /// The buffer's width and height.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Clears depth, colour and ids for a new picture.
    pub fn clear(&mut self) {
        self.depth32.fill(f32::INFINITY);
        self.depth64.fill(f64::INFINITY);
        self.ranks.fill((u32::MAX, 0));
        self.ids.ids.fill(0);
    }

    /// Rasterises every polygon of the frame (order matters only for equal depths).
    pub fn draw_frame(&mut self, frame: &ProjectedFrame) {
        for polygon in frame.polygons() {
            self.draw_polygon(frame.vertices(polygon), polygon.face, polygon.colour);
        }
    }

    /// Rasterises one convex screen polygon.
    pub fn draw_polygon(&mut self, vertices: &[ScreenVertex], face: FaceId, colour: [u8; 3]) {
        let (width, height) = (self.width, self.height);
        for_each_piece(vertices, width, height, |setup| {
            self.draw_piece(setup, face, colour);
        });
    }

    /// Rasterises one set-up piece, depth-tested at the buffer's precision.
    fn draw_piece(&mut self, setup: &Setup, face: FaceId, colour: [u8; 3]) {
        match self.precision {
            DepthPrecision::F32 => {
                let depth = std::mem::take(&mut self.depth32);
                let mut depth = depth;
                self.scan(setup, face, colour, |i, z| {
                    test_and_set(&mut depth[i], z as f32)
                });
                self.depth32 = depth;
            }
            DepthPrecision::F64 => {
                let mut depth = std::mem::take(&mut self.depth64);
                self.scan(setup, face, colour, |i, z| test_and_set(&mut depth[i], z));
                self.depth64 = depth;
            }
        }
    }

    /// Rasterises a polygon that belongs to a class of coplanar polygons, with a rank in
    /// it: against a polygon of another class the nearer wins, as usual; against one of
    /// its own class the higher rank wins, whatever rounding says of their depths. This is
    /// how a reference draws an order defined for coplanar polygons (such as the BSP
    /// painter's) with a depth test between everything else. 64-bit depth is used
    /// whatever the buffer's precision.
    pub fn draw_ranked(
        &mut self,
        vertices: &[ScreenVertex],
        face: FaceId,
        colour: [u8; 3],
        class: u32,
        rank: u32,
    ) {
        let (width, height) = (self.width, self.height);
        for_each_piece(vertices, width, height, |setup| {
            self.draw_ranked_piece(setup, face, colour, (class, rank));
        });
    }

    fn draw_ranked_piece(
        &mut self,
        setup: &Setup,
        face: FaceId,
        colour: [u8; 3],
        (class, rank): (u32, u32),
    ) {
        let pixels = self.width as usize * self.height as usize;
        if self.depth64.len() != pixels {
            self.depth64 = vec![f64::INFINITY; pixels];
        }
        if self.ranks.len() != pixels {
            self.ranks = vec![(u32::MAX, 0); pixels];
        }
        let mut depth = std::mem::take(&mut self.depth64);
        let mut ranks = std::mem::take(&mut self.ranks);
        self.scan(setup, face, colour, |i, z| {
            let (stored_class, stored_rank) = ranks[i];
            let wins = if stored_class == class {
                rank > stored_rank
            } else {
                z < depth[i]
            };
            if wins {
                depth[i] = z;
                ranks[i] = (class, rank);
            }
            wins
        });
        self.depth64 = depth;
        self.ranks = ranks;
    }

    /// Walks the pixels inside the polygon; where `depth_test` passes, the polygon shows.
    fn scan(
        &mut self,
        s: &Setup,
        face: FaceId,
        colour: [u8; 3],
        mut depth_test: impl FnMut(usize, f64) -> bool,
    ) {
        let id = face.0 + 1;
        s.for_each_pixel(self.width, |index, z| {
            if depth_test(index, z) {
                self.colour[index] = colour;
                self.ids.ids[index] = id;
            }
        });
    }

    /// The face-id image.
    #[must_use]
    pub fn ids(&self) -> &IdImage {
        &self.ids
    }

    /// The colour image over `background`.
    #[must_use]
    pub fn colour_pixmap(&self, background: [u8; 3]) -> Pixmap {
        let colours = self
            .colour
            .iter()
            .zip(&self.ids.ids)
            .map(|(&c, &id)| if id == 0 { background } else { c });
        pixmap_from_colours(self.width, self.height, colours)
    }
}

/// The z-buffer as a sink: every polygon of the frame depth-tested, in the frame's order
/// (which decides only ties).
impl FrameSink for ZBuffer {
    /// Clears the buffer for a new picture, or makes one of the new size. Anti-aliasing
    /// and culling do not apply: the buffer samples pixel centres and tests depth.
    fn begin(&mut self, size: (u32, u32), options: &PaintOptions) {
        if self.size() == size {
            self.clear();
        } else {
            *self = ZBuffer::new(size.0, size.1, self.precision);
        }
        self.background = options.background;
        self.shading = options.shading;
    }

    fn draw(&mut self, frame: &ProjectedFrame) {
        self.draw_frame(frame);
    }

    fn end(&mut self) {}
}

impl RasterSink for ZBuffer {
    fn picture(&self) -> Cow<'_, Pixmap> {
        Cow::Owned(match self.shading {
            Shading::Flat | Shading::Unlit => self.colour_pixmap(self.background),
            Shading::FaceId => self.ids.to_pixmap(),
        })
    }

    fn id_image(&self) -> IdImage {
        self.ids.clone()
    }
}

/// The depth test "less": stores and accepts `z` if it is nearer than what is there.
#[inline]
fn test_and_set<T: PartialOrd + Copy>(stored: &mut T, z: T) -> bool {
    if z < *stored {
        *stored = z;
        true
    } else {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> ScreenVertex {
        ScreenVertex {
            x,
            y,
            z,
            inv_w: 1.0,
        }
    }

    fn draw(vertices: &[ScreenVertex], face: u32, z: &mut ZBuffer) {
        z.draw_polygon(vertices, FaceId(face), [9, 9, 9]);
    }

    #[test]
    fn abutting_triangles_cover_each_pixel_exactly_once() {
        // Two triangles sharing the diagonal of an 8x8 square, pixel centres on it.
        let mut a = ZBuffer::new(8, 8, DepthPrecision::F64);
        let corners = [v(0., 0., 0.), v(8., 0., 0.), v(8., 8., 0.), v(0., 8., 0.)];
        draw(&[corners[0], corners[1], corners[2]], 0, &mut a);
        let mut b = ZBuffer::new(8, 8, DepthPrecision::F64);
        draw(&[corners[0], corners[2], corners[3]], 1, &mut b);
        for y in 0..8 {
            for x in 0..8 {
                let covered = usize::from(a.ids().face(x, y).is_some())
                    + usize::from(b.ids().face(x, y).is_some());
                assert_eq!(covered, 1, "pixel ({x}, {y})");
            }
        }
    }

    #[test]
    fn top_left_rule_on_a_pixel_aligned_square() {
        // The square [1, 3] x [1, 3] has pixel centres at 1.5 and 2.5 inside, and its edges
        // between pixels: exactly the 2x2 pixels (1..3, 1..3).
        // The pixels of a 5x5 buffer that the square [lo, hi]^2 covers.
        let covered = |lo: f64, hi: f64| {
            let mut z = ZBuffer::new(5, 5, DepthPrecision::F32);
            draw(
                &[v(lo, lo, 0.), v(hi, lo, 0.), v(hi, hi, 0.), v(lo, hi, 0.)],
                4,
                &mut z,
            );
            (0..5)
                .flat_map(|y| (0..5).map(move |x| (x, y)))
                .filter(|&(x, y)| z.ids().face(x, y).is_some())
                .collect::<Vec<(u32, u32)>>()
        };
        assert_eq!(covered(1.0, 3.0), [(1, 1), (2, 1), (1, 2), (2, 2)]);
        // Edges through pixel centres: x = 0.5 (left, included) and x = 2.5 (right, not).
        assert_eq!(covered(0.5, 2.5), [(0, 0), (1, 0), (0, 1), (1, 1)]);
    }

    #[test]
    fn a_face_of_many_vertices_is_drawn_whole() {
        // A 100-gon (more than one piece of at most 32 edges): every pixel well inside is
        // covered, and nothing outside.
        let mut z = ZBuffer::new(40, 40, DepthPrecision::F32);
        let ring: Vec<ScreenVertex> = (0..100)
            .map(|i| {
                let a = std::f64::consts::TAU * f64::from(i) / 100.0;
                v(20.0 + 15.0 * a.cos(), 20.0 + 15.0 * a.sin(), 0.0)
            })
            .collect();
        draw(&ring, 1, &mut z);
        for y in 0..40 {
            for x in 0..40 {
                let r = ((f64::from(x) + 0.5 - 20.0).powi(2) + (f64::from(y) + 0.5 - 20.0).powi(2))
                    .sqrt();
                let shown = z.ids().face(x, y).is_some();
                if r < 14.5 {
                    assert!(shown, "({x}, {y}) inside");
                } else if r > 15.5 {
                    assert!(!shown, "({x}, {y}) outside");
                }
            }
        }
    }

    #[test]
    fn nearer_wins_whatever_the_order() {
        let square = |z: f64| [v(0., 0., z), v(4., 0., z), v(4., 4., z), v(0., 4., z)];
        for precision in [DepthPrecision::F32, DepthPrecision::F64] {
            let mut zb = ZBuffer::new(4, 4, precision);
            draw(&square(0.5), 1, &mut zb);
            draw(&square(-0.5), 2, &mut zb);
            draw(&square(0.9), 3, &mut zb);
            assert_eq!(zb.ids().face(2, 2), Some(FaceId(2)));
        }
    }
}
