//! SVG: one `<path>` per fragment in document order, styles shared in one `<style>`.
//!
//! Each path carries only its colour (`color`, which the style sheet makes both its fill
//! and its stroke) and its path data in relative coordinates, so the file stays near 60
//! bytes a triangle. Classes: `n` fills without the seam stroke, `s` strokes seam edges
//! only, `e` draws a face's outline (`--edges`).

use std::fmt::Write;

use super::number::{hex_colour, push_pair};
use super::{SeamStroke, VectorPicture, VectorPolygon};
use crate::raster::EdgeFlags;
use crate::vector::SEAM_STROKE;

/// The picture as an SVG document: `viewBox="0 0 W H"`, y down, the PNG's pixel
/// coordinates.
#[must_use]
pub fn write_svg(picture: &VectorPicture) -> String {
    let (w, h) = picture.size();
    let mut out = String::with_capacity(256 + picture.polygons().len() * 64);
    let crisp = if picture.anti_alias() {
        ""
    } else {
        r#" shape-rendering="crispEdges""#
    };
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"{crisp}>"#
    );
    out.push_str(&style_sheet(picture));
    let _ = writeln!(
        out,
        r#"<rect width="{w}" height="{h}" fill="{}"/>"#,
        hex_colour(picture.background())
    );
    for polygon in picture.polygons() {
        push_polygon(&mut out, picture, polygon);
    }
    out.push_str("</svg>\n");
    out
}

/// The shared styles: fills in `currentColor`, stroked against seams where the picture is
/// anti-aliased.
fn style_sheet(picture: &VectorPicture) -> String {
    let mut css = String::from("<style>path{fill:currentColor");
    if picture.anti_alias() {
        let _ = write!(
            css,
            ";stroke:currentColor;stroke-width:{SEAM_STROKE};stroke-linejoin:bevel"
        );
    }
    css.push_str("}.n{stroke:none}.s{fill:none}");
    if let Some(edges) = picture.edges() {
        let _ = write!(
            css,
            ".e{{fill:none;stroke:{};stroke-width:{};stroke-linecap:square;stroke-linejoin:miter}}",
            hex_colour(edges.colour),
            edges.width
        );
    }
    css.push_str("</style>\n");
    css
}

fn push_polygon(out: &mut String, picture: &VectorPicture, polygon: &VectorPolygon) {
    let stroke = picture.seam_stroke(polygon);
    let colour = hex_colour(polygon.colour);
    let class = match stroke {
        SeamStroke::Whole => "",
        SeamStroke::None | SeamStroke::SeamEdges if !picture.anti_alias() => "",
        SeamStroke::None | SeamStroke::SeamEdges => r#" class="n""#,
    };
    let _ = write!(out, r#"<path{class} color="{colour}""#);
    if polygon.alpha != 255 {
        out.push_str(r#" fill-opacity=""#);
        push_opacity(out, polygon.alpha);
        out.push('"');
    }
    out.push_str(r#" d=""#);
    push_runs(out, picture, polygon, &[(0, picture.points(polygon).len())]);
    out.push_str("\"/>\n");
    if stroke == SeamStroke::SeamEdges {
        let runs = picture.edge_runs(polygon, EdgeFlags::is_seam);
        let _ = write!(out, r#"<path class="s" color="{colour}" d=""#);
        push_runs(out, picture, polygon, &runs);
        out.push_str("\"/>\n");
    }
    if picture.edges().is_some() {
        let runs = picture.edge_runs(polygon, EdgeFlags::is_outline);
        if !runs.is_empty() {
            out.push_str(r#"<path class="e" d=""#);
            push_runs(out, picture, polygon, &runs);
            out.push_str("\"/>\n");
        }
    }
}

/// Path data for runs of edges `(first corner, edge count)`: each an absolute move and
/// relative lines, closed (`z`) where a run is every edge.
fn push_runs(
    out: &mut String,
    picture: &VectorPicture,
    polygon: &VectorPolygon,
    runs: &[(usize, usize)],
) {
    let points = picture.points(polygon);
    let n = points.len();
    for &(first, count) in runs {
        let closed = count == n;
        let at = |i: usize| {
            let (x, y) = points[(first + i) % n];
            (i64::from(x), i64::from(y))
        };
        out.push('M');
        push_pair(out, at(0), false);
        out.push('l');
        // A closed run's last edge is the `z`.
        let lines = if closed { count - 1 } else { count };
        for i in 1..=lines {
            let (p, q) = (at(i - 1), at(i));
            push_pair(out, (q.0 - p.0, q.1 - p.1), i > 1);
        }
        if closed {
            out.push('z');
        }
    }
}

/// An opacity `alpha / 255` with at most three decimals and no leading zero (enough to
/// give back the byte).
fn push_opacity(out: &mut String, alpha: u8) {
    let text = format!("{:.3}", f64::from(alpha) / 255.0);
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text.strip_prefix('0') {
        Some("") | None => out.push_str(text),
        Some(short) => out.push_str(short),
    }
}
