//! Builds one scene repeatedly with one heuristic, for profiling the build.
//!
//! `cargo run --release --example build_profile -- bunny sampled:32 20`

use bspaint::{BspTree, BuildOptions};

mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (scene, heuristic, mut args) = common::scene_and_heuristic("bunny", "fewest-splits")?;
    let name = scene.name();
    let repeats: usize = args.next().map_or(Ok(5), |r| r.parse())?;
    let options = BuildOptions::for_scene(&scene).with_heuristic(heuristic);
    let start = std::time::Instant::now();
    let mut fragments = 0;
    for _ in 0..repeats {
        fragments = BspTree::build_scene(&scene, &options)?.fragments().len();
    }
    let each = start.elapsed().as_secs_f64() * 1e3 / repeats as f64;
    println!("{name} {heuristic}: {fragments} fragments, {each:.1} ms per build");
    Ok(())
}
