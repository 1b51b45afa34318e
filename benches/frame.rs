//! Frame times on the bunny at 1280x720, every method through the same renderer, each
//! reusing its buffers from frame to frame as the viewer does; and the stages of the BSP
//! painter's frame on their own. Compare ratios within one run (the machine is shared
//! and noisy). Targets: the BSP painter's frame (no anti-aliasing) at most 1.3 times
//! projecting and filling the same fragments in an order fixed beforehand (the tree costs
//! little beyond the filling it orders); with anti-aliasing at most 4 times without. The
//! same ratio against the input triangles (what the splits add) is measured beside it.

use std::hint::black_box;
use std::time::Duration;

use bspaint::bsp::Order;
use bspaint::lab::baselines::SortKey;
use bspaint::raster::{
    AaMethod, Canvas, DepthPrecision, ProjectedFrame, SampleCount, project_fragments,
};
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
            // The other ways of anti-aliasing (`aa` is 16-sample masks, the default).
            for (name, aa_method) in [
                ("aa_saturate", AaMethod::Saturate),
                ("aa_masks4", AaMethod::Masks(SampleCount::Four)),
                ("aa_masks64", AaMethod::Masks(SampleCount::SixtyFour)),
                ("aa_tiny_skia", AaMethod::TinySkia),
            ] {
                let options = PaintOptions {
                    aa_method,
                    ..PaintOptions::default()
                };
                group.bench_function(format!("{method}/{name}"), |b| {
                    b.iter(|| renderer.time_frame(&scene, &camera, &options))
                });
            }
        }
    }
    group.finish();

    // The BSP painter's stages alone.
    let tree = std::sync::Arc::new(bspaint::BspTree::build_scene(&scene, &build).expect("tree"));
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
                &PaintOptions::DEFAULT,
                &mut frame,
            );
            frame.polygons().len()
        })
    });
    let mut canvas = Canvas::new(1280, 720).expect("canvas");
    for (name, anti_alias) in [("fill_no_aa", false), ("fill_aa", true)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                canvas.start(anti_alias, [255; 3]);
                canvas.fill_frame(&frame);
                canvas.finish().width()
            })
        });
    }
    // What the tree's order is compared with: polygons in an order fixed beforehand (a
    // centroid depth sort, its cost not counted), projected and filled on the same canvas.
    // Of the tree's own fragments, the ratio is what the walk costs beyond the filling it
    // orders; of the input triangles, it adds what the splits cost.
    let fragments: Vec<bspaint::Polygon> = tree.fragments().map(|f| f.to_polygon()).collect();
    for (name, polygons) in [
        ("sorted_fragments", &fragments[..]),
        ("sorted_triangles", scene.polygons()),
    ] {
        let sorted =
            bspaint::lab::baselines::depth_sorted(polygons, camera.eye(), SortKey::Centroid);
        let mut sorted_frame = ProjectedFrame::new();
        group.bench_function(format!("{name}/project_and_fill_no_aa"), |b| {
            b.iter(|| {
                sorted_frame.clear();
                project_fragments(
                    sorted.iter().copied(),
                    &scene,
                    &camera,
                    &PaintOptions::DEFAULT,
                    &mut sorted_frame,
                );
                canvas.start(false, [255; 3]);
                canvas.fill_frame(&sorted_frame);
                canvas.finish().width()
            })
        });
        group.bench_function(format!("{name}/fill_no_aa"), |b| {
            b.iter(|| {
                canvas.start(false, [255; 3]);
                canvas.fill_frame(&sorted_frame);
                canvas.finish().width()
            })
        });
    }
    group.finish();

    translucent_frames(c, &scene, &camera);
    vector_output(c, &scene, &camera);

    #[cfg(feature = "viewer")]
    viewer_frames(c, &scene, &tree, &camera);
}

