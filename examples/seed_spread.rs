//! Fragment counts of one heuristic over many seeds: how much a multi-start search gains.
//!
//! `cargo run --release --example seed_spread -- teapot sampled:8 50`

use bspaint::{BspTree, BuildOptions};

mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (scene, heuristic, mut args) = common::scene_and_heuristic("teapot", "sampled:8")?;
    let name = scene.name();
    let seeds: u64 = args.next().map_or(Ok(20), |s| s.parse())?;
    let mut counts: Vec<usize> = (0..seeds)
        .map(|seed| {
            let options = BuildOptions {
                seed,
                ..BuildOptions::for_scene(&scene).with_heuristic(heuristic)
            };
            BspTree::build_scene(&scene, &options).map_or(usize::MAX, |t| t.fragments().len())
        })
        .collect();
    counts.sort_unstable();
    let n = scene.polygons().len() as f64;
    println!(
        "{name} {heuristic} over {seeds} seeds: min {} ({:.3}x), median {} ({:.3}x), max {}",
        counts[0],
        counts[0] as f64 / n,
        counts[counts.len() / 2],
        counts[counts.len() / 2] as f64 / n,
        counts[counts.len() - 1]
    );
    Ok(())
}
