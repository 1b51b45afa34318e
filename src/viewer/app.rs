//! The viewer application: its state, the frame loop, the picture and the eye controls.
//!
//! Each frame: take the finished background job if there is one, read the keys that fly
//! the eye, lay out the menus and the side panel and apply the actions they return, then
//! draw the picture if anything it depends on changed (eye, settings, size, tree) and hand
//! it to egui's texture in place. Nothing is rebuilt when only the eye moves.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;
use std::time::Instant;

use egui::{Color32, ColorImage, Key, PointerButton, Rect, Sense, TextureHandle, TextureOptions};

use super::eye::Eye;
use super::jobs::{Built, Job, JobError, Task};
use super::panel::{self, Action, Controls, PanelInput, PanelState};
use super::picture::{DrawSettings, FrameFigures, PictureMaker, Source, StepInfo};
use super::playback::{Playback, PlaybackState, SPEEDS};
use super::script::{self, Next, Script};
use super::{ViewerError, ViewerOptions};

/// Base flying speed, in bounding-box diagonals per second; Shift flies four times as fast.
const FLY_SPEED: f64 = 0.25;
/// The nearest the dolly brings the eye to the target, in bounding-box diagonals.
const MIN_DOLLY: f64 = 0.01;

/// Everything the picture depends on: when none of it changes, the last one is reused.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PictureKey {
    eye: Eye,
    settings: DrawSettings,
    size: (u32, u32),
    generation: u64,
    /// An animated scene's time.
    time: Option<f64>,
}

/// The last picture drawn, as shown.
struct Shown {
    key: PictureKey,
    image: Arc<ColorImage>,
    figures: FrameFigures,
    step: Option<StepInfo>,
    /// Where it is on the screen, in points.
    rect: Rect,
}

/// The bspaint viewer as an eframe app.
pub struct ViewerApp {
    built: Option<Built>,
    /// Bumped whenever `built` changes, so that the picture is redrawn.
    generation: u64,
    /// The eye, drawing settings, heuristic choice and overlay toggle.
    controls: Controls,
    job: Option<Job>,
    /// The message in the error box.
    error: Option<String>,
    /// The last job's failure, until a job succeeds: a scripted screenshot exits with it.
    failed_job: Option<JobError>,
    panel: PanelState,
    maker: PictureMaker,
    texture: Option<TextureHandle>,
    shown: Option<Shown>,
    /// Smoothed frames per second while the picture is being redrawn.
    fps: Option<f64>,
    /// Where the figures were drawn over the picture in the last frame, in points.
    overlay: Option<Rect>,
    /// Draw the picture again next frame even if nothing changed (screenshot warm-up).
    redraw: bool,
    last_redraw: Option<Instant>,
    script: Option<Script>,
    /// The eye asked for on the command line, used for the first scene instead of the
    /// framing one.
    initial_eye: Option<Eye>,
    /// The orthographic height asked for on the command line, for the first scene.
    initial_ortho: Option<f64>,
    /// The time every scene loaded is posed at (animated scenes only).
    time: f64,
    /// Whether an animated scene plays as soon as it is loaded.
    play: bool,
    /// Whether a scripted screenshot plays the animation while it warms up.
    play_frames: bool,
    /// An animated scene's frame and clock.
    playback: Option<Playback>,
    /// Set when a scripted screenshot failed: the process exits with this error.
    pub(super) exit_error: Rc<RefCell<Option<ViewerError>>>,
    wake: egui::Context,
}

impl ViewerApp {
    /// The app, starting to load `options.scene` in the background.
    #[must_use]
    pub fn new(ctx: &egui::Context, options: ViewerOptions) -> Self {
        let mut app = Self {
            built: None,
            generation: 0,
            controls: Controls {
                eye: Eye {
                    eye: glam::DVec3::new(0.0, 0.0, 1.0),
                    target: glam::DVec3::ZERO,
                    fov_y_degrees: crate::camera::DEFAULT_FOV_Y,
                    ortho: None,
                },
                settings: options.settings,
                choice: options.heuristic,
                show_overlay: true,
            },
            job: None,
            error: None,
            failed_job: None,
            panel: PanelState {
                path_field: options.scene.clone(),
            },
            maker: PictureMaker::default(),
            texture: None,
            shown: None,
            fps: None,
            overlay: None,
            redraw: false,
            last_redraw: None,
            script: options
                .screenshot
                .map(|path| Script::new(path, options.play_frames.unwrap_or(0))),
            play_frames: options.play_frames.is_some(),
            initial_eye: options.eye,
            initial_ortho: options.ortho,
            time: options.time,
            play: options.play,
            playback: None,
            exit_error: Rc::new(RefCell::new(None)),
            wake: ctx.clone(),
        };
        app.start(Task::Load(options.scene));
        app
    }

