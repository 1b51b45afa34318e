//! How two pictures differ, pixel by pixel: by the face visible at each (face-id images),
//! or by colour (for translucent scenes, where colour is what a method gets right or wrong).

use rayon::prelude::*;
use tiny_skia::{Pixmap, PremultipliedColorU8};

use crate::raster::IdImage;

/// How far a channel may be from the reference's, in 1/255 steps, before a colour counts
/// as different: rounding in a few compositing steps stays within it, a wrong order does
/// not.
pub const COLOUR_TOLERANCE: u8 = 3;

/// How two pictures differ.
///
/// For face-id images a pixel is *interior* when its 3x3 neighbourhood holds a single face
/// (or only background) in both images and it shows a face in at least one; it differs
/// when the faces do. For colours a pixel is interior when its 3x3 neighbourhood is one
/// colour in the reference and it is not background in both; it differs when a channel is
/// more than [`COLOUR_TOLERANCE`] from the reference's.
#[derive(Clone, Debug)]
pub struct Comparison {
    width: u32,
    height: u32,
    /// Pixels showing a face (or, for colours, anything but the background) in the image
    /// under test.
    pub covered_test: usize,
    /// Pixels showing a face (or anything but the background) in the reference image.
    pub covered_reference: usize,
    /// Pixels that differ.
    pub differing: usize,
    /// Interior pixels.
    pub interior: usize,
    /// Interior pixels that differ.
    pub interior_differing: usize,
    /// For colours: the largest channel difference on an interior pixel, in 1/255 steps.
    pub max_error: Option<u8>,
    marks: Vec<Mark>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mark {
    Same,
    EdgeDiffers,
    InteriorDiffers,
}

/// Two images as one value per pixel, and what makes pixels count.
struct Pixels<'a> {
    test: &'a [u32],
    reference: &'a [u32],
    width: usize,
    height: usize,
    /// The value that is not covered (no face; the background colour).
    empty: u32,
}

impl Comparison {
    /// Compares the face-id image under test with the reference. Both must have the same
    /// size.
    ///
    /// # Panics
    /// If the sizes differ.
    #[must_use]
    pub fn new(test: &IdImage, reference: &IdImage) -> Self {
        assert_eq!(
            test.size(),
            reference.size(),
            "images to compare must have the same size"
        );
        let (width, height) = test.size();
        let pixels = Pixels {
            test: test.raw(),
            reference: reference.raw(),
            width: width as usize,
            height: height as usize,
            empty: 0,
        };
        let uniform_test = uniform_neighbourhoods(pixels.test, pixels.width, pixels.height);
        Self::count(&pixels, Some(&uniform_test), |a, b| (a != b, None))
    }

    /// Compares the colours of the picture under test with the reference's, over a
    /// background of `background`. Both must have the same size.
    ///
    /// # Panics
    /// If the sizes differ.
    #[must_use]
    pub fn of_colours(test: &Pixmap, reference: &Pixmap, background: [u8; 3]) -> Self {
        assert_eq!(
            (test.width(), test.height()),
            (reference.width(), reference.height()),
            "pictures to compare must have the same size"
        );
        let (a, b) = (packed_colours(test), packed_colours(reference));
        let pixels = Pixels {
            test: &a,
            reference: &b,
            width: test.width() as usize,
            height: test.height() as usize,
            empty: pack(background),
        };
        Self::count(&pixels, None, |a, b| {
            let error = channel_error(a, b);
            (error > COLOUR_TOLERANCE, Some(error))
        })
    }

