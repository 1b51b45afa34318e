//! The supersampled z-buffer, the reference for anti-aliased pictures, and the AA error
//! measured against it.

mod common;

use bspaint::lab::check::aa_error;
use bspaint::lab::method::{Method, Renderer};
use bspaint::raster::DepthPrecision;
use bspaint::{BuildOptions, CameraSettings, PaintOptions};

fn camera(scene: &bspaint::Scene) -> bspaint::Camera {
    CameraSettings {
        size: Some((160, 120)),
        ..CameraSettings::default()
    }
    .resolve(scene.bounds())
    .unwrap()
}

#[test]
fn one_sample_a_pixel_is_the_z_buffer() {
    let scene = common::scene("teapot");
    let camera = camera(&scene);
    let options = BuildOptions::for_scene(&scene);
    let mut one = Renderer::new(Method::SupersampledZBuffer(1), &scene, &options).unwrap();
    let mut plain = Renderer::zbuffer(DepthPrecision::F64);
    let flat = PaintOptions::default();
    assert_eq!(
        one.draw(&scene, &camera, &flat).data(),
        plain.draw(&scene, &camera, &flat).data()
    );
    assert_eq!(one.ids(&scene, &camera), plain.ids(&scene, &camera));
    assert!(
        one.edge_pixels().unwrap().iter().all(|&e| !e),
        "one sample shows one face"
    );
}

#[test]
fn edge_pixels_are_where_faces_meet_and_the_rest_matches_the_z_buffer() {
    let scene = common::scene("cube");
    let camera = camera(&scene);
    let options = BuildOptions::for_scene(&scene);
    let mut eight = Renderer::new(Method::SupersampledZBuffer(8), &scene, &options).unwrap();
    let mut plain = Renderer::zbuffer(DepthPrecision::F64);
    let flat = PaintOptions::default();
    let smooth = eight.draw(&scene, &camera, &flat);
    let hard = plain.draw(&scene, &camera, &flat);
    let edges = eight.edge_pixels().unwrap().to_vec();
    let ids = plain.ids(&scene, &camera);
    let (w, h) = ids.size();
    let edge_count = edges.iter().filter(|&&e| e).count();
    // A cube's outline and its visible edges: a few pixels wide, a small part of it.
    assert!(
        edge_count > 100 && edge_count < (w * h / 10) as usize,
        "{edge_count}"
    );
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let at = (y * w + x) as usize;
            let around = [(0, 0), (1, 0), (0, 1), (-1, 0), (0, -1)]
                .map(|(dx, dy)| ids.face((x as i32 + dx) as u32, (y as i32 + dy) as u32));
            if around.iter().all(|&f| f == around[0]) && !edges[at] {
                // Inside one face: every sample is that face's colour.
                assert_eq!(
                    &smooth.data()[at * 4..at * 4 + 4],
                    &hard.data()[at * 4..at * 4 + 4]
                );
            }
        }
    }
    // The reference against itself has no error; the aliased z-buffer has some.
    assert_eq!(aa_error(&smooth, &smooth, &edges).max, 0);
    let aliased = aa_error(&hard, &smooth, &edges);
    assert_eq!(aliased.edge_pixels, edge_count);
    assert!(aliased.mean > 5.0, "{aliased:?}");
}

#[test]
fn method_names_parse() {
    assert_eq!("zbuffer/ss8".parse(), Ok(Method::SupersampledZBuffer(8)));
    assert!("zbuffer/ss0".parse::<Method>().is_err());
    assert!("zbuffer/ss17".parse::<Method>().is_err());
}
