//! Convex planar polygons, their classification against a plane, and splitting.

use glam::{DQuat, DVec3};

use super::plane::{PointSide, newell_normal, side_of_distance};
use super::{Plane, Tolerance};

/// The id of an input face: the index of its `f` statement in the OBJ file (from 0, in
/// file order across all objects and groups), or the polygon's index in a built-in scene.
/// Every fragment made from a face by triangulation or splitting keeps its id.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FaceId(pub u32);

/// An index into a scene's material list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct MaterialId(pub u32);

/// Whether a coplanar polygon faces the same way as the plane it lies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Facing {
    /// Its normal points to the plane's front.
    Same,
    /// Its normal points to the plane's back.
    Opposite,
}

/// Where a polygon lies relative to a plane, decided with a [`Tolerance`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Classification {
    /// No vertex behind the plane, at least one in front.
    Front,
    /// No vertex in front of the plane, at least one behind.
    Back,
    /// Every vertex within tolerance of the plane.
    Coplanar(Facing),
    /// Vertices strictly on both sides: splitting is needed.
    Spanning,
}

/// The result of splitting a polygon by a plane.
#[derive(Clone, Debug, PartialEq)]
pub enum Split {
    /// The polygon lies in front; it was not cut.
    Front,
    /// The polygon lies behind; it was not cut.
    Back,
    /// The polygon lies in the plane; it was not cut.
    Coplanar(Facing),
    /// The polygon was cut into a piece on each side. Vertices within tolerance of the
    /// plane belong to both pieces; new vertices lie on the plane.
    Spanning {
        /// The piece in front of the plane.
        front: Polygon,
        /// The piece behind the plane.
        back: Polygon,
    },
}

/// Why a list of points is not a valid [`Polygon`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three distinct points, or a coordinate that is not finite.
    #[error("fewer than three distinct finite points")]
    TooFewPoints,
    /// The points are (within tolerance) on one line: the polygon has no area.
    #[error("zero area")]
    ZeroArea,
    /// Some vertex is farther than the tolerance from the polygon's Newell plane.
    #[error("not planar within tolerance")]
    NotPlanar,
    /// The polygon turns the wrong way at some vertex, or winds more than once.
    #[error("not convex")]
    NotConvex,
}

/// A convex planar polygon: at least three vertices, its plane, its face id and material.
///
/// The plane comes from the vertices by Newell's method; the vertices wind
/// counter-clockwise around the plane's normal. Fragments cut from a polygon keep its
/// plane exactly, so every fragment of a face classifies the same way against any plane
/// the face itself lies in.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<DVec3>,
    plane: Plane,
    face: FaceId,
    material: MaterialId,
}

impl Polygon {
    /// A polygon from its vertices in order, checked to be a non-degenerate convex planar
    /// polygon within `tolerance`. Consecutive vertices closer than the tolerance are merged.
    pub fn new(
        vertices: Vec<DVec3>,
        face: FaceId,
        material: MaterialId,
        tolerance: Tolerance,
    ) -> Result<Self, PolygonError> {
        let vertices = dedup_ring(vertices, tolerance.get());
        let plane = checked_plane(&vertices, tolerance)?;
        if vertices
            .iter()
            .any(|&v| plane.signed_distance(v).abs() > tolerance.get())
        {
            return Err(PolygonError::NotPlanar);
        }
        if !is_convex(&vertices, plane.normal(), tolerance) {
            return Err(PolygonError::NotConvex);
        }
        Ok(Self {
            vertices,
            plane,
            face,
            material,
        })
    }

    /// A piece of `parent` with the given vertices, keeping the parent's plane, face and
    /// material. The caller guarantees the vertices are a convex part of the parent.
    fn piece_of(parent: &Polygon, vertices: Vec<DVec3>) -> Self {
        Self {
            vertices,
            plane: parent.plane,
            face: parent.face,
            material: parent.material,
        }
    }

