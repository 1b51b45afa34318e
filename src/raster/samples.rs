//! Where a pixel's samples sit, and how many there are: the patterns of the sample masks
//! that translucent compositing and opaque anti-aliasing use (see `composite.rs`,
//! `sample_rows.rs` and `masks.rs`), and the vector tests of a pixel's samples that their
//! row scan makes.
//!
//! Every pattern puts one sample in each row and each column of an `N` x `N` grid
//! ("n-rooks"), so that a nearly horizontal or nearly vertical edge sweeps through all
//! `N + 1` coverage levels as it crosses the pixel. Which permutation matters for the
//! other slopes. The 16- and 64-sample patterns step down the rows by a stride coprime to
//! `N` (7 and 27); 27 has about the smallest worst coverage error of the strides over
//! 1,500 random edges through a pixel: 0.065 of the pixel's area against the exact area,
//! where stride 7 at 16 samples has 0.18 (and its 1,500 edges' 99th percentile is 0.14
//! against 0.038). The 4-sample pattern is the rotated grid of graphics hardware (RGSS),
//! which no stride gives (0.30 at worst).

/// The positions of `N` samples in a pixel, as fractions of its side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Pattern<const N: usize> {
    /// The samples' `x` in the pixel, `0..1`.
    pub x: [f64; N],
    /// The samples' `y` in the pixel, `0..1`.
    pub y: [f64; N],
    /// `x` in `f32` (exactly: each is an odd multiple of `1 / 2N`), as the rows of samples
    /// compare them (`sample_rows.rs`).
    pub x32: [f32; N],
    /// `y` in `f32`, likewise.
    pub y32: [f32; N],
}

impl<const N: usize> Pattern<N> {
    /// The pattern whose `i`-th sample sits in column `columns[i]` and row `rows[i]` of
    /// the `N` x `N` grid, at the cell's centre.
    const fn from_cells(columns: [usize; N], rows: [usize; N]) -> Self {
        let mut pattern = Self {
            x: [0.0; N],
            y: [0.0; N],
            x32: [0.0; N],
            y32: [0.0; N],
        };
        let mut i = 0;
        while i < N {
            pattern.x[i] = (columns[i] as f64 + 0.5) / N as f64;
            pattern.y[i] = (rows[i] as f64 + 0.5) / N as f64;
            pattern.x32[i] = pattern.x[i] as f32;
            pattern.y32[i] = pattern.y[i] as f32;
            i += 1;
        }
        pattern
    }

    /// The `i`-th sample in column `(i + 3) mod N` and row `(i * stride + 3) mod N`:
    /// n-rooks for a stride coprime to `N`.
    const fn strided(stride: usize) -> Self {
        let mut columns = [0; N];
        let mut rows = [0; N];
        let mut i = 0;
        while i < N {
            columns[i] = (i + 3) % N;
            rows[i] = (i * stride + 3) % N;
            i += 1;
        }
        Self::from_cells(columns, rows)
    }
}

/// Four samples on the rotated grid: columns 1, 3, 0, 2 of rows 0 to 3.
pub(super) const FOUR: Pattern<4> = Pattern::from_cells([1, 3, 0, 2], [0, 1, 2, 3]);
/// Sixteen samples, stride 7: the pattern translucent compositing uses.
pub(super) const SIXTEEN: Pattern<16> = Pattern::strided(7);
/// Sixty-four samples, stride 27.
pub(super) const SIXTY_FOUR: Pattern<64> = Pattern::strided(27);

/// How the row scan tests a pixel's samples against its rows' intervals:
/// [`samples_within`] and [`sample_reach`], the same for every processor, or a build of
/// them for one processor's vector instructions. (The compiler does not make two
/// comparisons and one "move mask" of eight samples out of those loops, so the AVX2 build
/// says so itself.)
pub(super) trait SampleTest: Copy {
    /// As [`sample_reach`], with exactly its answer.
    fn reach<const N: usize>(
        self,
        offsets: &[f32; N],
        left: &[f32; N],
        right: &[f32; N],
    ) -> (f32, f32);
    /// As [`samples_within`], with exactly its answer.
    fn within<const N: usize>(
        self,
        x: f32,
        offsets: &[f32; N],
        left: &[f32; N],
        right: &[f32; N],
    ) -> u64;
}

/// The columns where a sample can lie within its row's interval `left[i]..right[i]`: the
/// least `left[i] - offsets[i]` and the greatest `right[i] - offsets[i]` over the rows
/// whose interval is not empty (`+inf` and `-inf` if none is).
#[inline(always)]
pub(super) fn sample_reach<const N: usize>(
    offsets: &[f32; N],
    left: &[f32; N],
    right: &[f32; N],
) -> (f32, f32) {
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for i in 0..N {
        if left[i] < right[i] {
            lo = lo.min(left[i] - offsets[i]);
            hi = hi.max(right[i] - offsets[i]);
        }
    }
    (lo, hi)
}

