//! PDF: the same picture as one page `W x H` points, one point per pixel.
//!
//! The page's coordinates are flipped once (`1 0 0 -1 0 H cm`) so that the fragments keep
//! the PNG's pixel coordinates; each opacity other than 1 is one extended graphics state
//! (`/ca`), shared by every fragment that uses it. Seams are hidden as in the SVG: opaque
//! fragments stroked in their own colour along their seam edges. The page's content is
//! deflated.

use std::collections::BTreeSet;

use pdf_writer::types::{LineCapStyle, LineJoinStyle};
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref};

use super::{Point, SEAM_STROKE, SeamStroke, VectorPicture, VectorPolygon};
use crate::raster::EdgeFlags;

/// The picture as the bytes of a one-page PDF.
#[must_use]
pub fn write_pdf(picture: &VectorPicture) -> Vec<u8> {
    let (w, h) = picture.size();
    let (catalog, pages, page, contents) = (Ref::new(1), Ref::new(2), Ref::new(3), Ref::new(4));
    // A state for every opacity used, opacity 1 included (to return to it), unless every
    // fragment is opaque.
    let mut alphas: BTreeSet<u8> = picture.polygons().iter().map(|p| p.alpha).collect();
    if alphas.iter().all(|&a| a == 255) {
        alphas.clear();
    }
    let state_ref = |i: usize| Ref::new(5 + i as i32);

    let mut pdf = Pdf::new();
    pdf.catalog(catalog).pages(pages);
    pdf.pages(pages).kids([page]).count(1);
    let mut page_writer = pdf.page(page);
    page_writer
        .media_box(Rect::new(0.0, 0.0, w as f32, h as f32))
        .parent(pages)
        .contents(contents);
    {
        let mut resources = page_writer.resources();
        let mut states = resources.ext_g_states();
        for (i, &alpha) in alphas.iter().enumerate() {
            states.pair(Name(state_name(alpha).as_bytes()), state_ref(i));
        }
        states.finish();
    }
    page_writer.finish();
    for (i, &alpha) in alphas.iter().enumerate() {
        pdf.ext_graphics(state_ref(i))
            .non_stroking_alpha(f32::from(alpha) / 255.0);
    }
    // Deflated at a fast level: path data shrinks about fourfold for little time.
    let content = page_content(picture).finish();
    let deflated = miniz_oxide::deflate::compress_to_vec_zlib(&content, DEFLATE_LEVEL);
    pdf.stream(contents, &deflated).filter(Filter::FlateDecode);
    pdf.finish()
}

/// miniz's compression level for the page's content (1 fastest, 9 smallest).
const DEFLATE_LEVEL: u8 = 2;

fn state_name(alpha: u8) -> String {
    format!("A{alpha}")
}

fn page_content(picture: &VectorPicture) -> Content {
    let (w, h) = picture.size();
    let mut content = Content::new();
    content.transform([1.0, 0.0, 0.0, -1.0, 0.0, h as f32]);
    let [r, g, b] = rgb(picture.background());
    content.set_fill_rgb(r, g, b);
    content.rect(0.0, 0.0, w as f32, h as f32).fill_nonzero();
    content
        .set_line_width(SEAM_STROKE as f32)
        .set_line_join(LineJoinStyle::BevelJoin);
    let mut current_alpha = 255u8;
    for polygon in picture.polygons() {
        if polygon.alpha != current_alpha {
            content.set_parameters(Name(state_name(polygon.alpha).as_bytes()));
            current_alpha = polygon.alpha;
        }
        push_polygon(&mut content, picture, polygon);
    }
    content
}

fn push_polygon(content: &mut Content, picture: &VectorPicture, polygon: &VectorPolygon) {
    let [r, g, b] = rgb(polygon.colour);
    content.set_fill_rgb(r, g, b);
    let points = picture.points(polygon);
    let stroke = picture.seam_stroke(polygon);
    if stroke != SeamStroke::None {
        content.set_stroke_rgb(r, g, b);
    }
    trace(content, points, &[(0, points.len())]);
    if stroke == SeamStroke::Whole {
        content.fill_nonzero_and_stroke();
    } else {
        content.fill_nonzero();
    }
    if stroke == SeamStroke::SeamEdges {
        trace(
            content,
            points,
            &picture.edge_runs(polygon, EdgeFlags::is_seam),
        );
        content.stroke();
    }
    if let Some(style) = picture.edges() {
        let runs = picture.edge_runs(polygon, EdgeFlags::is_outline);
        if !runs.is_empty() {
            let [r, g, b] = rgb(style.colour);
            content
                .save_state()
                .set_stroke_rgb(r, g, b)
                .set_line_width(style.width as f32)
                .set_line_cap(LineCapStyle::ProjectingSquareCap)
                .set_line_join(LineJoinStyle::MiterJoin);
            trace(content, points, &runs);
            content.stroke().restore_state();
        }
    }
}

/// Runs of edges `(first corner, edge count)` as subpaths, closed where a run is every
/// edge.
fn trace(content: &mut Content, points: &[Point], runs: &[(usize, usize)]) {
    let n = points.len();
    let at = |i: usize| {
        let (x, y) = points[i % n];
        (x as f32 / 100.0, y as f32 / 100.0)
    };
    for &(first, count) in runs {
        let (x, y) = at(first);
        content.move_to(x, y);
        let lines = if count == n { count - 1 } else { count };
        for i in 1..=lines {
            let (x, y) = at(first + i);
            content.line_to(x, y);
        }
        if count == n {
            content.close_path();
        }
    }
}

fn rgb(colour: [u8; 3]) -> [f32; 3] {
    colour.map(|c| f32::from(c) / 255.0)
}
