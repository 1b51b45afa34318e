//! A pixel's running sum of colour shares, as anti-aliasing front to back keeps it: each
//! fragment adds its colour times its share of the pixel (samples taken, or coverage),
//! and the resolve divides. The three channels sit in 16-bit lanes of one word, so that
//! adding a share is one multiplication and one addition rather than three of each.

/// A colour spread over the lanes of a [`ColourSum`], to be multiplied by a share.
#[derive(Clone, Copy, Debug)]
pub(super) struct Spread(u64);

impl Spread {
    /// `colour`'s channels in lanes 0, 1 and 2.
    #[inline(always)]
    pub(super) fn new([r, g, b]: [u8; 3]) -> Self {
        Self(u64::from(r) | u64::from(g) << 16 | u64::from(b) << 32)
    }
}

/// Three channels of summed colour shares, 16 bits each. A lane cannot carry into the
/// next as long as the shares added to one pixel sum to at most 257 (then no channel
/// exceeds 257 x 255 = 65,535): 64 samples at most with masks, 255 with saturating
/// coverage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct ColourSum(u64);

impl ColourSum {
    /// Nothing added.
    pub(super) const ZERO: Self = Self(0);

    /// Adds `share` times the spread colour.
    #[inline(always)]
    pub(super) fn add(&mut self, colour: Spread, share: u16) {
        debug_assert!(
            self.channels()
                .iter()
                .zip(Self(colour.0).channels())
                .all(|(&sum, c)| u32::from(sum) + u32::from(c) * u32::from(share) <= 0xFFFF),
            "a colour sum's channel overflows"
        );
        self.0 += colour.0 * u64::from(share);
    }

    /// The mean colour of `samples` samples (a power of two) when these sums are those of
    /// the taken ones and the `free` others show `background`: each channel's
    /// `(sum + free x background + samples / 2) / samples`, all three lanes at once (a
    /// lane's quotient is at most 255, and what the shift brings down from the lane
    /// above lands above its low byte).
    #[inline(always)]
    pub(super) fn mean(self, free: u32, background: Spread, samples: u32) -> [u8; 3] {
        debug_assert!(samples.is_power_of_two() && free <= samples && samples <= 64);
        let half = Spread::new([1; 3]).0 * u64::from(samples / 2);
        let total = self.0 + background.0 * u64::from(free) + half;
        let means = total >> samples.trailing_zeros();
        [means as u8, (means >> 16) as u8, (means >> 32) as u8]
    }

    /// The channels' sums.
    #[inline(always)]
    pub(super) fn channels(self) -> [u16; 3] {
        [self.0 as u16, (self.0 >> 16) as u16, (self.0 >> 32) as u16]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_add_up_channel_by_channel() {
        let mut sum = ColourSum::ZERO;
        // 64 samples of white, the most masks take: every lane at its 16,320, no carry.
        sum.add(Spread::new([255, 255, 255]), 64);
        assert_eq!(sum.channels(), [16_320; 3]);
        let mut sum = ColourSum::ZERO;
        sum.add(Spread::new([10, 0, 255]), 200);
        sum.add(Spread::new([255, 7, 1]), 55);
        assert_eq!(sum.channels(), [2000 + 14_025, 385, 51_000 + 55]);
        // Saturating coverage: 255 shares of white reach 65,025 and stay in their lanes.
        let mut sum = ColourSum::ZERO;
        for _ in 0..5 {
            sum.add(Spread::new([255, 255, 255]), 51);
        }
        assert_eq!(sum.channels(), [65_025; 3]);
    }

    #[test]
    fn the_mean_is_each_channels_rounded_quotient() {
        let colours = [[0, 0, 0], [255, 255, 255], [1, 128, 254], [37, 200, 9]];
        for samples in [4u32, 16, 64] {
            for taken in 0..=samples {
                for (i, &colour) in colours.iter().enumerate() {
                    let background = colours[(i + 1) % colours.len()];
                    let mut sum = ColourSum::ZERO;
                    sum.add(Spread::new(colour), taken as u16);
                    let free = samples - taken;
                    let want: [u8; 3] = std::array::from_fn(|c| {
                        let total = u32::from(colour[c]) * taken + u32::from(background[c]) * free;
                        ((total + samples / 2) / samples) as u8
                    });
                    assert_eq!(sum.mean(free, Spread::new(background), samples), want);
                }
            }
        }
    }

    #[test]
    fn a_pixel_nothing_reached_resolves_to_the_background_exactly() {
        // What lets the masks' resolve treat such a pixel as any other (no branch).
        for samples in [4u32, 16, 64] {
            for value in 0..=255u8 {
                let background = [value, 255 - value, value / 3];
                let mean = ColourSum::ZERO.mean(samples, Spread::new(background), samples);
                assert_eq!(mean, background, "{samples} samples");
            }
        }
    }
}