/// The samples of the pixel at column `x` that lie within their rows' intervals, as bits
/// `0..N`: those with `left[i] <= x + offsets[i] < right[i]` (see `sample_rows.rs`).
#[inline(always)]
pub(super) fn samples_within<const N: usize>(
    x: f32,
    offsets: &[f32; N],
    left: &[f32; N],
    right: &[f32; N],
) -> u64 {
    let mut bits = 0u64;
    for i in 0..N {
        let at = x + offsets[i];
        bits |= u64::from(left[i] <= at && at < right[i]) << i;
    }
    bits
}

/// [`samples_within`] and [`sample_reach`] as written, for any processor.
#[derive(Clone, Copy, Debug)]
pub(super) struct Portable;

impl SampleTest for Portable {
    #[inline(always)]
    fn reach<const N: usize>(
        self,
        offsets: &[f32; N],
        left: &[f32; N],
        right: &[f32; N],
    ) -> (f32, f32) {
        sample_reach(offsets, left, right)
    }

    #[inline(always)]
    fn within<const N: usize>(
        self,
        x: f32,
        offsets: &[f32; N],
        left: &[f32; N],
        right: &[f32; N],
    ) -> u64 {
        samples_within(x, offsets, left, right)
    }
}

/// The sample tests eight samples at a time in AVX2 ([`samples_within`]: one addition,
/// two comparisons and one move of the eight sign bits; [`sample_reach`] likewise). The same sums and comparisons as the portable loops (`f32`
/// additions and subtractions, ordered comparisons, false for NaN), so the same answers.
/// Only to be had where the processor has AVX2 ([`Avx2::new_unchecked`]).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub(super) struct Avx2(());

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// The AVX2 sample test.
    ///
    /// # Safety
    ///
    /// The processor must have AVX2.
    #[inline(always)]
    pub(super) unsafe fn new_unchecked() -> Self {
        Self(())
    }
}

#[cfg(target_arch = "x86_64")]
impl SampleTest for Avx2 {
    #[inline(always)]
    fn reach<const N: usize>(
        self,
        offsets: &[f32; N],
        left: &[f32; N],
        right: &[f32; N],
    ) -> (f32, f32) {
        // SAFETY: an `Avx2` exists only where the processor has AVX2.
        unsafe { sample_reach_avx2(offsets, left, right) }
    }

    #[inline(always)]
    fn within<const N: usize>(
        self,
        x: f32,
        offsets: &[f32; N],
        left: &[f32; N],
        right: &[f32; N],
    ) -> u64 {
        // SAFETY: an `Avx2` exists only where the processor has AVX2.
        unsafe { samples_within_avx2(x, offsets, left, right) }
    }
}

/// [`sample_reach`] in AVX2 for whole groups of eight samples, the least and greatest
/// found across the lanes at the end (the same values: a minimum is exact in any order,
/// and no value is NaN); fewer than eight go through the portable loop.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn sample_reach_avx2<const N: usize>(
    offsets: &[f32; N],
    left: &[f32; N],
    right: &[f32; N],
) -> (f32, f32) {
    use std::arch::x86_64::{
        _CMP_LT_OQ, _mm_cvtss_f32, _mm_max_ps, _mm_min_ps, _mm_movehl_ps, _mm_shuffle_ps,
        _mm256_blendv_ps, _mm256_castps256_ps128, _mm256_cmp_ps, _mm256_extractf128_ps,
        _mm256_loadu_ps, _mm256_max_ps, _mm256_min_ps, _mm256_set1_ps, _mm256_sub_ps,
    };
    if !N.is_multiple_of(8) {
        return sample_reach(offsets, left, right);
    }
    let (mut lo, mut hi) = (
        _mm256_set1_ps(f32::INFINITY),
        _mm256_set1_ps(f32::NEG_INFINITY),
    );
    let groups = offsets
        .as_chunks::<8>()
        .0
        .iter()
        .zip(left.as_chunks::<8>().0)
        .zip(right.as_chunks::<8>().0);
    for ((offsets, left), right) in groups {
        // SAFETY: each is eight `f32`s, and an unaligned load reads any of them.
        let (offsets, left, right) = unsafe {
            (
                _mm256_loadu_ps(offsets.as_ptr()),
                _mm256_loadu_ps(left.as_ptr()),
                _mm256_loadu_ps(right.as_ptr()),
            )
        };
        let open = _mm256_cmp_ps::<_CMP_LT_OQ>(left, right);
        lo = _mm256_min_ps(lo, _mm256_blendv_ps(lo, _mm256_sub_ps(left, offsets), open));
        hi = _mm256_max_ps(
            hi,
            _mm256_blendv_ps(hi, _mm256_sub_ps(right, offsets), open),
        );
    }
    let lo = _mm_min_ps(_mm256_castps256_ps128(lo), _mm256_extractf128_ps::<1>(lo));
    let lo = _mm_min_ps(lo, _mm_movehl_ps(lo, lo));
    let lo = _mm_min_ps(lo, _mm_shuffle_ps::<0b01>(lo, lo));
    let hi = _mm_max_ps(_mm256_castps256_ps128(hi), _mm256_extractf128_ps::<1>(hi));
    let hi = _mm_max_ps(hi, _mm_movehl_ps(hi, hi));
    let hi = _mm_max_ps(hi, _mm_shuffle_ps::<0b01>(hi, hi));
    (_mm_cvtss_f32(lo), _mm_cvtss_f32(hi))
}

