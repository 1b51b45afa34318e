//! Building a scene from raw faces: tolerance, triangulation, dropping degenerate faces.

use glam::DVec3;

use super::{LoadError, LoadErrorKind, Material, Opacity, Scene, SceneOptions, SceneStats};
use crate::geom::{
    Aabb, FaceId, MaterialId, Polygon, PolygonError, Tolerance, dedup_ring, ear_clip, face_plane,
    remove_spikes,
};

/// One face as read: its points in order, its id and its material.
#[derive(Clone, Debug)]
struct RawFace {
    points: Vec<DVec3>,
    face: FaceId,
    material: MaterialId,
}

/// Collects faces and materials, then prepares them into a [`Scene`].
///
/// Faces get ids in the order they are added unless given one explicitly (the OBJ loader
/// passes the index of the `f` statement).
#[derive(Clone, Debug)]
pub struct SceneBuilder {
    name: String,
    faces: Vec<RawFace>,
    materials: Vec<Material>,
    next_face: u32,
    warnings: Vec<String>,
    default_view: Option<(DVec3, DVec3)>,
}

impl SceneBuilder {
    /// An empty scene called `name`, with only the default material.
    #[must_use]
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            faces: Vec::new(),
            materials: vec![Material::default_material()],
            next_face: 0,
            warnings: Vec::new(),
            default_view: None,
        }
    }

    /// Where the scene is best seen from when no eye is given: an eye and a target.
    pub fn set_default_view(&mut self, eye: DVec3, target: DVec3) {
        self.default_view = Some((eye, target));
    }

    /// Renames the scene.
    pub fn rename(&mut self, name: impl Into<String>) {
        self.name = name.into();
    }

    /// Adds an opaque material and returns its id.
    pub fn material(&mut self, name: impl Into<String>, diffuse: [f32; 3]) -> MaterialId {
        self.translucent_material(name, diffuse, Opacity::OPAQUE)
    }

    /// Adds a material of any opacity and returns its id.
    pub fn translucent_material(
        &mut self,
        name: impl Into<String>,
        diffuse: [f32; 3],
        opacity: Opacity,
    ) -> MaterialId {
        self.materials.push(Material {
            name: name.into(),
            diffuse,
            opacity,
        });
        MaterialId((self.materials.len() - 1) as u32)
    }

    /// Adds a face with the next face id and returns the id.
    pub fn face(&mut self, points: Vec<DVec3>, material: MaterialId) -> FaceId {
        let face = FaceId(self.next_face);
        self.face_with_id(points, face, material);
        face
    }

    /// Adds a face with a given id; later [`face`](Self::face) calls continue after it.
    pub fn face_with_id(&mut self, points: Vec<DVec3>, face: FaceId, material: MaterialId) {
        self.next_face = self.next_face.max(face.0.saturating_add(1));
        self.faces.push(RawFace {
            points,
            face,
            material,
        });
    }

    /// Adds a box with the given centre, three orthogonal half-axes, as six quads facing out.
    pub fn cuboid(&mut self, center: DVec3, half_axes: [DVec3; 3], material: MaterialId) {
        for quad in cuboid_quads(center, half_axes) {
            self.face(quad.to_vec(), material);
        }
    }

    /// Records a problem that does not stop loading.
    pub fn warn(&mut self, warning: impl Into<String>) {
        self.warnings.push(warning.into());
    }

    /// Adds materials read from a file; returns the id of the first.
    pub(crate) fn extend_materials(
        &mut self,
        materials: impl IntoIterator<Item = Material>,
    ) -> u32 {
        let first = self.materials.len() as u32;
        self.materials.extend(materials);
        first
    }

    /// Prepares the faces: picks the tolerance, triangulates faces that are not convex or
    /// not planar, drops degenerate ones.
    ///
    /// Fails if there are no faces, a coordinate is not finite, or every face is degenerate.
    pub fn finish(self, options: &SceneOptions) -> Result<Scene, LoadError> {
        let error = |kind| LoadError::new(self.name.clone(), None, kind);
        if self.faces.is_empty() {
            return Err(error(LoadErrorKind::NoFaces));
        }
        let all_points = self.faces.iter().flat_map(|f| f.points.iter().copied());
        let Some(bounds) = Aabb::from_points(all_points) else {
            let what = "a face has a coordinate that is not finite".to_owned();
            return Err(error(LoadErrorKind::NonFinite(what)));
        };
        let tolerance = options
            .tolerance
            .unwrap_or_else(|| Tolerance::for_bounds(&bounds));
        let mut stats = SceneStats {
            faces: self.faces.len(),
            ..SceneStats::default()
        };
        let mut polygons = Vec::with_capacity(self.faces.len());
        let mut triangulated_rings = Vec::new();
        for raw in self.faces {
            let face = raw.face;
            match prepare_face(raw, tolerance) {
                Prepared::Whole(polygon) => polygons.push(polygon),
                Prepared::Triangulated(triangles, given) => {
                    stats.triangulated += 1;
                    polygons.extend(triangles);
                    triangulated_rings.push((face, given));
                }
                Prepared::Dropped => stats.dropped += 1,
            }
        }
        triangulated_rings.sort_by_key(|(face, _)| *face);
        if polygons.is_empty() {
            return Err(LoadError::new(
                self.name,
                None,
                LoadErrorKind::AllDegenerate(stats.dropped),
            ));
        }
        let bounds = Aabb::from_points(polygons.iter().flat_map(|p| p.vertices().iter().copied()))
            .unwrap_or(bounds);
        let materials = self.materials;
        let translucent = polygons.iter().any(|p| {
            materials
                .get(p.material().0 as usize)
                .is_some_and(|m| !m.opacity.is_opaque())
        });
        Ok(Scene {
            name: self.name,
            polygons,
            materials,
            bounds,
            tolerance,
            stats,
            triangulated_rings,
            warnings: self.warnings,
            translucent,
            default_view: self.default_view,
            outlines: std::sync::OnceLock::new(),
        })
    }
}

