//! The interactive viewer (`bspaint view`), behind the default-on `viewer` feature.
//!
//! An eframe/egui window whose picture is the painter's tiny-skia pixmap at the panel's
//! size in physical pixels, handed to one egui texture that is updated in place. The eye
//! orbits, pans, dollies and flies ([`Eye`]); the picture is the painter's, the
//! z-buffer's, their difference or both side by side ([`Mode`]); a step-through draws
//! only the first `k` fragments of the back-to-front order; scenes load and trees build
//! on a background thread ([`jobs`]), so the window never stalls.
//!
//! The modules: [`eye`] (camera motion, no egui), [`picture`] (one frame's pixels and
//! figures), [`jobs`] (background loading and building), `app` (state, frame loop, eye
//! controls), `panel` (the side panel, menus and status bar, which read a snapshot of the
//! app and return actions for it to apply) and `script` (a scripted
//! screenshot). Imports run one way: `app` uses the others, none of them uses `app`.

mod app;
pub mod eye;
pub mod jobs;
mod panel;
pub mod picture;
pub mod playback;
mod script;

pub use app::ViewerApp;
pub use eye::Eye;
pub use jobs::JobError;
pub use picture::{DrawSettings, FrameFigures, Mode, StepInfo};
pub use playback::PlaybackState;

use std::path::PathBuf;

use crate::Heuristic;
use crate::bsp::{HeuristicFamily, Parameter};
use crate::output::OutputError;

/// How the viewer starts.
#[derive(Clone, Debug)]
pub struct ViewerOptions {
    /// The scene: an OBJ path or a built-in scene's name.
    pub scene: String,
    /// The eye to start from; `None` frames the scene as `bspaint render` does.
    pub eye: Option<Eye>,
    /// Start orthographic with a view volume this many scene units high (`--ortho H`),
    /// whether or not `eye` is given.
    pub ortho: Option<f64>,
    /// The time an animated scene is posed at, in seconds (`--time T`).
    pub time: f64,
    /// Whether an animated scene plays from `time` at once (`false` with `--paused`; a
    /// scripted screenshot never plays).
    pub play: bool,
    /// The first mode and drawing options.
    pub settings: DrawSettings,
    /// The heuristic the first tree is built with.
    pub heuristic: HeuristicChoice,
    /// The window's inner size in points.
    pub window_size: (f32, f32),
    /// Save a screenshot of the window here once the scene is shown, then quit.
    pub screenshot: Option<PathBuf>,
    /// For a screenshot of an animated scene: play it for this many frames first, so
    /// that the figures on the screenshot are those of the animation playing.
    pub play_frames: Option<u32>,
}

impl Default for ViewerOptions {
    fn default() -> Self {
        Self {
            scene: "teapot".into(),
            eye: None,
            ortho: None,
            time: 0.0,
            play: true,
            settings: DrawSettings::default(),
            heuristic: HeuristicChoice::from(Heuristic::default()),
            window_size: (1280.0, 800.0),
            screenshot: None,
            play_frames: None,
        }
    }
}

/// The heuristic picker's state: which family, and a value for each kind of parameter, so
/// that switching back and forth keeps what was typed. The families are the tree's own
/// table, [`Heuristic::FAMILIES`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeuristicChoice {
    /// The family chosen: an index into [`Heuristic::FAMILIES`].
    pub family: usize,
    /// Candidates per node, for the families that take [`Parameter::Candidates`].
    pub k: u32,
    /// The split weight, for the families that take [`Parameter::Weight`].
    pub weight: f64,
    /// Seed for the randomised families.
    pub seed: u64,
    /// Free planes between parts that lie apart before the heuristic chooses any plane
    /// (see [`BuildOptions::separate`](crate::BuildOptions::separate)); off, an
    /// auto-partition.
    pub free_planes: bool,
}

impl HeuristicChoice {
    /// The family chosen.
    #[must_use]
    pub fn family(&self) -> &'static HeuristicFamily {
        &Heuristic::FAMILIES[self.family.min(Heuristic::FAMILIES.len() - 1)]
    }

    /// The heuristic chosen (parameters out of range brought into it).
    #[must_use]
    pub fn heuristic(&self) -> Heuristic {
        let family = self.family();
        let parameter = family.parameter.map(|kind| match kind {
            Parameter::Candidates => f64::from(self.k.max(1)),
            Parameter::Weight if self.weight.is_finite() => self.weight.max(0.0),
            Parameter::Weight => 0.0,
        });
        Heuristic::of_family(family.name, parameter).unwrap_or_default()
    }
}

impl From<Heuristic> for HeuristicChoice {
    fn from(heuristic: Heuristic) -> Self {
        let mut choice = Self {
            family: Heuristic::FAMILIES
                .iter()
                .position(|f| f == heuristic.family())
                .unwrap_or(0),
            k: 32,
            weight: 8.0,
            seed: 0,
            free_planes: true,
        };
        match (heuristic.family().parameter, heuristic.parameter()) {
            (Some(Parameter::Candidates), Some(k)) => choice.k = k as u32,
            (Some(Parameter::Weight), Some(weight)) => choice.weight = weight,
            _ => {}
        }
        choice
    }
}

/// The window could not be opened or the scripted screenshot could not be taken.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// eframe could not open a window (no display, no OpenGL).
    #[error("cannot open the viewer window: {source}{}", display_hint())]
    Window {
        /// What eframe said.
        #[source]
        source: eframe::Error,
    },
    /// The screenshot asked for could not be saved.
    #[error("screenshot: {0}")]
    Screenshot(#[source] OutputError),
    /// A scripted screenshot was asked for, but the scene could not be loaded or built.
    #[error(transparent)]
    Scene(#[from] JobError),
}

/// What to do when there is no display at all (nothing when there is one).
fn display_hint() -> &'static str {
    let no_display = ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"]
        .iter()
        .all(|v| std::env::var_os(v).is_none_or(|s| s.is_empty()));
    if no_display {
        "\n  no display is set: run it on a desktop, or headless under Xvfb \
         (xvfb-run bspaint view ...)"
    } else {
        ""
    }
}

/// Opens the viewer window and runs it until it is closed.
///
/// # Errors
/// If no window can be opened (no display or no OpenGL), or a scripted screenshot could
/// not be taken: its scene failed to load, or the file could not be written.
pub fn run(options: ViewerOptions) -> Result<(), ViewerError> {
    let (width, height) = options.window_size;
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("bspaint")
            .with_inner_size([width, height]),
        ..Default::default()
    };
    let exit_error = std::rc::Rc::new(std::cell::RefCell::new(None::<ViewerError>));
    let slot = std::rc::Rc::clone(&exit_error);
    eframe::run_native(
        "bspaint",
        native,
        Box::new(move |cc| {
            let mut app = ViewerApp::new(&cc.egui_ctx, options);
            app.exit_error = slot;
            Ok(Box::new(app))
        }),
    )
    .map_err(|source| ViewerError::Window { source })?;
    let failed = exit_error.borrow_mut().take();
    failed.map_or(Ok(()), Err)
}
