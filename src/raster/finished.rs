//! What a band of a front-to-back picture remembers of its finished pixels between the
//! walk's questions, so that asking about large rectangles stays cheap: 8x8 tiles found
//! finished, as bits, and the pixel the last question found open.
//!
//! "Finished" is the canvas's to say (a pixel fully covered, or with every sample taken:
//! nothing drawn later can change it); here it is asked through a function giving the
//! first open pixel of an area.

/// The side of the tiles remembered as finished, in pixels.
const TILE: u32 = 8;

/// How many tiles cover `pixels` pixels.
fn tiles(pixels: u32) -> usize {
    pixels.div_ceil(TILE) as usize
}

/// A band's finished tiles and its last open pixel, in band coordinates.
#[derive(Clone, Debug, Default)]
pub(super) struct FinishedTiles {
    /// A bit per tile, set once a question found every pixel of it finished: nothing can
    /// change there for the rest of the picture. Row by row of tiles, each row in
    /// `words_per_row` words.
    words: Vec<u64>,
    words_per_row: usize,
    /// The band's size in pixels.
    width: u32,
    rows: u32,
    /// A pixel a question last found open.
    witness: Option<(u32, u32)>,
}

impl FinishedTiles {
    /// Starts a picture of a band `width` pixels wide and `rows` high: nothing finished.
    pub(super) fn begin(&mut self, width: u32, rows: u32) {
        (self.width, self.rows) = (width, rows);
        self.words_per_row = tiles(width).div_ceil(64);
        self.words.clear();
        self.words.resize(self.words_per_row * tiles(rows), 0);
        self.witness = None;
    }

    /// Whether every pixel of columns `x0..x1`, rows `y0..y1` (within the band) is
    /// finished, where `first_open(area)` gives the first pixel of an area that is not.
    /// Tiles found finished are remembered; the last open pixel found is tried first (a
    /// subtree's box is within its parent's, the walk's next polygon near its last).
    pub(super) fn covered(
        &mut self,
        (x0, y0, x1, y1): (u32, u32, u32, u32),
        first_open: impl Fn((u32, u32, u32, u32)) -> Option<(u32, u32)>,
    ) -> bool {
        if x0 >= x1 || y0 >= y1 {
            return true;
        }
        if let Some((x, y)) = self.witness
            && (x0..x1).contains(&x)
            && (y0..y1).contains(&y)
            && first_open((x, y, x + 1, y + 1)).is_some()
        {
            return false;
        }
        let (tx0, tx1) = (x0 / TILE, x1.div_ceil(TILE));
        let words = (tx0 / 64) as usize..((tx1 - 1) / 64) as usize + 1;
        // The tiles of each word the rectangle reaches: all of them but in the first
        // and the last word (most rectangles lie within one).
        let (first_word, last_word) = (words.start, words.end - 1);
        let first_tiles = u64::MAX << (tx0 % 64);
        let last_tiles = bit_range(0, tx1 - last_word as u32 * 64);
        for ty in y0 / TILE..y1.div_ceil(TILE) {
            let row = ty as usize * self.words_per_row;
            for word in words.clone() {
                let mut reached = u64::MAX;
                if word == first_word {
                    reached &= first_tiles;
                }
                if word == last_word {
                    reached &= last_tiles;
                }
                // Those not known finished.
                let mut open = reached & !self.words[row + word];
                while open != 0 {
                    let tx = word as u32 * 64 + open.trailing_zeros();
                    open &= open - 1;
                    // The tile's part of the band, and of it the part the rectangle holds.
                    let tile_area = (
                        tx * TILE,
                        ty * TILE,
                        ((tx + 1) * TILE).min(self.width),
                        ((ty + 1) * TILE).min(self.rows),
                    );
                    let (ax, ay) = (tile_area.0.max(x0), tile_area.1.max(y0));
                    let (bx, by) = (tile_area.2.min(x1), tile_area.3.min(y1));
                    if let Some(pixel) = first_open((ax, ay, bx, by)) {
                        self.witness = Some(pixel);
                        return false;
                    }
                    if (ax, ay, bx, by) == tile_area {
                        // All of the tile was looked at: remember it finished.
                        self.words[row + word] |= 1 << (tx % 64);
                    }
                }
            }
        }
        true
    }
}

/// The bits `from..to` of a word (`from < to <= 64`).
fn bit_range(from: u32, to: u32) -> u64 {
    let below_to = if to == 64 { u64::MAX } else { (1 << to) - 1 };
    below_to & !((1 << from) - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bit_ranges_cover_what_they_say() {
        assert_eq!(bit_range(0, 64), u64::MAX);
        assert_eq!(bit_range(3, 5), 0b11000);
        assert_eq!(bit_range(63, 64), 1 << 63);
    }

    #[test]
    fn remembered_tiles_and_the_open_pixel_answer_as_the_pixels_do() {
        // A band 600 pixels wide (75 tiles a row, two words) with an open pixel that
        // moves: a tile remembered finished must stay so, and an open pixel be found.
        let mut tiles = FinishedTiles::default();
        tiles.begin(600, 20);
        let open_at = std::cell::Cell::new((590u32, 3u32));
        let first_open = |(x0, y0, x1, y1): (u32, u32, u32, u32)| {
            let (x, y) = open_at.get();
            ((x0..x1).contains(&x) && (y0..y1).contains(&y)).then_some((x, y))
        };
        assert!(!tiles.covered((0, 0, 600, 20), first_open));
        assert_eq!(tiles.witness, Some((590, 3)));
        assert!(tiles.covered((0, 0, 580, 20), first_open));
        // The first question looked at tiles 0 to 72 of the first row of tiles whole
        // before it met the open pixel in tile 73 (584..592): they are remembered, across
        // both words, and tile 73 is not.
        assert_eq!(tiles.words[0], u64::MAX);
        assert_eq!(tiles.words[1] & 0x3ff, 0x1ff);
        // Another pixel opens inside a remembered tile (which cannot happen in a real
        // picture): the tile is not looked at again.
        open_at.set((5, 5));
        assert!(
            tiles.covered((0, 0, 8, 8), first_open),
            "remembered finished"
        );
        assert!(tiles.covered((0, 0, 600, 20), |_| None), "all finished");
        assert!(
            tiles.covered((3, 3, 3, 9), first_open),
            "an empty rectangle"
        );
    }
}
