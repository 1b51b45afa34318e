//! Builds one scene repeatedly with one heuristic, for profiling the build.
//!
//! `cargo run --release --example build_profile -- bunny sampled:32 20`

use bspaint::{BspTree, BuildOptions, Heuristic, SceneOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "bunny".to_owned());
    let heuristic: Heuristic = args
        .next()
        .unwrap_or_else(|| "fewest-splits".to_owned())
        .parse()?;
    let repeats: usize = args.next().map_or(Ok(5), |r| r.parse())?;
    let scene = bspaint::scene::load(&name, &SceneOptions::default())?;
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
