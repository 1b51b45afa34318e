//! Vector output checked by rasterising it: SVGs with resvg (built on tiny-skia, as the
//! canvas is), PDFs with poppler's `pdftoppm`; the pictures compared with the z-buffer and
//! with the PNG of the same arguments.
//!
//! `pdftoppm` comes from poppler-utils; `.ci/run` installs it and sets
//! `BSPAINT_REQUIRE_PDFTOPPM=1`, which makes its absence a failure rather than a skip.

mod common;

use std::path::Path;

use bspaint::lab::check::{Comparison, check_views};
use bspaint::lab::method::Renderer;
use bspaint::raster::{DepthPrecision, EdgeStyle, IdImage, classify_edges};
use bspaint::scene::SceneBuilder;
use bspaint::vector::{VectorPicture, VectorSink, write_pdf, write_svg};
use bspaint::{
    BspTree, Camera, CameraSettings, Heuristic, PaintOptions, Scene, SceneOptions, Shading,
};
use common::{checked_tree, paint, reference_ids, scene};
use tiny_skia::Pixmap;

/// The vector picture of a tree's order.
fn vector_picture(
    tree: &BspTree,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
) -> VectorPicture {
    let mut renderer = Renderer::bsp(tree.clone());
    let mut sink = VectorSink::new();
    renderer.render_into(scene, camera, options, &mut sink);
    sink.picture().clone()
}

/// An SVG document rasterised by resvg at its own size.
fn rasterise_svg(svg: &str) -> Pixmap {
    let tree = resvg::usvg::Tree::from_str(svg, &resvg::usvg::Options::default())
        .expect("resvg parses our SVG");
    let size = tree.size().to_int_size();
    let mut pixmap = Pixmap::new(size.width(), size.height()).expect("a pixmap");
    resvg::render(
        &tree,
        tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    pixmap
}

/// A PDF rasterised by `pdftoppm` at 72 dpi (a pixel a point), or `None` where poppler is
/// not installed and not required.
fn rasterise_pdf(pdf: &[u8], name: &str) -> Option<image::RgbImage> {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("vector-pdf");
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join(format!("{name}.pdf"));
    std::fs::write(&input, pdf).unwrap();
    let prefix = dir.join(name);
    let status = std::process::Command::new("pdftoppm")
        .args(["-r", "72", "-png", "-singlefile"])
        .arg(&input)
        .arg(&prefix)
        .status();
    match status {
        Ok(s) if s.success() => {}
        Ok(s) => panic!("pdftoppm failed on {}: {s}", input.display()),
        Err(e) if std::env::var_os("BSPAINT_REQUIRE_PDFTOPPM").is_none() => {
            eprintln!("skipping the PDF check: pdftoppm not found ({e}); install poppler-utils");
            return None;
        }
        Err(e) => panic!("pdftoppm is required (BSPAINT_REQUIRE_PDFTOPPM): {e}"),
    }
    let png = prefix.with_extension("png");
    Some(image::open(&png).expect("pdftoppm's PNG").to_rgb8())
}

fn rgb_of_pixmap(pixmap: &Pixmap) -> image::RgbImage {
    image::DynamicImage::ImageRgba8(bspaint::output::to_rgba_image(pixmap)).to_rgb8()
}

/// The share of pixels whose largest channel difference is above `threshold`.
fn share_off(a: &image::RgbImage, b: &image::RgbImage, threshold: u8) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions());
    let off = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > threshold))
        .count();
    off as f64 / f64::from(a.width() * a.height())
}

/// Pixels strictly inside the surface's silhouette: the z-buffer shows a face at each
/// pixel of their 3x3 neighbourhood.
fn inside_silhouette(ids: &IdImage) -> Vec<(u32, u32)> {
    let (w, h) = ids.size();
    let mut out = Vec::new();
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let covered = (0..9).all(|k| ids.face(x + k % 3 - 1, y + k / 3 - 1).is_some());
            if covered {
                out.push((x, y));
            }
        }
    }
    out
}