    /// A polygon from parts known to fit together: the vertices of a convex part of a
    /// polygon with this plane, face and material (a copy of a tree's fragment).
    pub(crate) fn with_parts(
        vertices: Vec<DVec3>,
        plane: Plane,
        face: FaceId,
        material: MaterialId,
    ) -> Self {
        Self {
            vertices,
            plane,
            face,
            material,
        }
    }

    /// Makes `self` the rigid move of `source` (rotated about the origin, then translated),
    /// reusing `self`'s vertex storage: a moving object's fragments are posed this way each
    /// frame without allocating.
    pub fn move_rigidly_from(&mut self, source: &Polygon, rotation: DQuat, translation: DVec3) {
        self.vertices.clear();
        self.vertices
            .extend(source.vertices.iter().map(|&v| rotation * v + translation));
        self.plane = source.plane.moved_rigidly(rotation, translation);
        self.face = source.face;
        self.material = source.material;
    }

    /// The vertices, counter-clockwise around the plane's normal.
    #[must_use]
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices
    }

    /// The polygon's plane.
    #[must_use]
    pub fn plane(&self) -> &Plane {
        &self.plane
    }

    /// The id of the input face this polygon came from.
    #[must_use]
    pub fn face(&self) -> FaceId {
        self.face
    }

    /// The polygon's material.
    #[must_use]
    pub fn material(&self) -> MaterialId {
        self.material
    }

    /// The polygon's area.
    #[must_use]
    pub fn area(&self) -> f64 {
        polygon_area(&self.vertices)
    }

    /// The average of the vertices.
    #[must_use]
    pub fn centroid(&self) -> DVec3 {
        self.vertices.iter().copied().sum::<DVec3>() / self.vertices.len() as f64
    }

    /// A sphere holding every vertex: centre and radius.
    #[must_use]
    pub fn bounding_sphere(&self) -> (DVec3, f64) {
        let center = self.centroid();
        let radius = self
            .vertices
            .iter()
            .map(|v| v.distance_squared(center))
            .fold(0.0, f64::max)
            .sqrt();
        (center, radius)
    }

    /// Where the polygon lies relative to `plane`.
    #[must_use]
    pub fn classify(&self, plane: &Plane, tolerance: Tolerance) -> Classification {
        match sides_of(&self.vertices, plane, tolerance) {
            PointSides::Both => Classification::Spanning,
            PointSides::Front => Classification::Front,
            PointSides::Back => Classification::Back,
            PointSides::On => Classification::Coplanar(self.facing(plane)),
        }
    }

    /// Which way the polygon faces relative to `plane`.
    #[must_use]
    pub fn facing(&self, plane: &Plane) -> Facing {
        if self.plane.normal().dot(plane.normal()) >= 0.0 {
            Facing::Same
        } else {
            Facing::Opposite
        }
    }

    /// Splits the polygon by `plane`.
    ///
    /// A polygon that is not [`Spanning`](Classification::Spanning) comes back uncut as
    /// its classification. A spanning one is cut into two convex pieces that partition it
    /// exactly (their areas add up to its area): an edge from a vertex strictly in front to
    /// one strictly behind gets a new vertex where the interpolated signed distance is zero,
    /// and a vertex within tolerance where the polygon passes from one side to the other is
    /// shared by both pieces instead (of several in a row, the one nearest the plane). Each
    /// piece keeps a vertex farther than the tolerance from the plane and two distinct
    /// points on it, so neither is a zero-area sliver.
    pub fn split(&self, plane: &Plane, tolerance: Tolerance) -> Split {
        let mut pieces = RingPieces::default();
        match split_ring(&self.vertices, plane, tolerance, &mut pieces) {
            RingSplit::Front => Split::Front,
            RingSplit::Back => Split::Back,
            RingSplit::On => Split::Coplanar(self.facing(plane)),
            RingSplit::Spanning => Split::Spanning {
                front: Polygon::piece_of(self, pieces.front),
                back: Polygon::piece_of(self, pieces.back),
            },
        }
    }
}