    /// Starts a background job, replacing (and so cancelling) any running one.
    fn start(&mut self, task: Task) {
        let scene = self.built.as_ref().map(|b| {
            let animated = b.animation.as_ref().map(|a| Arc::clone(&a.animated));
            (Arc::clone(&b.scene), animated)
        });
        let wake = self.wake.clone();
        self.job = Some(Job::start(
            task,
            scene,
            self.controls.choice.heuristic(),
            (self.controls.choice.seed, self.controls.choice.free_planes),
            self.time,
            move || wake.request_repaint(),
        ));
    }

    /// Blocks until the background job (if any) is done and takes its result: for tests
    /// and scripted screenshots, which must not depend on how fast the machine is.
    pub fn wait_for_jobs(&mut self) {
        if let Some(job) = self.job.take() {
            let outcome = job.wait();
            self.take_outcome(outcome);
        }
    }

    /// The scene and tree shown, if any is loaded.
    #[must_use]
    pub fn built(&self) -> Option<&Built> {
        self.built.as_ref()
    }

    /// The eye.
    #[must_use]
    pub fn eye(&self) -> Eye {
        self.controls.eye
    }

    /// The drawing settings.
    #[must_use]
    pub fn settings(&self) -> DrawSettings {
        self.controls.settings
    }

    /// The last error shown in the window, if it is still shown.
    #[must_use]
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The figures of the last picture drawn.
    #[must_use]
    pub fn figures(&self) -> Option<FrameFigures> {
        self.shown.as_ref().map(|s| s.figures)
    }

    /// The last picture drawn, pixel for pixel as handed to egui.
    #[must_use]
    pub fn picture(&self) -> Option<Arc<ColorImage>> {
        self.shown.as_ref().map(|s| Arc::clone(&s.image))
    }

    /// Where the picture is in the window, in points.
    #[must_use]
    pub fn picture_rect(&self) -> Option<Rect> {
        self.shown.as_ref().map(|s| s.rect)
    }

    /// Where the step-through stopped in the last picture.
    #[must_use]
    pub fn step_info(&self) -> Option<StepInfo> {
        self.shown.as_ref().and_then(|s| s.step)
    }

    /// Puts the eye back where a new scene starts, keeping the projection's kind: an
    /// orthographic view stays orthographic, as high as the framing perspective shows.
    pub fn reset_eye(&mut self) {
        if let Some(built) = &self.built
            && let Ok(mut eye) = Eye::for_scene(&built.scene)
        {
            eye.set_orthographic(self.controls.eye.ortho.is_some());
            self.controls.eye = eye;
        }
    }

    fn poll_job(&mut self) {
        let Some(job) = &mut self.job else {
            return;
        };
        if let Some(outcome) = job.poll() {
            self.job = None;
            self.take_outcome(outcome);
        }
    }

    fn take_outcome(&mut self, outcome: Result<Built, JobError>) {
        match outcome {
            Ok(built) => {
                let had_scene = self.built.is_some();
                let new_scene = self
                    .built
                    .as_ref()
                    .is_none_or(|old| !Arc::ptr_eq(&old.scene, &built.scene));
                self.panel.path_field = built.scene.name().to_owned();
                self.start_playback(&built, new_scene);
                self.built = Some(built);
                self.generation += 1;
                self.error = None;
                self.failed_job = None;
                if new_scene {
                    if had_scene {
                        // A step count means nothing in another scene's order.
                        self.controls.settings.step = None;
                    }
                    match self.initial_eye.take() {
                        Some(eye) if eye.is_usable() => self.controls.eye = eye,
                        _ => self.reset_eye(),
                    }
                    if let Some(height) = self.initial_ortho.take() {
                        self.controls.eye.ortho = Some(height);
                    }
                }
            }
            Err(failure) => {
                self.error = Some(failure.to_string());
                self.failed_job = Some(failure);
            }
        }
    }

