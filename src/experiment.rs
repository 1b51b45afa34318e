//! Measurements behind the charts: builds per heuristic, frame time and accuracy per
//! method, scaling with scene size, and a tolerance sweep.
//!
//! Times are minimums (builds) or medians (frames) over repeats, measured in this process;
//! compare them with each other, not with another machine's.

use std::time::{Duration, Instant};

use crate::bsp::{BspTree, BuildError, BuildOptions, Heuristic};
use crate::check::{Comparison, View};
use crate::geom::Tolerance;
use crate::method::{Method, Renderer};
use crate::raster::{DepthPrecision, PaintOptions, ReferenceRenderer, Shading};
use crate::scene::{LoadError, Scene, SceneOptions};

/// One build: how many fragments, how long.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildRun {
    /// The scene's name.
    pub scene: String,
    /// The heuristic.
    pub heuristic: Heuristic,
    /// Polygons in.
    pub polygons: usize,
    /// Fragments out.
    pub fragments: usize,
    /// The fastest of the repeated builds, milliseconds.
    pub build_ms: f64,
}

/// A build this long is timed once, not `repeats` times.
const LONG_BUILD: Duration = Duration::from_secs(1);

/// Builds the scene with each heuristic `repeats` times (at least once, and only once if
/// that takes over a second) and keeps the fastest time. `progress` is called after each
/// heuristic.
pub fn build_runs(
    scene: &Scene,
    heuristics: &[Heuristic],
    repeats: usize,
    mut progress: impl FnMut(&BuildRun),
) -> Result<Vec<(BuildRun, BspTree)>, BuildError> {
    let mut out = Vec::with_capacity(heuristics.len());
    for &heuristic in heuristics {
        let options = BuildOptions::for_scene(scene).with_heuristic(heuristic);
        let mut best = Duration::MAX;
        let mut tree = None;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let built = BspTree::build_scene(scene, &options)?;
            best = best.min(start.elapsed());
            tree = Some(built);
            // Repeats only smooth out noise in short builds; a long one is measured once.
            if best > LONG_BUILD {
                break;
            }
        }
        let Some(tree) = tree else { continue };
        let run = BuildRun {
            scene: scene.name().to_owned(),
            heuristic,
            polygons: scene.polygons().len(),
            fragments: tree.fragments().len(),
            build_ms: ms(best),
        };
        progress(&run);
        out.push((run, tree));
    }
    Ok(out)
}

/// Indices of the runs on the Pareto front of (build time, fragments): those that no
/// other run beats on both, in order of build time.
#[must_use]
pub fn pareto_front(runs: &[BuildRun]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..runs.len()).collect();
    order.sort_by(|&a, &b| {
        runs[a]
            .build_ms
            .total_cmp(&runs[b].build_ms)
            .then(runs[a].fragments.cmp(&runs[b].fragments))
    });
    let mut front = Vec::new();
    let mut fewest = usize::MAX;
    for i in order {
        if runs[i].fragments < fewest {
            fewest = runs[i].fragments;
            front.push(i);
        }
    }
    front
}

/// One method's frame time and accuracy over a set of views.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodRun {
    /// The scene's name.
    pub scene: String,
    /// The method.
    pub method: Method,
    /// Median frame time over the views (no anti-aliasing), milliseconds.
    pub frame_ms: f64,
    /// Mean interior mismatch over the views.
    pub interior_mismatch: f64,
    /// Worst interior mismatch over the views.
    pub worst_interior: f64,
    /// Mean of all mismatching pixels over covered pixels.
    pub total_mismatch: f64,
}

/// The reference every method is checked against in [`method_runs`]: the z-buffer with
/// 64-bit depth, so that the 32-bit one's precision failures show.
pub const CHART_REFERENCE: DepthPrecision = DepthPrecision::F64;

/// Draws every view with each method: the median frame time of `frames` timed frames per
/// view, and the interior mismatch of its face-id image against the reference
/// ([`CHART_REFERENCE`]). `trees` supplies built trees for BSP methods (by heuristic);
/// others are built here. `progress` is called after each method.
pub fn method_runs(
    scene: &Scene,
    methods: &[Method],
    trees: &[(Heuristic, BspTree)],
    views: &[View],
    frames: usize,
    mut progress: impl FnMut(&MethodRun),
) -> Result<Vec<MethodRun>, BuildError> {
    let mut reference = ReferenceRenderer::new(CHART_REFERENCE);
    let references: Vec<_> = views
        .iter()
        .map(|v| {
            reference
                .render(scene, &v.camera, Shading::FaceId)
                .ids()
                .clone()
        })
        .collect();
    let hard = PaintOptions {
        anti_alias: false,
        ..PaintOptions::default()
    };
    let mut out = Vec::with_capacity(methods.len());
    for &method in methods {
        let mut renderer = match (
            method,
            trees.iter().find(|(h, _)| Method::Bsp(*h) == method),
        ) {
            (Method::Bsp(_), Some((_, tree))) => Renderer::bsp(tree.clone()),
            _ => Renderer::new(method, scene, &BuildOptions::for_scene(scene))?,
        };
        let mut times = Vec::with_capacity(views.len());
        let (mut interior, mut worst, mut total) = (0.0, 0.0f64, 0.0);
        for (view, reference) in views.iter().zip(&references) {
            let c = Comparison::new(&renderer.ids(scene, &view.camera), reference);
            interior += c.interior_mismatch();
            worst = worst.max(c.interior_mismatch());
            total += c.total_mismatch();
            let mut frame_times: Vec<Duration> = (0..frames.max(1))
                .map(|_| renderer.time_frame(scene, &view.camera, &hard).total())
                .collect();
            frame_times.sort_unstable();
            times.push(frame_times[frame_times.len() / 2]);
        }
        times.sort_unstable();
        let n = views.len().max(1) as f64;
        let run = MethodRun {
            scene: scene.name().to_owned(),
            method,
            frame_ms: times.get(times.len() / 2).map_or(0.0, |t| ms(*t)),
            interior_mismatch: interior / n,
            worst_interior: worst,
            total_mismatch: total / n,
        };
        progress(&run);
        out.push(run);
    }
    Ok(out)
}

