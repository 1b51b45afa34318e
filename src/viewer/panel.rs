//! The viewer's controls: the menu bar, the side panel (scene, view, step-through, tree,
//! frame figures) and the status bar.
//!
//! They read a snapshot of the app ([`PanelInput`]) and return what the user asked for as
//! [`Action`]s, which the app applies before it draws the picture on the same frame. The
//! only state kept here is the panel's own: the text of the scene field ([`PanelState`]).

use std::time::Duration;

use egui::{Color32, RichText, Ui};

use super::eye::Eye;
use super::jobs::{Built, Job, JobProgress, Task};
use super::picture::{DrawSettings, FrameFigures, StepInfo};
use super::playback::{PlaybackState, SPEEDS};
use super::{HeuristicChoice, Mode};
use crate::Shading;
use crate::bsp::{Heuristic, Parameter};
use crate::raster::{AaMethod, EdgeStyle};
use crate::scene::Opacity;

/// What the user asked for this frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Start a background job (load a scene, rebuild the tree).
    Start(Task),
    /// Stop the background job.
    CancelJob,
    /// Put the eye back where a new scene starts.
    ResetEye,
    /// Hide the error box.
    DismissError,
    /// A new eye (typed into the camera section).
    SetEye(Eye),
    /// New drawing settings.
    SetSettings(DrawSettings),
    /// A new heuristic choice (applied by the next rebuild).
    SetChoice(HeuristicChoice),
    /// Show or hide the figures over the picture.
    ShowOverlay(bool),
    /// Start (`true`) or stop an animated scene's clock.
    Play(bool),
    /// Move an animated scene's clock to this time, seconds.
    Seek(f64),
    /// Play an animated scene this many times real time.
    SetSpeed(f64),
}

/// The values the controls edit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controls {
    /// The eye.
    pub eye: Eye,
    /// The drawing settings.
    pub settings: DrawSettings,
    /// The heuristic picker's state.
    pub choice: HeuristicChoice,
    /// Whether the figures are drawn over the picture.
    pub show_overlay: bool,
}

/// What the controls show: a snapshot of the app for one frame.
pub struct PanelInput<'a> {
    /// The scene and tree, once one is loaded.
    pub built: Option<&'a Built>,
    /// The background job, while one runs.
    pub job: Option<&'a Job>,
    /// The error to show, if any.
    pub error: Option<String>,
    /// The values the controls edit, as they are.
    pub controls: Controls,
    /// The figures of the last picture.
    pub figures: Option<FrameFigures>,
    /// Where the step-through stopped in the last picture.
    pub step: Option<StepInfo>,
    /// Frames per second while the picture is redrawn.
    pub fps: Option<f64>,
    /// An animated scene's clock and last update.
    pub playback: Option<PlaybackState>,
}

/// The panel's own state, kept from frame to frame.
#[derive(Clone, Debug, Default)]
pub struct PanelState {
    /// The text of the scene field.
    pub path_field: String,
}

/// Examples of the generated and hard scene families, for the Scene menu.
const GENERATED_EXAMPLES: &[&str] = &[
    "sphere:3",
    "terrain:40",
    "staircase:200",
    "soup:60",
    "cyclic:12",
    "pierce:8",
    "coplanar:6",
    "slivers:40",
    "depth-range",
    "swarm:16",
    "city:8",
];

/// The controls, listed in the Help menu and the README.
pub const CONTROLS: &[(&str, &str)] = &[
    ("Left drag", "orbit around the target"),
    ("Right or middle drag", "pan"),
    ("Wheel", "dolly towards the target (and on through it)"),
    ("W A S D", "fly forward, left, back, right"),
    ("Q / E", "fly down / up"),
    ("Shift", "fly four times as fast"),
    ("R", "reset the view"),
    ("Drop a file", "open an OBJ"),
];

