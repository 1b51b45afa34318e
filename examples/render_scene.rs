//! Load a scene, build its BSP tree and paint it back to front into a PNG.
//!
//! `cargo run --release --example render_scene -- bunny bunny.png`

use bspaint::output::write_png;
use bspaint::raster::paint_bsp;
use bspaint::{BspTree, BuildOptions, CameraSettings, PaintOptions, SceneOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "teapot".to_owned());
    let output = args.next().unwrap_or_else(|| "example.png".to_owned());

    let scene = bspaint::scene::load(&name, &SceneOptions::default())?;
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene))?;
    let camera = CameraSettings::default().resolve(scene.bounds())?;
    let pixmap = paint_bsp(&tree, &scene, &camera, &PaintOptions::default());
    write_png(&pixmap, output.as_ref())?;

    let stats = tree.stats();
    println!(
        "{}: {} polygons -> {} fragments, depth {}, written to {output}",
        scene.name(),
        stats.input_polygons,
        stats.fragments,
        stats.max_depth
    );
    Ok(())
}