/// [`samples_within`] in AVX2 for whole groups of eight samples: one addition, two
/// comparisons and one move of the eight sign bits (ordered comparisons, false for NaN,
/// as the portable ones); fewer than eight go through the portable loop.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn samples_within_avx2<const N: usize>(
    x: f32,
    offsets: &[f32; N],
    left: &[f32; N],
    right: &[f32; N],
) -> u64 {
    use std::arch::x86_64::{
        _CMP_GE_OQ, _CMP_LT_OQ, _mm256_add_ps, _mm256_and_ps, _mm256_cmp_ps, _mm256_loadu_ps,
        _mm256_movemask_ps, _mm256_set1_ps,
    };
    if !N.is_multiple_of(8) {
        return samples_within(x, offsets, left, right);
    }
    let column = _mm256_set1_ps(x);
    let mut bits = 0u64;
    let groups = offsets
        .as_chunks::<8>()
        .0
        .iter()
        .zip(left.as_chunks::<8>().0)
        .zip(right.as_chunks::<8>().0);
    for (group, ((offsets, left), right)) in groups.enumerate() {
        // SAFETY: each is eight `f32`s, and an unaligned load reads any of them.
        let (at, left, right) = unsafe {
            (
                _mm256_add_ps(column, _mm256_loadu_ps(offsets.as_ptr())),
                _mm256_loadu_ps(left.as_ptr()),
                _mm256_loadu_ps(right.as_ptr()),
            )
        };
        let within = _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_GE_OQ>(at, left),
            _mm256_cmp_ps::<_CMP_LT_OQ>(at, right),
        );
        bits |= u64::from(_mm256_movemask_ps(within) as u8) << (8 * group);
    }
    bits
}

/// The word one pixel's opaque sample mask is kept in, a bit per sample taken: `u8` for
/// 4 samples (the high bits unused), `u16` for 16, `u64` for 64.
pub(super) trait MaskWord: Copy + Default + PartialEq + Send + Sync {
    /// Samples per pixel.
    const SAMPLES: usize;
    /// Every sample taken.
    const ALL: Self;
    /// The word of the mask `bits` (at most [`SAMPLES`](Self::SAMPLES) bits).
    fn from_bits(bits: u64) -> Self;
    /// The mask as bits.
    fn bits(self) -> u64;
}

impl MaskWord for u8 {
    const SAMPLES: usize = 4;
    const ALL: Self = 0x0F;
    #[inline(always)]
    fn from_bits(bits: u64) -> Self {
        bits as u8
    }
    #[inline(always)]
    fn bits(self) -> u64 {
        u64::from(self)
    }
}

impl MaskWord for u16 {
    const SAMPLES: usize = 16;
    const ALL: Self = u16::MAX;
    #[inline(always)]
    fn from_bits(bits: u64) -> Self {
        bits as u16
    }
    #[inline(always)]
    fn bits(self) -> u64 {
        u64::from(self)
    }
}

impl MaskWord for u64 {
    const SAMPLES: usize = 64;
    const ALL: Self = u64::MAX;
    #[inline(always)]
    fn from_bits(bits: u64) -> Self {
        bits
    }
    #[inline(always)]
    fn bits(self) -> u64 {
        self
    }
}

/// How many samples a pixel's mask has when opaque pictures are anti-aliased by sample
/// masks (`--samples`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SampleCount {
    /// Four samples (the rotated grid): the cheapest, coverage in 5 levels.
    Four,
    /// Sixteen samples (the default): coverage in 17 levels.
    #[default]
    Sixteen,
    /// Sixty-four samples: coverage in 65 levels, masks four times the memory of 16.
    SixtyFour,
}

impl SampleCount {
    /// Every count, fewest first.
    pub const ALL: [SampleCount; 3] = [Self::Four, Self::Sixteen, Self::SixtyFour];

