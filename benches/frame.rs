//! Frame times on the bunny at 1280x720, every method through the same renderer, each
//! reusing its buffers from frame to frame as the viewer does; and the stages of the BSP
//! painter's frame on their own. Compare ratios within one run (the machine is shared
//! and noisy). Targets: the BSP painter's frame (no anti-aliasing) at most 1.3 times a
//! depth-sorted fill of the same triangles; with anti-aliasing at most 4 times without.

use std::hint::black_box;
use std::time::Duration;

use bspaint::bsp::Order;
use bspaint::depth_sort::SortKey;
use bspaint::raster::{Canvas, DepthPrecision, ProjectedFrame, Shading, project_fragments};
use bspaint::{
    BuildOptions, CameraSettings, Heuristic, Method, PaintOptions, Renderer, SceneOptions,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn frames(c: &mut Criterion) {
    let scene = bspaint::scene::load("bunny", &SceneOptions::default()).expect("bunny");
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
    let build = BuildOptions::for_scene(&scene);
    let mut group = c.benchmark_group("frame_bunny_1280x720");
    group.measurement_time(Duration::from_secs(4));
    for method in [
        Method::Bsp(Heuristic::FewestSplits),
        Method::Bsp(Heuristic::Weighted { weight: 11.0 }),
        Method::DepthSort(SortKey::Centroid),
        Method::DepthSort(SortKey::FarthestVertex),
        Method::Newell,
        Method::ZBuffer(DepthPrecision::F32),
        Method::ZBuffer(DepthPrecision::F64),
    ] {
        let mut renderer = Renderer::new(method, &scene, &build).expect("renderer");
        group.bench_function(format!("{method}/no_aa"), |b| {
            b.iter(|| renderer.time_frame(&scene, &camera, &hard))
        });
        if method.is_painter() {
            group.bench_function(format!("{method}/aa"), |b| {
                b.iter(|| renderer.time_frame(&scene, &camera, &PaintOptions::default()))
            });
        }
    }
    group.finish();

    // The BSP painter's stages alone.
    let tree = bspaint::BspTree::build_scene(&scene, &build).expect("tree");
    let mut group = c.benchmark_group("stages_bunny_1280x720");
    group.measurement_time(Duration::from_secs(3));
    group.bench_function("traverse", |b| {
        b.iter(|| {
            tree.traverse(black_box(camera.eye()), Order::BackToFront)
                .count()
        })
    });
    let mut frame = ProjectedFrame::new();
    group.bench_function("project", |b| {
        b.iter(|| {
            frame.clear();
            project_fragments(
                tree.back_to_front(camera.eye()),
                &scene,
                &camera,
                Shading::Flat,
                &mut frame,
            );
            frame.polygons().len()
        })
    });
    let mut canvas = Canvas::new(1280, 720).expect("canvas");
    for (name, anti_alias) in [("fill_no_aa", false), ("fill_aa", true)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                canvas.begin(anti_alias, [255; 3]);
                canvas.fill_frame(&frame);
                canvas.finish().width()
            })
        });
    }
    // The same triangles, depth-sorted once, filled on the same canvas: what the tree's
    // order is to be compared with.
    let sorted =
        bspaint::depth_sort::depth_sorted(scene.polygons(), camera.eye(), SortKey::Centroid);
    let mut sorted_frame = ProjectedFrame::new();
    project_fragments(sorted, &scene, &camera, Shading::Flat, &mut sorted_frame);
    group.bench_function("fill_sorted_triangles_no_aa", |b| {
        b.iter(|| {
            canvas.begin(false, [255; 3]);
            canvas.fill_frame(&sorted_frame);
            canvas.finish().width()
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // Criterion's own plots need a system font, which plotters (set up for bspaint's
    // embedded one) does not look for; the numbers are what matters here.
    config = Criterion::default().without_plots();
    targets = frames
}
criterion_main!(benches);