    /// Counts and marks every pixel: interior where the reference's neighbourhood (and the
    /// test's, if given) is uniform; `differs` says whether two values differ, and by how
    /// much where that is measured.
    fn count(
        pixels: &Pixels<'_>,
        uniform_test: Option<&[bool]>,
        differs: impl Fn(u32, u32) -> (bool, Option<u8>) + Sync,
    ) -> Self {
        let (w, h) = (pixels.width, pixels.height);
        let uniform_reference = uniform_neighbourhoods(pixels.reference, w, h);
        let mut marks = vec![Mark::Same; w * h];
        let rows = w.max(1);
        let empty = pixels.empty;
        // Rows in parallel: each marks its own pixels and counts them; the counts add up.
        let counts = marks
            .par_chunks_mut(rows)
            .enumerate()
            .map(|(y, marks)| {
                let row = y * rows..(y + 1) * rows;
                let (a, b) = (&pixels.test[row.clone()], &pixels.reference[row.clone()]);
                let ub = &uniform_reference[row.clone()];
                let ua = uniform_test.map(|u| &u[row]);
                let mut counts = Counts::default();
                for i in 0..marks.len() {
                    counts.covered_test += usize::from(a[i] != empty);
                    counts.covered_reference += usize::from(b[i] != empty);
                    let uniform = ub[i] && ua.is_none_or(|ua| ua[i]);
                    let interior = uniform && (a[i] != empty || b[i] != empty);
                    counts.interior += usize::from(interior);
                    let (differ, error) = differs(a[i], b[i]);
                    if interior && let Some(error) = error {
                        counts.max_error = Some(counts.max_error.unwrap_or(0).max(error));
                    }
                    if differ {
                        counts.differing += 1;
                        if interior {
                            counts.interior_differing += 1;
                            marks[i] = Mark::InteriorDiffers;
                        } else {
                            marks[i] = Mark::EdgeDiffers;
                        }
                    }
                }
                counts
            })
            .reduce(Counts::default, Counts::add);
        Comparison {
            width: pixels.width as u32,
            height: pixels.height as u32,
            covered_test: counts.covered_test,
            covered_reference: counts.covered_reference,
            differing: counts.differing,
            interior: counts.interior,
            interior_differing: counts.interior_differing,
            max_error: counts.max_error,
            marks,
        }
    }

    /// Interior pixels that differ, as a fraction of interior pixels (0 if none).
    #[must_use]
    pub fn interior_mismatch(&self) -> f64 {
        ratio(self.interior_differing, self.interior)
    }

    /// All differing pixels as a fraction of the pixels covered in either image.
    #[must_use]
    pub fn total_mismatch(&self) -> f64 {
        ratio(
            self.differing,
            self.covered_test.max(self.covered_reference),
        )
    }

    /// `picture` in grey with differing pixels marked: interior mismatches red, edge-only
    /// differences light red.
    #[must_use]
    pub fn diff_image(&self, picture: &Pixmap) -> Pixmap {
        let mut out = picture.clone();
        out.pixels_mut()
            .par_iter_mut()
            .zip(self.marks.par_iter())
            .for_each(|(pixel, mark)| {
                let c = pixel.demultiply();
                let grey = ((u32::from(c.red()) * 3
                    + u32::from(c.green()) * 6
                    + u32::from(c.blue()))
                    / 10) as u8;
                let grey = 128 + grey / 2;
                let [r, g, b] = match mark {
                    Mark::Same => [grey, grey, grey],
                    Mark::EdgeDiffers => [255, 170, 170],
                    Mark::InteriorDiffers => [230, 0, 0],
                };
                if let Some(p) = PremultipliedColorU8::from_rgba(r, g, b, 255) {
                    *pixel = p;
                }
            });
        out
    }

    /// The image size compared.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }
}

fn ratio(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        0.0
    } else {
        part as f64 / whole as f64
    }
}

/// For each pixel, whether its 3x3 neighbourhood holds one value. Border pixels, whose
/// neighbourhood is incomplete, count as not uniform.
fn uniform_neighbourhoods(ids: &[u32], w: usize, h: usize) -> Vec<bool> {
    let mut out = vec![false; w * h];
    if w < 3 || h < 3 {
        return out;
    }
    out.par_chunks_mut(w)
        .enumerate()
        .skip(1)
        .take(h - 2)
        .for_each(|(y, row)| {
            let (above, here, below) = (
                &ids[(y - 1) * w..y * w],
                &ids[y * w..(y + 1) * w],
                &ids[(y + 1) * w..(y + 2) * w],
            );
            for x in 1..w - 1 {
                let v = here[x];
                row[x] = [above, here, below]
                    .iter()
                    .all(|r| r[x - 1] == v && r[x] == v && r[x + 1] == v);
            }
        });
    out
}

