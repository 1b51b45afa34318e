//! A vector figure from the library: an orthographic view of a scene with its outlines,
//! hidden lines removed, as SVG and PDF.
//!
//! `cargo run --release --example vector_figure -- teapot figure`
//! writes `figure.svg` and `figure.pdf`.

use bspaint::camera::Projection;
use bspaint::raster::{EdgeStyle, FrameDrawer};
use bspaint::vector::{VectorFormat, VectorSink};
use bspaint::{BspTree, BuildOptions, CameraSettings, PaintOptions, SceneOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "teapot".to_owned());
    let stem = args.next().unwrap_or_else(|| "figure".to_owned());
    let scene = bspaint::scene::load(&name, &SceneOptions::default())?;
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene))?;
    // A view volume 0.7 of the bounding box's diagonal high, from the default direction.
    let camera = CameraSettings {
        size: Some((640, 480)),
        ortho: Some(scene.bounds().diagonal() * 0.7),
        ..CameraSettings::default()
    }
    .resolve(scene.bounds())?;
    assert!(matches!(
        camera.projection_kind(),
        Projection::Orthographic { .. }
    ));
    let options = PaintOptions {
        edges: Some(EdgeStyle {
            colour: [40, 40, 40],
            width: 0.75,
        }),
        ..PaintOptions::default()
    };
    let mut sink = VectorSink::new();
    FrameDrawer::new().draw(&tree, &scene, &camera, &options, &mut sink);
    for (format, extension) in [(VectorFormat::Svg, "svg"), (VectorFormat::Pdf, "pdf")] {
        let path = std::path::PathBuf::from(format!("{stem}.{extension}"));
        bspaint::output::write_vector(sink.picture(), format, &path)?;
        println!(
            "{}: {} fragments",
            path.display(),
            sink.picture().polygons().len()
        );
    }
    Ok(())
}
