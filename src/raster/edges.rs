//! Polygon edges: which are a face's own outline (drawn by `--edges`) and which lie inside
//! the picture of one surface (seams a vector picture must hide), and the outlines drawn as
//! thin quads for the raster sinks.
//!
//! Hidden lines need no test of their own: each fragment's outline is drawn right after the
//! fragment, so whatever is nearer, drawn later, covers both.

use glam::DVec2;

use super::edge_flags::EdgeFlags;
use super::project::{ProjectedFrame, ProjectedPolygon, ScreenVertex};
use crate::geom::{PolygonRef, Viewpoint};
use crate::scene::Scene;

/// How outlines are drawn: `--edges`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeStyle {
    /// The line colour, 8-bit sRGB.
    pub colour: [u8; 3],
    /// The line width in pixels.
    pub width: f64,
}

impl EdgeStyle {
    /// Black lines one pixel wide.
    pub const DEFAULT: EdgeStyle = EdgeStyle {
        colour: [0, 0, 0],
        width: 1.0,
    };
}

impl Default for EdgeStyle {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Classifies each edge of `polygon` (a fragment of one of `scene`'s faces) into `out`
/// (cleared first), one entry per vertex for the edge it starts.
pub fn classify_edges<'p>(
    polygon: impl Into<PolygonRef<'p>>,
    scene: &Scene,
    viewpoint: &Viewpoint,
    out: &mut Vec<EdgeFlags>,
) {
    out.clear();
    let polygon = polygon.into();
    let outlines = scene.outlines();
    let tolerance = scene.tolerance();
    let facing = viewpoint.side(polygon.plane()) >= 0.0;
    let ahead = polygon.vertices().cycle().skip(1);
    out.extend(polygon.vertices().zip(ahead).map(|(a, b)| {
        match outlines.segment_under(polygon.face(), a, b, tolerance) {
            // Made by splitting or triangulating: the same face lies on the other side.
            None => EdgeFlags::SEAM,
            Some(segment) => match segment.neighbour {
                Some(plane) if (viewpoint.side(&plane) >= 0.0) == facing => {
                    EdgeFlags::OUTLINE.union(EdgeFlags::SEAM)
                }
                _ => EdgeFlags::OUTLINE,
            },
        }
    }));
}

/// Appends to `out` the polygons of `frame`, each followed by its outline edges drawn as
/// quads `style.width` wide, squarely capped (half the width past each end, so that the
/// quads of one outline close its corners).
pub fn with_outline_quads(frame: &ProjectedFrame, style: &EdgeStyle, out: &mut ProjectedFrame) {
    out.clear();
    for polygon in frame.polygons() {
        let vertices = frame.vertices(polygon);
        out.push_flagged(
            vertices,
            frame.edge_flags(polygon),
            polygon.face,
            polygon.colour,
            polygon.alpha,
        );
        push_outline_quads(frame, polygon, style, out);
    }
}

fn push_outline_quads(
    frame: &ProjectedFrame,
    polygon: &ProjectedPolygon,
    style: &EdgeStyle,
    out: &mut ProjectedFrame,
) {
    let vertices = frame.vertices(polygon);
    let flags = frame.edge_flags(polygon);
    let n = vertices.len();
    let half = 0.5 * style.width;
    for i in (0..n).filter(|&i| flags[i].is_outline()) {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        let (pa, pb) = (DVec2::new(a.x, a.y), DVec2::new(b.x, b.y));
        let Some(along) = (pb - pa).try_normalize() else {
            continue;
        };
        let (along, across) = (along * half, along.perp() * half);
        let at = |v: ScreenVertex, p: DVec2| ScreenVertex {
            x: p.x,
            y: p.y,
            ..v
        };
        let quad = [
            at(a, pa - along - across),
            at(b, pb + along - across),
            at(b, pb + along + across),
            at(a, pa - along + across),
        ];
        out.push(&quad, polygon.face, style.colour, 255);
    }
}
