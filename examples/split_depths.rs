//! Where a tree's splits happen: fragments made per depth, against node sizes.
//!
//! `cargo run --release --example split_depths -- bunny weighted:11`

use bspaint::{BspTree, BuildOptions};

mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (scene, heuristic, _) = common::scene_and_heuristic("bunny", "weighted:11")?;
    let options = BuildOptions::for_scene(&scene).with_heuristic(heuristic);
    let mut splits_at: Vec<(u32, usize, usize)> = Vec::new();
    let mut last = (0, scene.polygons().len());
    let tree = BspTree::build_with_progress(scene.polygons().to_vec(), &options, |p| {
        let made = p.total - last.1;
        splits_at.push((0, made, p.total - last.0));
        last = (p.placed, p.total);
    })?;
    // Node i was built i-th: pair each node's depth with the splits its partition made.
    let mut by_depth = std::collections::BTreeMap::<u32, (usize, usize)>::new();
    for (node, (_, made, _)) in tree.nodes().iter().zip(&splits_at) {
        let e = by_depth.entry(node.depth() / 4 * 4).or_default();
        e.0 += made;
        e.1 += 1;
    }
    println!("{} {heuristic}: {} splits", scene.name(), tree.splits());
    for (depth, (made, nodes)) in by_depth {
        println!(
            "depth {depth:>3}..{:<3} nodes {nodes:>5} splits {made:>5}",
            depth + 3
        );
    }
    Ok(())
}
