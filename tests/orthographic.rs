//! Orthographic cameras: the painter's order taken along parallel rays, checked against the
//! z-buffer, which needs no order at all.

mod common;

use bspaint::lab::check::check_views;
use bspaint::raster::DepthPrecision;
use bspaint::scene::SceneBuilder;
use bspaint::{Camera, Heuristic, SceneOptions};
use common::{checked_tree, compare_bsp, ids_of, scene};
use glam::DVec3;

const SIZE: (u32, u32) = (320, 240);

/// The check views of a scene, each made orthographic with a view volume as high as the
/// perspective showed at the target (so the same things are in the picture).
fn orthographic_views(name: &str, count: usize) -> Vec<Camera> {
    let scene = scene(name);
    check_views(&scene, &[], count, SIZE)
        .into_iter()
        .map(|view| {
            let c = view.camera;
            let fov = c.fov_y_degrees().expect("check views are perspective");
            let height = 2.0 * c.eye().distance(c.target()) * (fov.to_radians() / 2.0).tan();
            Camera::orthographic(c.eye(), c.target(), c.up(), height, SIZE, c.near(), c.far())
                .expect("a valid orthographic camera")
        })
        .collect()
}

#[test]
fn orthographic_pictures_match_the_zbuffer_from_every_check_view() {
    for name in ["teapot", "crossing", "cyclic", "seed", "glass", "sphere:2"] {
        let scene = scene(name);
        let tree = checked_tree(&scene, Heuristic::FewestSplits);
        let views = orthographic_views(name, 20);
        assert!(views.len() >= 20, "{name}: only {} views", views.len());
        for (i, camera) in views.iter().enumerate() {
            let c = compare_bsp(&tree, &scene, camera, DepthPrecision::F32);
            assert_eq!(
                c.interior_differing, 0,
                "{name}, orthographic view {i}: {} interior pixels differ; {camera:?}",
                c.interior_differing
            );
        }
    }
}

/// A floor and a square below it, seen from below the floor's plane but looking down at
/// 45 degrees. The eye point is under the floor; the parallel rays come from above it. An
/// order taken from the eye point draws the lower square over the floor.
#[test]
fn the_order_follows_the_rays_not_the_eye_point() {
    let mut b = SceneBuilder::new("floor over square");
    let m = b.material("m", [0.5, 0.5, 0.5]);
    let square = |y: f64| {
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, z)| DVec3::new(x, y, -z))
            .to_vec()
    };
    let floor = b.face(square(0.0), m);
    let below = b.face(square(-0.5), m);
    let scene = b.finish(&SceneOptions::default()).unwrap();
    let tree = checked_tree(&scene, Heuristic::FewestSplits);

    let eye = DVec3::new(0.0, -0.3, 5.0);
    let forward = DVec3::new(0.0, -1.0, -1.0).normalize();
    let camera =
        Camera::orthographic(eye, eye + forward * 5.0, DVec3::Y, 12.0, SIZE, 0.1, 20.0).unwrap();
    assert!(
        scene.polygons()[0].plane().signed_distance(eye) < 0.0,
        "the eye is below the floor"
    );
    let ids = ids_of(&tree, &scene, &camera);
    // Near its front edge the floor projects onto the lower square and is on top.
    let (pixel, _) = camera.project_point(DVec3::new(0.0, 0.0, 0.9)).unwrap();
    let shown = ids.face(pixel.x as u32, pixel.y as u32);
    assert_eq!(shown, Some(floor), "the floor hides the square below it");
    assert_ne!(floor, below);
    let c = compare_bsp(&tree, &scene, &camera, DepthPrecision::F64);
    assert_eq!(c.interior_differing, 0);
    // The square's own front edge shows in front of the floor's.
    let (pixel, _) = camera.project_point(DVec3::new(0.0, -0.5, 0.9)).unwrap();
    assert_eq!(ids.face(pixel.x as u32, pixel.y as u32), Some(below));
}
