//! Vector pictures: the painter's order written as a document, SVG or PDF.
//!
//! A [`VectorSink`] is one more frame sink: it takes the projected fragments back to front
//! and keeps each as a filled polygon in document order, so that any viewer that paints
//! a document in order (every SVG and PDF viewer) removes the hidden surfaces exactly as
//! the painter does. Translucent fragments keep their opacity (`fill-opacity`, a PDF
//! `/ca`). Coordinates are the PNG's pixel coordinates (y down), rounded to 1/100 pixel.
//!
//! Not written, since no reader can ever see them: fragments wholly outside the image,
//! fragments facing away when culling is on (the order source leaves them out), and
//! fragments of zero area once rounded.
//!
//! # Seams
//!
//! Anti-aliasing renderers fill each path on its own, so where two fragments of one
//! surface abut, each covers part of the edge's pixels and the background leaks through
//! between them (coverage conflation): a hairline seam along every shared edge. Here each
//! opaque fragment is also stroked in its own colour, a [`SEAM_STROKE`]-pixel line centred
//! on its seam edges, which reaches half that width under its neighbour. Of any two
//! fragments that abut, the later one in document order is exact on top of the earlier
//! one's stroke, so the edge shows no background and stays where it is to within half the
//! stroke width.
//!
//! A seam is an edge with the same surface on both sides facing the same way: an edge a
//! split or a triangulation made, or a mesh edge whose neighbour faces the eye as this
//! face does ([`EdgeFlags::SEAM`]). Contours (silhouette edges, a mesh's boundary, the
//! near plane's cut) are never stroked, so silhouettes do not grow. A fragment whose
//! edges are all seams is stroked whole; one with a contour edge is filled unstroked and
//! its seam edges stroked as a separate line. What this costs: the stroke's bevelled ends
//! can reach half the stroke width past a silhouette where a seam meets it. Translucent
//! fragments are not stroked (a stroke would double their opacity along it); their seams
//! are the renderer's. Without anti-aliasing (`crispEdges`) renderers sample pixel
//! centres and no stroke is needed.

mod number;
mod pdf;
mod svg;

pub use pdf::write_pdf;
pub use svg::write_svg;

use crate::geom::FaceId;
use crate::raster::{EdgeFlags, EdgeStyle, FrameSink, PaintOptions, ProjectedFrame};

/// The width of the stroke that hides seams, in pixels: wide enough that each fragment's
/// stroke covers every pixel its seam edges pass through.
pub const SEAM_STROKE: f64 = 1.0;

/// A point in hundredths of a pixel.
pub type Point = (i32, i32);

/// One fragment of the picture.
#[derive(Clone, Debug, PartialEq)]
pub struct VectorPolygon {
    /// The face it came from.
    pub face: FaceId,
    /// Its fill colour, 8-bit sRGB.
    pub colour: [u8; 3],
    /// Its opacity, 255 opaque.
    pub alpha: u8,
    start: u32,
    end: u32,
}

/// What the picture shows, in document order (back to front).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VectorPicture {
    width: u32,
    height: u32,
    background: [u8; 3],
    anti_alias: bool,
    edges: Option<EdgeStyle>,
    polygons: Vec<VectorPolygon>,
    points: Vec<Point>,
    flags: Vec<EdgeFlags>,
}

/// How a fragment's seams are hidden.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeamStroke {
    /// Not at all: translucent, no anti-aliasing, or no seam edge.
    None,
    /// The whole outline: every edge is a seam.
    Whole,
    /// Only the seam edges, as a line apart from the fill.
    SeamEdges,
}

impl VectorPicture {
    /// The picture's size in pixels (the SVG's viewBox, the PDF page in points).
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The background colour.
    #[must_use]
    pub fn background(&self) -> [u8; 3] {
        self.background
    }

    /// Whether a reader should anti-alias (else `crispEdges`).
    #[must_use]
    pub fn anti_alias(&self) -> bool {
        self.anti_alias
    }

    /// How outlines are drawn, if they are.
    #[must_use]
    pub fn edges(&self) -> Option<EdgeStyle> {
        self.edges
    }

    /// The fragments, back to front.
    #[must_use]
    pub fn polygons(&self) -> &[VectorPolygon] {
        &self.polygons
    }

    /// A fragment's corners in hundredths of a pixel.
    #[must_use]
    pub fn points(&self, polygon: &VectorPolygon) -> &[Point] {
        &self.points[polygon.start as usize..polygon.end as usize]
    }

