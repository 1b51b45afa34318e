//! How big the pieces of split faces are: many tiny pieces would mean planes grazing
//! their neighbours; large ones mean real cuts.
//!
//! `cargo run --release --example split_pieces -- teapot weighted:9`

use std::collections::HashMap;

use bspaint::{BspTree, BuildOptions};

mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (scene, heuristic, _) = common::scene_and_heuristic("teapot", "weighted:9")?;
    let tree = BspTree::build_scene(
        &scene,
        &BuildOptions::for_scene(&scene).with_heuristic(heuristic),
    )?;
    let mut area: HashMap<u32, f64> = HashMap::new();
    for p in scene.polygons() {
        *area.entry(p.face().0).or_default() += p.area();
    }
    let mut pieces: HashMap<u32, Vec<f64>> = HashMap::new();
    for f in tree.fragments() {
        pieces.entry(f.face().0).or_default().push(f.area());
    }
    let mut buckets = [0usize; 6];
    let (mut split_faces, mut fragments_of_split) = (0, 0);
    for (face, list) in &pieces {
        if list.len() < 2 {
            continue;
        }
        split_faces += 1;
        fragments_of_split += list.len();
        for a in list {
            let r = a / area[face];
            let b = match r {
                r if r < 1e-4 => 0,
                r if r < 1e-3 => 1,
                r if r < 1e-2 => 2,
                r if r < 1e-1 => 3,
                r if r < 0.5 => 4,
                _ => 5,
            };
            buckets[b] += 1;
        }
    }
    println!(
        "{} {heuristic}: {} fragments, {split_faces} faces split into {fragments_of_split} pieces",
        scene.name(),
        tree.fragments().len()
    );
    for (label, n) in ["<1e-4", "<1e-3", "<1e-2", "<0.1", "<0.5", ">=0.5"]
        .iter()
        .zip(buckets)
    {
        println!("  pieces with area ratio {label:>6}: {n}");
    }
    Ok(())
}
