//! Measurements behind the charts: builds per heuristic, frame time and accuracy per
//! method, scaling with scene size, moving scenes' updates, and a tolerance sweep; and the
//! [`Plan`] that says which of them `bspaint chart` runs.
//!
//! Times are minimums (builds) or medians (frames) over repeats, measured in this process;
//! compare them with each other, not with another machine's. Every row derives
//! `Serialize`: its fields are the CSV columns written beside the charts.

use std::sync::Arc;
use std::time::{Duration, Instant};

use serde::Serialize;

use super::check::{CheckView, Reference, Timing, Truth, check_views, evaluate};
use super::method::{Method, Renderer};
use crate::bsp::{
    BspTree, BuildError, BuildOptions, Heuristic, MovingFrame, MovingScene, Placement,
};
use crate::geom::Tolerance;
use crate::raster::DepthPrecision;
use crate::scene::{LoadError, Scene, SceneOptions};

/// One build: how many fragments, how long.
#[derive(Clone, Debug, PartialEq, Serialize)]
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
    /// Bytes the tree holds.
    pub tree_bytes: usize,
    /// What the builds needed at their peak beyond the memory resident before them (the
    /// scene's own polygons not counted), where the system tells (see
    /// [`memory`](super::memory)).
    pub build_peak_bytes: Option<usize>,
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
        let meter = super::memory::PeakMeter::start();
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
            tree_bytes: tree.memory_bytes(),
            build_peak_bytes: meter.and_then(|m| m.growth_bytes()),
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
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodRun {
    /// The scene's name.
    pub scene: String,
    /// The method.
    pub method: Method,
    /// What it was checked against (by face, or for translucent scenes by colour).
    pub reference: Reference,
    /// Median frame time over the views (no anti-aliasing), milliseconds.
    pub frame_ms: f64,
    /// Mean interior mismatch over the views.
    pub interior_mismatch: f64,
    /// Worst interior mismatch over the views.
    #[serde(rename = "worst_interior_mismatch")]
    pub worst_interior: f64,
    /// Mean of all mismatching pixels over covered pixels.
    pub total_mismatch: f64,
    /// For colour comparisons: the largest channel error on an interior pixel of any
    /// view, in 1/255 steps.
    pub max_error: Option<u8>,
}

/// The reference every method is checked against in [`method_runs`]: the z-buffer with
/// 64-bit depth, so that the 32-bit one's precision failures show.
pub const CHART_REFERENCE: Reference = Reference::ZBuffer(DepthPrecision::F64);

/// Draws every view with each method: the median frame time of `frames` timed frames per
/// view, and the interior mismatch of its picture against `reference`'s (by face for
/// [`CHART_REFERENCE`]; by colour, unlit, for the A-buffer on translucent scenes).
/// `trees` supplies built trees for BSP methods (by heuristic); others are built here.
/// `progress` is called after each method.
pub fn method_runs(
    scene: &Scene,
    methods: &[Method],
    trees: &[(Heuristic, Arc<BspTree>)],
    (views, reference): (&[CheckView], Reference),
    frames: usize,
    mut progress: impl FnMut(&MethodRun),
) -> Result<Vec<MethodRun>, BuildError> {
    let truth = Truth::new(reference, scene, views.iter().map(|v| v.camera));
    let mut out = Vec::with_capacity(methods.len());
    for &method in methods {
        let built = trees.iter().find(|(h, _)| Method::Bsp(*h) == method);
        let mut renderer = match built {
            Some((_, tree)) => Renderer::bsp(Arc::clone(tree)),
            None => Renderer::new(method, scene, &BuildOptions::for_scene(scene))?,
        };
        let evaluation = evaluate(
            &mut renderer,
            scene,
            &truth,
            Timing::frames(frames.max(1)),
            |_| {},
        );
        let run = MethodRun {
            scene: scene.name().to_owned(),
            method,
            reference,
            frame_ms: ms(evaluation.median_frame_time()),
            interior_mismatch: evaluation.mean_interior(),
            worst_interior: evaluation.worst_interior(),
            total_mismatch: evaluation.mean_total(),
            max_error: evaluation.max_error(),
        };
        progress(&run);
        out.push(run);
    }
    Ok(out)
}

/// One build of a generated scene of some size.
#[derive(Clone, Debug, PartialEq, Serialize)]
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
    /// Bytes the tree holds.
    pub tree_bytes: usize,
    /// What the build needed at its peak beyond the memory resident before it.
    pub build_peak_bytes: Option<usize>,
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
                tree_bytes: run.tree_bytes,
                build_peak_bytes: run.build_peak_bytes,
            };
            progress(&run);
            out.push(run);
        }
    }
    Ok(out)
}