/// The menu bar: built-in scenes, view reset, the controls.
pub fn menu_bar(ui: &mut Ui) -> Vec<Action> {
    let mut actions = Vec::new();
    egui::Panel::top("menu").show(ui, |ui| {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("Scene", |ui| {
                let listed = crate::scene::BUILTIN_SCENES
                    .iter()
                    .chain(crate::scene::ANIMATED_SCENES);
                for (name, description) in listed {
                    if ui.button(*name).on_hover_text(*description).clicked() {
                        actions.push(Action::Start(Task::Load((*name).to_owned())));
                        ui.close();
                    }
                }
                ui.separator();
                ui.menu_button("Generated", |ui| {
                    for name in GENERATED_EXAMPLES {
                        if ui.button(*name).clicked() {
                            actions.push(Action::Start(Task::Load((*name).to_owned())));
                            ui.close();
                        }
                    }
                });
            });
            ui.menu_button("View", |ui| {
                if ui.button("Reset view (R)").clicked() {
                    actions.push(Action::ResetEye);
                    ui.close();
                }
            });
            ui.menu_button("Help", |ui| {
                egui::Grid::new("controls").show(ui, |ui| {
                    for (input, action) in CONTROLS {
                        ui.label(RichText::new(*input).strong());
                        ui.label(*action);
                        ui.end_row();
                    }
                });
            });
        });
    });
    actions
}

/// The status bar: scene, tree, background work, frame rate.
pub fn status_bar(input: &PanelInput<'_>, ui: &mut Ui) {
    egui::Panel::bottom("status").show(ui, |ui| {
        ui.horizontal(|ui| {
            match input.built {
                Some(built) => ui.label(format!(
                    "{}: {} polygons, {} fragments ({})",
                    built.scene.name(),
                    built.scene.polygons().len(),
                    built.stats.fragments,
                    built.options.heuristic
                )),
                None => ui.label("no scene"),
            };
            if let Some(job) = input.job {
                ui.separator();
                ui.spinner();
                ui.label(&job.description);
            }
            if let Some(fps) = input.fps {
                ui.separator();
                ui.label(format!("{fps:.0} fps"));
            }
        });
    });
}

/// The side panel with every section.
pub fn side_panel(input: &PanelInput<'_>, state: &mut PanelState, ui: &mut Ui) -> Vec<Action> {
    let mut actions = Vec::new();
    egui::Panel::left("controls")
        .resizable(true)
        .default_size(300.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                error_box(input, ui, &mut actions);
                scene_section(input, state, ui, &mut actions);
                animation_section(input, ui, &mut actions);
                view_section(input, ui, &mut actions);
                camera_section(input, ui, &mut actions);
                step_section(input, ui, &mut actions);
                tree_section(input, ui, &mut actions);
                frame_section(input, ui);
            });
        });
    actions
}

fn error_box(input: &PanelInput<'_>, ui: &mut Ui, actions: &mut Vec<Action>) {
    let Some(message) = &input.error else {
        return;
    };
    egui::Frame::new()
        .fill(Color32::from_rgb(120, 20, 20))
        .inner_margin(6.0)
        .corner_radius(4.0)
        .show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                ui.label(RichText::new(format!("Error: {message}")).color(Color32::WHITE));
                if ui.small_button("Dismiss").clicked() {
                    actions.push(Action::DismissError);
                }
            });
        });
}

fn scene_section(
    input: &PanelInput<'_>,
    state: &mut PanelState,
    ui: &mut Ui,
    actions: &mut Vec<Action>,
) {
    ui.heading("Scene");
    ui.horizontal(|ui| {
        let field = ui
            .add(
                egui::TextEdit::singleline(&mut state.path_field)
                    .hint_text("OBJ path or built-in name")
                    .desired_width(190.0),
            )
            .accessible_name("Scene path");
        let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if ui.button("Open").clicked() || entered {
            let source = state.path_field.trim().to_owned();
            actions.push(Action::Start(Task::Load(source)));
        }
    });
    if let Some(built) = input.built {
        let stats = built.scene.stats();
        ui.label(format!(
            "{} faces, {} polygons ({} dropped, {} triangulated)",
            stats.faces,
            built.scene.polygons().len(),
            stats.dropped,
            stats.triangulated
        ));
        for warning in built.scene.warnings().iter().take(3) {
            ui.label(RichText::new(format!("warning: {warning}")).small());
        }
    }
    ui.separator();
}

