//! Frame times on the bunny at 1280x720: the BSP painter (with and without anti-aliasing)
//! against the z-buffer reference, each reusing its buffers from frame to frame as the
//! viewer does. Compare them as ratios within one run: the machine is shared and noisy.

use std::hint::black_box;

use bspaint::raster::{DepthPrecision, Painter, ReferenceRenderer};
use bspaint::{BspTree, BuildOptions, CameraSettings, PaintOptions, SceneOptions, Shading};
use criterion::{Criterion, criterion_group, criterion_main};

fn frames(c: &mut Criterion) {
    let scene = bspaint::scene::load("bunny", &SceneOptions::default()).expect("bunny");
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene)).expect("tree");
    let camera = CameraSettings {
        size: Some((1280, 720)),
        ..CameraSettings::default()
    }
    .resolve(scene.bounds())
    .expect("camera");
    let hard = PaintOptions {
        anti_alias: false,
        ..PaintOptions::default()
    };
    let mut group = c.benchmark_group("bunny_1280x720");
    let mut painter = Painter::new();
    group.bench_function("bsp_painter_no_aa", |b| {
        b.iter(|| black_box(painter.paint_bsp(&tree, &scene, &camera, &hard)).width())
    });
    group.bench_function("bsp_painter_aa", |b| {
        b.iter(|| {
            black_box(painter.paint_bsp(&tree, &scene, &camera, &PaintOptions::default())).width()
        })
    });
    let mut reference = ReferenceRenderer::new(DepthPrecision::F32);
    group.bench_function("zbuffer_f32", |b| {
        b.iter(|| black_box(reference.render(&scene, &camera, Shading::Flat)).size())
    });
    let mut reference64 = ReferenceRenderer::new(DepthPrecision::F64);
    group.bench_function("zbuffer_f64", |b| {
        b.iter(|| black_box(reference64.render(&scene, &camera, Shading::Flat)).size())
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(4));
    targets = frames
}
criterion_main!(benches);