    /// A playback for an animated scene: from the loading time for a new scene, from
    /// where it was for a rebuilt one. It plays at once unless asked not to, and for a
    /// scripted screenshot only if asked to play frames first (else the screenshot shows
    /// the time asked for).
    fn start_playback(&mut self, built: &Built, new_scene: bool) {
        let Some(trees) = &built.animation else {
            self.playback = None;
            return;
        };
        let previous = self.playback.take().filter(|_| !new_scene);
        let time = previous.as_ref().map_or(self.time, Playback::time);
        let mut playback =
            Playback::new(Arc::clone(&trees.animated), Arc::clone(&trees.moving), time);
        playback.playing = previous.as_ref().map_or(
            self.play && (self.script.is_none() || self.play_frames),
            |p| p.playing,
        );
        playback.speed = previous.as_ref().map_or(1.0, |p| p.speed);
        self.playback = Some(playback);
    }

    /// The playback's state, for the controls and tests.
    #[must_use]
    pub fn playback(&self) -> Option<PlaybackState> {
        self.playback.as_ref().map(Playback::state)
    }

    /// Moves an animated scene's clock on by the frame's time and brings its frame there.
    fn advance_playback(&mut self, ctx: &egui::Context) {
        let Some(playback) = &mut self.playback else {
            return;
        };
        playback.tick(f64::from(ctx.input(|i| i.stable_dt).min(0.1)));
        if let Err(e) = playback.update() {
            playback.playing = false;
            self.error = Some(format!("t = {:.3} s: {e}", playback.time()));
        }
        if playback.playing {
            ctx.request_repaint();
        }
    }

    /// Does what the controls asked for.
    fn apply(&mut self, actions: Vec<Action>) {
        for action in actions {
            match action {
                Action::Start(task) => self.start(task),
                Action::CancelJob => self.job = None,
                Action::ResetEye => self.reset_eye(),
                Action::DismissError => self.error = None,
                Action::SetEye(eye) => self.controls.eye = eye,
                Action::SetSettings(settings) => self.controls.settings = settings,
                Action::SetChoice(choice) => self.controls.choice = choice,
                Action::ShowOverlay(show) => self.controls.show_overlay = show,
                Action::Play(playing) => {
                    if let Some(p) = &mut self.playback {
                        p.playing = playing;
                    }
                }
                Action::Seek(time) => {
                    if let Some(p) = &mut self.playback {
                        p.seek(time);
                    }
                }
                Action::SetSpeed(speed) => {
                    if let Some(p) = &mut self.playback {
                        p.speed = speed.clamp(*SPEEDS.start(), *SPEEDS.end());
                    }
                }
            }
        }
    }

