//! From world polygons to clipped screen polygons.
//!
//! Each polygon is clipped against the near plane in view space (`z <= -near`), then in
//! clip space against the far plane and a guard band: four side planes at
//! `|x|, |y| <= GUARD_BAND * w`. The guard band leaves everything inside the viewport as it
//! was while keeping the pixel coordinates handed to the canvas small: tiny-skia drops or
//! mis-draws paths with huge coordinates, which appear when a vertex is close to the eye
//! plane far off to the side.

use glam::{DMat4, DVec3, DVec4};

use super::edge_flags::EdgeFlags;
use super::vertex_cache::VertexCache;
use crate::camera::Camera;
use crate::geom::{Cut, FaceId, PolygonRef, clip_convex_by};

/// The guard band as a multiple of the viewport's half-size in NDC: clipped polygons stay
/// within `[-GUARD_BAND, GUARD_BAND]` in NDC, about three image sizes beyond each border.
pub const GUARD_BAND: f64 = 8.0;

/// A vertex on the screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenVertex {
    /// Pixel column (0 at the left edge of the image).
    pub x: f64,
    /// Pixel row (0 at the top edge of the image).
    pub y: f64,
    /// NDC depth: -1 on the near plane, 1 on the far plane.
    pub z: f64,
    /// `1 / w` in clip space: linear across the screen, larger nearer the eye.
    pub inv_w: f64,
}

/// The least and the greatest `(x, y)` of screen vertices: a polygon's screen box.
#[must_use]
pub(super) fn screen_bounds(vertices: &[ScreenVertex]) -> ((f64, f64), (f64, f64)) {
    vertices.iter().fold(
        (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), v| {
            (
                (lo.0.min(v.x), lo.1.min(v.y)),
                (hi.0.max(v.x), hi.1.max(v.y)),
            )
        },
    )
}

/// One projected polygon: a run of vertices in a [`ProjectedFrame`], its face and colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectedPolygon {
    start: u32,
    end: u32,
    /// The face the polygon came from.
    pub face: FaceId,
    /// The colour to fill it with.
    pub colour: [u8; 3],
    /// How much of what lies behind it shows through: 255 hides it all.
    pub alpha: u8,
}

/// Projected polygons in drawing order, their vertices in one buffer (no allocation per
/// polygon once the buffers have grown), with what each edge is.
#[derive(Clone, Debug, Default)]
pub struct ProjectedFrame {
    vertices: Vec<ScreenVertex>,
    /// Per vertex, what the edge from it to the next vertex is.
    edge_flags: Vec<EdgeFlags>,
    polygons: Vec<ProjectedPolygon>,
}

impl ProjectedFrame {
    /// An empty frame.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Removes every polygon, keeping the buffers.
    pub fn clear(&mut self) {
        self.vertices.clear();
        self.edge_flags.clear();
        self.polygons.clear();
    }

    /// The polygons in drawing order.
    #[must_use]
    pub fn polygons(&self) -> &[ProjectedPolygon] {
        &self.polygons
    }

    /// The vertices of one polygon.
    #[must_use]
    pub fn vertices(&self, polygon: &ProjectedPolygon) -> &[ScreenVertex] {
        &self.vertices[polygon.start as usize..polygon.end as usize]
    }

    /// What each edge of one polygon is: entry `i` for the edge from vertex `i` to the
    /// next. All [`EdgeFlags::NONE`] unless the frame was projected with edges classified.
    #[must_use]
    pub fn edge_flags(&self, polygon: &ProjectedPolygon) -> &[EdgeFlags] {
        &self.edge_flags[polygon.start as usize..polygon.end as usize]
    }

    /// Appends a polygon already on the screen (for sinks tested on their own), its edges
    /// unclassified.
    pub fn push(&mut self, vertices: &[ScreenVertex], face: FaceId, colour: [u8; 3], alpha: u8) {
        self.push_with_flags(vertices, None, face, colour, alpha);
    }

    /// Appends a polygon already on the screen with what each of its edges is.
    pub fn push_flagged(
        &mut self,
        vertices: &[ScreenVertex],
        flags: &[EdgeFlags],
        face: FaceId,
        colour: [u8; 3],
        alpha: u8,
    ) {
        self.push_with_flags(vertices, Some(flags), face, colour, alpha);
    }

