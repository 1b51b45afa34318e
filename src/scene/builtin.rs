//! Scenes built into the binary, selectable by name.

use glam::DVec3;

use super::builder::cuboid_quads;
use super::{LoadError, Material, Opacity, Scene, SceneBuilder, SceneOptions, load_obj_str};

/// The names of the built-in scenes, with a one-line description each. The first is the
/// default scene.
pub const BUILTIN_SCENES: &[(&str, &str)] = &[
    (
        "teapot",
        "the Utah teapot, 992 triangles (Martin Newell, 1975)",
    ),
    (
        "bunny",
        "the Stanford bunny, low-resolution reconstruction, 3,674 triangles",
    ),
    ("cube", "a cube with a different colour on each face"),
    (
        "cyclic",
        "three bars that overlap each other cyclically: no depth sort orders them",
    ),
    ("crossing", "three rectangles that pierce each other"),
    (
        "seed",
        "three walls: the third as root forces a split, the other two do not",
    ),
    (
        "glass",
        "three translucent rectangles piercing each other pairwise, over an opaque wall",
    ),
    (
        "glass-cyclic",
        "three translucent bars overlapping cyclically, over an opaque floor",
    ),
    ("teapot-in-glass", "the opaque teapot in a translucent box"),
];

/// The opacity of the built-in glass.
const GLASS: f32 = 0.5;

const TEAPOT_OBJ: &str = include_str!("../../data/teapot.obj");
const BUNNY_OBJ: &str = include_str!("../../data/bunny.obj");

/// The built-in scene called `name` (or a generated one, `family:parameters`, see
/// [`GENERATED_SCENES`](super::GENERATED_SCENES)), or `None` if there is none of that name.
pub fn builtin(name: &str, options: &SceneOptions) -> Option<Result<Scene, LoadError>> {
    if let Some(generated) = super::generate::generated(name) {
        return Some(generated.and_then(|b| b.finish(options)));
    }
    let scene = match name {
        "teapot" => return Some(load_obj_str(TEAPOT_OBJ, "teapot", None, options)),
        "bunny" => return Some(load_obj_str(BUNNY_OBJ, "bunny", None, options)),
        "cube" => cube(),
        "cyclic" => super::hard::cyclic(3),
        "depth-range" => super::hard::depth_range(),
        "crossing" => crossing(),
        "seed" => seed(),
        "glass" => glass(),
        "glass-cyclic" => glass_cyclic(),
        "teapot-in-glass" => match teapot_in_glass(options) {
            Ok(builder) => builder,
            Err(e) => return Some(Err(e)),
        },
        _ => return None,
    };
    Some(scene.finish(options))
}

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// A 2x2x2 cube at the origin, each face its own colour.
fn cube() -> SceneBuilder {
    let mut b = SceneBuilder::new("cube");
    let colours = [
        ("red", [0.9, 0.2, 0.2]),
        ("cyan", [0.2, 0.8, 0.8]),
        ("green", [0.2, 0.8, 0.3]),
        ("magenta", [0.8, 0.3, 0.8]),
        ("blue", [0.25, 0.35, 0.9]),
        ("yellow", [0.9, 0.8, 0.2]),
    ];
    let quads = cuboid_quads(DVec3::ZERO, [DVec3::X, DVec3::Y, DVec3::Z]);
    for (quad, (name, colour)) in quads.iter().zip(colours) {
        let material = b.material(name, colour);
        b.face(quad.to_vec(), material);
    }
    b
}

/// Three mutually perpendicular golden rectangles through the origin (the rectangles of
/// an icosahedron): every one pierces the other two.
fn crossing() -> SceneBuilder {
    crossing_rectangles(SceneBuilder::new("crossing"), Opacity::OPAQUE)
}

/// The crossing rectangles in red, green and blue glass, over an opaque wall behind them
/// (as the default camera sees them).
fn glass() -> SceneBuilder {
    let glass = Opacity::new(GLASS).unwrap_or(Opacity::OPAQUE);
    let mut b = crossing_rectangles(SceneBuilder::new("glass"), glass);
    let wall = b.material("wall", [0.88, 0.85, 0.78]);
    let (s, z) = (3.2, -2.4);
    b.face(
        vec![v(-s, -s, z), v(s, -s, z), v(s, s, z), v(-s, s, z)],
        wall,
    );
    b
}

