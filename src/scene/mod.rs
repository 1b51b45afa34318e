//! Scenes: polygons with face ids and diffuse materials, from OBJ files or built in.
//!
//! A scene is a flat list of convex polygons ready for the BSP build. Faces that are not
//! convex or not planar are triangulated on the way in; degenerate faces are dropped and
//! counted. Nothing else is modelled: no scene graph, no material beyond a diffuse colour.
//! [`export_obj`] writes a scene back as OBJ and MTL text, face ids kept.

mod animated;
mod builder;
mod builtin;
mod city;
mod error;
mod export;
mod generate;
mod hard;
mod motion;
mod mtl;
mod obj;
mod obj_scan;
mod read;

pub use animated::{
    ANIMATED_SCENES, AnimatedScene, GENERATED_ANIMATED_SCENES, ORBIT_PERIOD, Part,
    STRADDLE_DURATION,
};
pub use builder::SceneBuilder;
pub use builtin::{BUILTIN_SCENES, builtin};
pub use city::city;
pub use error::{LoadError, LoadErrorKind};
pub use export::{ObjExport, export_obj};
pub use generate::{GENERATED_SCENES, soup, sphere, staircase, terrain};
pub use hard::{HARD_SCENES, coplanar, cyclic, depth_range, far, near_coplanar, pierce, slivers};
pub use motion::{Keyframe, Motion, RigidPose};
pub use obj::{MAX_LIBRARIES, MAX_OBJ_BYTES, load_obj, load_obj_bytes, load_obj_str};

use std::path::Path;

use glam::DVec3;

use crate::geom::{Aabb, FaceId, FaceOutlines, MaterialId, Polygon, Tolerance};

/// How much of what lies behind a surface it hides: 0 lets everything through, 1 is
/// opaque. MTL's `d` (or `1 - Tr`). Never NaN, always within `0..=1`.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Opacity(f32);

/// Opacities are never NaN, so equality is total.
impl Eq for Opacity {}

impl Opacity {
    /// Fully opaque.
    pub const OPAQUE: Opacity = Opacity(1.0);

    /// The opacity `value`, if it is a number within `0..=1`.
    #[must_use]
    pub fn new(value: f32) -> Option<Self> {
        (0.0..=1.0).contains(&value).then_some(Self(value))
    }

    /// The value.
    #[must_use]
    pub fn get(self) -> f32 {
        self.0
    }

    /// Whether nothing behind shows through.
    #[must_use]
    pub fn is_opaque(self) -> bool {
        self.0 >= 1.0
    }

    /// The 8-bit alpha it composites with: `round(255 * opacity)`.
    #[must_use]
    pub fn alpha(self) -> u8 {
        (self.0 * 255.0).round() as u8
    }
}

impl Default for Opacity {
    fn default() -> Self {
        Self::OPAQUE
    }
}

/// A diffuse material: a name, an RGB colour in `[0, 1]` (MTL's `Kd`) and an opacity
/// (MTL's `d`).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The material's name (`newmtl` in MTL files).
    pub name: String,
    /// The diffuse colour `Kd`.
    pub diffuse: [f32; 3],
    /// How opaque the surface is.
    pub opacity: Opacity,
}

impl Material {
    /// The colour used where a face has no material: a light grey.
    pub const DEFAULT_DIFFUSE: [f32; 3] = [0.8, 0.8, 0.8];

    /// The material at index 0 of every scene, used by faces without `usemtl`.
    #[must_use]
    pub fn default_material() -> Self {
        Self {
            name: "default".to_owned(),
            diffuse: Self::DEFAULT_DIFFUSE,
            opacity: Opacity::OPAQUE,
        }
    }
}

/// Counts kept while a scene is prepared, for reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneStats {
    /// Faces read (OBJ `f` statements, or polygons given to a builder).
    pub faces: usize,
    /// Degenerate faces dropped: fewer than three distinct points, or zero area.
    pub dropped: usize,
    /// Faces that were not convex or not planar and were triangulated.
    pub triangulated: usize,
}

/// Options for preparing a scene.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SceneOptions {
    /// The tolerance for planarity and degeneracy, and the default for the build.
    /// `None` means [`Tolerance::for_bounds`] of the scene.
    pub tolerance: Option<Tolerance>,
    /// The time, in seconds, an animated scene is posed at (static scenes ignore it).
    pub time: f64,
}