/// Buffers for [`split_ring`]: the vertices' signed distances, and the two pieces. One
/// kept and reused makes a split allocate nothing.
#[derive(Debug, Default)]
pub(crate) struct RingPieces {
    distances: Vec<f64>,
    /// The piece in front, after a [`RingSplit::Spanning`] split.
    pub(crate) front: Vec<DVec3>,
    /// The piece behind, after a [`RingSplit::Spanning`] split.
    pub(crate) back: Vec<DVec3>,
}

/// Where [`split_ring`] put a ring: whole on one side or in the plane, or cut in two.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RingSplit {
    Front,
    Back,
    On,
    Spanning,
}

/// [`Polygon::split`] for a convex ring's vertices: the pieces of a spanning ring are left
/// in `pieces`.
pub(crate) fn split_ring(
    vertices: &[DVec3],
    plane: &Plane,
    tolerance: Tolerance,
    pieces: &mut RingPieces,
) -> RingSplit {
    match sides_of(vertices, plane, tolerance) {
        PointSides::Front => return RingSplit::Front,
        PointSides::Back => return RingSplit::Back,
        PointSides::On => return RingSplit::On,
        PointSides::Both => {}
    }
    let RingPieces {
        distances,
        front,
        back,
    } = pieces;
    distances.clear();
    distances.extend(vertices.iter().map(|&v| plane.signed_distance(v)));
    if !partition_ring(vertices, distances, tolerance, front, back) {
        share_on_vertices(vertices, distances, tolerance, front, back);
    }
    dedup_ring_in_place(front, 0.0);
    dedup_ring_in_place(back, 0.0);
    // Defensive: with a vertex strictly on each side both pieces have three distinct
    // points; should rounding ever collapse one, keep the polygon whole on the other side.
    match (front.len() >= 3, back.len() >= 3) {
        (true, true) => RingSplit::Spanning,
        (true, false) => RingSplit::Front,
        _ => RingSplit::Back,
    }
}

/// Cuts a convex ring with vertices on both sides of a plane (beyond the tolerance) into
/// the ring in front and the ring behind, given each vertex's signed distance.
///
/// Along a convex ring the signed distance to a plane rises and falls once, so the
/// vertices beyond the tolerance form one front arc and one back arc, separated by two
/// gaps. A gap is either an edge crossing the plane, which gets a new vertex where the
/// interpolated distance is zero, or a run of vertices within tolerance of the plane: the
/// one nearest the plane becomes the cut and is shared by both pieces, those before it
/// stay with the arc before, those after with the arc after. The pieces therefore meet
/// along one chord and partition the ring exactly: no overlap, no gap, and no sliver.
///
/// `None` if the vertices beyond the tolerance do not form exactly two arcs (a ring that is
/// convex only within tolerance can, in principle, wobble).
fn partition_ring(
    vertices: &[DVec3],
    distances: &[f64],
    tolerance: Tolerance,
    front: &mut Vec<DVec3>,
    back: &mut Vec<DVec3>,
) -> bool {
    let n = vertices.len();
    let side = |i: usize| side_of_distance(distances[i % n], tolerance);
    front.clear();
    back.clear();
    // Start at the first vertex of the front arc.
    let Some(start) =
        (0..n).find(|&i| side(i) == PointSide::Front && side(i + n - 1) != PointSide::Front)
    else {
        return false;
    };
    front.reserve(n + 2);
    back.reserve(n + 2);
    let mut i = start;
    // The front arc, then the first gap, the back arc and the second gap; each gap's cut
    // point closes one piece and opens the other.
    let mut current = (front, back);
    for arc in [PointSide::Front, PointSide::Back] {
        while side(i) == arc {
            current.0.push(vertices[i % n]);
            i += 1;
        }
        let gap_start = i;
        while side(i) == PointSide::On {
            i += 1;
        }
        if gap_start == i {
            // An edge from the last vertex of the arc straight across the plane.
            let (a, b) = ((i + n - 1) % n, i % n);
            let t = distances[a] / (distances[a] - distances[b]);
            let p = vertices[a] + (vertices[b] - vertices[a]) * t;
            current.0.push(p);
            current.1.push(p);
        } else {
            // The gap's vertices, the first nearest the plane becoming the cut.
            let gap = gap_start..i;
            let cut = gap
                .clone()
                .min_by(|&x, &y| distances[x % n].abs().total_cmp(&distances[y % n].abs()))
                .unwrap_or(gap_start);
            current.0.extend((gap_start..=cut).map(|k| vertices[k % n]));
            current.1.extend((cut..i).map(|k| vertices[k % n]));
        }
        current = (current.1, current.0);
    }
    // Exactly two arcs: the walk came round to where it started.
    i == start + n
}