/// The pixel counts of a comparison, per row and summed.
#[derive(Clone, Copy, Default)]
struct Counts {
    covered_test: usize,
    covered_reference: usize,
    differing: usize,
    interior: usize,
    interior_differing: usize,
    max_error: Option<u8>,
}

impl Counts {
    fn add(self, other: Self) -> Self {
        Self {
            covered_test: self.covered_test + other.covered_test,
            covered_reference: self.covered_reference + other.covered_reference,
            differing: self.differing + other.differing,
            interior: self.interior + other.interior,
            interior_differing: self.interior_differing + other.interior_differing,
            max_error: self.max_error.max(other.max_error),
        }
    }
}

/// A colour as one value: red the high byte.
fn pack([r, g, b]: [u8; 3]) -> u32 {
    (u32::from(r) << 16) | (u32::from(g) << 8) | u32::from(b)
}

/// Every pixel's colour, packed (the pixmaps are opaque: premultiplied is straight).
fn packed_colours(pixmap: &Pixmap) -> Vec<u32> {
    pixmap
        .pixels()
        .iter()
        .map(|p| pack([p.red(), p.green(), p.blue()]))
        .collect()
}

/// The largest difference of one channel between two packed colours.
fn channel_error(a: u32, b: u32) -> u8 {
    (0..3)
        .map(|c| {
            let shift = 8 * c;
            ((a >> shift) as u8).abs_diff((b >> shift) as u8)
        })
        .max()
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::FaceId;
    use crate::raster::{DepthPrecision, ScreenVertex, ZBuffer};

    fn square_image(face: u32, x0: f64, x1: f64) -> IdImage {
        let mut z = ZBuffer::new(10, 10, DepthPrecision::F64);
        let v = |x, y| ScreenVertex {
            x,
            y,
            z: 0.0,
            inv_w: 1.0,
        };
        z.draw_polygon(
            &[v(x0, 1.0), v(x1, 1.0), v(x1, 9.0), v(x0, 9.0)],
            FaceId(face),
            [0; 3],
        );
        z.ids().clone()
    }

    fn solid(w: u32, h: u32, colour: [u8; 3]) -> Pixmap {
        let mut p = Pixmap::new(w, h).unwrap();
        p.fill(tiny_skia::Color::from_rgba8(
            colour[0], colour[1], colour[2], 255,
        ));
        p
    }

    #[test]
    fn colours_differ_beyond_the_tolerance_and_the_largest_error_is_kept() {
        let reference = solid(6, 6, [100, 150, 200]);
        let near = solid(6, 6, [103, 148, 200]);
        let c = Comparison::of_colours(&near, &reference, [255; 3]);
        assert_eq!((c.interior, c.interior_differing, c.differing), (16, 0, 0));
        assert_eq!(c.max_error, Some(3));
        let off = solid(6, 6, [100, 150, 204]);
        let c = Comparison::of_colours(&off, &reference, [255; 3]);
        assert_eq!((c.interior_differing, c.max_error), (16, Some(4)));
        assert!((c.interior_mismatch() - 1.0).abs() < 1e-12);
        // The background is not interior where both show it.
        let white = solid(6, 6, [255; 3]);
        assert_eq!(Comparison::of_colours(&white, &white, [255; 3]).interior, 0);
    }

    #[test]
    fn identical_images_do_not_differ() {
        let a = square_image(0, 1.0, 9.0);
        let c = Comparison::new(&a, &a);
        assert_eq!((c.differing, c.interior_differing), (0, 0));
        assert_eq!(c.covered_test, 64);
        // Interior: covered pixels at least one pixel inside the square: 6x6.
        assert_eq!(c.interior, 36);
    }

    #[test]
    fn a_shifted_edge_is_not_interior_but_a_wrong_face_is() {
        let a = square_image(0, 1.0, 9.0);
        let shifted = square_image(0, 2.0, 9.0);
        let c = Comparison::new(&shifted, &a);
        assert_eq!(c.differing, 8);
        assert_eq!(c.interior_differing, 0);
        let wrong = square_image(1, 1.0, 9.0);
        let c = Comparison::new(&wrong, &a);
        assert_eq!(c.interior_differing, c.interior);
        assert!((c.interior_mismatch() - 1.0).abs() < 1e-12);
    }
}
