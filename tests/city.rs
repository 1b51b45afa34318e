//! `city:N`: big enough, seen from a street, and drawn right from there and from above.

mod common;

use bspaint::lab::check::Comparison;
use bspaint::lab::method::Renderer;
use bspaint::raster::DepthPrecision;
use bspaint::{BspTree, BuildOptions, CameraSettings, Heuristic, Scene};
use glam::DVec3;

fn street_camera(scene: &Scene, size: (u32, u32)) -> bspaint::Camera {
    let (eye, target) = scene.default_view().expect("a city has a default view");
    CameraSettings {
        eye: Some(eye),
        target: Some(target),
        size: Some(size),
        ..CameraSettings::default()
    }
    .resolve(scene.bounds())
    .unwrap()
}

#[test]
fn city_24_has_over_a_hundred_thousand_polygons() {
    let scene = common::scene("city:24");
    assert!(
        scene.polygons().len() >= 100_000,
        "{}",
        scene.polygons().len()
    );
    assert_eq!(scene.stats().dropped, 0);
}

#[test]
fn the_default_camera_stands_in_a_street_and_sees_down_it() {
    let scene = common::scene("city:6");
    let camera = street_camera(&scene, (320, 180));
    assert!(
        (camera.eye().y - 1.7).abs() < 1e-9,
        "eye height {}",
        camera.eye().y
    );
    let ids = Renderer::zbuffer(DepthPrecision::F64).ids(&scene, &camera);
    let mut faces: Vec<u32> = ids.raw().iter().copied().filter(|&id| id != 0).collect();
    let covered = faces.len();
    faces.sort_unstable();
    faces.dedup();
    // Many faces seen, none filling the picture (the eye is not against a wall), and
    // sky above the street.
    assert!(faces.len() > 100, "{} faces seen", faces.len());
    assert!(
        covered < ids.raw().len(),
        "no sky: the eye is not in a street"
    );
}

#[test]
fn city_matches_the_z_buffer_from_the_street_and_from_above() {
    let scene = common::scene("city:4");
    let options = BuildOptions::for_scene(&scene).with_heuristic(Heuristic::Sampled { k: 8 });
    let tree = BspTree::build_scene(&scene, &options).unwrap();
    let above = CameraSettings {
        eye: Some(DVec3::new(150.0, 160.0, -80.0)),
        target: Some(DVec3::new(100.0, 0.0, 100.0)),
        size: Some((320, 240)),
        ..CameraSettings::default()
    }
    .resolve(scene.bounds())
    .unwrap();
    let mut cameras = vec![street_camera(&scene, (320, 240)), above];
    cameras.extend(
        bspaint::lab::check::check_views(&scene, &[], 6, (240, 180))
            .into_iter()
            .map(|v| v.camera),
    );
    let mut bsp = Renderer::bsp(tree);
    let mut zbuffer = Renderer::zbuffer(DepthPrecision::F64);
    for (i, camera) in cameras.iter().enumerate() {
        let c = Comparison::new(&bsp.ids(&scene, camera), &zbuffer.ids(&scene, camera));
        assert!(c.interior > 1_000, "view {i}: {} interior", c.interior);
        assert_eq!(c.interior_differing, 0, "view {i}");
    }
}
