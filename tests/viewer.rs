//! The viewer driven headless through egui_kittest: real clicks, drags and drops on the
//! real app, then checks of what it shows. Background jobs are waited for explicitly
//! (`wait_for_jobs`), so nothing here depends on how fast the machine is.

#![cfg(feature = "viewer")]

use std::path::{Path, PathBuf};
use std::sync::Arc;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

use bspaint::viewer::{Mode, ViewerApp, ViewerOptions};

fn viewer(scene: &str) -> Harness<'static, ViewerApp> {
    viewer_with(ViewerOptions {
        scene: scene.into(),
        ..ViewerOptions::default()
    })
}

fn viewer_with(options: ViewerOptions) -> Harness<'static, ViewerApp> {
    let scene = options.scene.clone();
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1100.0, 800.0))
        .build_eframe(move |cc| ViewerApp::new(&cc.egui_ctx, options));
    settle(&mut harness);
    assert!(harness.state().built().is_some(), "{scene} loaded");
    harness
}

/// Clicks the widget labelled `label`, lets the click start whatever it starts, and
/// settles.
fn click_and_settle(harness: &mut Harness<'_, ViewerApp>, label: &str) {
    harness.get_by_label(label).click();
    harness.step();
    settle(harness);
}

/// Takes any finished background job, then runs frames until the UI is still.
fn settle(harness: &mut Harness<'_, ViewerApp>) {
    harness.state_mut().wait_for_jobs();
    harness.run();
}

fn picture(harness: &Harness<'_, ViewerApp>) -> Arc<egui::ColorImage> {
    harness.state().picture().expect("a picture is shown")
}

/// Pixels that are not the background colour of the top-left corner.
fn drawn_pixels(image: &egui::ColorImage) -> usize {
    let background = image.pixels[0];
    image.pixels.iter().filter(|&&p| p != background).count()
}

#[test]
fn dragging_on_the_picture_orbits_the_eye() {
    let mut harness = viewer("cube");
    let before = harness.state().eye();
    let rect = harness.state().picture_rect().expect("picture rect");
    let start = rect.center();
    harness.drag_at(start);
    harness.hover_at(start + egui::vec2(40.0, 10.0));
    harness.hover_at(start + egui::vec2(120.0, 30.0));
    harness.drop_at(start + egui::vec2(120.0, 30.0));
    harness.run();
    let after = harness.state().eye();
    assert!(
        after.eye.distance(before.eye) > 1e-3,
        "{before:?} -> {after:?}"
    );
    assert_eq!(after.target, before.target, "orbiting keeps the target");
    assert!((after.distance() - before.distance()).abs() < 1e-9 * before.distance());
    assert_ne!(*picture(&harness), *Arc::new(egui::ColorImage::default()));
}

#[test]
fn switching_mode_changes_the_image_and_computes_only_what_it_shows() {
    let mut harness = viewer("cube");
    let painter = picture(&harness);
    let figures = harness.state().figures().expect("figures");
    assert!(figures.painter.is_some() && figures.zbuffer.is_none() && figures.diff.is_none());

    harness.get_by_label("Z-buffer").click();
    harness.run();
    assert_eq!(harness.state().settings().mode, Mode::ZBuffer);
    let zbuffer = picture(&harness);
    assert_ne!(
        painter.pixels, zbuffer.pixels,
        "anti-aliased painter vs z-buffer edges"
    );
    let figures = harness.state().figures().expect("figures");
    assert!(figures.painter.is_none() && figures.zbuffer.is_some());

    harness.get_by_label("Diff").click();
    harness.run();
    let diff = picture(&harness);
    assert_ne!(diff.pixels, painter.pixels);
    let figures = harness.state().figures().expect("figures");
    let (interior, differing) = figures.interior.expect("the diff counts mismatches");
    assert!(
        interior > 10_000,
        "the cube fills much of the picture: {interior}"
    );
    assert_eq!(differing, 0, "the painter is right on the cube");

    harness.get_by_label("Split").click();
    harness.run();
    let figures = harness.state().figures().expect("figures");
    assert!(figures.painter.is_some() && figures.zbuffer.is_some());
    assert_eq!(
        picture(&harness).size,
        painter.size,
        "split fills the same panel"
    );
}

#[test]
fn a_step_asked_for_at_start_survives_the_loading() {
    let mut options = ViewerOptions {
        scene: "teapot".into(),
        ..ViewerOptions::default()
    };
    options.settings.step = Some(700);
    let harness = viewer_with(options);
    let figures = harness.state().figures().expect("figures");
    assert_eq!(figures.fragments_drawn, 700);
    assert!(figures.fragments_in_order > 700);
    assert_eq!(harness.state().step_info().map(|s| s.index), Some(700));
}