/// An animated scene's clock: play and pause, the time, the speed, and what the last
/// update (posing the objects and merging them into the static tree) cost.
fn animation_section(input: &PanelInput<'_>, ui: &mut Ui, actions: &mut Vec<Action>) {
    let Some(playback) = input.playback else {
        return;
    };
    ui.heading("Animation");
    ui.horizontal(|ui| {
        let label = if playback.playing { "Pause" } else { "Play" };
        if ui.button(label).clicked() {
            actions.push(Action::Play(!playback.playing));
        }
        let mut time = playback.time;
        let slider = egui::Slider::new(&mut time, 0.0..=playback.duration)
            .text("time (s)")
            .max_decimals(2);
        if ui.add(slider).changed() {
            actions.push(Action::Seek(time));
        }
    });
    let mut speed = playback.speed;
    let slider = egui::Slider::new(&mut speed, SPEEDS)
        .logarithmic(true)
        .text("speed (x real time)");
    if ui.add(slider).changed() {
        actions.push(Action::SetSpeed(speed));
    }
    if let Some(update) = playback.update {
        figure_grid(ui, "update-figures", |row| {
            row("update", ms(update.duration));
            row("splits by objects", update.splits.to_string());
            row("frame fragments", update.fragments.to_string());
            row("nodes made", update.nodes.to_string());
            row("planes between objects", update.separators.to_string());
        });
        ui.label(
            RichText::new(
                "Each update poses the objects and merges them into the static tree, which \
                 is never rebuilt.",
            )
            .small(),
        );
    }
    ui.separator();
}

fn view_section(input: &PanelInput<'_>, ui: &mut Ui, actions: &mut Vec<Action>) {
    ui.heading("View");
    let mut settings = input.controls.settings;
    ui.horizontal(|ui| {
        for mode in Mode::ALL {
            ui.selectable_value(&mut settings.mode, mode, mode.label());
        }
    });
    ui.checkbox(
        &mut settings.front_to_back,
        "Front to back, hidden parts skipped",
    )
    .on_hover_text(
        "the tree walked nearest first, skipping every subtree and fragment whose pixels \
             are already covered; the same picture (a step-through goes back to front)",
    );
    ui.checkbox(&mut settings.anti_alias, "Anti-aliasing");
    if settings.anti_alias {
        aa_method_choice(ui, &mut settings.aa_method);
    }
    ui.horizontal(|ui| {
        ui.label("Shading:");
        ui.selectable_value(&mut settings.shading, Shading::Flat, "Flat");
        ui.selectable_value(&mut settings.shading, Shading::FaceId, "Face id");
    });
    ui.checkbox(&mut settings.cull_back_faces, "Cull back faces");
    let mut edges = settings.edges.is_some();
    if ui
        .checkbox(&mut edges, "Face outlines (hidden lines removed)")
        .changed()
    {
        settings.edges = edges.then_some(EdgeStyle::DEFAULT);
    }
    opacity_control(ui, &mut settings.opacity);
    if settings != input.controls.settings {
        actions.push(Action::SetSettings(settings));
    }
    let mut overlay = input.controls.show_overlay;
    if ui
        .checkbox(&mut overlay, "Figures over the picture")
        .changed()
    {
        actions.push(Action::ShowOverlay(overlay));
    }
    if settings.mode == Mode::Diff {
        ui.label(
            RichText::new(
                "The diff compares every fragment, culling off, with the z-buffer; where \
                 anything is translucent, by colour with the A-buffer.",
            )
            .small(),
        );
    }
    ui.separator();
}

/// The opacity override: a checkbox, and a slider while it is on.
fn opacity_control(ui: &mut Ui, opacity: &mut Option<Opacity>) {
    let mut overriding = opacity.is_some();
    if ui
        .checkbox(&mut overriding, "Override every material's opacity")
        .changed()
    {
        *opacity = overriding.then_some(Opacity::new(0.5).unwrap_or(Opacity::OPAQUE));
    }
    if let Some(current) = opacity {
        let mut value = current.get();
        ui.add(egui::Slider::new(&mut value, 0.0..=1.0).text("opacity"));
        if let Some(changed) = Opacity::new(value) {
            *current = changed;
        }
    }
}

