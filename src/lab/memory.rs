//! The process's peak memory, for build reports: Linux's high-water mark of resident
//! memory (`VmHWM`), which can be reset, so that each build's peak is its own.
//!
//! Elsewhere there is no such figure, and reports leave it out.

/// Resets the high-water mark of resident memory to the memory resident now (Linux:
/// `5` written to `/proc/self/clear_refs`). False where that cannot be done.
pub fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// The most memory resident at once since the process started or [`reset_peak`] last
/// succeeded, in bytes (Linux: `VmHWM` in `/proc/self/status`); `None` where unknown.
#[must_use]
pub fn peak_resident_bytes() -> Option<usize> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peak_grows_with_a_large_allocation_and_resets() {
        if !reset_peak() {
            return; // Not Linux, or no /proc: nothing to measure.
        }
        let before = peak_resident_bytes().expect("VmHWM beside clear_refs");
        let block = vec![1u8; 64 << 20];
        std::hint::black_box(&block);
        let during = peak_resident_bytes().expect("VmHWM");
        assert!(during >= before + (60 << 20), "{before} then {during}");
        drop(block);
        assert!(reset_peak());
        let after = peak_resident_bytes().expect("VmHWM");
        assert!(after < during, "reset left {after} (was {during})");
    }
}
