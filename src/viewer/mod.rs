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
//! figures), [`jobs`] (background loading and building), `app` (state and frame loop)
//! and `panel` (the side panel, menus and status bar).

mod app;
pub mod eye;
pub mod jobs;
mod panel;
pub mod picture;

pub use app::ViewerApp;
pub use eye::Eye;
pub use picture::{DrawSettings, FrameFigures, Mode, StepInfo};

use std::path::PathBuf;

use crate::Heuristic;

/// How the viewer starts.
#[derive(Clone, Debug)]
pub struct ViewerOptions {
    /// The scene: an OBJ path or a built-in scene's name.
    pub scene: String,
    /// The eye to start from; `None` frames the scene as `bspaint render` does.
    pub eye: Option<Eye>,
    /// The first mode and drawing options.
    pub settings: DrawSettings,
    /// The heuristic the first tree is built with.
    pub heuristic: HeuristicChoice,
    /// The window's inner size in points.
    pub window_size: (f32, f32),
    /// Save a screenshot of the window here once the scene is shown, then quit.
    pub screenshot: Option<PathBuf>,
}

impl Default for ViewerOptions {
    fn default() -> Self {
        Self {
            scene: "teapot".into(),
            eye: None,
            settings: DrawSettings::default(),
            heuristic: HeuristicChoice::from(Heuristic::default()),
            window_size: (1280.0, 800.0),
            screenshot: None,
        }
    }
}

/// The heuristic picker's state: which family, and every family's parameter, so that
/// switching back and forth keeps what was typed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeuristicChoice {
    /// The family chosen.
    pub family: Family,
    /// Candidates per node for [`Family::Sampled`].
    pub k: u32,
    /// Split weight for [`Family::Weighted`] and [`Family::Pilot`].
    pub weight: f64,
    /// Seed for the randomised families.
    pub seed: u64,
}

/// A heuristic family, without its parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// [`Heuristic::FewestSplits`].
    FewestSplits,
    /// [`Heuristic::Sampled`].
    Sampled,
    /// [`Heuristic::Weighted`].
    Weighted,
    /// [`Heuristic::Pilot`].
    Pilot,
    /// [`Heuristic::Balanced`].
    Balanced,
    /// [`Heuristic::First`].
    First,
    /// [`Heuristic::Random`].
    Random,
}

impl Family {
    /// Every family, in the picker's order.
    pub const ALL: [Family; 7] = [
        Family::FewestSplits,
        Family::Sampled,
        Family::Weighted,
        Family::Pilot,
        Family::Balanced,
        Family::First,
        Family::Random,
    ];

    /// The family's name as the command line spells it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Family::FewestSplits => "fewest-splits",
            Family::Sampled => "sampled",
            Family::Weighted => "weighted",
            Family::Pilot => "pilot",
            Family::Balanced => "balanced",
            Family::First => "first",
            Family::Random => "random",
        }
    }
}

impl HeuristicChoice {
    /// The heuristic chosen.
    #[must_use]
    pub fn heuristic(&self) -> Heuristic {
        match self.family {
            Family::FewestSplits => Heuristic::FewestSplits,
            Family::Sampled => Heuristic::Sampled { k: self.k.max(1) },
            Family::Weighted => Heuristic::Weighted {
                weight: self.weight.max(0.0),
            },
            Family::Pilot => Heuristic::Pilot {
                weight: self.weight.max(0.0),
            },
            Family::Balanced => Heuristic::Balanced,
            Family::First => Heuristic::First,
            Family::Random => Heuristic::Random,
        }
    }
}

impl From<Heuristic> for HeuristicChoice {
    fn from(heuristic: Heuristic) -> Self {
        let mut choice = Self {
            family: Family::FewestSplits,
            k: 32,
            weight: 8.0,
            seed: 0,
        };
        choice.family = match heuristic {
            Heuristic::FewestSplits => Family::FewestSplits,
            Heuristic::Sampled { k } => {
                choice.k = k;
                Family::Sampled
            }
            Heuristic::Weighted { weight } => {
                choice.weight = weight;
                Family::Weighted
            }
            Heuristic::Pilot { weight } => {
                choice.weight = weight;
                Family::Pilot
            }
            Heuristic::Balanced => Family::Balanced,
            Heuristic::First => Family::First,
            Heuristic::Random => Family::Random,
        };
        choice
    }
}

/// The window could not be opened or the scripted screenshot could not be saved.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// eframe could not open a window (no display, no OpenGL).
    #[error("cannot open the viewer window: {0}")]
    Window(String),
    /// The screenshot asked for could not be saved.
    #[error("screenshot: {0}")]
    Screenshot(String),
    /// A scripted screenshot was asked for, but the scene could not be loaded or built.
    #[error("{0}")]
    Scene(String),
}

/// The window error, with what to do when there is no display at all.
fn with_display_hint(message: String) -> String {
    let no_display = ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"]
        .iter()
        .all(|v| std::env::var_os(v).is_none_or(|s| s.is_empty()));
    if no_display {
        format!(
            "{message}\n  no display is set: run it on a desktop, or headless under Xvfb \
             (xvfb-run bspaint view ...)"
        )
    } else {
        message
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
    let exit_error = std::sync::Arc::new(std::sync::Mutex::new(None::<ViewerError>));
    let slot = std::sync::Arc::clone(&exit_error);
    eframe::run_native(
        "bspaint",
        native,
        Box::new(move |cc| {
            let mut app = ViewerApp::new(&cc.egui_ctx, options);
            app.exit_error = slot;
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| ViewerError::Window(with_display_hint(e.to_string())))?;
    let failed = exit_error.lock().ok().and_then(|mut e| e.take());
    failed.map_or(Ok(()), Err)
}