fn camera_section(input: &PanelInput<'_>, ui: &mut Ui, actions: &mut Vec<Action>) {
    ui.heading("Camera");
    let scale = input
        .built
        .map_or(1.0, |b| b.scene.bounds().diagonal().max(f64::MIN_POSITIVE));
    let mut eye = input.controls.eye;
    egui::Grid::new("camera").num_columns(4).show(ui, |ui| {
        for (label, point) in [("Eye", &mut eye.eye), ("Target", &mut eye.target)] {
            ui.label(label);
            let axes = [
                ("x", &mut point.x),
                ("y", &mut point.y),
                ("z", &mut point.z),
            ];
            for (axis, value) in axes {
                ui.add(
                    egui::DragValue::new(value)
                        .speed(scale * 0.002)
                        .max_decimals(4),
                )
                .accessible_name(format!("{label} {axis}"));
            }
            ui.end_row();
        }
    });
    let mut orthographic = eye.ortho.is_some();
    if ui.checkbox(&mut orthographic, "Orthographic").changed() {
        eye.set_orthographic(orthographic);
    }
    match eye.ortho.as_mut() {
        Some(height) => {
            ui.add(
                egui::DragValue::new(height)
                    .speed(scale * 0.002)
                    .range(scale * 1e-4..=scale * 100.0)
                    .prefix("view height "),
            )
            .accessible_name("orthographic height");
        }
        None => {
            ui.add(
                egui::Slider::new(&mut eye.fov_y_degrees, 5.0..=150.0).text("field of view (°)"),
            );
        }
    }
    if eye != input.controls.eye && eye.is_usable() {
        actions.push(Action::SetEye(eye));
    }
    if ui.button("Reset view (R)").clicked() {
        actions.push(Action::ResetEye);
    }
    ui.separator();
}

fn step_section(input: &PanelInput<'_>, ui: &mut Ui, actions: &mut Vec<Action>) {
    ui.heading("Step through");
    // Before the first picture of a scene there is no order to count yet: a k asked for
    // on the command line must survive until there is.
    let drawn_order = input.figures.map(|f| f.fragments_in_order);
    let total = drawn_order.unwrap_or(0);
    let mut settings = input.controls.settings;
    let mut stepping = settings.step.is_some();
    if ui
        .checkbox(&mut stepping, "Draw only the first k fragments")
        .changed()
    {
        settings.step = stepping.then_some(total);
    }
    if let Some(k) = &mut settings.step {
        match drawn_order {
            None => {
                ui.label(format!("k = {k}, once the scene is drawn"));
            }
            Some(total) => {
                *k = (*k).min(total);
                step_controls(ui, k, total);
                step_figures(ui, input.step, total);
            }
        }
    }
    if settings != input.controls.settings {
        actions.push(Action::SetSettings(settings));
    }
    ui.separator();
}

/// The slider and buttons that move `k` through `0..=total`.
fn step_controls(ui: &mut Ui, k: &mut usize, total: usize) {
    ui.add(egui::Slider::new(k, 0..=total).text("k"));
    ui.horizontal(|ui| {
        if ui.button("First").on_hover_text("first fragment").clicked() {
            *k = 1.min(total);
        }
        if ui.button("−1").on_hover_text("one fewer").clicked() {
            *k = k.saturating_sub(1);
        }
        if ui.button("+1").on_hover_text("one more").clicked() {
            *k = (*k + 1).min(total);
        }
        if ui.button("All").on_hover_text("all fragments").clicked() {
            *k = total;
        }
    });
}

/// Where the step-through stopped: the fragment, its node and plane.
fn step_figures(ui: &mut Ui, step: Option<StepInfo>, total: usize) {
    let Some(info) = step else {
        ui.label("Nothing drawn yet.");
        return;
    };
    let n = info.plane.normal();
    ui.label(format!(
        "Fragment {} of {total}: face {}, node {} at depth {}",
        info.index, info.face.0, info.node.0, info.depth
    ));
    ui.label(format!(
        "plane {:.3}x {:+.3}y {:+.3}z {:+.3} = 0, eye on its {} side",
        n.x,
        n.y,
        n.z,
        info.plane.d(),
        if info.eye_in_front { "front" } else { "back" }
    ));
}