    fn push_with_flags(
        &mut self,
        vertices: &[ScreenVertex],
        flags: Option<&[EdgeFlags]>,
        face: FaceId,
        colour: [u8; 3],
        alpha: u8,
    ) {
        match flags {
            Some(flags) => {
                let flags = flags[..vertices.len()].iter().copied();
                self.append(vertices, flags, face, (colour, alpha));
            }
            None => {
                let flags = std::iter::repeat_n(EdgeFlags::NONE, vertices.len());
                self.append(vertices, flags, face, (colour, alpha));
            }
        }
    }

    /// Appends a screen polygon and what its edges are (one per vertex).
    fn append(
        &mut self,
        vertices: &[ScreenVertex],
        flags: impl Iterator<Item = EdgeFlags>,
        face: FaceId,
        (colour, alpha): ([u8; 3], u8),
    ) {
        let start = self.vertices.len() as u32;
        self.vertices.extend_from_slice(vertices);
        self.edge_flags.extend(flags);
        debug_assert_eq!(self.edge_flags.len(), self.vertices.len());
        self.polygons.push(ProjectedPolygon {
            start,
            end: self.vertices.len() as u32,
            face,
            colour,
            alpha,
        });
    }

    /// Whether every polygon hides what lies behind it.
    #[must_use]
    pub fn is_opaque(&self) -> bool {
        self.polygons.iter().all(|p| p.alpha == 255)
    }

    /// Keeps only the first `n` polygons.
    pub fn truncate(&mut self, n: usize) {
        if let Some(p) = self.polygons.get(n) {
            self.vertices.truncate(p.start as usize);
            self.edge_flags.truncate(p.start as usize);
        }
        self.polygons.truncate(n);
    }
}

/// Clips and projects polygons for one camera, reusing its scratch buffers.
#[derive(Clone, Debug)]
pub struct Projector {
    lens: Lens,
    view_space: Vec<(DVec3, EdgeFlags)>,
    clipped: Vec<(DVec3, EdgeFlags)>,
    clip_space: Vec<(DVec4, EdgeFlags)>,
    clip_scratch: Vec<(DVec4, EdgeFlags)>,
    /// One polygon's corners on the screen, when none needs clipping.
    screen: Vec<ScreenVertex>,
    /// What was worked out this frame for the shared vertices met so far.
    cache: VertexCache<Corner>,
}

/// The camera as the projector uses it: each step below is the one place its arithmetic
/// is written, so that a vertex projected on its own and one projected as a clipped
/// polygon's corner land on exactly the same screen position.
#[derive(Clone, Copy, Debug)]
struct Lens {
    view: DMat4,
    projection: DMat4,
    near: f64,
    width: f64,
    height: f64,
}

/// What the projector keeps of a pooled vertex for a frame: its screen position, if it
/// lies inside every clipping plane (a polygon whose corners all have one is not cut by
/// any, so needs no clipping).
///
/// Not its view-space position, which only a polygon to be clipped needs (few): that is
/// worked out again for it, the same arithmetic giving the same point. Kept, it made each
/// vertex's entry 64 bytes where 40 do, and the walk's look-ups are scattered over a
/// city's hundreds of thousands of vertices.
type Corner = Option<ScreenVertex>;

/// The clipping planes of clip space, each positive inside: the far plane and the four
/// sides of the guard band.
const CLIP_PLANES: [fn(DVec4) -> f64; 5] = [
    |c| c.w - c.z,
    |c| GUARD_BAND * c.w - c.x,
    |c| GUARD_BAND * c.w + c.x,
    |c| GUARD_BAND * c.w - c.y,
    |c| GUARD_BAND * c.w + c.y,
];

impl Lens {
    fn new(camera: &Camera) -> Self {
        Self {
            view: camera.view(),
            projection: camera.projection(),
            near: camera.near(),
            width: f64::from(camera.width()),
            height: f64::from(camera.height()),
        }
    }

    /// How far a view-space point is beyond the near plane (`z <= -near`): negative
    /// between the eye and the near plane.
    fn beyond_near(&self, p: DVec3) -> f64 {
        -p.z - self.near
    }

    fn clip(&self, p: DVec3) -> DVec4 {
        self.projection * p.extend(1.0)
    }

