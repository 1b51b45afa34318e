//! Where the bands of a front-to-back picture begin, so that their walks take as long
//! as each other.
//!
//! A front-to-back frame is drawn by one walk per band of rows, the bands in parallel
//! (see `CullingSink`), and a frame takes as long as its slowest thread. Bands of equal
//! rows rarely cost the same: from the air over `city:24`, four of them took 0, 16, 11
//! and 3 ms, so one thread walked 16 ms and the other 14. Sort-first renderers balance
//! such screen regions by the cost measured in the last frame (Mueller 1995; Samanta et
//! al. 2000), which is what this does: as many bands as there are threads, their
//! boundaries moved to where the last frame's walk time, taken as spread evenly over
//! each band's rows, splits evenly, halfway from where they were (the time is not spread
//! evenly, and a full step would swing to and fro about the balance).
//!
//! It changes no pixel: the front-to-back pictures do not depend on where their bands
//! begin (hard-edged fills are found in the whole picture, sample masks in picture
//! coordinates; tested in `canvas.rs`).

use std::time::Duration;

/// The last front-to-back frame's bands, with how long each one's walk took.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct BandBalance {
    last: Vec<((u32, u32), Duration)>,
}

impl BandBalance {
    /// Remembers the bands of a frame and how long each one's walk took.
    pub(super) fn record(
        &mut self,
        rows: impl IntoIterator<Item = (u32, u32)>,
        times: &[Duration],
    ) {
        self.last.clear();
        self.last
            .extend(rows.into_iter().zip(times.iter().copied()));
    }

    /// The rows of `count` bands of a picture `height` rows high for the next frame:
    /// even ones if the last frame's bands were not of this picture or took no time.
    pub(super) fn rows(&self, height: u32, count: u32) -> Vec<(u32, u32)> {
        let count = count.clamp(1, height.max(1));
        let total: f64 = self.last.iter().map(|(_, time)| time.as_secs_f64()).sum();
        let whole = self.last.first().map(|&((y0, _), _)| y0) == Some(0)
            && self.last.last().map(|&((_, y1), _)| y1) == Some(height);
        if !(total > 0.0 && whole) {
            return even_rows(height, count);
        }
        // Halfway from the last boundary where there was one (the same count of bands).
        let same_count = self.last.len() == count as usize;
        let mut boundaries = Vec::with_capacity(count as usize + 1);
        boundaries.push(0);
        for k in 1..count {
            let balanced = self.row_at(total * f64::from(k) / f64::from(count));
            let target = if same_count {
                (balanced + f64::from(self.last[k as usize - 1].0.1)) / 2.0
            } else {
                balanced
            };
            // At least a row per band, in order.
            let previous = boundaries[k as usize - 1];
            let row = (target.round() as u32).clamp(previous + 1, height - (count - k));
            boundaries.push(row);
        }
        boundaries.push(height);
        boundaries.windows(2).map(|w| (w[0], w[1])).collect()
    }

    /// The row by which the last frame's walks had spent `time`, each band's time spread
    /// evenly over its rows.
    fn row_at(&self, time: f64) -> f64 {
        let mut spent = 0.0;
        for &((y0, y1), band_time) in &self.last {
            let band_time = band_time.as_secs_f64();
            if band_time > 0.0 && spent + band_time >= time {
                return f64::from(y0) + (time - spent) / band_time * f64::from(y1 - y0);
            }
            spent += band_time;
        }
        self.last.last().map_or(0.0, |&((_, y1), _)| f64::from(y1))
    }
}

/// `count` bands of a picture `height` rows high, as even as whole rows make them (at
/// least one, at most one per row).
pub(super) fn even_rows(height: u32, count: u32) -> Vec<(u32, u32)> {
    let count = count.clamp(1, height.max(1));
    (0..count)
        .map(|i| (height * i / count, height * (i + 1) / count))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(ms: u64) -> Duration {
        Duration::from_millis(ms)
    }

    #[test]
    fn bands_move_halfway_to_where_the_last_frames_time_splits_evenly() {
        let mut balance = BandBalance::default();
        // No frame yet: even bands.
        assert_eq!(balance.rows(720, 2), vec![(0, 360), (360, 720)]);
        // The top band took three times the bottom one's: the even split of the time,
        // spread evenly over each band's rows, lies at row 240; halfway there from 360.
        balance.record([(0, 360), (360, 720)], &[ms(30), ms(10)]);
        assert_eq!(balance.rows(720, 2), vec![(0, 300), (300, 720)]);
        // Balanced: the bands stay.
        balance.record([(0, 300), (300, 720)], &[ms(10), ms(10)]);
        assert_eq!(balance.rows(720, 2), vec![(0, 300), (300, 720)]);
        // Four bands from two: straight to the split of the time, no halfway.
        balance.record([(0, 400), (400, 720)], &[ms(20), ms(20)]);
        assert_eq!(
            balance.rows(720, 4),
            vec![(0, 200), (200, 400), (400, 560), (560, 720)]
        );
    }

    #[test]
    fn bands_keep_a_row_each_and_fall_back_to_even_ones() {
        let mut balance = BandBalance::default();
        // All the time in the first row: every band keeps at least one row.
        balance.record([(0, 1), (1, 10)], &[ms(50), ms(0)]);
        let rows = balance.rows(10, 4);
        assert_eq!(rows.len(), 4);
        assert!(rows.windows(2).all(|w| w[0].1 == w[1].0 && w[0].0 < w[0].1));
        assert_eq!((rows[0].0, rows[3].1), (0, 10));
        // No time spent, or bands of another picture: even bands.
        balance.record([(0, 5), (5, 10)], &[ms(0), ms(0)]);
        assert_eq!(balance.rows(10, 2), even_rows(10, 2));
        balance.record([(0, 5), (5, 10)], &[ms(3), ms(1)]);
        assert_eq!(balance.rows(12, 2), even_rows(12, 2));
        // More bands than rows: one row each.
        assert_eq!(even_rows(3, 8), vec![(0, 1), (1, 2), (2, 3)]);
    }
}