/// The anti-aliasing method, with what each does at edges.
fn aa_method_choice(ui: &mut Ui, method: &mut AaMethod) {
    ui.horizontal(|ui| {
        ui.label("  by");
        egui::ComboBox::from_id_salt("aa-method")
            .selected_text(aa_method_label(*method))
            .show_ui(ui, |ui| {
                for choice in AaMethod::ALL {
                    ui.selectable_value(method, choice, aa_method_label(choice))
                        .on_hover_text(aa_method_about(choice));
                }
            })
            .response
            .accessible_name("Anti-aliasing method");
    });
}

fn aa_method_label(method: AaMethod) -> String {
    match method {
        AaMethod::Masks(count) => format!("{}-sample masks", count.samples()),
        AaMethod::Saturate => "saturating coverage".to_owned(),
        AaMethod::TinySkia => "tiny-skia, back to front".to_owned(),
    }
}

fn aa_method_about(method: AaMethod) -> &'static str {
    match method {
        AaMethod::Masks(_) => {
            "each fragment takes only the samples of a pixel no nearer one took: no hidden \
             surface shows along an occluding edge; more samples, finer coverage"
        }
        AaMethod::Saturate => {
            "exact-area coverage, saturating: exact along long straight edges, with a halo of \
             the far side along occluding edges"
        }
        AaMethod::TinySkia => {
            "every fragment blended over what is drawn: seams where fragments share an edge \
             (never front to back)"
        }
    }
}

fn tree_section(input: &PanelInput<'_>, ui: &mut Ui, actions: &mut Vec<Action>) {
    let animated = input.built.is_some_and(|b| b.animation.is_some());
    ui.heading(if animated { "Static tree" } else { "Tree" });
    let mut choice = input.controls.choice;
    ui.horizontal(|ui| {
        ui.label("Heuristic:");
        egui::ComboBox::from_id_salt("heuristic")
            .selected_text(choice.family().name)
            .show_ui(ui, |ui| {
                for (index, family) in Heuristic::FAMILIES.iter().enumerate() {
                    ui.selectable_value(&mut choice.family, index, family.name)
                        .on_hover_text(family.about);
                }
            })
            .response
            .accessible_name("Heuristic");
    });
    match choice.family().parameter {
        Some(Parameter::Candidates) => {
            ui.add(
                egui::Slider::new(&mut choice.k, 1..=1024)
                    .logarithmic(true)
                    .text("candidates k"),
            );
        }
        Some(Parameter::Weight) => {
            ui.add(egui::Slider::new(&mut choice.weight, 0.0..=64.0).text("split weight"));
        }
        None => {}
    }
    if choice.family().seeded {
        ui.horizontal(|ui| {
            ui.label("Seed:");
            ui.add(egui::DragValue::new(&mut choice.seed))
                .accessible_name("Seed");
        });
    }
    ui.checkbox(&mut choice.free_planes, "Free planes between parts")
        .on_hover_text(
            "before the heuristic chooses any plane, divide the scene by axis-aligned planes \
             through gaps between its polygons' boxes: parts apart never split each other \
             (off: every plane a polygon's own)",
        );
    if choice != input.controls.choice {
        actions.push(Action::SetChoice(choice));
    }
    ui.horizontal(|ui| {
        let ready = input.built.is_some();
        if ui
            .add_enabled(ready, egui::Button::new("Rebuild"))
            .clicked()
        {
            actions.push(Action::Start(Task::Rebuild));
        }
        if input.job.is_some() && ui.button("Cancel").clicked() {
            actions.push(Action::CancelJob);
        }
    });
    if let Some(job) = input.job {
        job_progress(ui, job);
    }
    if let Some(built) = input.built {
        tree_figures(ui, built);
    }
    ui.separator();
}