/// Seams: pixels inside the silhouette lighter than both their neighbours along a row, a
/// column or a diagonal by more than 24/255, *and* lighter than every pixel of the PNG's
/// 3x3 neighbourhood there by more than 24/255: what only the background leaking through
/// an edge can make (a thin bright face that the PNG shows too is no seam). Returns the
/// count and the worst excess.
fn seams(picture: &image::RgbImage, png: &image::RgbImage, inside: &[(u32, u32)]) -> (usize, i32) {
    let grey = |img: &image::RgbImage, x: u32, y: u32| {
        let p = img.get_pixel(x, y);
        (i32::from(p[0]) + i32::from(p[1]) + i32::from(p[2])) / 3
    };
    let mut count = 0;
    let mut worst = i32::MIN;
    for &(x, y) in inside {
        let v = grey(picture, x, y);
        let around = (0..9)
            .map(|k| grey(png, x + k % 3 - 1, y + k / 3 - 1))
            .max()
            .unwrap_or(0);
        let pairs = [
            ((0, 1), (2, 1)),
            ((1, 0), (1, 2)),
            ((0, 0), (2, 2)),
            ((2, 0), (0, 2)),
        ];
        let local_peak = pairs.iter().any(|&((ax, ay), (bx, by))| {
            let a = grey(picture, x + ax - 1, y + ay - 1);
            let b = grey(picture, x + bx - 1, y + by - 1);
            v - a.max(b) > 24
        });
        worst = worst.max(v - around);
        if local_peak && v - around > 24 {
            count += 1;
        }
    }
    (count, worst)
}

fn bunny_camera() -> Camera {
    let bunny = scene("bunny");
    CameraSettings {
        size: Some((1280, 720)),
        ..CameraSettings::default()
    }
    .resolve(bunny.bounds())
    .unwrap()
}