    /// The number of samples.
    #[must_use]
    pub fn samples(self) -> u32 {
        match self {
            Self::Four => 4,
            Self::Sixteen => 16,
            Self::SixtyFour => 64,
        }
    }

    /// The count of this many samples, if it is one.
    #[must_use]
    pub fn from_samples(samples: u32) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.samples() == samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The columns and rows a pattern's samples sit in, each sorted.
    fn cells<const N: usize>(pattern: &Pattern<N>) -> (Vec<usize>, Vec<usize>) {
        let sorted = |values: &[f64; N]| {
            let mut cells: Vec<usize> = values.iter().map(|v| (v * N as f64) as usize).collect();
            cells.sort_unstable();
            cells
        };
        (sorted(&pattern.x), sorted(&pattern.y))
    }

    fn assert_n_rooks<const N: usize>(pattern: &Pattern<N>) {
        let every: Vec<usize> = (0..N).collect();
        assert_eq!(cells(pattern), (every.clone(), every), "{N} samples");
    }

    #[test]
    fn a_patterns_f32_positions_are_its_positions_exactly() {
        fn exact<const N: usize>(pattern: &Pattern<N>) -> bool {
            (0..N).all(|i| {
                f64::from(pattern.x32[i]) == pattern.x[i]
                    && f64::from(pattern.y32[i]) == pattern.y[i]
            })
        }
        assert!(exact(&FOUR) && exact(&SIXTEEN) && exact(&SIXTY_FOUR));
    }

    #[test]
    fn every_pattern_has_one_sample_in_each_row_and_column() {
        assert_n_rooks(&FOUR);
        assert_n_rooks(&SIXTEEN);
        assert_n_rooks(&SIXTY_FOUR);
    }

    /// The largest difference, over many edges through the pixel, between the share of
    /// samples inside the edge and the exact area inside it.
    fn worst_coverage_error<const N: usize>(pattern: &Pattern<N>) -> f64 {
        let mut worst = 0.0f64;
        for step in 0..720 {
            let angle = f64::from(step) * std::f64::consts::TAU / 720.0;
            let (a, b) = (angle.cos(), angle.sin());
            for through in 1..16 {
                // The edge through (t, t) for t in (0, 1): a x + b y + c = 0.
                let t = f64::from(through) / 16.0;
                let c = -(a + b) * t;
                let inside = (0..N)
                    .filter(|&i| a * pattern.x[i] + b * pattern.y[i] + c > 0.0)
                    .count();
                let exact = exact_area(a, b, c);
                worst = worst.max((inside as f64 / N as f64 - exact).abs());
            }
        }
        worst
    }

    /// The area of the unit square where `a x + b y + c > 0`: the square clipped by the
    /// half-plane, by the shoelace formula.
    fn exact_area(a: f64, b: f64, c: f64) -> f64 {
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let value = |(x, y): (f64, f64)| a * x + b * y + c;
        let mut clipped: Vec<(f64, f64)> = Vec::new();
        for (i, &p) in square.iter().enumerate() {
            let q = square[(i + 1) % 4];
            let (vp, vq) = (value(p), value(q));
            if vp > 0.0 {
                clipped.push(p);
            }
            if (vp > 0.0) != (vq > 0.0) {
                let t = vp / (vp - vq);
                clipped.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
            }
        }
        let n = clipped.len();
        let twice: f64 = (0..n)
            .map(|i| {
                let (p, q) = (clipped[i], clipped[(i + 1) % n]);
                p.0 * q.1 - q.0 * p.1
            })
            .sum();
        twice.abs() / 2.0
    }

    #[test]
    fn the_exact_area_is_the_square_cut_by_the_line() {
        assert_eq!(exact_area(1.0, 0.0, -0.25), 0.75);
        assert_eq!(exact_area(-1.0, -1.0, 1.0), 0.5);
        assert_eq!(exact_area(0.0, 1.0, 1.0), 1.0);
        assert_eq!(exact_area(0.0, 1.0, -2.0), 0.0);
    }

    #[test]
    fn more_samples_follow_an_edge_more_closely() {
        let (four, sixteen, sixty_four) = (
            worst_coverage_error(&FOUR),
            worst_coverage_error(&SIXTEEN),
            worst_coverage_error(&SIXTY_FOUR),
        );
        assert!(
            sixty_four < sixteen && sixteen < four,
            "{four} {sixteen} {sixty_four}"
        );
        // Each pattern is within a few of its own quantisation steps of the exact area.
        assert!(
            four < 0.35 && sixteen < 0.2 && sixty_four < 0.08,
            "{four} {sixteen} {sixty_four}"
        );
    }

    #[test]
    fn sample_counts_round_trip() {
        for count in SampleCount::ALL {
            assert_eq!(SampleCount::from_samples(count.samples()), Some(count));
        }
        assert_eq!(SampleCount::from_samples(8), None);
    }
}