/// The cyclic bars in glass, over an opaque floor below them.
fn glass_cyclic() -> SceneBuilder {
    let glass = Opacity::new(GLASS).unwrap_or(Opacity::OPAQUE);
    let mut b = super::hard::cyclic_bars(SceneBuilder::new("glass-cyclic"), 3, glass);
    let floor = b.material("floor", [0.82, 0.8, 0.74]);
    let (s, z) = (3.4, -0.9);
    b.face(
        vec![v(-s, -s, z), v(s, -s, z), v(s, s, z), v(-s, s, z)],
        floor,
    );
    b
}

/// The teapot (faces 0 to 991, opaque grey) in a translucent box around it (faces 992 to
/// 997, facing out).
fn teapot_in_glass(options: &SceneOptions) -> Result<SceneBuilder, LoadError> {
    let teapot = load_obj_str(TEAPOT_OBJ, "teapot", None, options)?;
    let mut b = SceneBuilder::new("teapot-in-glass");
    let pot = b.material("teapot", Material::DEFAULT_DIFFUSE);
    for polygon in teapot.polygons() {
        b.face_with_id(polygon.vertices().to_vec(), polygon.face(), pot);
    }
    let bounds = teapot.bounds();
    let half = (bounds.max() - bounds.min()) * 0.5 * 1.2;
    let glass = b.translucent_material(
        "glass",
        [0.62, 0.84, 0.95],
        Opacity::new(0.35).unwrap_or(Opacity::OPAQUE),
    );
    b.cuboid(
        bounds.center(),
        [DVec3::X * half.x, DVec3::Y * half.y, DVec3::Z * half.z],
        glass,
    );
    Ok(b)
}

/// The three crossing rectangles, in this opacity, added to `b`.
fn crossing_rectangles(mut b: SceneBuilder, opacity: Opacity) -> SceneBuilder {
    let (long, short) = (1.618, 1.0);
    let rectangles = [
        (
            [0.9, 0.3, 0.25],
            [
                v(-long, -short, 0.),
                v(long, -short, 0.),
                v(long, short, 0.),
                v(-long, short, 0.),
            ],
        ),
        (
            [0.25, 0.8, 0.35],
            [
                v(0., -long, -short),
                v(0., long, -short),
                v(0., long, short),
                v(0., -long, short),
            ],
        ),
        (
            [0.3, 0.45, 0.95],
            [
                v(-short, 0., -long),
                v(-short, 0., long),
                v(short, 0., long),
                v(short, 0., -long),
            ],
        ),
    ];
    for (i, (colour, corners)) in rectangles.into_iter().enumerate() {
        let material = b.translucent_material(format!("rect{i}"), colour, opacity);
        b.face(corners.to_vec(), material);
    }
    b
}

/// Three vertical walls seen from above as segments in the x-z plane:
/// wall 0 from (0, 0) to (4, 0), wall 1 from (3, 5) to (6, 5), wall 2 from (2, 1) to (2, 3).
/// The lines of walls 0 and 1 miss the other walls; the line x = 2 of wall 2 crosses wall 0,
/// so taking wall 2 as the root splits wall 0 and the others do not.
fn seed() -> SceneBuilder {
    let mut b = SceneBuilder::new("seed");
    let walls = [
        ([0.85, 0.35, 0.3], (0.0, 0.0), (4.0, 0.0)),
        ([0.3, 0.7, 0.4], (3.0, 5.0), (6.0, 5.0)),
        ([0.35, 0.45, 0.9], (2.0, 1.0), (2.0, 3.0)),
    ];
    for (i, (colour, (x0, z0), (x1, z1))) in walls.into_iter().enumerate() {
        let material = b.material(format!("wall{i}"), colour);
        let height = 2.0;
        b.face(
            vec![
                v(x0, 0., z0),
                v(x1, 0., z1),
                v(x1, height, z1),
                v(x0, height, z0),
            ],
            material,
        );
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_loads() {
        for (name, _) in BUILTIN_SCENES {
            let scene = builtin(name, &SceneOptions::default()).unwrap().unwrap();
            assert_eq!(scene.name(), *name);
            assert_eq!(scene.stats().dropped, 0, "{name}");
        }
        assert!(builtin("nope", &SceneOptions::default()).is_none());
    }

    #[test]
    fn teapot_and_bunny_have_their_triangles() {
        let teapot = builtin("teapot", &SceneOptions::default())
            .unwrap()
            .unwrap();
        assert_eq!(teapot.stats().faces, 992);
        let bunny = builtin("bunny", &SceneOptions::default()).unwrap().unwrap();
        assert_eq!(bunny.stats().faces, 3674);
    }
}
