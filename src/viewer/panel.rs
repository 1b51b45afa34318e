//! The viewer's controls: the menu bar, the side panel (scene, view, step-through, tree,
//! frame figures) and the status bar. Each section reads and changes the app's state;
//! the picture follows on the same frame.

use std::time::Duration;

use egui::{Color32, RichText, Ui};

use super::app::ViewerApp;
use super::jobs::{JobProgress, Task};
use super::{Family, Mode};
use crate::Shading;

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
pub fn menu_bar(app: &mut ViewerApp, ui: &mut Ui) {
    egui::Panel::top("menu").show(ui, |ui| {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("Scene", |ui| {
                for (name, description) in crate::scene::BUILTIN_SCENES {
                    if ui.button(*name).on_hover_text(*description).clicked() {
                        app.start(Task::Load((*name).to_owned()));
                        ui.close();
                    }
                }
                ui.separator();
                ui.menu_button("Generated", |ui| {
                    for name in GENERATED_EXAMPLES {
                        if ui.button(*name).clicked() {
                            app.start(Task::Load((*name).to_owned()));
                            ui.close();
                        }
                    }
                });
            });
            ui.menu_button("View", |ui| {
                if ui.button("Reset view (R)").clicked() {
                    app.reset_eye();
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
}

/// The status bar: scene, tree, background work, frame rate.
pub fn status_bar(app: &mut ViewerApp, ui: &mut Ui) {
    egui::Panel::bottom("status").show(ui, |ui| {
        ui.horizontal(|ui| {
            match &app.built {
                Some(built) => ui.label(format!(
                    "{}: {} polygons, {} fragments ({})",
                    built.scene.name(),
                    built.scene.polygons().len(),
                    built.stats.fragments,
                    built.options.heuristic
                )),
                None => ui.label("no scene"),
            };
            if let Some(job) = &app.job {
                ui.separator();
                ui.spinner();
                ui.label(&job.description);
            }
            if let Some(fps) = app.fps {
                ui.separator();
                ui.label(format!("{fps:.0} fps"));
            }
        });
    });
}

/// The side panel with every section.
pub fn side_panel(app: &mut ViewerApp, ui: &mut Ui) {
    egui::Panel::left("controls")
        .resizable(true)
        .default_size(300.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                error_box(app, ui);
                scene_section(app, ui);
                view_section(app, ui);
                camera_section(app, ui);
                step_section(app, ui);
                tree_section(app, ui);
                frame_section(app, ui);
            });
        });
}

fn error_box(app: &mut ViewerApp, ui: &mut Ui) {
    let Some(message) = app.error.clone() else {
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
                    app.error = None;
                }
            });
        });
}

