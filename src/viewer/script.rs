//! A scripted screenshot (`bspaint view --screenshot FILE`): wait for the scene and a few
//! warm frames of it, ask the backend for the window's pixels, save them, print where the
//! picture is and the camera flags that reproduce it with `bspaint render`, and close.
//!
//! The script only looks at what the app shows ([`Status`]) and says what to do next
//! ([`Next`]); the app does it.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use egui::{ColorImage, Rect};

use super::ViewerError;
use super::eye::Eye;

/// Frames of the scene drawn before the screenshot is taken, so that the figures on it are
/// a warm frame's, not the first one's (allocations).
const WARM_UP_FRAMES: u32 = 6;

/// A screenshot on its way: asked for, then received, then saved.
pub(super) enum Script {
    Waiting {
        path: PathBuf,
        frames_shown: u32,
        warm_up: u32,
    },
    Requested {
        path: PathBuf,
        slot: Arc<Mutex<Option<Arc<ColorImage>>>>,
    },
    Done,
}

/// What the script sees of the app this frame.
pub(super) struct Status {
    /// A background job is still running.
    pub busy: bool,
    /// The last job failed and left nothing to show.
    pub failed: bool,
    /// The picture shown, if any.
    pub shown: Option<Shown>,
}

/// Where the picture is and what it shows, for the lines printed with the screenshot.
#[derive(Clone, Copy, Debug)]
pub(super) struct Shown {
    /// The picture's place in the window, in points.
    pub rect: Rect,
    /// Its size in pixels.
    pub size: (u32, u32),
    /// The eye it was drawn from.
    pub eye: Eye,
    /// Where the figures were drawn over it, in points.
    pub overlay: Option<Rect>,
}

/// What the app is to do for the script.
#[derive(Debug)]
pub(super) enum Next {
    /// Nothing yet: look again next frame.
    Wait,
    /// Draw the same picture again next frame (warming up).
    Redraw,
    /// The scene failed to load or build: exit with its error, writing nothing.
    FailWithSceneError,
    /// Close the window; exit with this error, if any.
    Close(Option<ViewerError>),
}

impl Script {
    /// A script that saves a screenshot to `path` after `warm_up` frames of the scene
    /// (at least [`WARM_UP_FRAMES`]).
    pub(super) fn new(path: PathBuf, warm_up: u32) -> Self {
        Script::Waiting {
            path,
            frames_shown: 0,
            warm_up: warm_up.max(WARM_UP_FRAMES),
        }
    }

    /// One frame of the script.
    pub(super) fn step(&mut self, ctx: &egui::Context, status: &Status) -> Next {
        let (next, state) = match std::mem::replace(self, Script::Done) {
            Script::Waiting {
                path,
                frames_shown,
                warm_up,
            } => Self::wait(ctx, status, path, (frames_shown, warm_up)),
            Script::Requested { path, slot } => Self::save_when_received(ctx, status, path, slot),
            Script::Done => (Next::Wait, Script::Done),
        };
        *self = state;
        next
    }

    fn wait(
        ctx: &egui::Context,
        status: &Status,
        path: PathBuf,
        (frames_shown, warm_up): (u32, u32),
    ) -> (Next, Script) {
        if !status.busy && status.shown.is_none() && status.failed {
            // Nothing to show and nothing coming: a script wants the error and a failing
            // exit, not a picture of it.
            return (Next::FailWithSceneError, Script::Done);
        }
        if status.busy || status.shown.is_none() {
            let waiting = Script::Waiting {
                path,
                frames_shown,
                warm_up,
            };
            return (Next::Wait, waiting);
        }
        if frames_shown < warm_up {
            let waiting = Script::Waiting {
                path,
                frames_shown: frames_shown + 1,
                warm_up,
            };
            return (Next::Redraw, waiting);
        }
        let slot = Arc::new(Mutex::new(None));
        let (filled, wake) = (Arc::clone(&slot), ctx.clone());
        ctx.request_screenshot(move |image| {
            if let Ok(mut filled) = filled.lock() {
                *filled = Some(image);
            }
            wake.request_repaint();
        });
        (Next::Wait, Script::Requested { path, slot })
    }

    fn save_when_received(
        ctx: &egui::Context,
        status: &Status,
        path: PathBuf,
        slot: Arc<Mutex<Option<Arc<ColorImage>>>>,
    ) -> (Next, Script) {
        let image = slot.lock().ok().and_then(|mut s| s.take());
        let Some(image) = image else {
            return (Next::Wait, Script::Requested { path, slot });
        };
        let saved = save(&path, &image, ctx.pixels_per_point(), status.shown.as_ref());
        (Next::Close(saved.err()), Script::Done)
    }
}

/// Saves the window's pixels and prints where the picture is and the camera flags that
/// reproduce it with `bspaint render`.
fn save(
    path: &std::path::Path,
    image: &ColorImage,
    ppp: f32,
    shown: Option<&Shown>,
) -> Result<(), ViewerError> {
    let [w, h] = image.size;
    let rgba: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    crate::output::write_rgba_png(path, w as u32, h as u32, &rgba)
        .map_err(ViewerError::Screenshot)?;
    if let Some(shown) = shown {
        let px = |v: f32| (v * ppp).round() as u32;
        let r = shown.rect;
        println!(
            "picture={},{},{},{}",
            px(r.min.x),
            px(r.min.y),
            shown.size.0,
            shown.size.1
        );
        match shown.overlay {
            Some(o) => println!(
                "overlay={},{},{},{}",
                px(o.min.x),
                px(o.min.y),
                px(o.max.x) - px(o.min.x),
                px(o.max.y) - px(o.min.y)
            ),
            None => println!("overlay=none"),
        }
        let e = shown.eye;
        let projection = match e.ortho {
            Some(height) => format!("--ortho {height}"),
            None => format!("--fov {}", e.fov_y_degrees),
        };
        println!(
            "camera=--eye {},{},{} --target {},{},{} {projection} --size {}x{}",
            e.eye.x,
            e.eye.y,
            e.eye.z,
            e.target.x,
            e.target.y,
            e.target.z,
            shown.size.0,
            shown.size.1
        );
    }
    println!("screenshot={}", path.display());
    Ok(())
}
