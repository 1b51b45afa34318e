//! Face-id images: which face is visible at each pixel.

use tiny_skia::{Pixmap, PremultipliedColorU8};

use crate::geom::FaceId;

/// A face-id image: per pixel `0` for background, else face id + 1.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IdImage {
    width: u32,
    height: u32,
    pub(super) ids: Vec<u32>,
}

impl IdImage {
    /// An all-background image.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            ids: vec![0; width as usize * height as usize],
        }
    }

    /// Reads an id image back from a face-id pixmap ([`Shading::FaceId`](super::Shading)).
    #[must_use]
    pub fn from_pixmap(pixmap: &Pixmap) -> Self {
        let ids = pixmap
            .pixels()
            .iter()
            .map(|p| {
                let c = p.demultiply();
                super::face_at([c.red(), c.green(), c.blue()]).map_or(0, |f| f.0 + 1)
            })
            .collect();
        Self {
            width: pixmap.width(),
            height: pixmap.height(),
            ids,
        }
    }

    /// Width and height in pixels.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The raw values, row by row: 0 for background, else face id + 1.
    #[must_use]
    pub fn raw(&self) -> &[u32] {
        &self.ids
    }

    /// The face visible at a pixel, if any.
    #[must_use]
    pub fn face(&self, x: u32, y: u32) -> Option<FaceId> {
        let v = self.ids[y as usize * self.width as usize + x as usize];
        v.checked_sub(1).map(FaceId)
    }

    /// The image as a face-id pixmap (colour `id + 1`, black background).
    #[must_use]
    pub fn to_pixmap(&self) -> Pixmap {
        let colours = self.ids.iter().map(|&v| {
            v.checked_sub(1)
                .map_or([0; 3], |f| super::face_colour(FaceId(f)))
        });
        pixmap_from_colours(self.width, self.height, colours)
    }
}

/// An opaque pixmap of the given colours, row by row.
pub(super) fn pixmap_from_colours(
    width: u32,
    height: u32,
    colours: impl Iterator<Item = [u8; 3]>,
) -> Pixmap {
    let mut pixmap = Pixmap::new(width.max(1), height.max(1))
        .unwrap_or_else(|| Pixmap::new(1, 1).expect("a 1x1 pixmap"));
    for (pixel, [r, g, b]) in pixmap.pixels_mut().iter_mut().zip(colours) {
        if let Some(p) = PremultipliedColorU8::from_rgba(r, g, b, 255) {
            *pixel = p;
        }
    }
    pixmap
}
