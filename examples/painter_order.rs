//! The painter's order made visible: which face is drawn when, for two eye positions.
//!
//! The `seed` scene has three walls; from each side of a wall the order flips.
//! `cargo run --example painter_order`

use bspaint::{BspTree, BuildOptions, Order, SceneOptions};
use glam::DVec3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scene = bspaint::scene::load("seed", &SceneOptions::default())?;
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene))?;
    for eye in [DVec3::new(2.0, 1.0, -6.0), DVec3::new(4.0, 1.0, 9.0)] {
        let order: Vec<String> = tree
            .traverse(eye, Order::BackToFront)
            .map(|(node, fragment)| format!("face {} (node {})", fragment.face().0, node.0))
            .collect();
        println!("eye {eye}: back to front: {}", order.join(", "));
    }
    Ok(())
}
