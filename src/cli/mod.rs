//! Argument parsing and subcommands. Thin: no algorithm lives here.

mod args;
mod chart;
mod compare;
mod export;
mod progress;
mod render;
mod report;
mod stability;
#[cfg(feature = "viewer")]
mod view;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Hidden-surface removal by the painter's algorithm over a BSP tree.
///
/// A scene is an OBJ file or a built-in scene (teapot, bunny, cube, cyclic, crossing,
/// seed). Its polygons are split into a BSP tree by planes Ax+By+Cz+D = 0; for each eye
/// position an in-order walk of the tree gives the fragments back to front, and painting
/// them in that order onto a canvas hides what lies behind, with no depth buffer.
#[derive(Parser, Debug)]
#[command(name = "bspaint", version, about, long_about, max_term_width = 100)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Draw a scene to a PNG with the BSP painter.
    ///
    /// Prints one summary line of key=value pairs: polygons in, dropped faces, fragments,
    /// splits, nodes, max depth, build and draw times.
    Render(render::RenderArgs),

    /// Check the BSP painter against the z-buffer reference, pixel by pixel.
    ///
    /// Draws both face-id images and prints the pixels covered in each, the pixels whose
    /// face differs, and the interior mismatch: differing pixels whose 3x3 neighbourhood
    /// holds a single face in both images, as a fraction of such pixels. Edge pixels may
    /// differ by coverage rules; interior pixels may not. The last line printed is
    /// interior_mismatch=<fraction>.
    Compare(compare::CompareArgs),

    /// Split-count and balance report: how much a scene grows under the BSP.
    ///
    /// Per scene: input polygons, dropped faces, fragments, splits, nodes, leaves, depth,
    /// balance, coplanar polygons per node, the tolerance, build time and memory. With
    /// --all-heuristics, one row per heuristic, sorted by fragments.
    Report(report::ReportArgs),

    /// Speed against accuracy, charted: SVG and PNG (with CSV data) in a directory.
    ///
    /// Build time against fragments per heuristic (Pareto front marked); frame time
    /// against interior mismatch per method (BSP painter per heuristic, depth sorts,
    /// z-buffer at 32- and 64-bit depth); build time, fragments, tree memory and peak
    /// memory against polygon count for generated families, log-log with fitted slopes;
    /// and a tolerance sweep. The default run takes about a minute.
    Chart(chart::ChartArgs),

    /// Where each method breaks: hard cases (cyclic overlap, piercing, coplanar overlaps,
    /// slivers, near-coplanar planes, far offsets, huge depth ranges, eyes on planes and
    /// inside meshes, soups, a 100,000-level staircase) against every method, with
    /// interior mismatch, fragments, build time and a verdict.
    Stability(stability::StabilityArgs),

    /// Write a scene (a built-in or generated one, or an OBJ file) as an OBJ file with its
    /// MTL, for any outside tool.
    ///
    /// Face k of the scene is the k-th f statement of the file, so face-id pictures agree:
    /// a face the loader triangulated is written as given (and triangulates the same again),
    /// a dropped degenerate face as a placeholder point. Coordinates and colours read back
    /// exactly. Prints one key=value summary line.
    Export(export::ExportArgs),

    /// Open the interactive viewer: move the eye through the scene and watch the BSP
    /// painter, the z-buffer and where they differ.
    ///
    /// Left drag orbits, right or middle drag pans, the wheel dollies, W A S D and Q E fly
    /// (Shift for speed), R resets the view; drop an OBJ file on the window to open it.
    /// The side panel switches modes (painter, z-buffer, diff, split), steps through the
    /// painter's order one fragment at a time, rebuilds the tree with another heuristic
    /// and shows the time of each stage of the frame.
    #[cfg(feature = "viewer")]
    View(view::ViewArgs),
}

/// Everything a subcommand can fail with; each message names what it is about.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A scene could not be loaded.
    #[error(transparent)]
    Load(#[from] bspaint::scene::LoadError),
    /// The camera flags do not make a camera.
    #[error("camera: {0}")]
    Camera(#[from] bspaint::camera::CameraError),
    /// The tree could not be built.
    #[error(transparent)]
    Build(#[from] bspaint::bsp::BuildError),
    /// An output file could not be written.
    #[error(transparent)]
    Output(#[from] bspaint::output::OutputError),
    /// No format could be chosen for an output file.
    #[error(transparent)]
    Format(#[from] bspaint::output::FormatError),
    /// An experiment could not run.
    #[error(transparent)]
    Experiment(#[from] bspaint::lab::experiment::ExperimentError),
    /// A chart could not be drawn or written.
    #[error(transparent)]
    Chart(#[from] bspaint::lab::chart::ChartError),
    /// The viewer could not open its window or take its screenshot.
    #[cfg(feature = "viewer")]
    #[error(transparent)]
    Viewer(#[from] bspaint::viewer::ViewerError),
    /// What was to be printed could not be written to standard output.
    #[error("cannot write to standard output: {0}")]
    Stdout(#[source] std::io::Error),
    /// A check failed (e.g. a mismatch above its limit).
    #[error("{0}")]
    Check(String),
    /// `--method` names no method.
    #[error(transparent)]
    Method(#[from] bspaint::lab::method::ParseMethodError),
    /// The arguments cannot be used together.
    #[error("{0}")]
    Usage(String),
}

/// Restores SIGPIPE's default action, ending the process, where a Rust program ignores it
/// (and then panics at the next line it prints to a closed pipe): output piped into
/// `head` ends the command as it ends `cat`. Every file is written before the summary
/// lines are printed, so none is left half-written.
fn end_quietly_when_output_is_closed() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to its default touches no memory of ours,
    // and this runs before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Parses the command line and runs the subcommand; errors go to stderr as one line, with
/// exit status 1 (bad flags included: a value out of range is bad input like any other).
pub fn main() -> ExitCode {
    end_quietly_when_output_is_closed();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            let text = e.to_string();
            let first = text.lines().next().unwrap_or_default();
            let message = first.strip_prefix("error: ").unwrap_or(first);
            eprintln!("bspaint: error: {message} (see --help)");
            return ExitCode::FAILURE;
        }
    };
    let result = match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Chart(args) => chart::run(&args),
        Command::Stability(args) => stability::run(&args),
        Command::Export(args) => export::run(&args),
        #[cfg(feature = "viewer")]
        Command::View(args) => view::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bspaint: error: {e}");
            ExitCode::FAILURE
        }
    }
}