/// The six faces of a box with the given centre and orthogonal half-axes, each wound
/// counter-clockwise seen from outside, in the order +a, -a, +b, -b, +c, -c.
pub(crate) fn cuboid_quads(center: DVec3, half_axes: [DVec3; 3]) -> [[DVec3; 4]; 6] {
    let [a, b, c] = half_axes;
    // Make (a, b, c) right-handed so the winding below faces outwards.
    let c = if a.cross(b).dot(c) < 0.0 { -c } else { c };
    let corner = |(i, j, k): (f64, f64, f64)| center + a * i + b * j + c * k;
    [
        [(1., -1., -1.), (1., 1., -1.), (1., 1., 1.), (1., -1., 1.)],
        [
            (-1., -1., -1.),
            (-1., -1., 1.),
            (-1., 1., 1.),
            (-1., 1., -1.),
        ],
        [(-1., 1., -1.), (-1., 1., 1.), (1., 1., 1.), (1., 1., -1.)],
        [
            (-1., -1., -1.),
            (1., -1., -1.),
            (1., -1., 1.),
            (-1., -1., 1.),
        ],
        [(-1., -1., 1.), (1., -1., 1.), (1., 1., 1.), (-1., 1., 1.)],
        [
            (-1., -1., -1.),
            (-1., 1., -1.),
            (1., 1., -1.),
            (1., -1., -1.),
        ],
    ]
    .map(|quad| quad.map(corner))
}

/// What became of one input face.
enum Prepared {
    Whole(Polygon),
    /// The triangles, and the points as given (kept for export).
    Triangulated(Vec<Polygon>, Vec<DVec3>),
    Dropped,
}

fn prepare_face(raw: RawFace, tolerance: Tolerance) -> Prepared {
    let RawFace {
        points,
        face,
        material,
    } = raw;
    match Polygon::new(points.clone(), face, material, tolerance) {
        Ok(polygon) => Prepared::Whole(polygon),
        Err(PolygonError::TooFewPoints | PolygonError::ZeroArea) => Prepared::Dropped,
        Err(PolygonError::NotPlanar | PolygonError::NotConvex) => {
            let ring = remove_spikes(dedup_ring(points.clone(), tolerance.get()), tolerance.get());
            let Ok(plane) = face_plane(&ring, tolerance) else {
                return Prepared::Dropped;
            };
            let triangles: Vec<Polygon> = ear_clip(&ring, plane.normal())
                .into_iter()
                .filter_map(|[a, b, c]| {
                    let mut corners = vec![ring[a], ring[b], ring[c]];
                    // A ring that crosses itself has lobes winding the other way; they
                    // are part of the face, so they face the way the face does.
                    let (p, q, r) = (corners[0], corners[1], corners[2]);
                    if (q - p).cross(r - p).dot(plane.normal()) < 0.0 {
                        corners.reverse();
                    }
                    Polygon::new(corners, face, material, tolerance).ok()
                })
                .collect();
            if triangles.is_empty() {
                Prepared::Dropped
            } else {
                Prepared::Triangulated(triangles, points)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    #[test]
    fn triangulates_concave_and_drops_degenerate() {
        let mut b = SceneBuilder::new("t");
        let m = MaterialId(0);
        let l_shape = [[0., 0.], [2., 0.], [2., 1.], [1., 1.], [1., 2.], [0., 2.]];
        b.face(l_shape.iter().map(|&[x, y]| v(x, y, 0.)).collect(), m);
        b.face(vec![v(0., 0., 0.), v(1., 0., 0.), v(2., 0., 0.)], m);
        b.face(vec![v(0., 0., 1.), v(1., 0., 1.), v(0., 1., 1.)], m);
        let scene = b.finish(&SceneOptions::default()).unwrap();
        assert_eq!(scene.stats().faces, 3);
        assert_eq!(scene.stats().dropped, 1);
        assert_eq!(scene.stats().triangulated, 1);
        assert_eq!(scene.polygons().len(), 5);
        let l_area: f64 = scene
            .polygons()
            .iter()
            .filter(|p| p.face() == FaceId(0))
            .map(Polygon::area)
            .sum();
        assert!((l_area - 3.0).abs() < 1e-12);
        // The triangle after the dropped face keeps its own id, 2.
        assert_eq!(scene.polygons()[4].face(), FaceId(2));
    }

    #[test]
    fn empty_and_all_degenerate_are_errors() {
        let err = SceneBuilder::new("e")
            .finish(&SceneOptions::default())
            .unwrap_err();
        assert!(matches!(err.kind, LoadErrorKind::NoFaces));
        let mut b = SceneBuilder::new("d");
        b.face(vec![v(0., 0., 0.), v(1., 1., 1.)], MaterialId(0));
        let err = b.finish(&SceneOptions::default()).unwrap_err();
        assert!(matches!(err.kind, LoadErrorKind::AllDegenerate(1)));
    }

    #[test]
    fn cuboid_faces_point_outwards() {
        let mut b = SceneBuilder::new("box");
        let center = v(1., 2., 3.);
        b.cuboid(
            center,
            [DVec3::X, DVec3::Y * 2.0, DVec3::Z * 0.5],
            MaterialId(0),
        );
        let scene = b.finish(&SceneOptions::default()).unwrap();
        assert_eq!(scene.polygons().len(), 6);
        for p in scene.polygons() {
            assert!(p.plane().signed_distance(center) < 0.0);
        }
    }
}
