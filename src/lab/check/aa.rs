//! How far an anti-aliased picture is from the supersampled truth, on the pixels where it
//! matters: the edge pixels (whose samples show more than one face).

use tiny_skia::Pixmap;

/// The error of a picture against a supersampled reference on its edge pixels, in 1/255
/// steps (the largest channel difference per pixel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AaError {
    /// Edge pixels compared.
    pub edge_pixels: usize,
    /// The mean error over them.
    pub mean: f64,
    /// The 99th percentile.
    pub p99: u8,
    /// The largest.
    pub max: u8,
}

/// The error of `picture` against `reference` (same size) on the pixels `edges` marks.
///
/// # Panics
/// If the pictures differ in size or `edges` does not have a flag per pixel.
#[must_use]
pub fn aa_error(picture: &Pixmap, reference: &Pixmap, edges: &[bool]) -> AaError {
    assert_eq!(
        (picture.width(), picture.height()),
        (reference.width(), reference.height())
    );
    assert_eq!(edges.len(), picture.data().len() / 4);
    let mut errors: Vec<u8> = picture
        .data()
        .chunks_exact(4)
        .zip(reference.data().chunks_exact(4))
        .zip(edges)
        .filter(|(_, edge)| **edge)
        .map(|((p, r), _)| (0..3).map(|c| p[c].abs_diff(r[c])).max().unwrap_or(0))
        .collect();
    errors.sort_unstable();
    let n = errors.len();
    AaError {
        edge_pixels: n,
        mean: errors.iter().map(|&e| f64::from(e)).sum::<f64>() / n.max(1) as f64,
        p99: errors
            .get((n * 99 / 100).min(n.saturating_sub(1)))
            .copied()
            .unwrap_or(0),
        max: errors.last().copied().unwrap_or(0),
    }
}
