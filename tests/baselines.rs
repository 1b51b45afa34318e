//! The depth-sort baselines: right where a sort of whole polygons can be right, wrong on
//! cyclic overlap and interpenetration (which is what the charts show), and the BSP
//! painter right everywhere.

mod common;

use bspaint::lab::baselines::{SortKey, newell_order};
use bspaint::lab::check::{Comparison, check_views};
use bspaint::raster::DepthPrecision;
use bspaint::{BuildOptions, Heuristic, Method, Renderer, Scene};
use common::{first_visible_violation, reference_ids, scene};

/// The worst interior mismatch of a method over `n` check views.
fn worst_interior(scene: &Scene, method: Method, n: usize) -> f64 {
    let mut renderer = Renderer::new(method, scene, &BuildOptions::for_scene(scene)).unwrap();
    check_views(scene, &[], n, (320, 240))
        .iter()
        .map(|view| {
            let truth = reference_ids(scene, &view.camera, DepthPrecision::F64);
            Comparison::new(&renderer.ids(scene, &view.camera), &truth).interior_mismatch()
        })
        .fold(0.0, f64::max)
}

#[test]
fn newell_is_exact_on_scenes_without_cycles_or_piercing() {
    // A terrain has no visibility cycles from any eye; a convex mesh and the separated
    // walls of `seed` none either.
    for name in ["terrain:10", "sphere:2", "cube", "seed"] {
        let scene = scene(name);
        assert_eq!(worst_interior(&scene, Method::Newell, 20), 0.0, "{name}");
    }
}

#[test]
fn newell_order_satisfies_the_oracle_on_a_terrain() {
    let scene = scene("terrain:8");
    let margin = 1e-7 * scene.bounds().diagonal();
    for view in check_views(&scene, &[], 15, (64, 48)) {
        let order = newell_order(scene.polygons(), &view.camera, scene.tolerance());
        assert_eq!(
            first_visible_violation(&order, &view.camera, margin),
            None,
            "{:?}",
            view.kind
        );
    }
}

#[test]
fn plain_depth_sorts_fail_even_on_a_terrain_seen_from_close() {
    // Centroids order neighbouring triangles wrongly when the eye is near the surface.
    let scene = scene("terrain:10");
    assert!(worst_interior(&scene, Method::DepthSort(SortKey::Centroid), 20) > 0.01);
}

#[test]
fn every_sort_fails_on_cycles_and_piercing_and_the_bsp_does_not() {
    for name in ["cyclic", "crossing"] {
        let scene = scene(name);
        for method in [
            Method::DepthSort(SortKey::Centroid),
            Method::DepthSort(SortKey::FarthestVertex),
            Method::Newell,
        ] {
            let worst = worst_interior(&scene, method, 20);
            assert!(
                worst > 0.02,
                "{name} {method}: worst interior mismatch {worst}"
            );
        }
        assert_eq!(
            worst_interior(&scene, Method::Bsp(Heuristic::FewestSplits), 20),
            0.0,
            "{name}"
        );
    }
}

#[test]
fn every_method_draws_through_the_same_interface() {
    let scene = scene("cube");
    let camera = bspaint::CameraSettings::default()
        .resolve(scene.bounds())
        .unwrap();
    for method in Method::catalogue() {
        let mut renderer = Renderer::new(method, &scene, &BuildOptions::for_scene(&scene)).unwrap();
        let picture = renderer.draw(&scene, &camera, &bspaint::PaintOptions::default());
        assert_eq!((picture.width(), picture.height()), (800, 600), "{method}");
        assert!(
            renderer.times().total() > std::time::Duration::ZERO,
            "{method}"
        );
        // The centre of the picture shows the cube, whatever the method.
        let centre = picture.pixel(400, 300).unwrap().demultiply();
        assert_ne!(
            (centre.red(), centre.green(), centre.blue()),
            (255, 255, 255),
            "{method}"
        );
    }
}