    fn screen(&self, c: DVec4) -> ScreenVertex {
        let inv_w = 1.0 / c.w;
        ScreenVertex {
            x: (c.x * inv_w + 1.0) * 0.5 * self.width,
            y: (1.0 - c.y * inv_w) * 0.5 * self.height,
            z: c.z * inv_w,
            inv_w,
        }
    }

    /// A pooled vertex's view-space position, and its screen position if no clipping
    /// plane leaves it outside.
    fn corner(&self, p: DVec3) -> Corner {
        let view = self.view.transform_point3(p);
        (self.beyond_near(view) >= 0.0)
            .then(|| self.clip(view))
            .filter(|&c| within(c))
            .map(|c| self.screen(c))
    }
}

/// Whether a clip-space point is inside every plane of [`CLIP_PLANES`].
fn within(c: DVec4) -> bool {
    CLIP_PLANES.iter().all(|inside| inside(c) >= 0.0)
}

/// The vertex where a clipping plane cuts the edge from `a` to `b`: a cut where the ring
/// comes back inside continues `a`'s edge, one where it leaves starts an edge along the
/// clipping plane, which is no edge of the scene's.
fn cut<P>((a, flags): (P, EdgeFlags), (b, _): (P, EdgeFlags), t: f64, kind: Cut) -> (P, EdgeFlags)
where
    P: Copy
        + std::ops::Add<Output = P>
        + std::ops::Sub<Output = P>
        + std::ops::Mul<f64, Output = P>,
{
    let flags = match kind {
        Cut::Entering => flags,
        Cut::Leaving => EdgeFlags::NONE,
    };
    (a + (b - a) * t, flags)
}

impl Projector {
    /// A projector for `camera`.
    #[must_use]
    pub fn new(camera: &Camera) -> Self {
        let mut projector = Self {
            lens: Lens::new(camera),
            view_space: Vec::new(),
            clipped: Vec::new(),
            clip_space: Vec::new(),
            clip_scratch: Vec::new(),
            screen: Vec::new(),
            cache: VertexCache::default(),
        };
        projector.aim(camera);
        projector
    }

    /// Starts a frame for `camera`, keeping the buffers (and the room for shared
    /// vertices) of earlier frames.
    pub fn aim(&mut self, camera: &Camera) {
        self.lens = Lens::new(camera);
        self.cache.next_frame();
    }

