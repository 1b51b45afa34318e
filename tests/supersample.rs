//! The supersampled z-buffer, the reference for anti-aliased pictures, and the AA error
//! measured against it.

mod common;

use bspaint::lab::check::aa_error;
use bspaint::lab::method::{Method, Renderer};
use bspaint::raster::{AaMethod, DepthPrecision, SampleCount};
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

#[test]
fn sample_masks_remove_the_error_saturation_makes_at_occluding_edges() {
    for name in ["teapot", "bunny"] {
        let scene = common::scene(name);
        let camera = CameraSettings {
            size: Some((320, 240)),
            ..CameraSettings::default()
        }
        .resolve(scene.bounds())
        .unwrap();
        let options = BuildOptions::for_scene(&scene);
        let mut truth = Renderer::new(Method::SupersampledZBuffer(8), &scene, &options).unwrap();
        let reference = truth.draw(&scene, &camera, &PaintOptions::default());
        let edges = truth.edge_pixels().unwrap().to_vec();
        let mut bsp =
            Renderer::new(Method::Bsp(bspaint::Heuristic::default()), &scene, &options).unwrap();
        let mut error = |options: PaintOptions| {
            aa_error(&bsp.draw(&scene, &camera, &options), &reference, &edges)
        };
        let mut by = |aa_method| {
            error(PaintOptions {
                aa_method,
                ..PaintOptions::default()
            })
        };
        // Masks of 16 samples are the default.
        let masked = by(AaMethod::Masks(SampleCount::Sixteen));
        let saturated = by(AaMethod::Saturate);
        let tiny_skia = by(AaMethod::TinySkia);
        let (four, sixty_four) = (
            by(AaMethod::Masks(SampleCount::Four)),
            by(AaMethod::Masks(SampleCount::SixtyFour)),
        );
        let hard = error(PaintOptions::HARD_EDGES);
        // Saturation is worse than none at its worst edge pixels; masks are far better
        // than both, at the worst and on average.
        assert!(saturated.p99 > hard.p99, "{name}: {saturated:?} {hard:?}");
        assert!(masked.p99 * 4 < hard.p99, "{name}: {masked:?} {hard:?}");
        assert!(
            masked.mean * 2.0 < saturated.mean,
            "{name}: {masked:?} {saturated:?}"
        );
        // The bound on the worst edge pixels, and what the sample count buys:
        // coverage in 5, 17 or 65 levels.
        assert!(masked.p99 <= 24, "{name}: {masked:?}");
        assert!(
            sixty_four.p99 <= masked.p99 && masked.p99 < four.p99,
            "{name}: {four:?} {masked:?} {sixty_four:?}"
        );
        assert!(
            sixty_four.mean < masked.mean && masked.mean < four.mean,
            "{name}: {four:?} {masked:?} {sixty_four:?}"
        );
        // tiny-skia's fill back to front leaks what lies behind through shared edges.
        assert!(
            tiny_skia.p99 > masked.p99 * 2,
            "{name}: {tiny_skia:?} {masked:?}"
        );
    }
}

#[test]
fn translucent_frames_composite_alike_whatever_the_opaque_anti_aliasing() {
    let scene = common::scene("glass");
    let camera = camera(&scene);
    let options = BuildOptions::for_scene(&scene);
    let mut bsp =
        Renderer::new(Method::Bsp(bspaint::Heuristic::default()), &scene, &options).unwrap();
    let masked = bsp.draw(&scene, &camera, &PaintOptions::default());
    for aa_method in AaMethod::ALL {
        let other = bsp.draw(
            &scene,
            &camera,
            &PaintOptions {
                aa_method,
                ..PaintOptions::default()
            },
        );
        assert!(other.data() == masked.data(), "{aa_method:?}");
    }
}

#[test]
fn a_picture_too_big_for_its_samples_gets_fewer() {
    let sixteen = bspaint::raster::SupersampledZBuffer::new(16);
    assert_eq!(sixteen.factor_for((320, 240)), 16);
    // 4000 x 3000 pixels: 2 x 2 samples fit in 64 Mi, 3 x 3 do not.
    assert_eq!(sixteen.factor_for((4000, 3000)), 2);
    assert_eq!(sixteen.factor_for((20_000, 20_000)), 1);
}
