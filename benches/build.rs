//! Tree builds per heuristic on the teapot, the bunny, generated terrains from about a
//! thousand to a million triangles, and cities (a mesh scene) to a million polygons.
//! Compare ratios within one run (the machine is shared and noisy); the targets:
//! fewest-splits builds the bunny in under a second, sampled:32 at least ten times faster,
//! `terrain:707` and `city:52` build with sampled:8 in at most 10 s, and fast-pilot:11
//! builds the bunny in at most 5x the time of weighted:11.
//!
//! With free planes (the default), terrains and cities fall apart into small parts, so
//! every heuristic builds them in about n log n. Without them (the `auto_partition`
//! groups, the baseline), exhaustive heuristics cost about the square of the polygons per
//! node, so each runs up to the size where a build takes seconds.

use std::hint::black_box;
use std::time::Duration;

use bspaint::{BspTree, BuildOptions, Heuristic, SceneOptions};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn bench_scene(
    c: &mut Criterion,
    group_name: &str,
    scene_name: &str,
    heuristics: &[Heuristic],
    (separate, seconds): (bool, u64),
) {
    let scene = bspaint::scene::load(scene_name, &SceneOptions::default()).expect("scene");
    let mut group = c.benchmark_group(group_name);
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(seconds));
    for &heuristic in heuristics {
        let options = BuildOptions {
            separate,
            ..BuildOptions::for_scene(&scene).with_heuristic(heuristic)
        };
        let id = BenchmarkId::new(heuristic.to_string(), scene.polygons().len());
        group.bench_function(id, |b| {
            b.iter(|| {
                BspTree::build_scene(black_box(&scene), &options)
                    .expect("build")
                    .fragments()
                    .len()
            })
        });
    }
    group.finish();
}

fn meshes(c: &mut Criterion) {
    // Every heuristic family, with the parameters the targets and the README quote.
    let heuristics = [
        Heuristic::FewestSplits,
        Heuristic::Sampled { k: 32 },
        Heuristic::Weighted { weight: 8.0 },
        Heuristic::Balanced,
        Heuristic::First,
        Heuristic::Random,
    ];
    bench_scene(c, "build_teapot", "teapot", &heuristics, (true, 8));
    bench_scene(c, "build_bunny", "bunny", &heuristics, (true, 8));
}

fn look_ahead(c: &mut Criterion) {
    // The fast-pilot target: at most 5x the build time of weighted:11, measured here in
    // the same run. pilot:11 takes about 30 s on the bunny, so only the teapot has it.
    use Heuristic::{FastPilot, Pilot, Weighted};
    let (weighted, fast) = (Weighted { weight: 11.0 }, FastPilot { weight: 11.0 });
    bench_scene(
        c,
        "build_look_ahead",
        "bunny",
        &[weighted, fast],
        (true, 20),
    );
    let teapot = [weighted, fast, Pilot { weight: 11.0 }];
    bench_scene(c, "build_look_ahead", "teapot", &teapot, (true, 8));
}

fn generated(c: &mut Criterion) {
    use Heuristic::{FewestSplits, First, Random, Sampled};
    // terrain:N has 2 N^2 triangles; city:N about 380 N^2 polygons.
    bench_scene(
        c,
        "build_terrain_auto_partition",
        "terrain:23",
        &[FewestSplits, Sampled { k: 32 }, First, Random],
        (false, 5),
    );
    bench_scene(
        c,
        "build_terrain_auto_partition",
        "terrain:224",
        &[Sampled { k: 32 }, Random],
        (false, 20),
    );
    bench_scene(
        c,
        "build_terrain",
        "terrain:224",
        &[FewestSplits, Sampled { k: 32 }, Random],
        (true, 10),
    );
    bench_scene(
        c,
        "build_terrain",
        "terrain:707",
        &[Sampled { k: 8 }],
        (true, 60),
    );
    bench_scene(
        c,
        "build_city",
        "city:16",
        &[FewestSplits, Sampled { k: 8 }],
        (true, 10),
    );
    bench_scene(c, "build_city", "city:52", &[Sampled { k: 8 }], (true, 60));
}

criterion_group! {
    name = benches;
    // Criterion's own plots need a system font, which plotters (set up for bspaint's
    // embedded one) does not look for; the numbers are what matters here.
    config = Criterion::default().without_plots();
    targets = meshes, look_ahead, generated
}
criterion_main!(benches);