/// A running job's progress bar and description.
fn job_progress(ui: &mut Ui, job: &Job) {
    let (fraction, text) = match job.progress() {
        JobProgress::Loading => (0.0, "loading the scene".to_owned()),
        JobProgress::Building { placed, total } => (
            placed as f32 / total.max(1) as f32,
            format!("{placed} of {total} fragments placed"),
        ),
    };
    ui.add(egui::ProgressBar::new(fraction).text(text));
    ui.label(format!(
        "{} ({:.1} s)",
        job.description,
        job.elapsed().as_secs_f64()
    ));
}

/// The tree's figures, as `bspaint report` gives them.
fn tree_figures(ui: &mut Ui, built: &Built) {
    let s = &built.stats;
    let input_polygons = built.tree.input_polygons();
    figure_grid(ui, "tree-figures", |row| {
        row("heuristic", built.options.heuristic.to_string());
        row("polygons in", input_polygons.to_string());
        row(
            "fragments",
            format!(
                "{} ({:.3}x)",
                s.fragments,
                s.fragments as f64 / input_polygons.max(1) as f64
            ),
        );
        row("splits", s.splits.to_string());
        row("nodes / leaves", format!("{} / {}", s.nodes, s.leaves));
        // Free planes divide parts that lie apart before the heuristic chooses any plane.
        row("free planes", s.free_planes.to_string());
        row(
            "depth max / mean",
            format!("{} / {:.1}", s.max_depth, s.mean_depth),
        );
        row("balance", format!("{:.3}", s.balance));
        if let Some(trees) = &built.animation {
            let objects: Vec<usize> = trees
                .moving
                .object_trees()
                .map(|t| t.fragments().len())
                .collect();
            row(
                "object trees",
                format!(
                    "{}, {} fragments",
                    objects.len(),
                    objects.iter().sum::<usize>()
                ),
            );
        }
        row("build time", ms(built.build_time));
    });
}

fn frame_section(input: &PanelInput<'_>, ui: &mut Ui) {
    ui.heading("Frame");
    let Some(f) = input.figures else {
        ui.label("No frame yet.");
        return;
    };
    figure_grid(ui, "frame-figures", |row| {
        if let Some(p) = f.painter {
            row("traverse", ms(p.order));
            row("project", ms(p.project));
            row("fill", ms(p.fill));
            row("painter total", ms(p.total()));
            match f.culling {
                // Front to back: the walk never sees what it skips, so there is no total.
                Some(c) => {
                    row("fragments drawn", c.drawn.to_string());
                    row(
                        "skipped",
                        format!("{} fragments, {} subtrees", c.skipped, c.subtrees_skipped),
                    );
                    if let Some(overdraw) = c.overdraw() {
                        row("writes per pixel", format!("{overdraw:.3}"));
                    }
                }
                None => row(
                    "fragments drawn",
                    format!("{} of {}", f.fragments_drawn, f.fragments_in_order),
                ),
            }
        }
        if let Some(z) = f.zbuffer {
            row("z-buffer", ms(z.total()));
        }
        if let Some(a) = f.abuffer {
            row("A-buffer", ms(a.total()));
        }
        if let Some(d) = f.diff {
            row("diff", ms(d));
        }
        row("to texture", ms(f.convert));
        if let Some((interior, differing)) = f.interior {
            row(
                "interior mismatch",
                format!(
                    "{differing} of {interior} px ({:.4}%)",
                    100.0 * differing as f64 / interior.max(1) as f64
                ),
            );
        }
        if let Some(differing) = f.differing {
            row("all differing", format!("{differing} px (edges included)"));
        }
        if let Some(fps) = input.fps {
            row("fps", format!("{fps:.0}"));
        }
    });
}

/// A two-column grid of named figures; `fill` adds the rows.
fn figure_grid(ui: &mut Ui, id: &str, fill: impl FnOnce(&mut dyn FnMut(&str, String))) {
    egui::Grid::new(id).num_columns(2).show(ui, |ui| {
        fill(&mut |name: &str, value: String| {
            ui.label(name);
            ui.label(value);
            ui.end_row();
        });
    });
}

fn ms(d: Duration) -> String {
    format!("{:.2} ms", d.as_secs_f64() * 1e3)
}
