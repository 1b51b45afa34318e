//! The process's peak memory, for build reports: Linux's high-water mark of resident
//! memory (`VmHWM`), which can be reset, so that each build's peak is its own.
//!
//! Elsewhere there is no such figure, and reports leave it out. The mark is process-wide:
//! work on other threads at the same time counts too.

/// Resets the high-water mark of resident memory to the memory resident now (Linux:
/// `5` written to `/proc/self/clear_refs`). False where that cannot be done.
pub fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// The most memory resident at once since the process started or [`reset_peak`] last
/// succeeded, in bytes (Linux: `VmHWM` in `/proc/self/status`); `None` where unknown.
#[must_use]
pub fn peak_resident_bytes() -> Option<usize> {
    status_bytes("VmHWM:")
}

/// The memory resident now, in bytes (Linux: `VmRSS`); `None` where unknown.
#[must_use]
pub fn resident_bytes() -> Option<usize> {
    status_bytes("VmRSS:")
}

/// A `/proc/self/status` figure given in kB, in bytes.
fn status_bytes(key: &str) -> Option<usize> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(key))?;
    let kib: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// What one piece of work needs at its peak beyond the memory resident when it began:
/// start one before the work, read it after.
#[derive(Clone, Copy, Debug)]
pub struct PeakMeter {
    resident_at_start: usize,
}

impl PeakMeter {
    /// Resets the high-water mark and notes what is resident; `None` where the system
    /// does not tell.
    #[must_use]
    pub fn start() -> Option<Self> {
        if !reset_peak() {
            return None;
        }
        Some(Self {
            resident_at_start: resident_bytes()?,
        })
    }

    /// The peak since the start, beyond what was resident then, in bytes.
    #[must_use]
    pub fn growth_bytes(&self) -> Option<usize> {
        Some(peak_resident_bytes()?.saturating_sub(self.resident_at_start))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One test, not several: the mark is the process's, and tests run side by side, so
    /// a second test's reset would cut this one's peak short. Other tests' allocations can
    /// only raise a peak, so the bounds below allow for them.
    #[test]
    fn a_meter_sees_a_large_allocation_and_a_reset_lowers_the_mark() {
        let Some(meter) = PeakMeter::start() else {
            return; // Not Linux, or no /proc: nothing to measure.
        };
        let block = vec![1u8; 64 << 20];
        std::hint::black_box(&block);
        let during = peak_resident_bytes().expect("VmHWM beside clear_refs");
        drop(block);
        let growth = meter.growth_bytes().expect("VmHWM");
        assert!(growth >= 60 << 20, "grew by {growth}");
        assert!(reset_peak());
        let after = peak_resident_bytes().expect("VmHWM");
        let resident = resident_bytes().expect("VmRSS");
        assert!(after < during, "reset left {after} (was {during})");
        assert!(
            after <= resident + (16 << 20),
            "{after} against {resident} resident"
        );
    }
}