/// One moving scene's per-frame update against a full rebuild of its posed scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MovingRun {
    /// The animated scene (`swarm:N:S`).
    pub scene: String,
    /// Moving objects in it.
    pub objects: usize,
    /// Polygons of each object.
    pub object_polygons: usize,
    /// The heuristic every tree was built with.
    pub heuristic: Heuristic,
    /// The median update (objects posed and merged into the static tree) over the times,
    /// milliseconds.
    pub update_ms: f64,
    /// The median splits the objects' insertion made.
    pub splits: usize,
    /// A full rebuild of the scene posed at time 0, milliseconds.
    pub rebuild_ms: f64,
}

/// `swarm:N:S` for each count of objects and each subdivision `S` of the spheres: the
/// median update over `frames` times across a period, against one full rebuild.
pub fn moving_runs(
    counts: &[usize],
    subdivisions: &[u32],
    frames: usize,
    mut progress: impl FnMut(&MovingRun),
) -> Result<Vec<MovingRun>, ExperimentError> {
    const HEURISTIC: Heuristic = Heuristic::Sampled { k: 8 };
    let mut out = Vec::new();
    for &level in subdivisions {
        for &count in counts {
            let name = format!("swarm:{count}:{level}");
            let animated = crate::scene::load_animated(&name, &SceneOptions::default())
                .transpose()?
                .ok_or_else(|| ExperimentError::NotAnimated(name.clone()))?;
            let rest = animated.pose(0.0, &SceneOptions::default())?;
            let options = BuildOptions::for_scene(&rest).with_heuristic(HEURISTIC);
            let start = Instant::now();
            BspTree::build_scene(&rest, &options)?;
            let rebuild = start.elapsed();
            let moving = Arc::new(MovingScene::build(&animated, &options)?);
            let mut frame = MovingFrame::new(moving, Placement::Exact);
            let mut updates = Vec::with_capacity(frames);
            let mut splits = Vec::with_capacity(frames);
            for i in 0..frames.max(1) {
                let time = animated.duration() * i as f64 / frames.max(1) as f64;
                let stats = frame.update(time)?;
                updates.push(stats.duration);
                splits.push(stats.splits);
            }
            updates.sort_unstable();
            splits.sort_unstable();
            let run = MovingRun {
                scene: name,
                objects: count,
                object_polygons: animated
                    .parts()
                    .last()
                    .map_or(0, |p| p.scene.polygons().len()),
                heuristic: HEURISTIC,
                update_ms: ms(updates[updates.len() / 2]),
                splits: splits[splits.len() / 2],
                rebuild_ms: ms(rebuild),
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
#[derive(Clone, Debug, PartialEq, Serialize)]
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
    #[serde(rename = "worst_interior_mismatch")]
    pub worst_interior: f64,
}

/// Loads the scene with each relative tolerance, builds it with the default heuristic and
/// checks it over the views against the [`CHART_REFERENCE`] z-buffer.
pub fn tolerance_runs(
    scene_name: &str,
    relatives: &[f64],
    views: &[CheckView],
    mut progress: impl FnMut(&ToleranceRun),
) -> Result<Vec<ToleranceRun>, ExperimentError> {
    let base = crate::scene::load(scene_name, &SceneOptions::default())?;
    let mut out = Vec::new();
    for &relative in relatives {
        let Some(tolerance) = Tolerance::try_relative(base.bounds(), relative) else {
            continue;
        };
        let scene = crate::scene::load(
            scene_name,
            &SceneOptions {
                tolerance: Some(tolerance),
                ..SceneOptions::default()
            },
        )?;
        let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene))?;
        let (splits, fragments) = (tree.splits(), tree.fragments().len());
        let truth = Truth::new(CHART_REFERENCE, &scene, views.iter().map(|v| v.camera));
        let mut renderer = Renderer::bsp(tree);
        let evaluation = evaluate(&mut renderer, &scene, &truth, Timing::NONE, |_| {});
        let run = ToleranceRun {
            scene: scene.name().to_owned(),
            relative,
            tolerance: tolerance.get(),
            splits,
            fragments,
            interior_mismatch: evaluation.mean_interior(),
            worst_interior: evaluation.worst_interior(),
        };
        progress(&run);
        out.push(run);
    }
    Ok(out)
}

/// What `bspaint chart` measures: the scenes and views, and the sizes of the scaling runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Scenes whose heuristics and methods are measured (the first also gets the
    /// tolerance sweep).
    pub scenes: Vec<String>,
    /// Check views per scene for the accuracy figures.
    pub views: usize,
    /// Image size of the timed and checked frames.
    pub size: (u32, u32),
    /// Timed frames per view (the median is kept).
    pub frames: usize,
    /// The scaling families and their sizes.
    pub scaling: Vec<(&'static str, Vec<u32>)>,
    /// Translucent scenes whose methods are checked by colour against the A-buffer.
    pub translucent: Vec<String>,
    /// The moving-scene runs: counts of objects, and the subdivisions of their spheres.
    pub moving: (Vec<usize>, Vec<u32>),
    /// Scenes drawn from their default cameras in both orders, for frame time against
    /// depth complexity.
    pub depth: Vec<String>,
}

impl Plan {
    /// The heuristics every scene is built with.
    #[must_use]
    pub fn heuristics() -> Vec<Heuristic> {
        Heuristic::catalogue()
    }

    /// The methods every scene is drawn with.
    #[must_use]
    pub fn methods() -> Vec<Method> {
        Method::catalogue()
    }

    /// The translucent scenes a chart run checks by default.
    #[must_use]
    pub fn translucent_scenes() -> Vec<String> {
        ["glass", "glass-cyclic", "teapot-in-glass"]
            .map(str::to_owned)
            .to_vec()
    }

    /// The depth-complexity scenes: cities seen down a street, more blocks behind each
    /// pixel as they grow (`full`: up to `city:24`, 213,501 polygons).
    #[must_use]
    pub fn depth_scenes(full: bool) -> Vec<String> {
        let sizes: &[u32] = if full {
            &[1, 2, 4, 8, 12, 16, 24]
        } else {
            &[1, 2, 4, 8]
        };
        sizes.iter().map(|n| format!("city:{n}")).collect()
    }

    /// The moving-scene runs: 1 to 64 spheres of 80, 320 and 1,280 triangles.
    #[must_use]
    pub fn moving_runs() -> (Vec<usize>, Vec<u32>) {
        (vec![1, 2, 4, 8, 16, 32, 64], vec![1, 2, 3])
    }

    /// Update times taken per moving scene (the median is kept).
    pub const MOVING_FRAMES: usize = 24;

    /// The heuristics of the scaling runs.
    pub const SCALING_HEURISTICS: [Heuristic; 2] =
        [Heuristic::FewestSplits, Heuristic::Sampled { k: 32 }];

    /// The relative tolerances of the sweep.
    pub const TOLERANCES: [f64; 8] = [1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2];

    /// The scaling sizes: a small set that runs in seconds, or (`full`) larger ones that
    /// take minutes, up to a million polygons (`terrain:707`, and `city:52`, a mesh scene
    /// of 1,022,581 polygons).
    #[must_use]
    pub fn scaling_sizes(full: bool) -> Vec<(&'static str, Vec<u32>)> {
        if full {
            vec![
                ("sphere", vec![1, 2, 3, 4, 5]),
                ("terrain", vec![8, 16, 32, 64, 128, 256, 707]),
                ("city", vec![1, 2, 4, 8, 16, 32, 52]),
                ("soup", vec![100, 200, 400, 800, 1600, 3200, 6400]),
            ]
        } else {
            vec![
                ("sphere", vec![1, 2, 3, 4]),
                ("terrain", vec![8, 16, 32, 64]),
                ("city", vec![1, 2, 4, 8]),
                ("soup", vec![100, 200, 400, 800, 1600]),
            ]
        }
    }

    /// How many measurements the plan makes, for a progress bar.
    #[must_use]
    pub fn steps(&self) -> usize {
        let per_scene = Self::heuristics().len() + Self::methods().len();
        let scaling: usize = self
            .scaling
            .iter()
            .map(|(_, sizes)| sizes.len() * Self::SCALING_HEURISTICS.len())
            .sum();
        let translucent = self.translucent.len() * Method::translucent_catalogue().len();
        let moving = self.moving.0.len() * self.moving.1.len();
        let depth = self.depth.len() * 2;
        // At most: translucent scenes have no anti-aliasing runs.
        let antialias = self.scenes.len() * super::frames::AA_RUNS_PER_SCENE;
        self.scenes.len() * per_scene
            + scaling
            + Self::TOLERANCES.len()
            + translucent
            + moving
            + depth
            + antialias
    }
}

/// Everything a [`Plan`] measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Measurements {
    /// Builds per scene and heuristic.
    pub builds: Vec<BuildRun>,
    /// Frame time and accuracy per scene and method.
    pub methods: Vec<MethodRun>,
    /// Builds of generated scenes of growing size.
    pub scaling: Vec<ScalingRun>,
    /// The tolerance sweep of the first scene.
    pub tolerance: Vec<ToleranceRun>,
    /// Frame time and colour error per translucent scene and method.
    pub translucent: Vec<MethodRun>,
    /// Per-frame updates of moving scenes against full rebuilds.
    pub moving: Vec<MovingRun>,
    /// Each heuristic's gap to the optimum on the small scenes.
    pub gaps: Vec<super::optimal::GapRow>,
    /// Frame time against depth complexity, per scene and drawing order.
    pub depth: Vec<super::frames::DepthRun>,
    /// Anti-aliasing error against frame time, per opaque scene and way of anti-aliasing.
    pub antialias: Vec<super::frames::AaRun>,
}

