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
    kib_field(&std::fs::read_to_string("/proc/self/status").ok()?, key)
}

/// The figure of the line starting with `key` in a `/proc/*/status` text (`VmHWM:  1234
/// kB`), in bytes.
fn kib_field(status: &str, key: &str) -> Option<usize> {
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

    /// The process's peak since the start, in bytes.
    #[must_use]
    pub fn peak_bytes(&self) -> Option<usize> {
        peak_resident_bytes()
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

    // The mark itself is the process's, shared by every test running beside these (and
    // reset by the lab's builds), so what it reads is tested in a process of its own: the
    // report test runs `bspaint report` and checks its peak against the tree's memory.

    #[test]
    fn status_figures_are_read_in_bytes() {
        let status = "Name:\tbspaint\nVmPeak:\t  900 kB\nVmHWM:\t   4096 kB\nVmRSS:\t 2048 kB\n";
        assert_eq!(kib_field(status, "VmHWM:"), Some(4096 * 1024));
        assert_eq!(kib_field(status, "VmRSS:"), Some(2048 * 1024));
        assert_eq!(kib_field(status, "VmSwap:"), None);
        assert_eq!(kib_field("VmHWM:\tlots kB\n", "VmHWM:"), None);
    }
}
