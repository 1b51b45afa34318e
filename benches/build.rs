//! Tree builds per heuristic on the teapot and the bunny. The targets are ratios within
//! one run (the machine is shared and noisy): fewest-splits builds the bunny in under a
//! second, and sampled:32 at least ten times faster.

use std::hint::black_box;
use std::time::Duration;

use bspaint::{BspTree, BuildOptions, Heuristic, SceneOptions};
use criterion::{Criterion, criterion_group, criterion_main};

fn builds(c: &mut Criterion) {
    for name in ["teapot", "bunny"] {
        let scene = bspaint::scene::load(name, &SceneOptions::default()).expect("scene");
        let mut group = c.benchmark_group(format!("build_{name}"));
        group
            .sample_size(10)
            .measurement_time(Duration::from_secs(8));
        for heuristic in [
            Heuristic::FewestSplits,
            Heuristic::Sampled { k: 32 },
            Heuristic::Weighted { weight: 8.0 },
            Heuristic::First,
        ] {
            let options = BuildOptions::for_scene(&scene).with_heuristic(heuristic);
            group.bench_function(heuristic.to_string(), |b| {
                b.iter(|| {
                    let tree = BspTree::build_scene(black_box(&scene), &options).expect("build");
                    tree.fragments().len()
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, builds);
criterion_main!(benches);