    /// Clips `polygon` to the view volume (near, far, guard band) and appends its screen
    /// polygon to `frame`. Returns `false` (appending nothing) if nothing is left.
    pub fn project<'p>(
        &mut self,
        polygon: impl Into<PolygonRef<'p>>,
        colour: [u8; 3],
        alpha: u8,
        frame: &mut ProjectedFrame,
    ) -> bool {
        self.project_flagged(polygon, None, colour, alpha, frame)
    }

    /// As [`project`](Self::project), carrying what each edge of `polygon` is (`flags[i]`
    /// for the edge from vertex `i`) through the clipping; edges along a clipping plane
    /// get [`EdgeFlags::NONE`].
    pub fn project_flagged<'p>(
        &mut self,
        polygon: impl Into<PolygonRef<'p>>,
        flags: Option<&[EdgeFlags]>,
        colour: [u8; 3],
        alpha: u8,
        frame: &mut ProjectedFrame,
    ) -> bool {
        self.view_space.clear();
        let polygon = polygon.into();
        let flag = |i: usize| flags.map_or(EdgeFlags::NONE, |f| f[i]);
        let (face, paint) = (polygon.face(), (colour, alpha));
        let lens = &self.lens;
        match polygon.pooled_corners() {
            Some((pool, indices)) => {
                // Shared vertices come worked out; a polygon whose corners are all inside
                // every clipping plane goes straight to the screen.
                self.screen.clear();
                let unclipped = indices.iter().all(|&k| {
                    let corner = self.cache.get(pool, k, |p| lens.corner(p));
                    self.screen.extend(corner);
                    corner.is_some()
                });
                if unclipped && self.screen.len() >= 3 {
                    let flags = (0..self.screen.len()).map(flag);
                    frame.append(&self.screen, flags, face, paint);
                    return true;
                }
                self.view_space.extend(
                    indices
                        .iter()
                        .enumerate()
                        .map(|(i, &k)| (lens.view.transform_point3(pool[k as usize]), flag(i))),
                );
            }
            None => self.view_space.extend(
                polygon
                    .vertices()
                    .enumerate()
                    .map(|(i, v)| (lens.view.transform_point3(v), flag(i))),
            ),
        }
        self.clip_and_push(face, paint, frame)
    }

    /// The screen corners of a polygon that needs no clipping, if it is one: its corners
    /// are shared vertices (worked out once a frame) and each lies inside every clipping
    /// plane, so they go straight to the screen. `None` for any other polygon, which
    /// [`project`](Self::project) clips.
    ///
    /// The same test [`project_flagged`](Self::project_flagged) makes first, written out
    /// twice on purpose: shared as one function (inlined or not) or with one calling the
    /// other, the back-to-front frame from the air took 1 to 3 % more instructions
    /// (660 M to 672 M against 654 M).
    pub fn unclipped_corners(&mut self, polygon: PolygonRef<'_>) -> Option<&[ScreenVertex]> {
        let (pool, indices) = polygon.pooled_corners()?;
        let lens = &self.lens;
        self.screen.clear();
        let unclipped = indices.iter().all(|&k| {
            let corner = self.cache.get(pool, k, |p| lens.corner(p));
            self.screen.extend(corner);
            corner.is_some()
        });
        (unclipped && self.screen.len() >= 3).then_some(&self.screen[..])
    }

    /// Clips the polygon in `view_space` and appends what is left of it to `frame`.
    fn clip_and_push(
        &mut self,
        face: FaceId,
        paint: ([u8; 3], u8),
        frame: &mut ProjectedFrame,
    ) -> bool {
        let lens = &self.lens;
        // Near plane in view space. Clipping a polygon wholly inside a plane would copy it
        // unchanged, so only polygons crossing it are clipped.
        if self
            .view_space
            .iter()
            .all(|&(p, _)| lens.beyond_near(p) >= 0.0)
        {
            std::mem::swap(&mut self.view_space, &mut self.clipped);
        } else {
            clip_convex_by(
                &self.view_space,
                &mut self.clipped,
                |(p, _)| lens.beyond_near(p),
                cut,
            );
        }
        if self.clipped.len() < 3 {
            return false;
        }
        self.clip_space.clear();
        self.clip_space
            .extend(self.clipped.iter().map(|&(p, f)| (lens.clip(p), f)));
        let crossing = !self.clip_space.iter().all(|&(c, _)| within(c));
        for inside in CLIP_PLANES.into_iter().filter(|_| crossing) {
            clip_convex_by(
                &self.clip_space,
                &mut self.clip_scratch,
                |(c, _)| inside(c),
                cut,
            );
            std::mem::swap(&mut self.clip_space, &mut self.clip_scratch);
            if self.clip_space.len() < 3 {
                return false;
            }
        }
        self.screen.clear();
        self.screen
            .extend(self.clip_space.iter().map(|&(c, _)| lens.screen(c)));
        let flags = self.clip_space.iter().map(|&(_, f)| f);
        frame.append(&self.screen, flags, face, paint);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{MaterialId, Polygon, Tolerance};

    fn camera() -> Camera {
        Camera::new(
            DVec3::ZERO,
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::Y,
            90.0,
            (100, 100),
            1.0,
            100.0,
        )
        .unwrap()
    }

    fn quad(points: [[f64; 3]; 4]) -> Polygon {
        let vertices = points.iter().map(|&p| DVec3::from(p)).collect();
        Polygon::new(
            vertices,
            FaceId(3),
            MaterialId(0),
            Tolerance::new(1e-9).unwrap(),
        )
        .unwrap()
    }

    #[test]
    fn polygon_crossing_the_near_plane_is_cut_at_it() {
        // A floor quad from z = +5 (behind the eye) to z = -5, below the eye.
        let floor = quad([
            [-1., -1., 5.],
            [1., -1., 5.],
            [1., -1., -5.],
            [-1., -1., -5.],
        ]);
        let mut projector = Projector::new(&camera());
        let mut frame = ProjectedFrame::new();
        assert!(projector.project(&floor, [1, 2, 3], 255, &mut frame));
        let p = frame.polygons()[0];
        assert_eq!(p.face, FaceId(3));
        let vs = frame.vertices(&p);
        assert!(vs.iter().all(|v| v.z >= -1.0 - 1e-12 && v.inv_w > 0.0));
        assert!(
            vs.iter().any(|v| (v.z + 1.0).abs() < 1e-12),
            "cut at the near plane"
        );
        assert!(vs.iter().all(|v| v.x.abs() < 1e4 && v.y.abs() < 1e4));
    }

    #[test]
    fn polygon_behind_the_eye_vanishes() {
        let behind = quad([[-1., -1., 2.], [1., -1., 2.], [1., 1., 2.], [-1., 1., 2.]]);
        let mut frame = ProjectedFrame::new();
        assert!(!Projector::new(&camera()).project(&behind, [0; 3], 255, &mut frame));
        assert!(frame.polygons().is_empty());
    }

    #[test]
    fn guard_band_bounds_huge_coordinates() {
        // Just beyond the near plane and far to the side: unclipped, x/w would be ~1e6.
        let z = -1.0001;
        let grazing = quad([[-1e6, -1., z], [1e6, -1., z], [1e6, 1., z], [-1e6, 1., z]]);
        let mut frame = ProjectedFrame::new();
        assert!(Projector::new(&camera()).project(&grazing, [0; 3], 255, &mut frame));
        let limit = (GUARD_BAND + 1.0) * 50.0;
        for v in frame.vertices(&frame.polygons()[0]) {
            assert!(
                v.x.abs() <= limit + 1e-6 && v.y.abs() <= limit + 1e-6,
                "{v:?}"
            );
        }
    }

    #[test]
    fn truncate_keeps_a_prefix() {
        let q = quad([
            [-1., -1., -3.],
            [1., -1., -3.],
            [1., 1., -3.],
            [-1., 1., -3.],
        ]);
        let mut projector = Projector::new(&camera());
        let mut frame = ProjectedFrame::new();
        for _ in 0..3 {
            projector.project(&q, [0; 3], 255, &mut frame);
        }
        frame.truncate(1);
        assert_eq!(frame.polygons().len(), 1);
        assert_eq!(frame.vertices(&frame.polygons()[0]).len(), 4);
    }

    #[test]
    fn shared_vertices_project_as_a_polygon_of_its_own_does() {
        // A tree's fragments share pooled vertices, worked out once a frame and sent
        // straight to the screen when nothing clips them; the same polygons as polygons
        // of their own are clipped and projected vertex by vertex. From inside the teapot
        // scene, near planes and guard bands cut many of them.
        let scene = crate::scene::builtin("teapot", &crate::SceneOptions::default())
            .expect("a built-in scene")
            .expect("it loads");
        let tree = crate::BspTree::build_scene(&scene, &crate::BuildOptions::for_scene(&scene))
            .expect("it builds");
        let (mut unclipped, mut clipped) = (0, 0);
        for eye in [[0.0, 1.5, 6.0], [0.3, 1.0, 0.4], [2.0, 0.2, -0.5]] {
            let camera = Camera::new(
                DVec3::from(eye),
                DVec3::new(0.0, 1.0, 0.0),
                DVec3::Y,
                70.0,
                (160, 120),
                0.05,
                50.0,
            )
            .unwrap();
            let (mut pooled, mut owned) = (Projector::new(&camera), Projector::new(&camera));
            for fragment in tree.fragments() {
                let own = fragment.to_polygon();
                let (mut a, mut b) = (ProjectedFrame::new(), ProjectedFrame::new());
                let drawn = pooled.project(fragment, [1, 2, 3], 255, &mut a);
                assert_eq!(drawn, owned.project(&own, [1, 2, 3], 255, &mut b));
                assert_eq!(a.polygons(), b.polygons());
                if let Some(p) = a.polygons().first() {
                    assert_eq!(a.vertices(p), b.vertices(&b.polygons()[0]));
                    if a.vertices(p).len() == fragment.vertex_count() {
                        unclipped += 1;
                    } else {
                        clipped += 1;
                    }
                }
            }
        }
        assert!(
            unclipped > 1000 && clipped > 20,
            "{unclipped} unclipped, {clipped} clipped"
        );
    }
}
