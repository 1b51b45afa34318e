//! Where a painter's frame goes: ordering, projection and filling, on any scene.
//!
//! `cargo run --release --example frame_split -- bunny 1280x720`

use bspaint::raster::Painter;
use bspaint::{BspTree, BuildOptions, CameraSettings, PaintOptions, SceneOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "bunny".to_owned());
    let size = args.next().unwrap_or_else(|| "1280x720".to_owned());
    let (w, h) = size.split_once('x').ok_or("size as WxH")?;
    let scene = bspaint::scene::load(&name, &SceneOptions::default())?;
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene))?;
    let camera = CameraSettings {
        size: Some((w.parse()?, h.parse()?)),
        ..CameraSettings::default()
    }
    .resolve(scene.bounds())?;
    let mut painter = Painter::new();
    for anti_alias in [false, true] {
        let options = PaintOptions {
            anti_alias,
            ..PaintOptions::default()
        };
        let mut best = None;
        let repeats: usize = std::env::var("REPEATS")
            .ok()
            .and_then(|r| r.parse().ok())
            .unwrap_or(20);
        for _ in 0..repeats {
            painter.paint(&tree, &scene, &camera, &options);
            let t = painter.times();
            if best.is_none_or(|b: bspaint::raster::FrameTimes| t.total() < b.total()) {
                best = Some(t);
            }
        }
        if let Some(t) = best {
            println!(
                "anti_alias={anti_alias}: order {:.2} ms, project {:.2} ms, fill {:.2} ms ({} fragments)",
                t.order.as_secs_f64() * 1e3,
                t.project.as_secs_f64() * 1e3,
                t.fill.as_secs_f64() * 1e3,
                tree.fragments().len()
            );
        }
    }
    Ok(())
}
