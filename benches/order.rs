//! The painter's two orders in one run: back to front (every fragment filled by tiny-skia,
//! farthest first) against front to back with occlusion culling (hidden subtrees and
//! fragments skipped, each pixel written once). On the bunny, whose far side is the only
//! thing hidden, and on `city:24` (213,501 polygons) from its street camera, from high
//! above, and over a corner of it. Target: front to back at least 5 times faster on the
//! city. Compare ratios within one run: the machine is shared and noisy.

use std::time::Duration;

use bspaint::raster::{AaMethod, PaintOrder};
use bspaint::{BuildOptions, CameraSettings, Heuristic, Method, PaintOptions, Renderer, Scene};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;

/// Times both orders of `renderer`'s frames for a camera, with the given options.
fn both_orders(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    renderer: &mut Renderer,
    (scene, camera): (&Scene, &bspaint::Camera),
    (name, options): (&str, PaintOptions),
) {
    for (name_of_order, order) in [
        ("back_to_front", PaintOrder::BackToFront),
        ("front_to_back", PaintOrder::FrontToBack),
    ] {
        let options = PaintOptions { order, ..options };
        group.bench_function(format!("{name}/{name_of_order}"), |b| {
            b.iter(|| renderer.time_frame(scene, camera, &options))
        });
    }
}

fn camera(scene: &Scene, eye_target: Option<(DVec3, DVec3)>) -> bspaint::Camera {
    let (eye, target) = eye_target.unzip();
    CameraSettings {
        eye,
        target,
        size: Some((1280, 720)),
        ..CameraSettings::default()
    }
    .resolve(scene.bounds())
    .expect("camera")
}

fn orders(c: &mut Criterion) {
    let bunny = bspaint::scene::load("bunny", &Default::default()).expect("bunny");
    let mut renderer = Renderer::new(
        Method::Bsp(Heuristic::FewestSplits),
        &bunny,
        &BuildOptions::for_scene(&bunny),
    )
    .expect("renderer");
    let view = camera(
        &bunny,
        Some((DVec3::new(0.0, 5.0, 14.0), DVec3::new(0.0, 4.5, 0.0))),
    );
    let mut group = c.benchmark_group("order_bunny_1280x720");
    group.measurement_time(Duration::from_secs(4));
    let saturating = PaintOptions {
        aa_method: AaMethod::Saturate,
        ..PaintOptions::DEFAULT
    };
    for options in [
        ("no_aa", PaintOptions::HARD_EDGES),
        ("aa", PaintOptions::DEFAULT),
        ("aa_saturate", saturating),
    ] {
        both_orders(&mut group, &mut renderer, (&bunny, &view), options);
    }
    group.finish();

    let city = bspaint::scene::load("city:24", &Default::default()).expect("city");
    let mut renderer = Renderer::new(
        Method::Bsp(Heuristic::Sampled { k: 8 }),
        &city,
        &BuildOptions::for_scene(&city),
    )
    .expect("renderer");
    let street = camera(&city, city.default_view());
    // From high above with the whole city in sight, as `benches/mesa-ratio.sh`.
    let aerial = camera(
        &city,
        Some((
            DVec3::new(-150.0, 250.0, -150.0),
            DVec3::new(624.0, 0.0, 624.0),
        )),
    );
    // Over a corner of the city: most of it behind the corner's buildings or off the
    // picture.
    let corner = camera(&city, Some((DVec3::new(60.0, 90.0, 160.0), DVec3::ZERO)));
    let mut group = c.benchmark_group("order_city24_1280x720");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(6));
    for (name, view) in [
        ("street", &street),
        ("aerial", &aerial),
        ("corner", &corner),
    ] {
        both_orders(
            &mut group,
            &mut renderer,
            (&city, view),
            (name, PaintOptions::HARD_EDGES),
        );
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // Criterion's own plots need a system font (see benches/frame.rs).
    config = Criterion::default().without_plots();
    targets = orders
}
criterion_main!(benches);