/// The simpler split (as csg.js does it): every vertex within tolerance goes to both
/// pieces. Pieces may then overlap by a sliver thinner than the tolerance; used only for
/// rings whose far vertices do not form two arcs.
fn share_on_vertices(
    vertices: &[DVec3],
    distances: &[f64],
    tolerance: Tolerance,
    front: &mut Vec<DVec3>,
    back: &mut Vec<DVec3>,
) {
    let n = vertices.len();
    let sides: Vec<PointSide> = distances
        .iter()
        .map(|&d| side_of_distance(d, tolerance))
        .collect();
    front.clear();
    back.clear();
    front.reserve(n + 1);
    back.reserve(n + 1);
    for i in 0..n {
        let j = (i + 1) % n;
        let (a, side_a, dist_a) = (vertices[i], sides[i], distances[i]);
        match side_a {
            PointSide::Front => front.push(a),
            PointSide::Back => back.push(a),
            PointSide::On => {
                front.push(a);
                back.push(a);
            }
        }
        let crosses = matches!(
            (side_a, sides[j]),
            (PointSide::Front, PointSide::Back) | (PointSide::Back, PointSide::Front)
        );
        if crosses {
            let b = vertices[j];
            let p = a + (b - a) * (dist_a / (dist_a - distances[j]));
            front.push(p);
            back.push(p);
        }
    }
}

/// Which sides of a plane a set of points reaches, decided with a [`Tolerance`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointSides {
    /// Some point strictly in front, none strictly behind.
    Front,
    /// Some point strictly behind, none strictly in front.
    Back,
    /// Every point within tolerance of the plane.
    On,
    /// Points strictly on both sides.
    Both,
}

/// Which sides of `plane` the points reach: the classification of a polygon with these
/// vertices, without the facing of a coplanar one.
#[must_use]
#[inline]
pub fn sides_of(points: &[DVec3], plane: &Plane, tolerance: Tolerance) -> PointSides {
    sides_of_points(points.iter().copied(), plane, tolerance)
}

/// [`sides_of`] for points from an iterator (a pooled polygon's vertices).
#[inline]
pub(crate) fn sides_of_points(
    points: impl Iterator<Item = DVec3>,
    plane: &Plane,
    tolerance: Tolerance,
) -> PointSides {
    // Without branches or an early exit: this is the build's innermost test, and whether
    // a vertex is in front is too random for the branch predictor.
    let eps = tolerance.get();
    let (mut front, mut back) = (false, false);
    for v in points {
        let distance = plane.signed_distance(v);
        front |= distance > eps;
        back |= distance < -eps;
    }
    match (front, back) {
        (true, true) => PointSides::Both,
        (true, false) => PointSides::Front,
        (false, true) => PointSides::Back,
        (false, false) => PointSides::On,
    }
}

/// The area of a planar polygon (half the length of its Newell normal).
#[must_use]
pub fn polygon_area(points: &[DVec3]) -> f64 {
    newell_normal(points).map_or(0.0, |(n, _)| 0.5 * n.length())
}

/// The Newell plane of `points`, rejecting too few points and zero-area shapes.
///
/// "Zero area" means thinner than the tolerance: twice the area over the extent of the
/// points is the polygon's mean width, and a polygon whose width is within the tolerance of
/// zero would be classified as lying on its own edge line by every plane through it.
fn checked_plane(points: &[DVec3], tolerance: Tolerance) -> Result<Plane, PolygonError> {
    if points.len() < 3 || points.iter().any(|p| !p.is_finite()) {
        return Err(PolygonError::TooFewPoints);
    }
    let Some((normal, centroid)) = newell_normal(points) else {
        return Err(PolygonError::ZeroArea);
    };
    let extent = super::Aabb::from_points(points.iter().copied()).map_or(0.0, |b| b.diagonal());
    if normal.length() <= tolerance.get() * extent {
        return Err(PolygonError::ZeroArea);
    }
    Plane::from_point_normal(centroid, normal).ok_or(PolygonError::ZeroArea)
}

