//! Tree builds per heuristic on the teapot, the bunny and generated terrains from about a
//! thousand to a million triangles. Compare ratios within one run (the machine is shared
//! and noisy); the targets: fewest-splits builds the bunny in under a second, and
//! sampled:32 at least ten times faster.
//!
//! Exhaustive heuristics cost about the square of the polygons per node, so each
//! heuristic runs up to the size where a build takes seconds: fewest-splits to 1k,
//! sampled:32 and first to 100k, random to 1M.

use std::hint::black_box;
use std::time::Duration;

use bspaint::{BspTree, BuildOptions, Heuristic, SceneOptions};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn bench_scene(
    c: &mut Criterion,
    group_name: &str,
    scene_name: &str,
    heuristics: &[Heuristic],
    seconds: u64,
) {
    let scene = bspaint::scene::load(scene_name, &SceneOptions::default()).expect("scene");
    let mut group = c.benchmark_group(group_name);
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(seconds));
    for &heuristic in heuristics {
        let options = BuildOptions::for_scene(&scene).with_heuristic(heuristic);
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
    bench_scene(c, "build_teapot", "teapot", &heuristics, 8);
    bench_scene(c, "build_bunny", "bunny", &heuristics, 8);
}

fn generated(c: &mut Criterion) {
    use Heuristic::{FewestSplits, First, Random, Sampled};
    // terrain:N has 2 N^2 triangles.
    bench_scene(
        c,
        "build_terrain",
        "terrain:23",
        &[FewestSplits, Sampled { k: 32 }, First, Random],
        5,
    );
    bench_scene(
        c,
        "build_terrain",
        "terrain:71",
        &[Sampled { k: 32 }, First, Random],
        5,
    );
    bench_scene(
        c,
        "build_terrain",
        "terrain:224",
        &[Sampled { k: 32 }, First, Random],
        20,
    );
    bench_scene(c, "build_terrain", "terrain:707", &[Random], 60);
}

criterion_group! {
    name = benches;
    // Criterion's own plots need a system font, which plotters (set up for bspaint's
    // embedded one) does not look for; the numbers are what matters here.
    config = Criterion::default().without_plots();
    targets = meshes, generated
}
criterion_main!(benches);