/// A polygon scene ready for the BSP build.
///
/// Invariants: at least one polygon; every polygon's material indexes `materials`;
/// `materials[0]` is the default material.
#[derive(Clone, Debug)]
pub struct Scene {
    name: String,
    polygons: Vec<Polygon>,
    materials: Vec<Material>,
    bounds: Aabb,
    tolerance: Tolerance,
    stats: SceneStats,
    /// The points as given of each face that was triangulated on the way in, by face id
    /// (ascending): what an exported OBJ writes, so that it triangulates the same again.
    triangulated_rings: Vec<(FaceId, Vec<DVec3>)>,
    warnings: Vec<String>,
    /// Whether some polygon's material lets light through.
    translucent: bool,
    /// Where the scene is best seen from (eye, target), if it says.
    default_view: Option<(DVec3, DVec3)>,
    /// The faces' outlines, found the first time edges are drawn.
    outlines: std::sync::OnceLock<FaceOutlines>,
}

impl Scene {
    /// The scene's name: the built-in name or the file's stem.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The polygons, in face order.
    #[must_use]
    pub fn polygons(&self) -> &[Polygon] {
        &self.polygons
    }

    /// The materials; index 0 is the default material.
    #[must_use]
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }

    /// The material of a polygon (the default if the id is out of range).
    #[must_use]
    pub fn material(&self, id: MaterialId) -> &Material {
        self.materials
            .get(id.0 as usize)
            .unwrap_or(&self.materials[0])
    }

    /// The bounding box of all polygons.
    #[must_use]
    pub fn bounds(&self) -> &Aabb {
        &self.bounds
    }

    /// The tolerance the scene was prepared with, and the default for its build.
    #[must_use]
    pub fn tolerance(&self) -> Tolerance {
        self.tolerance
    }

    /// Counts of faces read, dropped and triangulated.
    #[must_use]
    pub fn stats(&self) -> SceneStats {
        self.stats
    }

    /// The points as given of a face that was triangulated on the way in (its triangles
    /// are among the polygons); `None` for a face kept whole or dropped.
    #[must_use]
    pub fn triangulated_ring(&self, face: FaceId) -> Option<&[DVec3]> {
        let rings = &self.triangulated_rings;
        let at = rings.binary_search_by_key(&face, |(id, _)| *id).ok()?;
        Some(&rings[at].1)
    }

    /// Where the scene is best seen from when no eye is given, as an eye and a target
    /// (`city:N` stands in a street); `None` frames the whole scene from outside.
    #[must_use]
    pub fn default_view(&self) -> Option<(DVec3, DVec3)> {
        self.default_view
    }

    /// Whether every polygon's material is opaque.
    #[must_use]
    pub fn is_opaque(&self) -> bool {
        !self.translucent
    }

    /// Problems that did not stop loading, such as a missing material library.
    #[must_use]
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Each face's own outline (no triangulation diagonals), and the face across each of
    /// its edges: found once, on first use.
    #[must_use]
    pub fn outlines(&self) -> &FaceOutlines {
        self.outlines
            .get_or_init(|| FaceOutlines::new(&self.polygons))
    }
}

/// An animated scene by name or path: a built-in animated scene, or a description file
/// (`.json`); `None` for anything else.
#[must_use]
pub fn load_animated(
    scene: &str,
    options: &SceneOptions,
) -> Option<Result<AnimatedScene, LoadError>> {
    if let Some(built) = animated::builtin(scene, options) {
        return Some(built);
    }
    let path = Path::new(scene);
    let is_description = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    is_description.then(|| AnimatedScene::load(path, options))
}

/// Loads a scene by name or path: a built-in scene's name, else an OBJ file. An animated
/// scene (built in, or a `.json` description) is posed at `options.time`.
///
/// A name that is not built in and has no file of that name gives the file's error, so a
/// mistyped path reports the path.
pub fn load(scene: &str, options: &SceneOptions) -> Result<Scene, LoadError> {
    if let Some(animated) = load_animated(scene, options) {
        return animated.and_then(|a| a.pose(options.time, options));
    }
    if let Some(built) = builtin(scene, options) {
        return built;
    }
    load_obj(Path::new(scene), options)
}