/// What a long measurement is doing, for a progress bar.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Progress {
    /// A new stage starts: what it measures.
    Stage(String),
    /// One more measurement is done.
    Step,
}

/// Runs every measurement of the plan; `progress` hears of each stage and step.
pub fn measure(
    plan: &Plan,
    mut progress: impl FnMut(Progress),
) -> Result<Measurements, ExperimentError> {
    let mut out = Measurements::default();
    for name in &plan.scenes {
        let scene = crate::scene::load(name, &SceneOptions::default())?;
        progress(Progress::Stage(format!("{name}: builds")));
        let built = build_runs(&scene, &Plan::heuristics(), 3, |_| progress(Progress::Step))?;
        let mut trees: Vec<(Heuristic, Arc<BspTree>)> = Vec::with_capacity(built.len());
        for (run, tree) in built {
            trees.push((run.heuristic, Arc::new(tree)));
            out.builds.push(run);
        }
        let planes: Vec<_> = trees
            .first()
            .map(|(_, t)| t.node_planes().copied().collect())
            .unwrap_or_default();
        let views = check_views(&scene, &planes, plan.views, plan.size);
        progress(Progress::Stage(format!("{name}: methods")));
        out.methods.extend(method_runs(
            &scene,
            &Plan::methods(),
            &trees,
            (&views, CHART_REFERENCE),
            plan.frames,
            |_| progress(Progress::Step),
        )?);
    }
    for name in &plan.translucent {
        let scene = crate::scene::load(name, &SceneOptions::default())?;
        progress(Progress::Stage(format!("{name}: translucent methods")));
        let views = check_views(&scene, &[], plan.views, plan.size);
        out.translucent.extend(method_runs(
            &scene,
            &Method::translucent_catalogue(),
            &[],
            (&views, Reference::ABuffer),
            plan.frames,
            |_| progress(Progress::Step),
        )?);
    }
    progress(Progress::Stage("scaling".into()));
    for (family, sizes) in &plan.scaling {
        out.scaling.extend(scaling_runs(
            family,
            sizes,
            &Plan::SCALING_HEURISTICS,
            |_| progress(Progress::Step),
        )?);
    }
    progress(Progress::Stage("anti-aliasing error".into()));
    out.antialias = super::frames::aa_runs(&plan.scenes, plan.size, plan.frames, |_| {
        progress(Progress::Step)
    })?;
    progress(Progress::Stage("depth complexity".into()));
    out.depth = super::frames::depth_runs(&plan.depth, plan.size, plan.frames, |_| {
        progress(Progress::Step)
    })?;
    progress(Progress::Stage("moving objects".into()));
    let (counts, subdivisions) = &plan.moving;
    out.moving = moving_runs(counts, subdivisions, Plan::MOVING_FRAMES, |_| {
        progress(Progress::Step)
    })?;
    progress(Progress::Stage("gaps to the optimum".into()));
    out.gaps = super::optimal::gap_rows(&Plan::heuristics(), |_| {}).map_err(|e| match e {
        super::optimal::GapError::Load(e) => ExperimentError::Load(e),
        super::optimal::GapError::Build(e) => ExperimentError::Build(e),
        super::optimal::GapError::Optimal(e) => ExperimentError::Unfinished(e.to_string()),
    })?;
    progress(Progress::Stage("tolerance sweep".into()));
    if let Some(first) = plan.scenes.first() {
        let scene = crate::scene::load(first, &SceneOptions::default())?;
        let views = check_views(&scene, &[], plan.views, plan.size);
        out.tolerance = tolerance_runs(first, &Plan::TOLERANCES, &views, |_| {
            progress(Progress::Step)
        })?;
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
    /// A moving scene's trees could not be built or merged.
    #[error(transparent)]
    Moving(#[from] crate::bsp::MovingSceneError),
    /// A scene that was to be animated is not.
    #[error("{0}: not an animated scene")]
    NotAnimated(String),
    /// A search ran out of its budget.
    #[error("{0}")]
    Unfinished(String),
    /// A frame run (depth complexity, anti-aliasing) could not be made.
    #[error(transparent)]
    Frames(#[from] super::frames::FrameRunError),
}

/// A duration in milliseconds, to the microsecond.
fn ms(d: Duration) -> f64 {
    (d.as_secs_f64() * 1e6).round() / 1e3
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
            tree_bytes: 0,
            build_peak_bytes: None,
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