/// The Newell plane of a face if it is not degenerate, whether or not it is planar or convex.
pub(crate) fn face_plane(points: &[DVec3], tolerance: Tolerance) -> Result<Plane, PolygonError> {
    checked_plane(points, tolerance)
}

/// Removes consecutive vertices (including last-to-first) closer than `min_distance`.
/// With `min_distance == 0` only exact duplicates go.
pub(crate) fn dedup_ring(mut points: Vec<DVec3>, min_distance: f64) -> Vec<DVec3> {
    dedup_ring_in_place(&mut points, min_distance);
    points
}

/// [`dedup_ring`] on a ring in place.
fn dedup_ring_in_place(points: &mut Vec<DVec3>, min_distance: f64) {
    let limit = min_distance * min_distance;
    points.dedup_by(|b, a| a.distance_squared(*b) <= limit);
    while points.len() > 1 {
        let (first, last) = (points[0], points[points.len() - 1]);
        if first.distance_squared(last) <= limit {
            points.pop();
        } else {
            break;
        }
    }
}

/// Removes spikes: vertices where the ring runs out along a line and straight back
/// (`a, b, a`, or `a, b, m` with `m` on the segment `ab`), within `min_distance` of the
/// line. A spike encloses no area, so taking it out changes no pixel, but it would leave a
/// ring that reverses on itself, which no convex polygon or ear does. One pass with a
/// stack, so a ring of a million back-and-forth vertices costs a million steps.
pub(crate) fn remove_spikes(points: Vec<DVec3>, min_distance: f64) -> Vec<DVec3> {
    let is_spike = |a: DVec3, b: DVec3, c: DVec3| {
        let (incoming, outgoing) = (b - a, c - b);
        incoming.dot(outgoing) < 0.0
            && incoming.cross(outgoing).length() <= min_distance * incoming.length()
    };
    let same = |a: DVec3, b: DVec3| a.distance_squared(b) <= min_distance * min_distance;
    let mut kept: Vec<DVec3> = Vec::with_capacity(points.len());
    for p in points {
        while kept.len() >= 2 && is_spike(kept[kept.len() - 2], kept[kept.len() - 1], p) {
            kept.pop();
        }
        if kept.last().is_none_or(|&last| !same(last, p)) {
            kept.push(p);
        }
    }
    // The seam: spikes at the last or first vertex, which the walk saw only one side of.
    let mut start = 0;
    loop {
        let n = kept.len() - start;
        if n < 3 {
            break;
        }
        let (first, second) = (kept[start], kept[start + 1]);
        let (before_last, last) = (kept[kept.len() - 2], kept[kept.len() - 1]);
        // The last vertex goes if it repeats the first or is the tip of a spike.
        if same(last, first) || is_spike(before_last, last, first) {
            kept.pop();
        } else if is_spike(last, first, second) {
            start += 1;
        } else {
            break;
        }
    }
    kept.drain(..start);
    kept
}