fn scene_section(app: &mut ViewerApp, ui: &mut Ui) {
    ui.heading("Scene");
    ui.horizontal(|ui| {
        let field = ui
            .add(
                egui::TextEdit::singleline(&mut app.path_field)
                    .hint_text("OBJ path or built-in name")
                    .desired_width(190.0),
            )
            .accessible_name("Scene path");
        let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if ui.button("Open").clicked() || entered {
            let source = app.path_field.trim().to_owned();
            app.start(Task::Load(source));
        }
    });
    if let Some(built) = &app.built {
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

fn view_section(app: &mut ViewerApp, ui: &mut Ui) {
    ui.heading("View");
    ui.horizontal(|ui| {
        for mode in Mode::ALL {
            ui.selectable_value(&mut app.settings.mode, mode, mode.label());
        }
    });
    ui.checkbox(&mut app.settings.anti_alias, "Anti-aliasing");
    ui.horizontal(|ui| {
        ui.label("Shading:");
        ui.selectable_value(&mut app.settings.shading, Shading::Flat, "Flat");
        ui.selectable_value(&mut app.settings.shading, Shading::FaceId, "Face id");
    });
    ui.checkbox(&mut app.settings.cull_back_faces, "Cull back faces");
    ui.checkbox(&mut app.show_overlay, "Figures over the picture");
    if app.settings.mode == Mode::Diff {
        ui.label(
            RichText::new("The diff compares every fragment, culling off, with the z-buffer.")
                .small(),
        );
    }
    ui.separator();
}

fn camera_section(app: &mut ViewerApp, ui: &mut Ui) {
    ui.heading("Camera");
    let scale = app
        .built
        .as_ref()
        .map_or(1.0, |b| b.scene.bounds().diagonal().max(f64::MIN_POSITIVE));
    let before = app.eye;
    egui::Grid::new("camera").num_columns(4).show(ui, |ui| {
        for (label, point) in [("Eye", &mut app.eye.eye), ("Target", &mut app.eye.target)] {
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
    ui.add(egui::Slider::new(&mut app.eye.fov_y_degrees, 5.0..=150.0).text("field of view (°)"));
    if !app.eye.is_usable() {
        app.eye = before;
    }
    if ui.button("Reset view (R)").clicked() {
        app.reset_eye();
    }
    ui.separator();
}

fn step_section(app: &mut ViewerApp, ui: &mut Ui) {
    ui.heading("Step through");
    // Before the first picture of a scene there is no order to count yet: a k asked for
    // on the command line must survive until there is.
    let drawn_order = app.figures().map(|f| f.fragments_in_order);
    let total = drawn_order.unwrap_or(0);
    let mut stepping = app.settings.step.is_some();
    if ui
        .checkbox(&mut stepping, "Draw only the first k fragments")
        .changed()
    {
        app.settings.step = stepping.then_some(total);
    }
    if let Some(k) = &mut app.settings.step {
        let Some(total) = drawn_order else {
            ui.label(format!("k = {k}, once the scene is drawn"));
            ui.separator();
            return;
        };
        *k = (*k).min(total);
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
        match app.step_info() {
            Some(info) => {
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
            None => {
                ui.label("Nothing drawn yet.");
            }
        }
    }
    ui.separator();
}

fn tree_section(app: &mut ViewerApp, ui: &mut Ui) {
    ui.heading("Tree");
    ui.horizontal(|ui| {
        ui.label("Heuristic:");
        egui::ComboBox::from_id_salt("heuristic")
            .selected_text(app.choice.family.name())
            .show_ui(ui, |ui| {
                for family in Family::ALL {
                    ui.selectable_value(&mut app.choice.family, family, family.name());
                }
            })
            .response
            .accessible_name("Heuristic");
    });
    match app.choice.family {
        Family::Sampled => {
            ui.add(
                egui::Slider::new(&mut app.choice.k, 1..=1024)
                    .logarithmic(true)
                    .text("candidates k"),
            );
        }
        Family::Weighted | Family::Pilot => {
            ui.add(egui::Slider::new(&mut app.choice.weight, 0.0..=64.0).text("split weight"));
        }
        _ => {}
    }
    if matches!(app.choice.family, Family::Sampled | Family::Random) {
        ui.horizontal(|ui| {
            ui.label("Seed:");
            ui.add(egui::DragValue::new(&mut app.choice.seed))
                .accessible_name("Seed");
        });
    }
    ui.horizontal(|ui| {
        let ready = app.built.is_some();
        if ui
            .add_enabled(ready, egui::Button::new("Rebuild"))
            .clicked()
        {
            app.start(Task::Rebuild);
        }
        if app.job.is_some() && ui.button("Cancel").clicked() {
            app.job = None;
        }
    });
    if let Some(job) = &app.job {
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
    if let Some(built) = &app.built {
        let s = &built.stats;
        figure_grid(ui, "tree-figures", |row| {
            row("heuristic", built.options.heuristic.to_string());
            row("polygons in", s.input_polygons.to_string());
            row(
                "fragments",
                format!(
                    "{} ({:.3}x)",
                    s.fragments,
                    s.fragments as f64 / s.input_polygons.max(1) as f64
                ),
            );
            row("splits", s.splits.to_string());
            row("nodes / leaves", format!("{} / {}", s.nodes, s.leaves));
            row(
                "depth max / mean",
                format!("{} / {:.1}", s.max_depth, s.mean_depth),
            );
            row("balance", format!("{:.3}", s.balance));
            row("build time", ms(built.build_time));
        });
    }
    ui.separator();
}

fn frame_section(app: &mut ViewerApp, ui: &mut Ui) {
    ui.heading("Frame");
    let Some(f) = app.figures() else {
        ui.label("No frame yet.");
        return;
    };
    figure_grid(ui, "frame-figures", |row| {
        if let Some(p) = f.painter {
            row("traverse", ms(p.order));
            row("project", ms(p.project));
            row("fill", ms(p.fill));
            row("painter total", ms(p.total()));
            row(
                "fragments drawn",
                format!("{} of {}", f.fragments_drawn, f.fragments_in_order),
            );
        }
        if let Some(z) = f.zbuffer {
            row("z-buffer", ms(z.total()));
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
        if let Some(fps) = app.fps {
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
