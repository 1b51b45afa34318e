//! Load a scene, build its BSP tree and paint it back to front into a PNG.
//!
//! `cargo run --release --example render_scene -- bunny bunny.png`

use bspaint::output::write_png;
use bspaint::{BspTree, BuildOptions, CameraSettings, PaintOptions, Painter, SceneOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "teapot".to_owned());
    let output = args.next().unwrap_or_else(|| "example.png".to_owned());

    let scene = bspaint::scene::load(&name, &SceneOptions::default())?;
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene))?;
    let camera = CameraSettings::default().resolve(scene.bounds())?;
    // The tree is the order source; the painter's canvas is the sink.
    let mut painter = Painter::new();
    let pixmap = painter.paint(&tree, &scene, &camera, &PaintOptions::default());
    write_png(pixmap, output.as_ref())?;

    let stats = tree.stats();
    println!(
        "{}: {} polygons -> {} fragments, depth {}, written to {output}",
        scene.name(),
        tree.input_polygons(),
        stats.fragments,
        stats.max_depth
    );
    Ok(())
}
