//! Opaque anti-aliasing by per-pixel sample masks, front to back, at 4, 16 or 64 samples
//! a pixel (Carpenter's A-buffer masks, without its fragment lists: the painter's
//! front-to-back order makes them unnecessary).
//!
//! Each pixel keeps a mask of the samples taken so far and the sum of the colours they
//! were taken in. A fragment takes only those of its samples no nearer fragment took
//! (which samples a fragment covers, row of samples by row of samples, so that two
//! fragments sharing an edge split them exactly, is in `sample_rows.rs`); the resolve
//! averages the taken samples with the background on the free ones. A hidden surface can
//! therefore never show where a nearer edge crosses a pixel, at any count. The count sets
//! how finely coverage is quantised (`N + 1` levels), and what a frame costs: the masks'
//! memory (a byte, two or eight a pixel) and the sample tests of the pixels a fragment
//! reaches.
//!
//! A mask whose samples are all taken is a finished pixel, so the masks are also the
//! coverage the front-to-back walk asks whether a subtree is hidden (see
//! `Canvas::covered`).

use rayon::prelude::*;
use tiny_skia::Pixmap;

use super::backdrop::{BLOCK_ROWS, DrawnColumns};
use super::colour_sum::{ColourSum, Spread};
use super::composite::Compositor;
use super::project::ScreenVertex;
use super::samples::{FOUR, MaskWord, SIXTEEN, SIXTY_FOUR, SampleCount};

/// Every pixel's sample mask, in the word of its sample count.
#[derive(Clone, Debug)]
pub(super) enum MaskPlane {
    Four(Vec<u8>),
    Sixteen(Vec<u16>),
    SixtyFour(Vec<u64>),
}