#[test]
fn the_step_controls_limit_the_fragments_drawn() {
    let mut harness = viewer("teapot");
    let full = picture(&harness);
    let all = harness
        .state()
        .figures()
        .expect("figures")
        .fragments_in_order;
    assert!(all > 1000, "{all}");

    harness
        .get_by_label("Draw only the first k fragments")
        .click();
    harness.run();
    assert_eq!(
        harness.state().settings().step,
        Some(all),
        "starts with everything"
    );
    harness.get_by_label("First").click();
    harness.run();
    harness.get_by_label("+1").click();
    harness.run();
    harness.get_by_label("+1").click();
    harness.run();
    let figures = harness.state().figures().expect("figures");
    assert_eq!(
        (figures.fragments_drawn, figures.fragments_in_order),
        (3, all)
    );
    let info = harness.state().step_info().expect("a current fragment");
    assert_eq!(info.index, 3);
    let built = harness.state().built().expect("built");
    assert_eq!(built.tree.node(info.node).depth(), info.depth);
    let few = picture(&harness);
    assert!(
        drawn_pixels(&few) < drawn_pixels(&full) / 4,
        "three fragments cover little"
    );

    // The slider itself, set as a screen reader sets it.
    harness
        .get_by_role_and_label(Role::Slider, "k")
        .set_value_accesskit(500.0);
    harness.run();
    let figures = harness.state().figures().expect("figures");
    assert_eq!(figures.fragments_drawn, 500);
    let middle = picture(&harness);
    assert!(drawn_pixels(&few) < drawn_pixels(&middle));
}

/// A file dropped on the window, as the windowing layer hands it to egui.
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// Drops the file on the window, as a file manager would, and settles.
fn drop_file(harness: &mut Harness<'_, ViewerApp>, path: PathBuf) {
    harness
        .input_mut()
        .dropped_files
        .push(Arc::new(Dropped(path)));
    harness.step();
    settle(harness);
}

fn bad_obj(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bspaint-viewer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n").expect("write");
    path
}

#[test]
fn a_bad_file_shows_its_error_and_keeps_the_scene() {
    let mut harness = viewer("cube");
    let before = picture(&harness);
    let bad = bad_obj("typed.obj");

    // Typed into the path field and opened.
    let field = harness.get_by_label("Scene path");
    field.set_text_value_accesskit(&bad.display().to_string());
    harness.run();
    click_and_settle(&mut harness, "Open");
    let error = harness
        .state()
        .error()
        .expect("an error is shown")
        .to_owned();
    assert!(
        error.contains("typed.obj:4:") && error.contains("index 7"),
        "{error}"
    );
    assert!(
        harness.query_by_label_contains("typed.obj").is_some(),
        "the error is in the window"
    );
    assert_eq!(harness.state().built().expect("kept").scene.name(), "cube");
    assert_eq!(picture(&harness).pixels, before.pixels, "the picture stays");

    // Dropped on the window.
    harness.get_by_label("Dismiss").click();
    harness.run();
    assert!(harness.state().error().is_none());
    drop_file(&mut harness, bad_obj("dropped.obj"));
    let error = harness.state().error().expect("an error is shown");
    assert!(error.contains("dropped.obj"), "{error}");
    assert_eq!(harness.state().built().expect("kept").scene.name(), "cube");
}

#[test]
fn a_good_file_dropped_on_the_window_replaces_the_scene() {
    let mut harness = viewer("cube");
    drop_file(
        &mut harness,
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/teapot.obj"),
    );
    let built = harness.state().built().expect("built");
    assert_eq!(built.scene.polygons().len(), 992);
    assert!(harness.state().error().is_none());
}

#[test]
fn rebuilding_with_another_heuristic_changes_the_tree_not_the_picture() {
    let mut harness = viewer("teapot");
    let before = harness.state().built().expect("built").stats;
    let picture_before = picture(&harness);
    harness.get_by_label("Heuristic").click();
    harness.run();
    harness.get_by_label("first").click();
    harness.run();
    click_and_settle(&mut harness, "Rebuild");
    let built = harness.state().built().expect("built");
    assert_eq!(built.options.heuristic, bspaint::Heuristic::First);
    assert_ne!(built.stats.fragments, before.fragments);
    // Another tree, another order, the same hidden-surface answer: compare by diff.
    harness.get_by_label("Diff").click();
    harness.run();
    let (_, differing) = harness
        .state()
        .figures()
        .expect("figures")
        .interior
        .expect("diff");
    assert_eq!(differing, 0);
    assert_eq!(picture(&harness).size, picture_before.size);
}