/// The same tree drawn opaque and at opacity 0.5, with and without anti-aliasing: what
/// compositing back to front (every fragment, back faces included, 16-sample masks with
/// anti-aliasing) costs against the opaque painter (which skips what is hidden when
/// anti-aliasing). Target: the translucent frame at most 1.3 times the opaque one.
fn translucent_frames(c: &mut Criterion, scene: &bspaint::Scene, camera: &bspaint::Camera) {
    let mut renderer = Renderer::new(
        Method::Bsp(Heuristic::FewestSplits),
        scene,
        &BuildOptions::for_scene(scene),
    )
    .expect("renderer");
    let half = bspaint::scene::Opacity::new(0.5);
    let mut group = c.benchmark_group("translucent_bunny_1280x720");
    group.measurement_time(Duration::from_secs(4));
    for (name, anti_alias, opacity) in [
        ("opaque/aa", true, None),
        ("opacity_0.5/aa", true, half),
        ("opaque/no_aa", false, None),
        ("opacity_0.5/no_aa", false, half),
    ] {
        let options = PaintOptions {
            anti_alias,
            opacity,
            ..PaintOptions::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| renderer.time_frame(scene, camera, &options))
        });
    }
    let mut abuffer = Renderer::abuffer();
    let half_options = PaintOptions {
        opacity: half,
        ..PaintOptions::HARD_EDGES
    };
    group.bench_function("abuffer/opacity_0.5", |b| {
        b.iter(|| abuffer.time_frame(scene, camera, &half_options))
    });
    group.finish();
}

/// A whole picture made and encoded, as `bspaint render` writes it (the file's bytes in
/// memory, so the disk does not count): PNG (the anti-aliased canvas, then PNG encoding)
/// against SVG and PDF (the vector sink, then the document). Target: SVG at most 2 times
/// the PNG.
fn vector_output(c: &mut Criterion, scene: &bspaint::Scene, camera: &bspaint::Camera) {
    use bspaint::vector::{VectorFormat, VectorSink, encode};

    let mut renderer = Renderer::new(
        Method::Bsp(Heuristic::FewestSplits),
        scene,
        &BuildOptions::for_scene(scene),
    )
    .expect("renderer");
    let options = PaintOptions::default();
    let mut group = c.benchmark_group("output_bunny_1280x720");
    group.measurement_time(Duration::from_secs(4));
    group.bench_function("png", |b| {
        b.iter(|| {
            let pixmap = renderer.draw(scene, camera, &options);
            let mut bytes = Vec::new();
            bspaint::output::to_rgba_image(&pixmap)
                .write_to(
                    &mut std::io::Cursor::new(&mut bytes),
                    image::ImageFormat::Png,
                )
                .expect("PNG encoding");
            black_box(bytes.len())
        })
    });
    let mut sink = VectorSink::new();
    for (name, format) in [("svg", VectorFormat::Svg), ("pdf", VectorFormat::Pdf)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                renderer.render_into(scene, camera, &options, &mut sink);
                black_box(encode(sink.picture(), format).len())
            })
        });
    }
    group.finish();
}

/// The viewer's whole picture per mode, as `bspaint view` makes it each time the eye
/// moves: walk, project, fill, and the copy into egui's image. Target: the painter mode
/// well under 16 ms.
#[cfg(feature = "viewer")]
fn viewer_frames(
    c: &mut Criterion,
    scene: &bspaint::Scene,
    tree: &std::sync::Arc<bspaint::BspTree>,
    camera: &bspaint::Camera,
) {
    use bspaint::viewer::picture::{PictureMaker, Source};
    use bspaint::viewer::{DrawSettings, Mode};

    let mut group = c.benchmark_group("viewer_bunny_1280x720");
    group.measurement_time(Duration::from_secs(3));
    let mut maker = PictureMaker::default();
    for (name, mode, anti_alias) in [
        ("painter/aa", Mode::Painter, true),
        ("painter/no_aa", Mode::Painter, false),
        ("zbuffer", Mode::ZBuffer, true),
        ("diff", Mode::Diff, true),
        ("split/aa", Mode::Split, true),
    ] {
        let settings = DrawSettings {
            mode,
            anti_alias,
            ..DrawSettings::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                maker
                    .make(Source::Tree(tree), scene, camera, &settings)
                    .image
                    .size
            })
        });
    }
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