    /// What the controls show this frame.
    fn panel_input(&self) -> PanelInput<'_> {
        PanelInput {
            built: self.built.as_ref(),
            job: self.job.as_ref(),
            error: self.error.clone(),
            controls: self.controls,
            figures: self.figures(),
            step: self.step_info(),
            fps: self.fps,
            playback: self.playback(),
        }
    }

    /// WASD / Q E flying, Shift for speed, R to reset: only while no text field has the
    /// keyboard.
    fn fly_by_keys(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let Some(built) = &self.built else {
            return;
        };
        let scale = built.scene.bounds().diagonal().max(f64::MIN_POSITIVE);
        let (ahead, sideways, upwards, fast, dt, reset) = ctx.input(|i| {
            let axis = |plus: Key, minus: Key| {
                f64::from(u8::from(i.key_down(plus))) - f64::from(u8::from(i.key_down(minus)))
            };
            (
                axis(Key::W, Key::S),
                axis(Key::D, Key::A),
                axis(Key::E, Key::Q),
                i.modifiers.shift,
                f64::from(i.stable_dt.min(0.1)),
                i.key_pressed(Key::R),
            )
        });
        if reset {
            self.reset_eye();
        }
        if ahead != 0.0 || sideways != 0.0 || upwards != 0.0 {
            let speed = FLY_SPEED * scale * if fast { 4.0 } else { 1.0 };
            let step = speed * dt;
            self.controls
                .eye
                .fly(ahead * step, sideways * step, upwards * step);
            // Keys held down move the eye every frame, input or not.
            ctx.request_repaint();
        }
    }

    fn open_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        if let Some(file) = dropped.first() {
            self.start(Task::Load(file.path().display().to_string()));
        }
    }

    /// The picture: eye control on it, redrawn when its key changed.
    fn central(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        let ppp = ui.pixels_per_point();
        let size = (
            ((rect.width() * ppp).round() as u32).max(1),
            ((rect.height() * ppp).round() as u32).max(1),
        );
        let rect = Rect::from_min_size(
            rect.min,
            egui::vec2(size.0 as f32 / ppp, size.1 as f32 / ppp),
        );
        let response = ui.allocate_rect(rect, Sense::click_and_drag());
        self.steer_by_mouse(ui, &response, f64::from(size.1) / f64::from(ppp));
        self.redraw_if_needed(ui.ctx(), size, rect);
        match (&self.texture, &self.shown) {
            (Some(texture), Some(_)) => {
                let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                ui.painter().image(texture.id(), rect, uv, Color32::WHITE);
                if self.controls.settings.mode == super::Mode::Split {
                    let x = rect.min.x + (size.0 / 2) as f32 / ppp;
                    ui.painter().vline(
                        x,
                        rect.y_range(),
                        egui::Stroke::new(1.0, Color32::from_gray(60)),
                    );
                }
            }
            _ => centred_text(ui, rect, "loading…", 20.0, Color32::GRAY),
        }
        self.overlay = match &self.shown {
            Some(shown) if self.controls.show_overlay => Some(heads_up(
                ui,
                rect,
                &shown.figures,
                self.fps,
                self.playback(),
            )),
            _ => None,
        };
        let hovering = ui.ctx().input(|i| !i.raw.hovered_files.is_empty());
        if hovering {
            ui.painter()
                .rect_filled(rect, 0.0, Color32::from_black_alpha(160));
            centred_text(
                ui,
                rect,
                "drop an OBJ file to open it",
                24.0,
                Color32::WHITE,
            );
        }
    }

    fn steer_by_mouse(&mut self, ui: &egui::Ui, response: &egui::Response, height: f64) {
        let before = self.controls.eye;
        let delta = response.drag_delta();
        let (dx, dy) = (f64::from(delta.x), f64::from(delta.y));
        if response.dragged_by(PointerButton::Primary) {
            self.controls.eye.orbit(dx, dy);
        } else if response.dragged_by(PointerButton::Secondary)
            || response.dragged_by(PointerButton::Middle)
        {
            self.controls.eye.pan(dx, dy, height);
        }
        if response.hovered() {
            let scroll = ui.ctx().input(|i| i.smooth_scroll_delta().y);
            if scroll != 0.0
                && let Some(built) = &self.built
            {
                let min = MIN_DOLLY * built.scene.bounds().diagonal();
                self.controls.eye.dolly(f64::from(scroll), min);
            }
        }
        if !self.controls.eye.is_usable() {
            self.controls.eye = before;
        }
    }

    fn redraw_if_needed(&mut self, ctx: &egui::Context, size: (u32, u32), rect: Rect) {
        let Some(built) = &self.built else {
            return;
        };
        let key = PictureKey {
            eye: self.controls.eye,
            settings: self.controls.settings,
            size,
            generation: self.generation,
            time: self.playback.as_ref().map(Playback::time),
        };
        if let Some(shown) = &mut self.shown
            && shown.key == key
            && !std::mem::take(&mut self.redraw)
        {
            shown.rect = rect;
            return;
        }
        // An animated scene's depth range is fitted to where it goes over time.
        let bounds = self
            .playback
            .as_ref()
            .map_or(built.scene.bounds(), Playback::reach);
        let camera = match self.controls.eye.camera(bounds, size) {
            Ok(camera) => camera,
            Err(e) => {
                self.error = Some(format!("camera: {e}"));
                return;
            }
        };
        let settings = &self.controls.settings;
        let picture = match &mut self.playback {
            None => self
                .maker
                .make(Source::Tree(&built.tree), &built.scene, &camera, settings),
            Some(playback) => {
                // The painter needs only the materials (the same at every time); the
                // references and the outlines need every polygon where it is now.
                let posed = settings.mode != super::Mode::Painter || settings.edges.is_some();
                let scene = match posed {
                    true => match playback.posed() {
                        Ok(scene) => scene,
                        Err(e) => {
                            self.error = Some(e.to_string());
                            return;
                        }
                    },
                    false => Arc::clone(&built.scene),
                };
                let source = Source::Moving(playback.frame());
                self.maker.make(source, &scene, &camera, settings)
            }
        };
        let image = Arc::new(picture.image);
        match &mut self.texture {
            Some(texture) => texture.set(Arc::clone(&image), TextureOptions::NEAREST),
            None => {
                self.texture = Some(ctx.load_texture(
                    "bspaint-picture",
                    Arc::clone(&image),
                    TextureOptions::NEAREST,
                ));
            }
        }
        let now = Instant::now();
        if let Some(last) = self.last_redraw {
            let rate = 1.0 / now.duration_since(last).as_secs_f64().max(1e-6);
            // Idle gaps are not frames: only count a redraw soon after the previous one.
            if rate > 2.0 {
                self.fps = Some(self.fps.map_or(rate, |fps| 0.8 * fps + 0.2 * rate));
            }
        }
        self.last_redraw = Some(now);
        self.shown = Some(Shown {
            key,
            image,
            figures: picture.figures,
            step: picture.step,
            rect,
        });
    }

    /// Drives a scripted screenshot one frame on.
    fn run_script(&mut self, ctx: &egui::Context) {
        let Some(script) = &mut self.script else {
            return;
        };
        let status = script::Status {
            busy: self.job.is_some(),
            failed: self.failed_job.is_some(),
            shown: self.shown.as_ref().map(|s| script::Shown {
                rect: s.rect,
                size: s.key.size,
                eye: s.key.eye,
                overlay: self.overlay,
            }),
        };
        match script.step(ctx, &status) {
            Next::Wait => {}
            Next::Redraw => self.redraw = true,
            Next::FailWithSceneError => {
                if let Some(failure) = self.failed_job.take() {
                    self.fail_with(ViewerError::Scene(failure));
                }
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            Next::Close(error) => {
                if let Some(error) = error {
                    self.fail_with(error);
                }
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        ctx.request_repaint();
    }

    /// Records why the process is to exit with an error once the window closes.
    fn fail_with(&self, error: ViewerError) {
        *self.exit_error.borrow_mut() = Some(error);
    }
}

/// A line of text in the middle of `rect`.
fn centred_text(ui: &egui::Ui, rect: Rect, text: &str, size: f32, colour: Color32) {
    let font = egui::FontId::proportional(size);
    ui.painter().text(
        rect.center(),
        egui::Align2::CENTER_CENTER,
        text,
        font,
        colour,
    );
}

/// One line of frame figures over the picture's top-left corner, so that they stay in
/// sight while the eye moves. Returns the rectangle it covers.
fn heads_up(
    ui: &egui::Ui,
    rect: Rect,
    figures: &FrameFigures,
    fps: Option<f64>,
    playback: Option<PlaybackState>,
) -> Rect {
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    let mut parts = Vec::new();
    if let Some(p) = playback {
        let mut text = format!("t {:.2} s", p.time);
        if let Some(u) = p.update {
            text += &format!(" update {:.1} ms ({} splits)", ms(u.duration), u.splits);
        }
        parts.push(text);
    }
    if let Some(p) = figures.painter {
        parts.push(format!(
            "painter {:.1} ms (walk {:.1}, project {:.1}, fill {:.1})",
            ms(p.total()),
            ms(p.order),
            ms(p.project),
            ms(p.fill)
        ));
    }
    if let Some(z) = figures.zbuffer {
        parts.push(format!("z-buffer {:.1} ms", ms(z.total())));
    }
    if let Some(a) = figures.abuffer {
        parts.push(format!("A-buffer {:.1} ms", ms(a.total())));
    }
    if let Some((interior, differing)) = figures.interior {
        parts.push(format!("interior mismatch {differing} of {interior} px"));
    }
    if let Some(fps) = fps {
        parts.push(format!("{fps:.0} fps"));
    }
    let text = parts.join("  ·  ");
    let font = egui::FontId::monospace(12.0);
    let at = rect.min + egui::vec2(8.0, 6.0);
    let galley = ui.painter().layout_no_wrap(text, font, Color32::WHITE);
    let backdrop = Rect::from_min_size(at, galley.size()).expand(4.0);
    ui.painter()
        .rect_filled(backdrop, 3.0, Color32::from_black_alpha(150));
    ui.painter().galley(at, galley, Color32::WHITE);
    backdrop
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.poll_job();
        self.open_dropped_files(&ctx);
        self.fly_by_keys(&ctx);
        self.advance_playback(&ctx);
        if self.job.is_some() {
            // Progress moves without input; look again soon.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        let mut actions = panel::menu_bar(ui);
        panel::status_bar(&self.panel_input(), ui);
        let mut panel_state = std::mem::take(&mut self.panel);
        let input = self.panel_input();
        actions.extend(panel::side_panel(&input, &mut panel_state, ui));
        self.panel = panel_state;
        self.apply(actions);
        egui::CentralPanel::no_frame().show(ui, |ui| self.central(ui));
        self.run_script(&ctx);
    }
}
