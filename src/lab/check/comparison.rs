//! How two face-id images differ, pixel by pixel.

use rayon::prelude::*;
use tiny_skia::{Pixmap, PremultipliedColorU8};

use crate::raster::IdImage;

/// How two face-id images differ.
#[derive(Clone, Debug)]
pub struct Comparison {
    width: u32,
    height: u32,
    /// Pixels showing a face in the first image (the one under test).
    pub covered_test: usize,
    /// Pixels showing a face in the reference image.
    pub covered_reference: usize,
    /// Pixels whose visible face (or background) differs.
    pub differing: usize,
    /// Interior pixels (see the module docs).
    pub interior: usize,
    /// Interior pixels whose faces differ.
    pub interior_differing: usize,
    marks: Vec<Mark>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mark {
    Same,
    EdgeDiffers,
    InteriorDiffers,
}

impl Comparison {
    /// Compares the image under test with the reference. Both must have the same size.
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
        let (w, h) = (width as usize, height as usize);
        let (a, b) = (test.raw(), reference.raw());
        let uniform_a = uniform_neighbourhoods(a, w, h);
        let uniform_b = uniform_neighbourhoods(b, w, h);
        let mut marks = vec![Mark::Same; w * h];
        // Rows in parallel: each marks its own pixels and counts them; the counts add up.
        let rows = w.max(1);
        let counts = marks
            .par_chunks_mut(rows)
            .zip(a.par_chunks(rows).zip(b.par_chunks(rows)))
            .zip(uniform_a.par_chunks(rows).zip(uniform_b.par_chunks(rows)))
            .map(|((marks, (a, b)), (ua, ub))| {
                let mut counts = Counts::default();
                for i in 0..marks.len() {
                    counts.covered_test += usize::from(a[i] != 0);
                    counts.covered_reference += usize::from(b[i] != 0);
                    let interior = ua[i] && ub[i] && (a[i] != 0 || b[i] != 0);
                    counts.interior += usize::from(interior);
                    if a[i] != b[i] {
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
            width,
            height,
            covered_test: counts.covered_test,
            covered_reference: counts.covered_reference,
            differing: counts.differing,
            interior: counts.interior,
            interior_differing: counts.interior_differing,
            marks,
        }
    }

    /// Interior pixels whose faces differ, as a fraction of interior pixels (0 if none).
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
}

impl Counts {
    fn add(self, other: Self) -> Self {
        Self {
            covered_test: self.covered_test + other.covered_test,
            covered_reference: self.covered_reference + other.covered_reference,
            differing: self.differing + other.differing,
            interior: self.interior + other.interior,
            interior_differing: self.interior_differing + other.interior_differing,
        }
    }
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
