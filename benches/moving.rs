//! Changing scenes: the per-frame update of a moving scene (objects posed and merged into
//! the static tree) against a full rebuild of the posed scene with the same heuristic, on
//! `orbit` over its period; and the update against the number of moving objects (`swarm`).
//! Compare ratios within one run (the machine is shared and noisy); the target: an update
//! costs at most 10% of the rebuild.

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use bspaint::bsp::{MovingFrame, MovingScene, Placement};
use bspaint::scene::{AnimatedScene, ORBIT_PERIOD, load_animated};
use bspaint::{BspTree, BuildOptions, Heuristic, Scene, SceneOptions};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

/// The times a run cycles through: across the period, objects in and out of the planes.
const TIMES: usize = 24;

fn times() -> impl Iterator<Item = f64> + Clone {
    (0..TIMES).map(|i| ORBIT_PERIOD * i as f64 / TIMES as f64)
}

fn animated(name: &str) -> AnimatedScene {
    load_animated(name, &SceneOptions::default())
        .expect("an animated scene")
        .expect("it loads")
}

fn options(animated: &AnimatedScene, heuristic: Heuristic) -> BuildOptions {
    let rest = animated.pose(0.0, &SceneOptions::default()).expect("pose");
    BuildOptions::for_scene(&rest).with_heuristic(heuristic)
}

fn update_against_rebuild(c: &mut Criterion) {
    let orbit = animated("orbit");
    let mut group = c.benchmark_group("moving_orbit");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    let heuristics = [
        Heuristic::Sampled { k: 8 },
        Heuristic::Weighted { weight: 11.0 },
        Heuristic::FewestSplits,
    ];
    for heuristic in heuristics {
        let options = options(&orbit, heuristic);
        let moving = Arc::new(MovingScene::build(&orbit, &options).expect("trees"));
        let mut frame = MovingFrame::new(moving, Placement::Exact);
        let mut time = times().cycle();
        group.bench_function(BenchmarkId::new("update", heuristic), |b| {
            b.iter(|| {
                frame
                    .update(black_box(time.next().unwrap_or(0.0)))
                    .expect("update")
                    .fragments
            })
        });
        let scene_options = SceneOptions {
            tolerance: Some(options.tolerance),
            time: 0.0,
        };
        let posed: Vec<Scene> = times()
            .map(|time| {
                orbit
                    .pose(
                        time,
                        &SceneOptions {
                            time,
                            ..scene_options
                        },
                    )
                    .expect("pose")
            })
            .collect();
        let mut scene = posed.iter().cycle();
        group.bench_function(BenchmarkId::new("rebuild", heuristic), |b| {
            b.iter(|| {
                let scene = scene.next().expect("a posed scene");
                BspTree::build_scene(black_box(scene), &options)
                    .expect("build")
                    .fragments()
                    .len()
            })
        });
    }
    group.finish();
}

fn update_against_objects(c: &mut Criterion) {
    let mut group = c.benchmark_group("moving_swarm");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    for subdivisions in [1, 3] {
        for count in [1, 4, 16, 64] {
            let swarm = animated(&format!("swarm:{count}:{subdivisions}"));
            let options = options(&swarm, Heuristic::Sampled { k: 8 });
            let moving = Arc::new(MovingScene::build(&swarm, &options).expect("trees"));
            let mut frame = MovingFrame::new(moving, Placement::Exact);
            let mut time = times().cycle();
            let id = BenchmarkId::new(format!("update/sphere:{subdivisions}"), count);
            group.bench_function(id, |b| {
                b.iter(|| {
                    frame
                        .update(black_box(time.next().unwrap_or(0.0)))
                        .expect("update")
                        .splits
                })
            });
        }
    }
    group.finish();
}

/// The viewer's frame while `orbit` plays at 1280x720: the clock moved on, the frame
/// updated, the painter's anti-aliased picture made (egui's texture upload aside). The
/// target: 30 frames a second or more, at most 33 ms.
fn viewer_frame(c: &mut Criterion) {
    use bspaint::CameraSettings;
    use bspaint::viewer::DrawSettings;
    use bspaint::viewer::picture::{PictureMaker, Source};
    use bspaint::viewer::playback::Playback;

    let orbit = Arc::new(animated("orbit"));
    let mut group = c.benchmark_group("moving_viewer_orbit_1280x720");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(6));
    for heuristic in [Heuristic::Sampled { k: 8 }, Heuristic::FewestSplits] {
        let options = options(&orbit, heuristic);
        let moving = Arc::new(MovingScene::build(&orbit, &options).expect("trees"));
        let scene = moving.scene().clone();
        let mut playback = Playback::new(Arc::clone(&orbit), moving, 0.0);
        let camera = CameraSettings {
            size: Some((1280, 720)),
            ..CameraSettings::default()
        }
        .resolve(playback.reach())
        .expect("camera");
        let mut maker = PictureMaker::default();
        let settings = DrawSettings::default();
        let mut time = times().cycle();
        group.bench_function(BenchmarkId::new("frame", heuristic), |b| {
            b.iter(|| {
                playback.seek(time.next().unwrap_or(0.0));
                playback.update().expect("update");
                let source = Source::Moving(playback.frame());
                maker.make(source, &scene, &camera, &settings).image.size
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // Criterion's own plots need a system font (see benches/frame.rs).
    config = Criterion::default().without_plots();
    targets = update_against_rebuild, update_against_objects, viewer_frame
}
criterion_main!(benches);
