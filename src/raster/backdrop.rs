//! Where a picture of sample masks was drawn, so that its resolve writes only there.
//!
//! A resolve of sample masks writes every pixel of the picture: the mean of a pixel's
//! samples where a fragment took one, the background everywhere else. Around a single
//! mesh most of the frame is background, and writing it again every frame was about a
//! tenth of the bunny's frame with anti-aliasing (1280x720). So each band notes the
//! columns its fragments reach in each block of rows ([`DrawnColumns`]), and the canvas
//! remembers, with its pixmap, where the last resolve left anything but the background
//! ([`KnownPixmap`]). The next resolve writes only the columns drawn in either picture:
//! outside them the pixmap already holds the background and the masks are empty.

use tiny_skia::Pixmap;

/// The rows of a block: the resolve's unit of work, and of what [`DrawnColumns`] notes.
pub(super) const BLOCK_ROWS: u32 = 16;

/// Per block of [`BLOCK_ROWS`] rows of a picture, the columns `start..end` that hold
/// every pixel drawn in those rows (empty where nothing was: `start >= end`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(super) struct DrawnColumns {
    blocks: Vec<(u32, u32)>,
}

/// A block in which nothing was drawn: the identity of [`DrawnColumns::join`].
const NOTHING: (u32, u32) = (u32::MAX, 0);

impl DrawnColumns {
    /// Nothing drawn in a picture `height` rows high.
    pub(super) fn reset(&mut self, height: u32) {
        self.blocks.clear();
        self.blocks
            .resize(height.div_ceil(BLOCK_ROWS) as usize, NOTHING);
    }

    /// Every column `0..width` of every block of a picture `height` rows high.
    pub(super) fn everywhere(width: u32, height: u32) -> Self {
        Self {
            blocks: vec![(0, width); height.div_ceil(BLOCK_ROWS) as usize],
        }
    }

    /// Notes that pixels were drawn within columns `x0..x1` of rows `y0..y1`.
    pub(super) fn note(&mut self, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) {
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        let blocks = (y0 / BLOCK_ROWS) as usize..=((y1 - 1) / BLOCK_ROWS) as usize;
        for block in self.blocks.get_mut(blocks).into_iter().flatten() {
            *block = (block.0.min(x0), block.1.max(x1));
        }
    }

    /// Each block's columns widened to hold `other`'s too (pictures of the same height).
    pub(super) fn join(&mut self, other: &Self) {
        debug_assert_eq!(self.blocks.len(), other.blocks.len());
        for (mine, &theirs) in self.blocks.iter_mut().zip(&other.blocks) {
            *mine = (mine.0.min(theirs.0), mine.1.max(theirs.1));
        }
    }

    /// The columns of block `block`, empty where nothing was drawn.
    pub(super) fn columns(&self, block: usize) -> std::ops::Range<u32> {
        let (start, end) = self.blocks.get(block).copied().unwrap_or(NOTHING);
        if start < end { start..end } else { 0..0 }
    }

    fn blocks(&self) -> usize {
        self.blocks.len()
    }
}

/// What the last resolve of sample masks left in a pixmap: the background everywhere
/// outside `drawn`.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Backdrop {
    background: [u8; 3],
    drawn: DrawnColumns,
}

/// A canvas's pixmap, and, while nothing else has written it since the last resolve of
/// sample masks, where that resolve left anything but the background. Every other way
/// of writing the pixmap ([`pixmap_mut`](Self::pixmap_mut)) forgets it.
#[derive(Clone, Debug)]
pub(super) struct KnownPixmap {
    pixmap: Pixmap,
    backdrop: Option<Backdrop>,
}

impl KnownPixmap {
    /// A pixmap of which nothing is known.
    pub(super) fn new(pixmap: Pixmap) -> Self {
        Self {
            pixmap,
            backdrop: None,
        }
    }

    /// The pixmap.
    pub(super) fn pixmap(&self) -> &Pixmap {
        &self.pixmap
    }

    /// The pixmap, to be written: what was known of it is forgotten.
    pub(super) fn pixmap_mut(&mut self) -> &mut Pixmap {
        self.backdrop = None;
        &mut self.pixmap
    }

    /// The pixmap, by value.
    pub(super) fn into_pixmap(self) -> Pixmap {
        self.pixmap
    }

    /// Resolves a picture of sample masks drawn within `drawn` over `background`:
    /// `resolve` is handed the pixmap and the columns of each block it must write (those
    /// drawn now, and those the last resolve left other than this background), and
    /// must leave every pixel outside `drawn` the background. Then that is what is
    /// known of the pixmap.
    pub(super) fn resolve_within(
        &mut self,
        drawn: DrawnColumns,
        background: [u8; 3],
        resolve: impl FnOnce(&mut Pixmap, &DrawnColumns),
    ) {
        let (width, height) = (self.pixmap.width(), self.pixmap.height());
        let mut columns = match self.backdrop.take() {
            Some(last)
                if last.background == background && last.drawn.blocks() == drawn.blocks() =>
            {
                last.drawn
            }
            _ => DrawnColumns::everywhere(width, height),
        };
        columns.join(&drawn);
        resolve(&mut self.pixmap, &columns);
        self.backdrop = Some(Backdrop { background, drawn });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawn_columns_hold_every_noted_pixel_block_by_block() {
        let mut drawn = DrawnColumns::default();
        drawn.reset(40);
        // Rows 10..20 reach blocks 0 and 1; rows 33..34 block 2 alone.
        drawn.note((5, 9), (10, 20));
        drawn.note((2, 4), (33, 34));
        drawn.note((7, 30), (17, 18));
        // Nothing drawn: no block widens.
        drawn.note((8, 8), (0, 40));
        drawn.note((0, 40), (12, 12));
        assert_eq!(drawn.columns(0), 5..9);
        assert_eq!(drawn.columns(1), 5..30);
        assert_eq!(drawn.columns(2), 2..4);
        // Beyond the picture: nothing.
        assert_eq!(drawn.columns(3), 0..0);
        let mut other = DrawnColumns::default();
        other.reset(40);
        other.note((1, 3), (0, 1));
        drawn.join(&other);
        assert_eq!(drawn.columns(0), 1..9);
        assert_eq!(drawn.columns(2), 2..4);
        assert_eq!(DrawnColumns::everywhere(12, 40).columns(2), 0..12);
    }

    #[test]
    fn a_resolve_writes_what_is_drawn_and_what_the_last_one_left() {
        let pixmap = Pixmap::new(20, 20).expect("a pixmap");
        let mut known = KnownPixmap::new(pixmap);
        let drawn = |x0, x1| {
            let mut drawn = DrawnColumns::default();
            drawn.reset(20);
            drawn.note((x0, x1), (0, 20));
            drawn
        };
        let mut asked = Vec::new();
        let mut resolve = |background, columns: DrawnColumns, known: &mut KnownPixmap| {
            known.resolve_within(columns, background, |_, columns| {
                asked.push(columns.columns(0));
            });
        };
        // Nothing known of a new pixmap: every column.
        resolve([0; 3], drawn(3, 5), &mut known);
        // Then what was drawn last and now.
        resolve([0; 3], drawn(8, 9), &mut known);
        resolve([0; 3], drawn(8, 9), &mut known);
        // Another background, or the pixmap written otherwise: every column again.
        resolve([1; 3], drawn(8, 9), &mut known);
        known.pixmap_mut();
        resolve([1; 3], drawn(8, 9), &mut known);
        assert_eq!(asked, vec![0..20, 3..9, 8..9, 0..20, 0..20]);
    }
}