    /// What each edge of a fragment is (entry `i` for the edge from corner `i`).
    #[must_use]
    pub fn edge_flags(&self, polygon: &VectorPolygon) -> &[EdgeFlags] {
        &self.flags[polygon.start as usize..polygon.end as usize]
    }

    /// How the fragment's seams are hidden.
    #[must_use]
    pub fn seam_stroke(&self, polygon: &VectorPolygon) -> SeamStroke {
        if !self.anti_alias || polygon.alpha != 255 {
            return SeamStroke::None;
        }
        let flags = self.edge_flags(polygon);
        if flags.iter().all(|f| f.is_seam()) {
            SeamStroke::Whole
        } else if flags.iter().any(|f| f.is_seam()) {
            SeamStroke::SeamEdges
        } else {
            SeamStroke::None
        }
    }

    /// Runs of consecutive edges of a fragment that pass `keep`, as corner indices
    /// `(first, count of edges)`; a run of every edge is `(0, n)`, a closed loop.
    #[must_use]
    pub fn edge_runs(
        &self,
        polygon: &VectorPolygon,
        keep: impl Fn(EdgeFlags) -> bool,
    ) -> Vec<(usize, usize)> {
        let flags = self.edge_flags(polygon);
        let n = flags.len();
        if flags.iter().all(|&f| keep(f)) {
            return vec![(0, n)];
        }
        // Start just after an edge that is not kept, so no run wraps past the start.
        let Some(gap) = flags.iter().position(|&f| !keep(f)) else {
            return Vec::new();
        };
        let mut runs = Vec::new();
        let mut run: Option<(usize, usize)> = None;
        for step in 1..=n {
            let i = (gap + step) % n;
            if keep(flags[i]) {
                run = Some(run.map_or((i, 1), |(first, count)| (first, count + 1)));
            } else if let Some(done) = run.take() {
                runs.push(done);
            }
        }
        runs.extend(run);
        runs
    }

    fn push(&mut self, frame: &ProjectedFrame) {
        let limit = (self.width as i64 * 100, self.height as i64 * 100);
        // Wholly transparent fragments show nothing.
        for polygon in frame.polygons().iter().filter(|p| p.alpha > 0) {
            let start = self.points.len();
            let vertices = frame.vertices(polygon);
            let flags = frame.edge_flags(polygon);
            for (v, &f) in vertices.iter().zip(flags) {
                let p = (round_hundredths(v.x), round_hundredths(v.y));
                // A corner rounded onto the previous one adds no edge: the previous corner
                // starts this corner's edge instead.
                if self.points.len() > start && self.points.last() == Some(&p) {
                    if let Some(last) = self.flags.last_mut() {
                        *last = f;
                    }
                    continue;
                }
                self.points.push(p);
                self.flags.push(f);
            }
            while self.points.len() > start + 1 && self.points.last() == self.points.get(start) {
                self.points.pop();
                self.flags.pop();
            }
            let corners = &self.points[start..];
            if corners.len() < 3 || twice_area(corners) == 0 || !overlaps(corners, limit) {
                self.points.truncate(start);
                self.flags.truncate(start);
                continue;
            }
            self.polygons.push(VectorPolygon {
                face: polygon.face,
                colour: polygon.colour,
                alpha: polygon.alpha,
                start: start as u32,
                end: self.points.len() as u32,
            });
        }
    }
}

/// A pixel coordinate in whole hundredths; clamped far outside any image (the guard band
/// keeps real ones within a few image sizes).
fn round_hundredths(v: f64) -> i32 {
    (v * 100.0).round().clamp(-1e9, 1e9) as i32
}

/// Twice the signed area of a ring of points (exact in `i64`).
fn twice_area(points: &[Point]) -> i64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            i64::from(a.0) * i64::from(b.1) - i64::from(b.0) * i64::from(a.1)
        })
        .sum()
}

/// Whether the ring's bounding box meets the image `(0, 0)..limit`, with a pixel's margin
/// for strokes.
fn overlaps(points: &[Point], (w, h): (i64, i64)) -> bool {
    let (mut lo, mut hi) = ((i64::MAX, i64::MAX), (i64::MIN, i64::MIN));
    for &(x, y) in points {
        let (x, y) = (i64::from(x), i64::from(y));
        lo = (lo.0.min(x), lo.1.min(y));
        hi = (hi.0.max(x), hi.1.max(y));
    }
    let margin = 100;
    hi.0 >= -margin && hi.1 >= -margin && lo.0 <= w + margin && lo.1 <= h + margin
}