#[test]
fn choosing_an_anti_aliasing_method_redraws_with_it() {
    let mut harness = viewer("teapot");
    let masks = picture(&harness);
    harness.get_by_label("Anti-aliasing method").click();
    harness.run();
    harness.get_by_label("tiny-skia, back to front").click();
    settle(&mut harness);
    let tiny_skia = picture(&harness);
    assert_eq!(tiny_skia.size, masks.size);
    assert!(
        tiny_skia.pixels != masks.pixels,
        "the method changed nothing"
    );
    // Seams: tiny-skia's fill lets the white background through the teapot's shared
    // edges, so some pixels well inside it are lighter than with masks.
    let lighter = masks
        .pixels
        .iter()
        .zip(&tiny_skia.pixels)
        .filter(|(m, t)| m.r() < 200 && t.r() > m.r().saturating_add(20))
        .count();
    assert!(lighter > 50, "{lighter} pixels lighter");
    harness.get_by_label("Anti-aliasing method").click();
    harness.run();
    harness.get_by_label("16-sample masks").click();
    settle(&mut harness);
    assert!(
        picture(&harness).pixels == masks.pixels,
        "back to the first picture"
    );
}

#[test]
fn turning_free_planes_off_rebuilds_the_terrain_as_an_auto_partition() {
    let mut harness = viewer("terrain:8");
    let before = harness.state().built().expect("built").stats;
    assert_eq!(
        before.splits, 0,
        "a height field falls apart into its cells"
    );
    assert!(before.free_planes > 0);
    harness.get_by_label("Free planes between parts").click();
    harness.run();
    click_and_settle(&mut harness, "Rebuild");
    let built = harness.state().built().expect("built");
    assert!(!built.options.separate);
    assert_eq!(built.stats.free_planes, 0);
    assert!(built.stats.splits > 0, "{:?}", built.stats);
}

#[test]
fn keys_fly_and_r_resets() {
    let mut harness = viewer("cube");
    let start = harness.state().eye();
    harness.key_down(egui::Key::W);
    harness.run_steps(5);
    harness.key_up(egui::Key::W);
    harness.run();
    let flown = harness.state().eye();
    let moved = flown.eye - start.eye;
    assert!(
        moved.dot(start.forward()) > 0.0,
        "W flies forward: {moved:?}"
    );
    assert!(
        (flown.target - start.target - moved).length() < 1e-9,
        "the target comes along"
    );
    harness.key_press(egui::Key::R);
    harness.run();
    assert_eq!(harness.state().eye(), start);
}

#[test]
fn a_translucent_scene_is_diffed_against_the_a_buffer_and_its_opacity_overridden() {
    let mut harness = viewer("glass");
    let painter = picture(&harness);

    harness.get_by_label("A-buffer").click();
    harness.run();
    assert_eq!(harness.state().settings().mode, Mode::ABuffer);
    let figures = harness.state().figures().expect("figures");
    assert!(figures.abuffer.is_some() && figures.painter.is_none());

    harness.get_by_label("Diff").click();
    harness.run();
    let figures = harness.state().figures().expect("figures");
    assert!(
        figures.abuffer.is_some(),
        "translucent: the A-buffer is the reference"
    );
    assert!(figures.zbuffer.is_none());
    let (interior, differing) = figures.interior.expect("the diff counts mismatches");
    assert!(interior > 10_000, "{interior}");
    assert_eq!(differing, 0, "the painter composites as the A-buffer does");

    harness.get_by_label("Painter").click();
    harness.run();
    harness
        .get_by_label("Override every material's opacity")
        .click();
    harness.run();
    let settings = harness.state().settings();
    assert_eq!(settings.opacity.map(|o| o.get()), Some(0.5));
    assert_ne!(
        picture(&harness).pixels,
        painter.pixels,
        "the wall turns to glass"
    );
}

#[test]
fn an_animated_scene_plays_pauses_and_matches_the_z_buffer_as_it_moves() {
    let mut harness = viewer_with(ViewerOptions {
        scene: "straddle".into(),
        time: 1.0,
        play: false,
        ..ViewerOptions::default()
    });
    let paused = harness
        .state()
        .playback()
        .expect("an animated scene has a clock");
    assert_eq!((paused.time, paused.playing), (1.0, false));
    let update = paused
        .update
        .expect("the frame is merged before it is drawn");
    assert!(update.splits > 0, "the bars straddle the wall: {update:?}");
    let still = picture(&harness);

    harness.get_by_label("Diff").click();
    harness.run();
    let check = |harness: &Harness<'_, ViewerApp>| {
        let figures = harness.state().figures().expect("figures");
        let (interior, differing) = figures.interior.expect("the diff counts mismatches");
        assert!(interior > 10_000, "{interior}");
        assert_eq!(
            differing,
            0,
            "t = {}",
            harness.state().playback().unwrap().time
        );
    };
    check(&harness);

    // Playing moves the clock on every frame, and the picture with it.
    harness.get_by_label("Play").click();
    for _ in 0..20 {
        harness.step();
    }
    harness.get_by_label("Pause").click();
    harness.step();
    harness.run();
    let played = harness.state().playback().expect("clock");
    assert!(!played.playing);
    assert!(played.time > 1.1, "{played:?}");
    check(&harness);
    harness.get_by_label("Painter").click();
    harness.run();
    assert_ne!(picture(&harness).pixels, still.pixels, "the bars moved");
}
