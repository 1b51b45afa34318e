//! Make a scene in code, check its tree and see how many splits it costs.
//!
//! Two quads that cross like an X: whichever is the root cuts the other in two.
//! `cargo run --example custom_scene`

use bspaint::scene::SceneBuilder;
use bspaint::{BspTree, BuildOptions, SceneOptions};
use glam::DVec3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut builder = SceneBuilder::new("cross");
    let red = builder.material("red", [0.9, 0.2, 0.2]);
    let blue = builder.material("blue", [0.2, 0.3, 0.9]);
    let v = DVec3::new;
    builder.face(
        vec![
            v(-1., 0., -1.),
            v(1., 0., 1.),
            v(1., 1., 1.),
            v(-1., 1., -1.),
        ],
        red,
    );
    builder.face(
        vec![
            v(-1., 0., 1.),
            v(1., 0., -1.),
            v(1., 1., -1.),
            v(-1., 1., 1.),
        ],
        blue,
    );
    let scene = builder.finish(&SceneOptions::default())?;

    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene))?;
    tree.validate()?;
    tree.validate_coverage(scene.polygons())?;
    let stats = tree.stats();
    println!(
        "{} polygons, {} fragments ({} split), {} nodes, tolerance {}",
        tree.input_polygons(),
        stats.fragments,
        stats.splits,
        stats.nodes,
        tree.tolerance()
    );
    Ok(())
}
