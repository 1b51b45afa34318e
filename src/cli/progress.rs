//! Progress bars on stderr for long work (hidden when stderr is not a terminal).

use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use bspaint::bsp::{BuildError, BuildOptions, MovingSceneError};
use bspaint::scene::AnimatedScene;
use bspaint::{BspTree, Method, Renderer, Scene};

use super::CliError;
use super::args::BuildArgs;

/// A bar counting up to `len` items of `what`, drawn on stderr only if it is a terminal.
pub fn bar(len: u64, what: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr_with_hz(8));
    let template = format!("{{msg}} [{{bar:30}}] {{pos}}/{{len}} {what} ({{eta}} left)");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Above this many polygons an exhaustive heuristic gets a warning before it starts.
const EXHAUSTIVE_WARNING: usize = 50_000;

/// The method `--method` names (`bsp`, `moving` and `centre-placement` with
/// `--heuristic`'s trees), ready to draw `scene` (posed at `time`, with its parts and
/// motions if it is animated), and how long its trees took to build and merge (zero for
/// methods without one).
pub fn prepare_method(
    (scene, animated): (&Scene, Option<&AnimatedScene>),
    time: f64,
    method: &str,
    build: &BuildArgs,
) -> Result<(Renderer, Duration), CliError> {
    let method = match method {
        "bsp" => Method::Bsp(build.heuristic),
        "moving" => Method::Moving(build.heuristic),
        "centre-placement" => Method::CentrePlacement(build.heuristic),
        other => other.parse()?,
    };
    let options = build.options(scene);
    Ok(match (method, animated) {
        (Method::Bsp(heuristic), _) => {
            let (tree, time) = build_tree(scene, &options.with_heuristic(heuristic))?;
            (Renderer::bsp(tree), time)
        }
        (Method::Moving(_) | Method::CentrePlacement(_), Some(animated)) => {
            prepare_moving(animated, method, time, &options, scene.name())?
        }
        _ => (Renderer::new(method, scene, &options)?, Duration::ZERO),
    })
}

/// A moving method on an animated scene: the static and object trees built (with a
/// spinner, as the builds take seconds) and merged at `time`.
fn prepare_moving(
    animated: &AnimatedScene,
    method: Method,
    time: f64,
    options: &BuildOptions,
    name: &str,
) -> Result<(Renderer, Duration), CliError> {
    let spinner = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr_with_hz(8));
    spinner.set_message(format!("building the static and object trees of {name}"));
    spinner.enable_steady_tick(Duration::from_millis(125));
    let start = Instant::now();
    let renderer = Renderer::for_animated(method, animated, time, options);
    spinner.finish_and_clear();
    let renderer = renderer.map_err(|e| match e {
        MovingSceneError::Load(e) => CliError::Load(e),
        MovingSceneError::Build(e) => CliError::Build(e),
    })?;
    Ok((renderer, start.elapsed()))
}

/// Builds the scene's tree with a progress bar; returns the tree and the build time.
pub fn build_tree(
    scene: &Scene,
    options: &BuildOptions,
) -> Result<(BspTree, Duration), BuildError> {
    let n = scene.polygons().len();
    if options.heuristic.is_exhaustive(n) && n > EXHAUSTIVE_WARNING {
        eprintln!(
            "warning: {} compares every plane with every polygon; on {n} polygons that can take \
             hours (--heuristic sampled:32 or random builds in seconds)",
            options.heuristic
        );
    }
    let progress = bar(n as u64, "fragments placed");
    progress.set_message(format!("building {} ({})", scene.name(), options.heuristic));
    let start = Instant::now();
    let tree = BspTree::build_with_progress(scene.polygons().to_vec(), options, |p| {
        progress.set_length(p.total as u64);
        progress.set_position(p.placed as u64);
    });
    let elapsed = start.elapsed();
    progress.finish_and_clear();
    Ok((tree?, elapsed))
}
