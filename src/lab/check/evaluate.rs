//! The one evaluation path: a method's pictures of a set of views against a reference's,
//! with the per-view and the worst figures.
//!
//! `compare`, `chart`, `stability`, the experiments, the fuzz oracle and the viewer's diff
//! mode all check pictures through [`evaluate`].

use std::time::{Duration, Instant};

use super::comparison::Comparison;
use super::reference::{Reference, Truth, TruthPicture};
use crate::camera::Camera;
use crate::lab::method::{Method, Renderer};
use crate::raster::PaintOptions;
use crate::scene::Scene;

/// Whether and how the method's frames are timed while it is checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// Frames timed per view (the median is kept); 0 times nothing.
    pub frames: usize,
    /// How the timed frames are drawn.
    pub options: PaintOptions,
}

impl Timing {
    /// Nothing timed beyond drawing the face-id image.
    pub const NONE: Timing = Timing {
        frames: 0,
        options: PaintOptions::HARD_EDGES,
    };

    /// `frames` timed frames per view, flat shading without anti-aliasing: what the
    /// charts and the stability table compare methods by.
    #[must_use]
    pub fn frames(frames: usize) -> Self {
        Self {
            frames,
            options: PaintOptions::HARD_EDGES,
        }
    }
}

/// One view checked.
#[derive(Clone, Debug)]
pub struct ViewCheck {
    /// The camera.
    pub camera: Camera,
    /// The method's face-id image against the reference's.
    pub comparison: Comparison,
    /// How long the method took to draw its face-id image.
    pub method_time: Duration,
    /// How long the reference took to draw its picture.
    pub reference_time: Duration,
    /// The median of the timed frames, if any were timed.
    pub frame_time: Option<Duration>,
}

/// A method checked over a set of views.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// The method checked.
    pub method: Method,
    /// What it was checked against.
    pub reference: Reference,
    /// Each view, in the order of the reference's pictures.
    pub views: Vec<ViewCheck>,
}

impl Evaluation {
    /// The worst view: the highest interior mismatch, then the highest total mismatch
    /// (the last of equals).
    #[must_use]
    pub fn worst(&self) -> Option<&ViewCheck> {
        self.worst_index().map(|i| &self.views[i])
    }

    /// Where in [`views`](Self::views) the [`worst`](Self::worst) view is.
    #[must_use]
    pub fn worst_index(&self) -> Option<usize> {
        let key = |v: &ViewCheck| {
            (
                v.comparison.interior_mismatch(),
                v.comparison.total_mismatch(),
            )
        };
        (0..self.views.len()).max_by(|&a, &b| {
            key(&self.views[a])
                .partial_cmp(&key(&self.views[b]))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
    }

    /// The highest interior mismatch of any view (0 for none).
    #[must_use]
    pub fn worst_interior(&self) -> f64 {
        self.fold_max(|c| c.interior_mismatch())
    }

    /// The highest total mismatch of any view (0 for none).
    #[must_use]
    pub fn worst_total(&self) -> f64 {
        self.fold_max(|c| c.total_mismatch())
    }

    /// The mean interior mismatch over the views (0 for none).
    #[must_use]
    pub fn mean_interior(&self) -> f64 {
        self.mean(|c| c.interior_mismatch())
    }

    /// The mean total mismatch over the views (0 for none).
    #[must_use]
    pub fn mean_total(&self) -> f64 {
        self.mean(|c| c.total_mismatch())
    }

    /// For colour comparisons, the largest channel error on an interior pixel of any view.
    #[must_use]
    pub fn max_error(&self) -> Option<u8> {
        self.views
            .iter()
            .filter_map(|v| v.comparison.max_error)
            .max()
    }

    /// The median over the views of each view's timed frame (zero if none was timed).
    #[must_use]
    pub fn median_frame_time(&self) -> Duration {
        let mut times: Vec<Duration> = self.views.iter().filter_map(|v| v.frame_time).collect();
        times.sort_unstable();
        times.get(times.len() / 2).copied().unwrap_or_default()
    }

    fn fold_max(&self, figure: impl Fn(&Comparison) -> f64) -> f64 {
        self.views
            .iter()
            .map(|v| figure(&v.comparison))
            .fold(0.0, f64::max)
    }

    fn mean(&self, figure: impl Fn(&Comparison) -> f64) -> f64 {
        let sum = self
            .views
            .iter()
            .map(|v| figure(&v.comparison))
            .fold(0.0, |sum, x| sum + x);
        sum / self.views.len().max(1) as f64
    }
}

/// Checks `renderer`'s method on every view of `truth`: its face-id image against the
/// reference's, pixel by pixel, and (with `timing`) the median time of its frames.
/// `progress` is called after each view.
pub fn evaluate(
    renderer: &mut Renderer,
    scene: &Scene,
    truth: &Truth,
    timing: Timing,
    mut progress: impl FnMut(&ViewCheck),
) -> Evaluation {
    let mut views = Vec::with_capacity(truth.views().len());
    for view in truth.views() {
        let start = Instant::now();
        let comparison = match &view.picture {
            TruthPicture::Ids(reference) => {
                Comparison::new(&renderer.ids(scene, &view.camera), reference)
            }
            TruthPicture::Colours(reference) => {
                renderer.render(scene, &view.camera, truth.options());
                let background = truth.options().effective().background;
                Comparison::of_colours(&renderer.picture(), reference, background)
            }
        };
        let method_time = start.elapsed();
        let frame_time = (timing.frames > 0).then(|| {
            let mut times: Vec<Duration> = (0..timing.frames)
                .map(|_| {
                    renderer
                        .time_frame(scene, &view.camera, &timing.options)
                        .total()
                })
                .collect();
            times.sort_unstable();
            times[times.len() / 2]
        });
        let checked = ViewCheck {
            camera: view.camera,
            comparison,
            method_time,
            reference_time: view.times.total(),
            frame_time,
        };
        progress(&checked);
        views.push(checked);
    }
    Evaluation {
        method: renderer.method(),
        reference: truth.reference(),
        views,
    }
}
