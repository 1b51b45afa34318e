//! The A-buffer: the reference for translucent scenes, which no z-buffer can draw.
//!
//! Every polygon is rasterised at pixel centres without any depth test (the references'
//! rasteriser, see `rasterise.rs`), into one list of fragments: pixel, depth, colour,
//! alpha. At the end each pixel's fragments are sorted far to near (ties: the later
//! polygon nearer) and composited over the background with the same 8-bit source-over step
//! as the painter's. It shares only the scene, the camera, the near-plane clip and the
//! shading with the painter, not its order: the order comes from depth, pixel by pixel.

use std::borrow::Cow;

use rayon::prelude::*;
use tiny_skia::Pixmap;

use super::PaintOptions;
use super::composite::over;
use super::frame::{FrameSink, RasterSink};
use super::ids::{IdImage, pixmap_from_colours};
use super::project::{ProjectedFrame, ProjectedPolygon};
use super::rasterise::for_each_piece;

/// One polygon at one pixel centre.
#[derive(Clone, Copy, Debug)]
struct Fragment {
    pixel: u32,
    /// Window depth: 0 at the near plane, 1 at the far plane.
    depth: f64,
    /// The polygon's place in the frame: among equal depths the later is nearer.
    order: u32,
    colour: [u8; 3],
    alpha: u8,
    /// Face id + 1.
    id: u32,
    /// The coplanar class and the rank in it, for [`ABuffer::draw_ranked`] (else the
    /// fragment's own order and 0).
    class: u32,
    rank: u32,
}

/// Per-pixel fragment lists, sorted by depth and composited when the picture ends.
#[derive(Clone, Debug)]
pub struct ABuffer {
    width: u32,
    height: u32,
    background: [u8; 3],
    fragments: Vec<Fragment>,
    colours: Vec<[u8; 3]>,
    ids: IdImage,
    /// Whether some fragment came with a coplanar class and rank.
    ranked: bool,
}

impl ABuffer {
    /// An empty buffer of the given size.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        let pixels = width as usize * height as usize;
        Self {
            width,
            height,
            background: [255; 3],
            fragments: Vec::new(),
            colours: vec![[255; 3]; pixels],
            ids: IdImage::new(width, height),
            ranked: false,
        }
    }

    /// Adds one polygon of a class of coplanar polygons, with a rank in it: fragments of
    /// one class at a pixel are composited in rank order (the lowest first), where the
    /// class's farthest fragment lies among the others. This is how a reference draws the
    /// order the BSP painter defines for coplanar polygons, which depth cannot decide.
    pub fn draw_ranked(
        &mut self,
        frame: &ProjectedFrame,
        polygon: &ProjectedPolygon,
        class: u32,
        rank: u32,
    ) {
        self.ranked = true;
        self.push(frame, polygon, (class, rank));
    }

    fn push(
        &mut self,
        frame: &ProjectedFrame,
        polygon: &ProjectedPolygon,
        (class, rank): (u32, u32),
    ) {
        let order = self.fragments.last().map_or(0, |f| f.order + 1);
        let (width, height) = (self.width, self.height);
        let fragments = &mut self.fragments;
        for_each_piece(frame.vertices(polygon), width, height, |setup| {
            setup.for_each_pixel(width, |pixel, depth| {
                fragments.push(Fragment {
                    pixel: pixel as u32,
                    depth,
                    order,
                    colour: polygon.colour,
                    alpha: polygon.alpha,
                    id: polygon.face.0 + 1,
                    class,
                    rank,
                });
            });
        });
    }

    /// How many fragments the last picture composited (its depth complexity times its
    /// covered pixels).
    #[must_use]
    pub fn fragment_count(&self) -> usize {
        self.fragments.len()
    }

    /// Sorts the fragments and composites each pixel's, far to near.
    fn resolve(&mut self) {
        self.fragments.par_sort_unstable_by(|a, b| {
            a.pixel
                .cmp(&b.pixel)
                .then(b.depth.total_cmp(&a.depth))
                .then(a.order.cmp(&b.order))
        });
        self.colours.fill(self.background);
        self.ids.ids.fill(0);
        let ranked = self.ranked;
        for run in self.fragments.chunk_by_mut(|a, b| a.pixel == b.pixel) {
            if ranked {
                order_classes(run);
            }
            let pixel = run[0].pixel as usize;
            let mut colour = self.background;
            for f in run.iter() {
                colour = over(colour, f.colour, f.alpha);
            }
            self.colours[pixel] = colour;
            self.ids.ids[pixel] = run[run.len() - 1].id;
        }
    }
}