/// Some rows of a [`MaskPlane`]: one band's, as it accumulates its fragments.
pub(super) enum MaskRows<'a> {
    Four(&'a mut [u8]),
    Sixteen(&'a mut [u16]),
    SixtyFour(&'a mut [u64]),
}

impl MaskPlane {
    /// A plane of `pixels` masks of `count` samples, none taken.
    pub fn new(count: SampleCount, pixels: usize) -> Self {
        match count {
            SampleCount::Four => Self::Four(vec![0; pixels]),
            SampleCount::Sixteen => Self::Sixteen(vec![0; pixels]),
            SampleCount::SixtyFour => Self::SixtyFour(vec![0; pixels]),
        }
    }

    /// The samples a mask of this plane has.
    pub fn count(&self) -> SampleCount {
        match self {
            Self::Four(_) => SampleCount::Four,
            Self::Sixteen(_) => SampleCount::Sixteen,
            Self::SixtyFour(_) => SampleCount::SixtyFour,
        }
    }

    /// Every mask cleared: nothing taken.
    pub fn clear(&mut self) {
        match self {
            Self::Four(masks) => masks.fill(0),
            Self::Sixteen(masks) => masks.fill(0),
            Self::SixtyFour(masks) => masks.fill(0),
        }
    }

    /// All the plane's rows, to be split between bands.
    pub fn rows(&mut self) -> MaskRows<'_> {
        match self {
            Self::Four(masks) => MaskRows::Four(masks),
            Self::Sixteen(masks) => MaskRows::Sixteen(masks),
            Self::SixtyFour(masks) => MaskRows::SixtyFour(masks),
        }
    }

    /// Writes each pixel's samples resolved over the background into the pixmap, in the
    /// columns `columns` gives for each block of rows, and clears the masks and the
    /// colour sums for the next picture. Every mask and sum outside those columns must
    /// be clear already (nothing drawn there), and the pixmap there is left as it is.
    pub fn resolve(
        &mut self,
        pixmap: &mut Pixmap,
        sums: &mut [ColourSum],
        background: [u8; 3],
        columns: &DrawnColumns,
    ) {
        match self {
            Self::Four(masks) => resolve_plane(pixmap, masks, sums, background, columns),
            Self::Sixteen(masks) => resolve_plane(pixmap, masks, sums, background, columns),
            Self::SixtyFour(masks) => resolve_plane(pixmap, masks, sums, background, columns),
        }
    }
}

/// [`MaskPlane::resolve`] for one word type, in parallel by blocks of rows, each row of a
/// block within the block's columns.
fn resolve_plane<W: MaskWord>(
    pixmap: &mut Pixmap,
    masks: &mut [W],
    sums: &mut [ColourSum],
    background: [u8; 3],
    columns: &DrawnColumns,
) {
    let width = pixmap.width() as usize;
    resolve_rows(pixmap, masks, sums, |block, bytes, masks, sums| {
        let range = columns.columns(block);
        let (start, end) = (range.start as usize, range.end as usize);
        for row in 0..masks.len() / width {
            let pixels = row * width + start..row * width + end;
            let bytes = &mut bytes[pixels.start * 4..pixels.end * 4];
            let (masks, sums) = (&mut masks[pixels.clone()], &mut sums[pixels]);
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("popcnt") {
                // SAFETY: the processor has POPCNT, checked just above.
                unsafe { resolve_run_popcnt(bytes, masks, sums, background) };
                continue;
            }
            resolve_run(bytes, masks, sums, background);
        }
    });
}

/// [`resolve_run`] compiled for POPCNT, which counts a mask's samples in one
/// instruction (the baseline x86-64 target has none): to be called only where the
/// processor has it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "popcnt")]
fn resolve_run_popcnt<W: MaskWord>(
    bytes: &mut [u8],
    masks: &mut [W],
    sums: &mut [ColourSum],
    background: [u8; 3],
) {
    resolve_run(bytes, masks, sums, background);
}

/// Resolves a run of pixels of a row (RGBA8 bytes, their masks and sums) and clears the
/// masks and sums. A pixel no fragment took a sample of (most of the frame, around a
/// single mesh) has nothing to clear: its sums are zero too, so it just takes the
/// background.
#[inline(always)]
fn resolve_run<W: MaskWord>(
    bytes: &mut [u8],
    masks: &mut [W],
    sums: &mut [ColourSum],
    background: [u8; 3],
) {
    const RUN: usize = 8;
    let [r, g, b] = background;
    let eight_backgrounds: [u8; 4 * RUN] = std::array::from_fn(|i| [r, g, b, 255][i % 4]);
    let (runs, rest) = masks.as_chunks_mut::<RUN>();
    let (byte_runs, rest_bytes) = bytes.as_chunks_mut::<{ 4 * RUN }>();
    let (sum_runs, rest_sums) = sums.as_chunks_mut::<RUN>();
    for ((pixels, run), run_sums) in byte_runs.iter_mut().zip(runs).zip(sum_runs) {
        // Eight pixels no fragment reached, as most around a mesh: one test, one store.
        if run.iter().all(|&m| m == W::default()) {
            *pixels = eight_backgrounds;
            continue;
        }
        resolve_each(pixels, run, run_sums, background);
    }
    resolve_each(rest_bytes, rest, rest_sums, background);
}

/// [`resolve_run`] pixel by pixel, then the masks and sums cleared at once. No pixel
/// needs a branch: one no fragment reached has a zero sum and every sample free, and
/// its mean is the background exactly (`(N x background + N / 2) / N`).
#[inline(always)]
fn resolve_each<W: MaskWord>(
    bytes: &mut [u8],
    masks: &mut [W],
    sums: &mut [ColourSum],
    background: [u8; 3],
) {
    let spread = Spread::new(background);
    for ((pixel, mask), sum) in bytes.chunks_exact_mut(4).zip(masks.iter()).zip(sums.iter()) {
        let [r, g, b] = resolve_mask(*mask, *sum, spread);
        pixel.copy_from_slice(&[r, g, b, 255]);
    }
    masks.fill(W::default());
    sums.fill(ColourSum::ZERO);
}

impl<'a> MaskRows<'a> {
    /// The first pixel of `pixels` (counted from its start) with a sample free.
    pub fn first_free(&self, pixels: std::ops::Range<usize>) -> Option<usize> {
        fn first<W: MaskWord>(masks: &[W]) -> Option<usize> {
            // Eight at a time, to find the run that holds it.
            let (runs, rest) = masks.as_chunks::<8>();
            let open = |m: &W| *m != W::ALL;
            match runs.iter().position(|run| run.iter().any(open)) {
                Some(run) => runs[run].iter().position(open).map(|i| run * 8 + i),
                None => rest.iter().position(open).map(|i| runs.len() * 8 + i),
            }
        }
        match self {
            Self::Four(masks) => first(&masks[pixels]),
            Self::Sixteen(masks) => first(&masks[pixels]),
            Self::SixtyFour(masks) => first(&masks[pixels]),
        }
    }

    /// The first `pixels` masks, and the rest.
    pub fn split_at(self, pixels: usize) -> (Self, Self) {
        match self {
            Self::Four(masks) => {
                let (mine, rest) = masks.split_at_mut(pixels);
                (Self::Four(mine), Self::Four(rest))
            }
            Self::Sixteen(masks) => {
                let (mine, rest) = masks.split_at_mut(pixels);
                (Self::Sixteen(mine), Self::Sixteen(rest))
            }
            Self::SixtyFour(masks) => {
                let (mine, rest) = masks.split_at_mut(pixels);
                (Self::SixtyFour(mine), Self::SixtyFour(rest))
            }
        }
    }

    /// Accumulates one opaque polygon into these rows, band rows `y0..y1` of a canvas
    /// `width` wide, adding its colour to `sums` once per sample it takes. Returns the
    /// pixels its bounding box touches (columns `x0..x1`, rows `y0..y1`), `None` if it
    /// misses the band.
    pub fn accumulate(
        &mut self,
        compositor: &mut Compositor,
        sums: &mut [ColourSum],
        band: (u32, u32, u32),
        polygon: (&[ScreenVertex], [u8; 3]),
    ) -> Option<(u32, u32, u32, u32)> {
        match self {
            Self::Four(masks) => compositor.accumulate((masks, sums), band, polygon, &FOUR),
            Self::Sixteen(masks) => compositor.accumulate((masks, sums), band, polygon, &SIXTEEN),
            Self::SixtyFour(masks) => {
                compositor.accumulate((masks, sums), band, polygon, &SIXTY_FOUR)
            }
        }
    }
}

/// The colour of a pixel accumulated by sample masks: the sums of its taken samples'
/// colours, and the background on the samples left free, averaged and rounded.
#[inline]
#[must_use]
fn resolve_mask<W: MaskWord>(taken: W, sums: ColourSum, background: Spread) -> [u8; 3] {
    let samples = W::SAMPLES as u32;
    sums.mean(samples - taken.bits().count_ones(), background, samples)
}

/// Runs `block` on every block of [`BLOCK_ROWS`] rows of the pixmap (opaque RGBA8, so
/// premultiplied bytes are plain colour bytes), with the block's number, accumulation
/// and colour sums, in parallel: the resolve of the masks here and of the canvas's
/// saturating coverage.
pub(super) fn resolve_rows<T: Send>(
    pixmap: &mut Pixmap,
    accumulation: &mut [T],
    colour: &mut [ColourSum],
    block: impl Fn(usize, &mut [u8], &mut [T], &mut [ColourSum]) + Sync,
) {
    let rows = BLOCK_ROWS as usize;
    let width = pixmap.width() as usize;
    pixmap
        .data_mut()
        .par_chunks_mut(width * 4 * rows)
        .zip(accumulation.par_chunks_mut(width * rows))
        .zip(colour.par_chunks_mut(width * rows))
        .enumerate()
        .for_each(|(i, ((bytes, accumulated), sums))| block(i, bytes, accumulated, sums));
}

/// Writes `colour_of(accumulation, colour sum)` to every pixel of a block and zeroes
/// both.
#[inline(always)]
pub(super) fn resolve_pixels<T: Copy + Default>(
    bytes: &mut [u8],
    accumulation: &mut [T],
    colour: &mut [ColourSum],
    colour_of: impl Fn(T, [u16; 3]) -> [u8; 3],
) {
    for ((pixel, taken), sum) in bytes.chunks_exact_mut(4).zip(accumulation).zip(colour) {
        pixel[..3].copy_from_slice(&colour_of(*taken, sum.channels()));
        pixel[3] = 255;
        *taken = T::default();
        *sum = ColourSum::ZERO;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mask_resolves_to_the_mean_of_its_samples_and_the_background_on_the_rest() {
        // Half the samples taken in black, on white: mid grey, at every count.
        let (none, white) = (ColourSum::ZERO, Spread::new([255; 3]));
        assert_eq!(resolve_mask(0b0011u8, none, white), [128; 3]);
        assert_eq!(resolve_mask(0x00FFu16, none, white), [128; 3]);
        assert_eq!(resolve_mask(u64::from(u32::MAX), none, white), [128; 3]);
        // All taken: the mean of the sums alone.
        let mut sums = ColourSum::ZERO;
        sums.add(Spread::new([10, 20, 255]), 64);
        assert_eq!(
            resolve_mask(u64::MAX, sums, Spread::new([0; 3])),
            [10, 20, 255]
        );
        assert_eq!(resolve_mask(0u8, none, Spread::new([1, 2, 3])), [1, 2, 3]);
    }

    #[test]
    fn rows_split_where_asked_and_a_plane_knows_its_count() {
        for count in SampleCount::ALL {
            let mut plane = MaskPlane::new(count, 10);
            assert_eq!(plane.count(), count);
            assert_eq!(plane.rows().first_free(0..10), Some(0));
            let (first, rest) = plane.rows().split_at(4);
            let length = |rows: &MaskRows<'_>| match rows {
                MaskRows::Four(m) => m.len(),
                MaskRows::Sixteen(m) => m.len(),
                MaskRows::SixtyFour(m) => m.len(),
            };
            assert_eq!((length(&first), length(&rest)), (4, 6));
            assert_eq!(rest.first_free(3..3), None, "an empty range is finished");
        }
    }
}