#[test]
fn id_svgs_rasterised_by_resvg_match_the_zbuffer_from_every_view() {
    for name in ["teapot", "bunny"] {
        let scene = scene(name);
        let tree = checked_tree(&scene, Heuristic::Sampled { k: 32 });
        let views = check_views(&scene, &[], 22, (320, 240));
        assert!(views.len() >= 20);
        let mut cameras: Vec<Camera> = views.iter().map(|v| v.camera).collect();
        // And two orthographic views.
        let c = cameras[0];
        for height in [0.8, 1.6] {
            let height = height * scene.bounds().diagonal();
            cameras.push(
                Camera::orthographic(
                    c.eye(),
                    c.target(),
                    c.up(),
                    height,
                    (320, 240),
                    c.near(),
                    c.far(),
                )
                .unwrap(),
            );
        }
        let mut interior = 0;
        for (i, camera) in cameras.iter().enumerate() {
            let picture = vector_picture(&tree, &scene, camera, &PaintOptions::face_ids());
            let svg = write_svg(&picture);
            assert!(svg.contains(r#"shape-rendering="crispEdges""#));
            let ids = IdImage::from_pixmap(&rasterise_svg(&svg));
            let c = Comparison::new(&ids, &reference_ids(&scene, camera, DepthPrecision::F32));
            assert_eq!(
                c.interior_differing, 0,
                "{name} view {i}: {} interior pixels differ; {camera:?}",
                c.interior_differing
            );
            interior += c.interior;
        }
        assert!(
            interior > 500_000,
            "{name}: only {interior} interior pixels checked"
        );
    }
}

#[test]
fn the_flat_svg_and_pdf_of_the_bunny_match_the_png_without_seams() {
    let scene = scene("bunny");
    let tree = checked_tree(&scene, Heuristic::Sampled { k: 32 });
    let camera = bunny_camera();
    let inside = inside_silhouette(&reference_ids(&scene, &camera, DepthPrecision::F32));
    assert!(inside.len() > 100_000, "{} pixels inside", inside.len());
    check_flat_bunny(&tree, &scene, &camera, &PaintOptions::default(), &inside);
}

fn check_flat_bunny(
    tree: &BspTree,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
    inside: &[(u32, u32)],
) {
    let png = rgb_of_pixmap(&paint(tree, scene, camera, options));
    let picture = vector_picture(tree, scene, camera, options);

    let svg = rgb_of_pixmap(&rasterise_svg(&write_svg(&picture)));
    let off = share_off(&svg, &png, 24);
    let (count, worst) = seams(&svg, &png, inside);
    println!(
        "svg: {:.3}% off by more than 24, {count} seam pixels, worst excess {worst}",
        off * 100.0
    );
    assert!(
        off <= 0.005,
        "SVG: {:.3}% of pixels more than 24/255 off",
        off * 100.0
    );
    assert_eq!(count, 0, "SVG: {count} seam pixels (worst excess {worst})");

    if let Some(pdf) = rasterise_pdf(&write_pdf(&picture), "bunny-flat") {
        let off = share_off(&pdf, &png, 24);
        let (count, worst) = seams(&pdf, &png, inside);
        println!(
            "pdf: {:.3}% off by more than 24, {count} seam pixels, worst excess {worst}",
            off * 100.0
        );
        assert!(
            off <= 0.005,
            "PDF: {:.3}% of pixels more than 24/255 off",
            off * 100.0
        );
        assert_eq!(count, 0, "PDF: {count} seam pixels (worst excess {worst})");
    }
}

/// A terrain in one dark colour, unlit: a single layer seen from above, so that in the PNG
/// every pixel inside it is that colour and anything lighter there in a vector picture is
/// the white background leaking through an edge.
fn dark_terrain() -> Scene {
    let terrain = scene("terrain:40");
    let mut builder = SceneBuilder::new("dark terrain");
    let dark = builder.material("dark", [0.15, 0.15, 0.2]);
    for polygon in terrain.polygons() {
        builder.face_with_id(polygon.vertices().to_vec(), polygon.face(), dark);
    }
    builder.finish(&SceneOptions::default()).unwrap()
}

#[test]
fn seam_strokes_are_what_hides_the_seams() {
    let scene = dark_terrain();
    let tree = checked_tree(&scene, Heuristic::Sampled { k: 32 });
    let bounds = scene.bounds();
    let camera = CameraSettings {
        eye: Some(bounds.center() + glam::DVec3::new(0.2, 1.2, 0.5) * bounds.diagonal()),
        target: Some(bounds.center()),
        size: Some((800, 600)),
        ..CameraSettings::default()
    }
    .resolve(bounds)
    .unwrap();
    let options = PaintOptions {
        shading: Shading::Unlit,
        ..PaintOptions::default()
    };
    let png = rgb_of_pixmap(&paint(&tree, &scene, &camera, &options));
    let inside = inside_silhouette(&reference_ids(&scene, &camera, DepthPrecision::F32));
    assert!(inside.len() > 100_000, "{} pixels inside", inside.len());
    let svg = write_svg(&vector_picture(&tree, &scene, &camera, &options));
    let (count, worst) = seams(&rgb_of_pixmap(&rasterise_svg(&svg)), &png, &inside);
    assert_eq!(
        count, 0,
        "stroked: {count} seam pixels, worst excess {worst}"
    );
    // The same document without its seam strokes: the shared edges show.
    let unstroked = svg
        .replace(
            ";stroke:currentColor;stroke-width:1;stroke-linejoin:bevel",
            "",
        )
        .lines()
        .filter(|line| !line.starts_with(r#"<path class="s""#))
        .collect::<Vec<_>>()
        .join("\n");
    assert_ne!(unstroked.len(), svg.len());
    let (count, worst) = seams(&rgb_of_pixmap(&rasterise_svg(&unstroked)), &png, &inside);
    println!("unstroked: {count} seam pixels, worst excess {worst}");
    assert!(
        count > 1000,
        "unstroked: only {count} seam pixels (worst excess {worst})"
    );
}

#[test]
fn the_bunny_svg_stays_small() {
    let scene = scene("bunny");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    let picture = vector_picture(&tree, &scene, &bunny_camera(), &PaintOptions::default());
    let bytes = write_svg(&picture).len();
    let written = picture.polygons().len();
    let per_fragment = bytes as f64 / written as f64;
    println!("{written} fragments written, {bytes} bytes, {per_fragment:.1} bytes each");
    assert!(written > 8000, "{written}");
    assert!(per_fragment <= 120.0, "{per_fragment:.1} bytes a fragment");
}

#[test]
fn outline_edges_are_each_faces_own_outline_and_never_a_split() {
    // Over the fragments of each face, the edges on its outline add up to its perimeter:
    // every outline edge is drawn once, and no edge that splitting made is.
    for name in ["crossing", "cyclic", "glass-cyclic", "teapot"] {
        let scene = scene(name);
        let tree = checked_tree(&scene, Heuristic::FewestSplits);
        assert!(tree.stats().splits > 0, "{name} has splits to leave out");
        let viewpoint = bspaint::geom::Viewpoint::Point(scene.bounds().max() * 3.0);
        let mut outline = vec![0.0f64; scene.polygons().len()];
        let mut flags = Vec::new();
        for fragment in tree.fragments() {
            classify_edges(fragment, &scene, &viewpoint, &mut flags);
            let vs: Vec<_> = fragment.vertices().collect();
            for (i, f) in flags.iter().enumerate() {
                if f.is_outline() {
                    outline[fragment.face().0 as usize] += vs[i].distance(vs[(i + 1) % vs.len()]);
                }
            }
        }
        for (face, polygon) in scene.polygons().iter().enumerate() {
            let vs = polygon.vertices();
            let perimeter: f64 = (0..vs.len())
                .map(|i| vs[i].distance(vs[(i + 1) % vs.len()]))
                .sum();
            assert!(
                (outline[face] - perimeter).abs() <= 1e-6 * perimeter,
                "{name} face {face}: outline edges {} against perimeter {perimeter}",
                outline[face]
            );
        }
    }
}

#[test]
fn hidden_edges_are_not_drawn_and_visible_ones_are() {
    // The cube from the default eye: three faces seen, three hidden. An edge between two
    // hidden faces must not show; one between two seen faces must.
    let scene = scene("cube");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    let camera = CameraSettings::default().resolve(scene.bounds()).unwrap();
    let red = [255, 0, 0];
    let options = PaintOptions {
        edges: Some(EdgeStyle {
            colour: red,
            width: 2.0,
        }),
        anti_alias: false,
        ..PaintOptions::default()
    };
    let with_edges = rgb_of_pixmap(&paint(&tree, &scene, &camera, &options));
    let eye = camera.eye();
    let polygons = scene.polygons();
    let seen = |i: usize| polygons[i].plane().signed_distance(eye) > 0.0;
    let (mut hidden_checked, mut visible_checked) = (0, 0);
    for i in 0..polygons.len() {
        for j in i + 1..polygons.len() {
            let shared: Vec<_> = polygons[i]
                .vertices()
                .iter()
                .filter(|v| polygons[j].vertices().contains(v))
                .collect();
            let [a, b] = shared[..] else { continue };
            let (p, _) = camera.project_point((*a + *b) * 0.5).unwrap();
            let pixel = with_edges.get_pixel(p.x as u32, p.y as u32);
            let is_red = pixel.0 == red;
            match (seen(i), seen(j)) {
                (false, false) => {
                    assert!(!is_red, "the hidden edge of faces {i} and {j} shows");
                    hidden_checked += 1;
                }
                (true, true) => {
                    assert!(is_red, "the edge of faces {i} and {j} is missing");
                    visible_checked += 1;
                }
                _ => {}
            }
        }
    }
    assert_eq!((hidden_checked, visible_checked), (3, 3));
    // And an SVG with edges writes outline paths in the chosen style.
    let svg = write_svg(&vector_picture(&tree, &scene, &camera, &options));
    assert!(svg.contains(".e{fill:none;stroke:#f00;stroke-width:2"));
    assert_eq!(svg.matches(r#"<path class="e""#).count(), 6);
}

#[test]
fn translucent_faces_become_fill_opacity_in_svg_and_pdf() {
    let scene = scene("glass");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    let camera = CameraSettings::default().resolve(scene.bounds()).unwrap();
    let options = PaintOptions {
        shading: Shading::Unlit,
        ..PaintOptions::default()
    };
    let picture = vector_picture(&tree, &scene, &camera, &options);
    assert!(picture.polygons().iter().any(|p| p.alpha < 255));
    let svg = write_svg(&picture);
    assert!(
        svg.contains("fill-opacity="),
        "translucent paths carry their opacity"
    );
    // Against the A-buffer: the composited colours agree away from edges.
    let png = paint(&tree, &scene, &camera, &options);
    let rasterised = rasterise_svg(&svg);
    let c = Comparison::of_colours(&rasterised, &png, options.background);
    assert!(c.interior > 10_000);
    assert!(
        c.interior_mismatch() <= 0.001,
        "{} of {} interior pixels off, max error {:?}",
        c.interior_differing,
        c.interior,
        c.max_error
    );
    let pdf = write_pdf(&picture);
    assert!(pdf.starts_with(b"%PDF-"));
    let text = String::from_utf8_lossy(&pdf);
    assert!(text.contains("/ca "), "an opacity state per alpha");
}
