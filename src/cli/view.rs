//! `bspaint view`: the interactive viewer.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use glam::DVec3;

use bspaint::Heuristic;
use bspaint::camera::DEFAULT_FOV_Y;
use bspaint::scene::Opacity;
use bspaint::viewer::{DrawSettings, Eye, HeuristicChoice, Mode, ViewerOptions};

use super::CliError;
use super::args::{EdgeArgs, ShadeArg, parse_opacity, parse_positive, parse_size, parse_vec3};

/// Arguments of `bspaint view`.
#[derive(Args, Debug)]
pub struct ViewArgs {
    /// An OBJ file, or a built-in scene: teapot, bunny, cube, cyclic, crossing, seed, or a
    /// generated one such as sphere:3 or terrain:40, or an animated one (orbit, or a .json
    /// description).
    #[arg(default_value = "teapot", value_name = "SCENE")]
    scene: String,

    /// The time in seconds an animated scene starts at; it then plays (Animation in the
    /// side panel: play and pause, the time, the speed).
    #[arg(long, value_name = "T", default_value_t = 0.0, value_parser = super::args::parse_finite, allow_hyphen_values = true)]
    time: f64,

    /// Start an animated scene paused at --time (it plays from there by default).
    #[arg(long)]
    paused: bool,

    /// Eye position to start from [default: framing the scene, as `render` does].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true, requires = "target")]
    eye: Option<DVec3>,

    /// The point looked at and orbited around (with --eye).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true, requires = "eye")]
    target: Option<DVec3>,

    /// Vertical field of view in degrees.
    #[arg(long, value_name = "DEG", default_value_t = DEFAULT_FOV_Y)]
    fov: f64,

    /// Start with an orthographic camera whose view volume is H scene units high.
    #[arg(long, value_name = "H", value_parser = parse_positive, allow_hyphen_values = true)]
    ortho: Option<f64>,

    /// The window's inner size in points.
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "1280x800")]
    size: (u32, u32),

    /// What the picture shows first.
    #[arg(long, value_enum, default_value = "painter")]
    mode: ModeArg,

    /// How to colour the polygons.
    #[arg(long, value_enum, default_value = "flat")]
    shade: ShadeArg,

    /// Start with anti-aliasing off.
    #[arg(long)]
    no_aa: bool,

    /// Start with back-face culling on.
    #[arg(long)]
    cull_back_faces: bool,

    /// Start drawing the whole picture back to front, every fragment filled, instead of
    /// front to back (the default), which skips every subtree and fragment whose pixels
    /// are already covered: the same picture. A step-through is always back to front.
    #[arg(long)]
    back_to_front: bool,

    /// Front to back is the default now: the flag that asked for it is still accepted, so
    /// that older command lines run.
    #[arg(long, hide = true, conflicts_with = "back_to_front")]
    front_to_back: bool,

    /// Start with every material's opacity replaced by A (0 to 1).
    #[arg(long, value_name = "A", value_parser = parse_opacity, allow_hyphen_values = true)]
    opacity: Option<Opacity>,

    #[command(flatten)]
    edges: EdgeArgs,

    /// Start stepping through the painter's order at the K-th fragment.
    #[arg(long, value_name = "K")]
    step: Option<usize>,

    /// Splitter heuristic for the first tree: fewest-splits, sampled:K, weighted:W,
    /// pilot:W (fewest fragments, slow), fast-pilot:W (nearly as few, about 5x
    /// weighted:W's build), balanced, first, random.
    #[arg(long, default_value = "fewest-splits", value_name = "H")]
    heuristic: Heuristic,

    /// Save a PNG screenshot of the window once the scene is shown, print where the
    /// picture is in it and the camera flags that reproduce it with `render`, and quit.
    #[arg(long, value_name = "FILE")]
    screenshot: Option<PathBuf>,

    /// With --screenshot of an animated scene: play it for N frames before the shot, so
    /// that the figures on it (frame rate, update time) are those of it playing.
    #[arg(long, value_name = "N", requires = "screenshot")]
    play_frames: Option<u32>,
}

/// `--mode`.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
enum ModeArg {
    /// The BSP painter's picture.
    Painter,
    /// The z-buffer reference's picture.
    Zbuffer,
    /// The A-buffer reference's picture (translucency composited by depth).
    Abuffer,
    /// Pixels where the painter differs from the reference (z-buffer, or A-buffer where
    /// anything is translucent), in red.
    Diff,
    /// Painter and reference side by side.
    Split,
}

impl From<ModeArg> for Mode {
    fn from(m: ModeArg) -> Self {
        match m {
            ModeArg::Painter => Mode::Painter,
            ModeArg::Zbuffer => Mode::ZBuffer,
            ModeArg::Abuffer => Mode::ABuffer,
            ModeArg::Diff => Mode::Diff,
            ModeArg::Split => Mode::Split,
        }
    }
}

/// Opens the viewer and returns when its window is closed.
pub fn run(args: &ViewArgs) -> Result<(), CliError> {
    let eye = match (args.eye, args.target) {
        (Some(eye), Some(target)) => {
            let eye = Eye {
                eye,
                target,
                fov_y_degrees: args.fov,
                ortho: args.ortho,
            };
            if !eye.is_usable() {
                return Err(CliError::Usage(
                    "--eye and --target must differ and not look straight up or down".into(),
                ));
            }
            Some(eye)
        }
        _ => None,
    };
    let options = ViewerOptions {
        scene: args.scene.clone(),
        eye,
        ortho: args.ortho,
        time: args.time,
        play: !args.paused,
        settings: DrawSettings {
            mode: args.mode.into(),
            anti_alias: !args.no_aa,
            aa_method: bspaint::raster::AaMethod::default(),
            front_to_back: !args.back_to_front,
            shading: args.shade.into(),
            cull_back_faces: args.cull_back_faces,
            step: args.step,
            opacity: args.opacity,
            edges: args.edges.style(),
        },
        heuristic: HeuristicChoice::from(args.heuristic),
        window_size: (args.size.0 as f32, args.size.1 as f32),
        screenshot: args.screenshot.clone(),
        play_frames: args.play_frames,
    };
    Ok(bspaint::viewer::run(options)?)
}
