//! Animated scenes: posing, face ids, periods, description files, and pictures checked
//! against the z-buffer at times across the period.

mod common;

use std::path::Path;

use bspaint::lab::check::Comparison;
use bspaint::lab::method::{Method, Renderer};
use bspaint::scene::{ANIMATED_SCENES, ORBIT_PERIOD, load, load_animated};
use bspaint::{BuildOptions, CameraSettings, Heuristic, Scene, SceneOptions};

fn at(time: f64) -> SceneOptions {
    SceneOptions {
        time,
        ..SceneOptions::default()
    }
}

fn orbit(time: f64) -> Scene {
    load("orbit", &at(time)).unwrap()
}

#[test]
fn the_built_in_animated_scenes_are_listed() {
    assert!(ANIMATED_SCENES.iter().any(|(name, _)| *name == "orbit"));
}

#[test]
fn face_ids_run_through_the_parts_in_order() {
    let animated = load_animated("orbit", &at(0.0)).unwrap().unwrap();
    let scene = orbit(1.3);
    let mut first = 0u32;
    for part in animated.parts() {
        let count = part.scene.stats().faces as u32;
        let ids: Vec<u32> = scene
            .polygons()
            .iter()
            .map(|p| p.face().0)
            .filter(|id| (first..first + count).contains(id))
            .collect();
        assert_eq!(
            ids.len(),
            part.scene.polygons().len(),
            "{}",
            part.scene.name()
        );
        assert!(ids.windows(2).all(|w| w[0] <= w[1]));
        first += count;
    }
    assert_eq!(scene.stats().faces, first as usize);
}

#[test]
fn static_parts_stand_still_and_every_motion_comes_round_each_period() {
    let animated = load_animated("orbit", &at(0.0)).unwrap().unwrap();
    let statics: usize = animated
        .parts()
        .iter()
        .filter(|p| !p.moving)
        .map(|p| p.scene.polygons().len())
        .sum();
    let (a, b, c) = (orbit(2.0), orbit(2.0 + ORBIT_PERIOD), orbit(5.0));
    for (i, (p, q)) in a.polygons().iter().zip(b.polygons()).enumerate() {
        for (u, v) in p.vertices().iter().zip(q.vertices()) {
            assert!((*u - *v).length() < 1e-9, "polygon {i}");
        }
    }
    let moved = |i: usize| a.polygons()[i].vertices() != c.polygons()[i].vertices();
    assert!((0..statics).all(|i| !moved(i)), "a static part moved");
    assert!(
        (statics..a.polygons().len()).all(moved),
        "an object stood still"
    );
}

#[test]
fn orbit_matches_the_z_buffer_at_times_across_its_period() {
    // Times chosen across the period, the objects in and through the static planes.
    for step in 0..6 {
        let time = ORBIT_PERIOD * f64::from(step) / 6.0 + 0.37;
        let scene = orbit(time);
        let camera = CameraSettings {
            size: Some((320, 240)),
            ..CameraSettings::default()
        }
        .resolve(scene.bounds())
        .unwrap();
        let method = Method::Bsp(Heuristic::Sampled { k: 8 });
        let build = BuildOptions::for_scene(&scene);
        let mut bsp = Renderer::new(method, &scene, &build).unwrap();
        let mut zbuffer = Renderer::zbuffer(bspaint::raster::DepthPrecision::F64);
        let c = Comparison::new(&bsp.ids(&scene, &camera), &zbuffer.ids(&scene, &camera));
        assert!(
            c.interior > 5_000,
            "t={time}: {} interior pixels",
            c.interior
        );
        assert_eq!(c.interior_differing, 0, "t={time}");
    }
}

#[test]
fn the_example_description_loads_and_poses() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/orbit-example.json");
    let path = path.to_str().unwrap();
    let (early, late) = (load(path, &at(0.5)).unwrap(), load(path, &at(3.5)).unwrap());
    assert_eq!(early.polygons().len(), late.polygons().len());
    assert_ne!(early.bounds(), late.bounds());
}

#[test]
fn bad_descriptions_name_the_file_and_what_is_wrong() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("animated-bad");
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            "syntax.json",
            "{\n  \"static\": [\"cube\",\n}",
            "syntax.json:3:",
        ),
        ("field.json", r#"{"statics": ["cube"]}"#, "unknown field"),
        (
            "period.json",
            r#"{"objects": [{"scene": "cube", "motion": {"spin": {"centre": [0,0,0], "period": -1}}}]}"#,
            "positive periods",
        ),
        (
            "nested.json",
            r#"{"static": ["other.json"]}"#,
            "cannot be another animated scene",
        ),
        ("empty.json", "{}", "no faces"),
        (
            "missing.json",
            r#"{"static": ["nowhere.obj"]}"#,
            "nowhere.obj",
        ),
    ];
    for (name, text, needle) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let error = load(path.to_str().unwrap(), &at(0.0))
            .unwrap_err()
            .to_string();
        assert!(error.contains(needle), "{name}: {error}");
        assert!(
            error.contains(name) || needle == "nowhere.obj",
            "{name}: {error}"
        );
    }
}

#[cfg(feature = "cli")]
#[test]
fn an_exported_frame_draws_as_the_posed_scene() {
    use common::cli::{run_ok, scratch};
    let dir = scratch("animated", "export");
    run_ok(
        &["export", "orbit", "--time", "4.2", "-o", "frame.obj"],
        &dir,
    );
    run_ok(
        &[
            "render", "orbit", "--time", "4.2", "--shade", "id", "--size", "200x150", "-o", "a.png",
        ],
        &dir,
    );
    run_ok(
        &[
            "render",
            "frame.obj",
            "--shade",
            "id",
            "--size",
            "200x150",
            "-o",
            "b.png",
        ],
        &dir,
    );
    let read = |f: &str| std::fs::read(dir.join(f)).unwrap();
    assert_eq!(read("a.png"), read("b.png"));
}