/// One build of a generated scene of some size.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalingRun {
    /// The family (`sphere`, `soup`, ...).
    pub family: String,
    /// The full scene name (`sphere:4`).
    pub scene: String,
    /// The heuristic.
    pub heuristic: Heuristic,
    /// Polygons in.
    pub polygons: usize,
    /// Fragments out.
    pub fragments: usize,
    /// Build time, milliseconds.
    pub build_ms: f64,
}

/// Builds `family:parameter` for each parameter with each heuristic.
pub fn scaling_runs(
    family: &str,
    parameters: &[u32],
    heuristics: &[Heuristic],
    mut progress: impl FnMut(&ScalingRun),
) -> Result<Vec<ScalingRun>, ExperimentError> {
    let mut out = Vec::new();
    for &parameter in parameters {
        let name = format!("{family}:{parameter}");
        let scene = crate::scene::load(&name, &SceneOptions::default())?;
        for (run, _) in build_runs(&scene, heuristics, 1, |_| {})? {
            let run = ScalingRun {
                family: family.to_owned(),
                scene: name.clone(),
                heuristic: run.heuristic,
                polygons: run.polygons,
                fragments: run.fragments,
                build_ms: run.build_ms,
            };
            progress(&run);
            out.push(run);
        }
    }
    Ok(out)
}

/// The least-squares slope of `log y` against `log x`: the exponent of a power law.
/// `None` for fewer than two points with positive coordinates.
#[must_use]
pub fn log_log_slope(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let n = logs.len() as f64;
    let (mx, my) = logs
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let (sxy, sxx) = logs.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    (sxx > 0.0).then(|| sxy / sxx)
}

/// One tolerance of a sweep: what it does to splits and to accuracy.
#[derive(Clone, Debug, PartialEq)]
pub struct ToleranceRun {
    /// The scene's name.
    pub scene: String,
    /// The tolerance as a fraction of the bounding-box diagonal.
    pub relative: f64,
    /// The tolerance in scene units.
    pub tolerance: f64,
    /// Splits made by the default heuristic.
    pub splits: usize,
    /// Fragments.
    pub fragments: usize,
    /// Mean interior mismatch over the views against the reference.
    pub interior_mismatch: f64,
    /// Worst interior mismatch over the views.
    pub worst_interior: f64,
}

/// Loads the scene with each relative tolerance, builds it with the default heuristic and
/// checks it over the views against the [`CHART_REFERENCE`] z-buffer.
pub fn tolerance_runs(
    scene_name: &str,
    relatives: &[f64],
    views: &[View],
    mut progress: impl FnMut(&ToleranceRun),
) -> Result<Vec<ToleranceRun>, ExperimentError> {
    let base = crate::scene::load(scene_name, &SceneOptions::default())?;
    let mut reference = ReferenceRenderer::new(CHART_REFERENCE);
    let mut out = Vec::new();
    for &relative in relatives {
        let Some(tolerance) = Tolerance::try_relative(base.bounds(), relative) else {
            continue;
        };
        let scene = crate::scene::load(
            scene_name,
            &SceneOptions {
                tolerance: Some(tolerance),
            },
        )?;
        let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene))?;
        let mut renderer = Renderer::bsp(tree);
        let (mut sum, mut worst) = (0.0, 0.0f64);
        for view in views {
            let truth = reference
                .render(&scene, &view.camera, Shading::FaceId)
                .ids()
                .clone();
            let c = Comparison::new(&renderer.ids(&scene, &view.camera), &truth);
            sum += c.interior_mismatch();
            worst = worst.max(c.interior_mismatch());
        }
        let tree = renderer.tree().map(|t| (t.splits(), t.fragments().len()));
        let (splits, fragments) = tree.unwrap_or_default();
        let run = ToleranceRun {
            scene: scene.name().to_owned(),
            relative,
            tolerance: tolerance.get(),
            splits,
            fragments,
            interior_mismatch: sum / views.len().max(1) as f64,
            worst_interior: worst,
        };
        progress(&run);
        out.push(run);
    }
    Ok(out)
}

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A scene did not load.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A tree could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law() {
        let points: Vec<(f64, f64)> = (1..6)
            .map(|i| (f64::from(i) * 10.0, 3.0 * (f64::from(i) * 10.0).powf(1.5)))
            .collect();
        assert!((log_log_slope(&points).unwrap() - 1.5).abs() < 1e-12);
        assert_eq!(log_log_slope(&[(1.0, 1.0)]), None);
    }

    #[test]
    fn pareto_front_keeps_the_undominated() {
        let run = |ms, fragments| BuildRun {
            scene: String::new(),
            heuristic: Heuristic::First,
            polygons: 1,
            fragments,
            build_ms: ms,
        };
        let runs = [
            run(1.0, 100),
            run(2.0, 90),
            run(3.0, 95),
            run(4.0, 50),
            run(0.5, 200),
        ];
        assert_eq!(pareto_front(&runs), [4, 0, 1, 3]);
    }
}
