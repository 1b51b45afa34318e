//! Scenes: polygons with face ids and diffuse materials, from OBJ files or built in.
//!
//! A scene is a flat list of convex polygons ready for the BSP build. Faces that are not
//! convex or not planar are triangulated on the way in; degenerate faces are dropped and
//! counted. Nothing else is modelled: no scene graph, no material beyond a diffuse colour.

mod builder;
mod builtin;
mod error;
mod generate;
mod hard;
mod mtl;
mod obj;
mod obj_scan;
mod read;

pub use builder::SceneBuilder;
pub use builtin::{BUILTIN_SCENES, builtin};
pub use error::{LoadError, LoadErrorKind};
pub use generate::{GENERATED_SCENES, soup, sphere, staircase, terrain};
pub use hard::{HARD_SCENES, coplanar, cyclic, depth_range, far, near_coplanar, pierce, slivers};
pub use obj::{MAX_LIBRARIES, MAX_OBJ_BYTES, load_obj, load_obj_bytes, load_obj_str};

use std::path::Path;

use crate::geom::{Aabb, MaterialId, Polygon, Tolerance};

/// A diffuse material: a name and an RGB colour in `[0, 1]` (MTL's `Kd`).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The material's name (`newmtl` in MTL files).
    pub name: String,
    /// The diffuse colour `Kd`.
    pub diffuse: [f32; 3],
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
    warnings: Vec<String>,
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

    /// Problems that did not stop loading, such as a missing material library.
    #[must_use]
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
}

/// Loads a scene by name or path: a built-in scene's name, else an OBJ file.
///
/// A name that is not built in and has no file of that name gives the file's error, so a
/// mistyped path reports the path.
pub fn load(scene: &str, options: &SceneOptions) -> Result<Scene, LoadError> {
    if let Some(built) = builtin(scene, options) {
        return built;
    }
    load_obj(Path::new(scene), options)
}