impl FrameSink for ABuffer {
    /// Empties the lists for a new picture (of a new size if it changed).
    fn begin(&mut self, size: (u32, u32), options: &PaintOptions) {
        if (self.width, self.height) != size {
            *self = ABuffer::new(size.0, size.1);
        }
        self.background = options.background;
        self.fragments.clear();
        self.ranked = false;
    }

    fn draw(&mut self, frame: &ProjectedFrame) {
        for polygon in frame.polygons() {
            // Each polygon its own class: depth alone orders it.
            let class = self.fragments.last().map_or(0, |f| f.order + 1);
            self.push(frame, polygon, (class, 0));
        }
    }

    fn end(&mut self) {
        self.resolve();
    }
}

/// Within one pixel's fragments (sorted far to near), each coplanar class's fragments in
/// rank order, at the place of the class's farthest one.
fn order_classes(run: &mut [Fragment]) {
    if run.len() < 2 {
        return;
    }
    let first_place =
        |class: u32, run: &[Fragment]| run.iter().position(|f| f.class == class).unwrap_or(0);
    let keys: Vec<(usize, u32)> = run
        .iter()
        .map(|f| (first_place(f.class, run), f.rank))
        .collect();
    let mut order: Vec<usize> = (0..run.len()).collect();
    order.sort_by_key(|&i| keys[i]);
    let sorted: Vec<Fragment> = order.iter().map(|&i| run[i]).collect();
    run.copy_from_slice(&sorted);
}

impl RasterSink for ABuffer {
    fn picture(&self) -> Cow<'_, Pixmap> {
        Cow::Owned(pixmap_from_colours(
            self.width,
            self.height,
            self.colours.iter().copied(),
        ))
    }

    /// The nearest face at each pixel.
    fn id_image(&self) -> IdImage {
        self.ids.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::FaceId;
    use crate::raster::{ProjectedFrame, ScreenVertex};

    /// A frame of axis-aligned squares `(x0, x1, depth, colour, alpha)`, in this order.
    fn frame(squares: &[(f64, f64, f64, [u8; 3], u8)]) -> ProjectedFrame {
        let mut frame = ProjectedFrame::new();
        for (i, &(x0, x1, z, colour, alpha)) in squares.iter().enumerate() {
            let v = |x, y| ScreenVertex {
                x,
                y,
                z,
                inv_w: 1.0,
            };
            frame.push(
                &[v(x0, 0.), v(x1, 0.), v(x1, 4.), v(x0, 4.)],
                FaceId(i as u32),
                colour,
                alpha,
            );
        }
        frame
    }

    fn draw(frame: &ProjectedFrame) -> ABuffer {
        let mut buffer = ABuffer::new(4, 4);
        buffer.begin((4, 4), &PaintOptions::default());
        buffer.draw(frame);
        buffer.end();
        buffer
    }

    #[test]
    fn fragments_composite_far_to_near_whatever_the_order_drawn() {
        let near = (0.0, 4.0, 0.1, [255, 0, 0], 128);
        let far = (0.0, 4.0, 0.5, [0, 0, 255], 128);
        let a = draw(&frame(&[near, far]));
        let b = draw(&frame(&[far, near]));
        assert_eq!(a.colours, b.colours);
        // Blue over white, then red over that.
        let expected = over(over([255; 3], [0, 0, 255], 128), [255, 0, 0], 128);
        assert_eq!(a.colours[5], expected);
        assert_eq!(a.id_image().face(1, 1), Some(FaceId(0)), "the nearer");
    }

    #[test]
    fn an_opaque_fragment_hides_what_is_behind_and_background_stays() {
        let buffer = draw(&frame(&[
            (0.0, 2.0, 0.2, [10, 20, 30], 255),
            (0.0, 4.0, 0.6, [0, 0, 255], 128),
        ]));
        assert_eq!(buffer.colours[0], [10, 20, 30]);
        assert_eq!(buffer.colours[3], over([255; 3], [0, 0, 255], 128));
        let empty = draw(&frame(&[]));
        assert!(empty.colours.iter().all(|&c| c == [255; 3]));
        assert_eq!(empty.fragment_count(), 0);
    }
}