/// A frame sink that keeps the picture as vectors; [`write_svg`] and [`write_pdf`] write
/// it out.
#[derive(Clone, Debug, Default)]
pub struct VectorSink {
    picture: VectorPicture,
}

impl VectorSink {
    /// An empty sink.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The picture drawn last.
    #[must_use]
    pub fn picture(&self) -> &VectorPicture {
        &self.picture
    }
}

impl FrameSink for VectorSink {
    fn begin(&mut self, (width, height): (u32, u32), options: &PaintOptions) {
        self.picture = VectorPicture {
            width,
            height,
            background: options.background,
            anti_alias: options.anti_alias,
            edges: options.edges,
            ..VectorPicture::default()
        };
    }

    fn draw(&mut self, frame: &ProjectedFrame) {
        self.picture.push(frame);
    }

    fn end(&mut self) {}

    fn wants_edge_flags(&self) -> bool {
        true
    }
}

/// The vector formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VectorFormat {
    /// Scalable Vector Graphics.
    Svg,
    /// A one-page PDF.
    Pdf,
}

/// The picture in a format, as the bytes of a file.
#[must_use]
pub fn encode(picture: &VectorPicture, format: VectorFormat) -> Vec<u8> {
    match format {
        VectorFormat::Svg => write_svg(picture).into_bytes(),
        VectorFormat::Pdf => write_pdf(picture),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::ScreenVertex;

    fn vertex(x: f64, y: f64) -> ScreenVertex {
        ScreenVertex {
            x,
            y,
            z: 0.0,
            inv_w: 1.0,
        }
    }

    fn picture_of(polygons: &[&[(f64, f64)]], flags: EdgeFlags) -> VectorPicture {
        let mut frame = ProjectedFrame::new();
        for points in polygons {
            let vs: Vec<ScreenVertex> = points.iter().map(|&(x, y)| vertex(x, y)).collect();
            frame.push_flagged(&vs, &vec![flags; vs.len()], FaceId(0), [10, 20, 30], 255);
        }
        let mut sink = VectorSink::new();
        sink.begin((100, 50), &PaintOptions::default());
        sink.draw(&frame);
        sink.end();
        sink.picture().clone()
    }

    #[test]
    fn invisible_fragments_are_not_kept() {
        let picture = picture_of(
            &[
                &[(1.0, 1.0), (9.0, 1.0), (9.0, 9.0)],
                // Outside the image.
                &[(200.0, 1.0), (290.0, 1.0), (290.0, 9.0)],
                // Zero area once rounded to hundredths.
                &[(1.0, 1.0), (9.0, 1.0), (5.0, 1.001)],
            ],
            EdgeFlags::SEAM,
        );
        assert_eq!(picture.polygons().len(), 1);
        let kept = &picture.polygons()[0];
        assert_eq!(picture.points(kept), [(100, 100), (900, 100), (900, 900)]);
        assert_eq!(picture.seam_stroke(kept), SeamStroke::Whole);
    }

    #[test]
    fn corners_that_round_together_become_one() {
        let picture = picture_of(
            &[&[(1.0, 1.0), (1.001, 1.001), (9.0, 1.0), (9.0, 9.0)]],
            EdgeFlags::NONE,
        );
        let kept = &picture.polygons()[0];
        assert_eq!(picture.points(kept).len(), 3);
        assert_eq!(picture.seam_stroke(kept), SeamStroke::None);
    }

    #[test]
    fn edge_runs_join_consecutive_edges_and_never_wrap_a_gap() {
        let mut frame = ProjectedFrame::new();
        let vs: Vec<ScreenVertex> = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
            .iter()
            .map(|&(x, y)| vertex(x, y))
            .collect();
        let (o, n) = (EdgeFlags::OUTLINE, EdgeFlags::NONE);
        frame.push_flagged(&vs, &[o, n, o, o], FaceId(0), [0; 3], 255);
        let mut sink = VectorSink::new();
        sink.begin((20, 20), &PaintOptions::default());
        sink.draw(&frame);
        let picture = sink.picture();
        let p = &picture.polygons()[0];
        // Edges 2, 3 and 0 in a row (wrapping past corner 0), edge 1 left out.
        assert_eq!(picture.edge_runs(p, EdgeFlags::is_outline), [(2, 3)]);
        assert_eq!(picture.edge_runs(p, |_| true), [(0, 4)]);
        assert!(picture.edge_runs(p, |_| false).is_empty());
    }
}