/// Whether the ring turns left (around `normal`) at every vertex, up to the tolerance, and
/// winds exactly once: a pentagram turns left everywhere but winds twice.
pub(crate) fn is_convex(points: &[DVec3], normal: DVec3, tolerance: Tolerance) -> bool {
    let n = points.len();
    let mut turning = 0.0;
    for i in 0..n {
        let prev = points[(i + n - 1) % n];
        let here = points[i];
        let next = points[(i + 1) % n];
        let (incoming, outgoing) = (here - prev, next - here);
        let sine = incoming.cross(outgoing).dot(normal);
        // `sine / |incoming|` is how far `next` lies left of the incoming edge's line.
        let off_line = tolerance.get() * incoming.length();
        if sine < -off_line {
            return false;
        }
        // A ring that doubles back on itself (a spike `a, b, a`) has no turn to measure:
        // its signed-zero sine can make the winding sum come out right by accident.
        if sine <= off_line && incoming.dot(outgoing) < 0.0 {
            return false;
        }
        turning += sine.atan2(incoming.dot(outgoing));
    }
    (turning - std::f64::consts::TAU).abs() < 1e-6
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-9;

    fn eps() -> Tolerance {
        Tolerance::new(EPS).unwrap()
    }

    fn poly(points: &[[f64; 3]]) -> Polygon {
        let vertices = points.iter().map(|&p| DVec3::from(p)).collect();
        Polygon::new(vertices, FaceId(7), MaterialId(2), eps()).unwrap()
    }

    fn unit_square() -> Polygon {
        poly(&[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ])
    }

    fn x_plane(x: f64) -> Plane {
        Plane::new(DVec3::X, -x).unwrap()
    }

    fn pieces(split: Split) -> (Polygon, Polygon) {
        match split {
            Split::Spanning { front, back } => (front, back),
            other => panic!("expected a split, got {other:?}"),
        }
    }

    #[test]
    fn rejects_degenerate_input() {
        let t = eps();
        let collinear = vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0];
        assert_eq!(
            Polygon::new(collinear, FaceId(0), MaterialId(0), t),
            Err(PolygonError::ZeroArea)
        );
        let repeated = vec![DVec3::ZERO, DVec3::X, DVec3::X, DVec3::ZERO];
        assert_eq!(
            Polygon::new(repeated, FaceId(0), MaterialId(0), t),
            Err(PolygonError::TooFewPoints)
        );
        let nan = vec![DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 1.0, 0.0)];
        assert_eq!(
            Polygon::new(nan, FaceId(0), MaterialId(0), t),
            Err(PolygonError::TooFewPoints)
        );
    }

    #[test]
    fn rejects_non_planar_and_non_convex() {
        let made = |points: Vec<DVec3>| Polygon::new(points, FaceId(0), MaterialId(0), eps());
        let of = |points: &[[f64; 3]]| points.iter().map(|&p| DVec3::from(p)).collect();
        let bent = of(&[[0., 0., 0.], [1., 0., 0.], [1., 1., 0.1], [0., 1., 0.]]);
        assert_eq!(made(bent), Err(PolygonError::NotPlanar));
        let dart = of(&[[0., 0., 0.], [2., 1., 0.], [0., 2., 0.], [0.5, 1., 0.]]);
        assert_eq!(made(dart), Err(PolygonError::NotConvex));
        // A pentagram turns left at every vertex but winds twice.
        let star: Vec<DVec3> = (0..5)
            .map(|i| {
                let a = f64::from(i) * 2.0 * std::f64::consts::TAU / 5.0;
                DVec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        assert_eq!(made(star), Err(PolygonError::NotConvex));
        // Found by fuzzing: a triangle with a spike out to a corner and back. Its two
        // reversals cancel in the winding sum, so only the reversal check catches it.
        let (a, b, c) = (DVec3::X, DVec3::Y, DVec3::Z);
        assert_eq!(made(vec![a, b, a, c, b]), Err(PolygonError::NotConvex));
    }

    #[test]
    fn spikes_go_wherever_they_are_in_the_ring() {
        let (a, b, c) = (DVec3::X, DVec3::Y, DVec3::Z);
        let mid = (a + b) / 2.0;
        // In the middle, at the seam (either side of it), and out to a point on an edge.
        // Rings are equal up to where they start.
        let same_ring = |got: Vec<DVec3>, want: &[DVec3]| {
            got.len() == want.len()
                && (0..got.len()).any(|k| got.iter().cycle().skip(k).zip(want).all(|(g, w)| g == w))
        };
        assert!(same_ring(
            remove_spikes(vec![a, b, a, c, b], EPS),
            &[a, c, b]
        ));
        assert!(same_ring(
            remove_spikes(vec![b, a, c, b, a], EPS),
            &[a, c, b]
        ));
        assert!(same_ring(
            remove_spikes(vec![a, c, b, mid, b], EPS),
            &[a, c, b]
        ));
        // Going straight on is not a spike: collinear vertices stay.
        let straight = vec![a, mid, b, c];
        assert!(same_ring(remove_spikes(straight.clone(), EPS), &straight));
        // A ring that is nothing but back and forth has no area left at all.
        let zigzag: Vec<DVec3> = (0..1000).map(|i| if i % 2 == 0 { a } else { b }).collect();
        assert!(remove_spikes(zigzag, EPS).len() < 3);
    }

    #[test]
    fn collinear_vertices_are_still_convex() {
        let p = poly(&[
            [0.0, 0.0, 0.0],
            [0.5, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ]);
        assert_eq!(p.vertices().len(), 5);
        assert!((p.area() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn classifies_all_cases() {
        let sq = unit_square();
        let t = eps();
        assert_eq!(sq.classify(&x_plane(-1.0), t), Classification::Front);
        assert_eq!(sq.classify(&x_plane(2.0), t), Classification::Back);
        assert_eq!(sq.classify(&x_plane(0.5), t), Classification::Spanning);
        let z = Plane::new(DVec3::Z, 0.0).unwrap();
        assert_eq!(sq.classify(&z, t), Classification::Coplanar(Facing::Same));
        assert_eq!(
            sq.classify(&z.flipped(), t),
            Classification::Coplanar(Facing::Opposite)
        );
    }

    #[test]
    fn touching_at_a_vertex_or_an_edge_is_not_spanning() {
        let sq = unit_square();
        let t = eps();
        // The plane x = 0 contains the left edge: the square is in front, uncut.
        assert_eq!(sq.classify(&x_plane(0.0), t), Classification::Front);
        assert_eq!(sq.split(&x_plane(0.0), t), Split::Front);
        assert_eq!(sq.split(&x_plane(1.0), t), Split::Back);
        // A diagonal plane through the corner (1, 0) only touches it.
        let corner = Plane::from_point_normal(DVec3::X, DVec3::new(1.0, -1.0, 0.0)).unwrap();
        assert_eq!(sq.classify(&corner, t), Classification::Back);
    }

    #[test]
    fn tolerance_boundary_decides_on_the_plane() {
        let sq = unit_square();
        let wide = Tolerance::new(0.1).unwrap();
        // Vertices at x = 0 are 0.1 behind x = 0.1: exactly the tolerance, so "on".
        assert_eq!(sq.classify(&x_plane(0.1), wide), Classification::Front);
        assert_eq!(
            sq.classify(&x_plane(0.1 + 1e-9), wide),
            Classification::Spanning
        );
    }

    #[test]
    fn split_conserves_area_and_places_new_vertices_on_the_plane() {
        let sq = unit_square();
        let t = eps();
        let plane =
            Plane::from_point_normal(DVec3::new(0.3, 0.0, 0.0), DVec3::new(1.0, 0.4, 0.0)).unwrap();
        let (front, back) = pieces(sq.split(&plane, t));
        assert!((front.area() + back.area() - sq.area()).abs() < 1e-12);
        assert_eq!(front.classify(&plane, t), Classification::Front);
        assert_eq!(back.classify(&plane, t), Classification::Back);
        let on_plane: Vec<_> = front
            .vertices()
            .iter()
            .filter(|&&v| plane.signed_distance(v).abs() <= EPS)
            .collect();
        assert_eq!(on_plane.len(), 2);
        for v in on_plane {
            assert!(back.vertices().contains(v));
        }
        assert_eq!(front.face(), FaceId(7));
        assert_eq!(back.material(), MaterialId(2));
        assert_eq!(front.plane(), sq.plane());
    }

    #[test]
    fn split_through_a_vertex_shares_it() {
        let sq = unit_square();
        let t = eps();
        // The diagonal from (0,0) to (1,1) passes through two vertices: no new vertices.
        let diagonal = Plane::from_point_normal(DVec3::ZERO, DVec3::new(1.0, -1.0, 0.0)).unwrap();
        let (front, back) = pieces(sq.split(&diagonal, t));
        assert_eq!(front.vertices().len(), 3);
        assert_eq!(back.vertices().len(), 3);
        assert!((front.area() - 0.5).abs() < 1e-15);
        assert!((back.area() - 0.5).abs() < 1e-15);
        for corner in [DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0)] {
            assert!(front.vertices().contains(&corner));
            assert!(back.vertices().contains(&corner));
        }
    }

    #[test]
    fn vertex_within_tolerance_is_shared_not_cut() {
        let sq = unit_square();
        let wide = Tolerance::new(0.01).unwrap();
        // The line x + y/2 = 1.005 passes 0.0045 from the corner (1, 0), which is therefore
        // "on" the plane, and cuts the top edge at x = 0.505.
        let plane =
            Plane::from_point_normal(DVec3::new(1.005, 0.0, 0.0), DVec3::new(1.0, 0.5, 0.0))
                .unwrap();
        let (front, back) = pieces(sq.split(&plane, wide));
        assert!(front.vertices().contains(&DVec3::X));
        assert!(back.vertices().contains(&DVec3::X));
        assert!((front.area() + back.area() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_run_of_vertices_within_tolerance_shares_one_and_keeps_the_area() {
        // A pentagon crossing x = 1.005 through a short edge from (0.995, 0) to (1.01, 0.01)
        // that lies within the tolerance 0.02 of the plane: two vertices "on" the plane in
        // a row. Sharing both would overlap the pieces by a sliver; the split shares one
        // and the areas still add up exactly.
        let p = poly(&[
            [0.0, 0.0, 0.0],
            [0.995, 0.0, 0.0],
            [1.01, 0.01, 0.0],
            [2.0, 1.0, 0.0],
            [0.0, 2.0, 0.0],
        ]);
        let wide = Tolerance::new(0.02).unwrap();
        let (front, back) = pieces(p.split(&x_plane(1.005), wide));
        assert!((front.area() + back.area() - p.area()).abs() < 1e-12);
        let shared = front
            .vertices()
            .iter()
            .filter(|v| back.vertices().contains(v))
            .count();
        assert_eq!(shared, 2, "one chord: two shared points");
    }

    #[test]
    fn random_splits_conserve_area() {
        let mut rng = crate::rng::SplitMix64::new(11);
        for _ in 0..2000 {
            // A random convex polygon: points on a circle at sorted random angles.
            let k = 3 + rng.below(6);
            let mut angles: Vec<f64> = (0..k)
                .map(|_| rng.range(0.0, std::f64::consts::TAU))
                .collect();
            angles.sort_by(f64::total_cmp);
            let ring: Vec<DVec3> = angles
                .iter()
                .map(|a| DVec3::new(a.cos(), a.sin(), 0.0))
                .collect();
            let Ok(p) = Polygon::new(ring, FaceId(0), MaterialId(0), eps()) else {
                continue;
            };
            let normal = DVec3::new(rng.range(-1., 1.), rng.range(-1., 1.), rng.range(-0.2, 0.2));
            let point = DVec3::new(rng.range(-0.8, 0.8), rng.range(-0.8, 0.8), 0.0);
            let Some(plane) = Plane::from_point_normal(point, normal) else {
                continue;
            };
            let tolerance = Tolerance::new(10f64.powf(rng.range(-9.0, -1.0))).unwrap();
            if let Split::Spanning { front, back } = p.split(&plane, tolerance) {
                let total = front.area() + back.area();
                assert!((total - p.area()).abs() < 1e-12, "{total} vs {}", p.area());
                assert_eq!(front.classify(&plane, tolerance), Classification::Front);
                assert_eq!(back.classify(&plane, tolerance), Classification::Back);
            }
        }
    }

    #[test]
    fn split_of_coplanar_polygon_reports_facing() {
        let sq = unit_square();
        let z = Plane::new(-DVec3::Z, 0.0).unwrap();
        assert_eq!(sq.split(&z, eps()), Split::Coplanar(Facing::Opposite));
    }
}
