//! Animated scenes: static parts, and rigid objects moving through them over time.
//!
//! An animated scene is a list of parts, each a scene of its own (an OBJ file or a built-in
//! scene): static parts stay where they are put, moving objects follow a [`Motion`]. Posed
//! at a time it is one ordinary [`Scene`] whose face ids follow the parts in order (static
//! parts first, then the objects, each part's faces in its own order), as `export` writes
//! them.
//!
//! # The description file (JSON)
//!
//! ```json
//! {
//!   "static": [
//!     "room.obj",
//!     { "scene": "crossing", "scale": 1.5, "at": [0, 1.5, 0] }
//!   ],
//!   "objects": [
//!     { "scene": "bunny", "scale": 0.3,
//!       "motion": { "orbit": { "centre": [0, 1.5, 0], "axis": [0, 1, 0], "radius": 3,
//!                              "period": 8, "phase": 0 } } },
//!     { "scene": "teapot", "scale": 0.2,
//!       "motion": { "spin": { "centre": [0, 1, 4], "axis": [0, 1, 0], "period": 5 } } },
//!     { "scene": "cube",
//!       "motion": { "keyframes": [
//!         { "time": 0, "at": [-4, 1, 0] },
//!         { "time": 4, "at": [4, 1, 0], "axis": [0, 1, 0], "degrees": 180 } ] } }
//!   ]
//! }
//! ```
//!
//! A static part is its scene scaled by `scale` (default 1) about the origin and moved by
//! `at` (default none). A moving object is its scene with the centre of its bounding box
//! moved to the origin and scaled, then posed by its motion (see [`Motion`]): an orbit or
//! a spin turns it, keyframes give positions (`at`) and rotations (`axis` and `degrees`).
//! File names are relative to the description's directory.

use std::path::Path;

use glam::{DQuat, DVec3};
use serde::Deserialize;

use super::motion::{Keyframe, Motion, RigidPose};
use super::{LoadError, LoadErrorKind, Scene, SceneBuilder, SceneOptions};
use crate::geom::{FaceId, MaterialId};

/// The largest description file read, in bytes.
const MAX_DESCRIPTION_BYTES: u64 = 1 << 20;

/// One part of an animated scene: a scene, how it is scaled and where it is at each time.
#[derive(Clone, Debug)]
pub struct Part {
    /// The part's own geometry.
    pub scene: Scene,
    /// The point of the part's geometry that the motion moves (the origin for a static
    /// part, the centre of its bounding box for a moving one).
    pub origin: DVec3,
    /// The scale about `origin`.
    pub scale: f64,
    /// Where the part is at each time (a single keyframe for a static part).
    pub motion: Motion,
    /// Whether the part moves.
    pub moving: bool,
}

impl Part {
    /// A static part: the scene scaled about the origin, then moved by `at`.
    #[must_use]
    pub fn fixed(scene: Scene, scale: f64, at: DVec3) -> Self {
        Self {
            scene,
            origin: DVec3::ZERO,
            scale,
            motion: Motion::Keyframes(vec![Keyframe {
                time: 0.0,
                pose: RigidPose {
                    rotation: DQuat::IDENTITY,
                    translation: at,
                },
            }]),
            moving: false,
        }
    }

    /// A moving object: the scene with the centre of its bounding box at the origin,
    /// scaled, then posed by the motion.
    #[must_use]
    pub fn moving(scene: Scene, scale: f64, motion: Motion) -> Self {
        Self {
            origin: scene.bounds().center(),
            scene,
            scale,
            motion,
            moving: true,
        }
    }

    /// A point of the part's geometry, posed at `time`.
    fn place(&self, pose: &RigidPose, point: DVec3) -> DVec3 {
        pose.apply((point - self.origin) * self.scale)
    }
}

/// Static parts and moving objects; [`pose`](Self::pose) makes the scene at one time.
#[derive(Clone, Debug)]
pub struct AnimatedScene {
    name: String,
    parts: Vec<Part>,
}

impl AnimatedScene {
    /// An animated scene of these parts (static ones first, by convention).
    #[must_use]
    pub fn new(name: impl Into<String>, parts: Vec<Part>) -> Self {
        Self {
            name: name.into(),
            parts,
        }
    }

    /// How long playing the scene once takes, in seconds: the longest of its objects'
    /// motions (a period, or the last keyframe), at least one second.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.parts
            .iter()
            .filter(|p| p.moving)
            .map(|p| p.motion.span())
            .fold(1.0, f64::max)
    }

    /// The parts, in face-id order.
    #[must_use]
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    /// The scene at `time`, seconds: every part posed, face ids in part order. A face
    /// the part's loader triangulated is added as it was given, so it triangulates alike.
    pub fn pose(&self, time: f64, options: &SceneOptions) -> Result<Scene, LoadError> {
        self.pose_parts(options, |_, part| Some(part.motion.at(time)))
    }

    /// The static parts alone, where they stand: what the static tree of a moving scene
    /// is built over. Its face ids and materials are those of the posed scene. `None` if
    /// there are no static parts.
    pub fn statics(&self, options: &SceneOptions) -> Option<Result<Scene, LoadError>> {
        self.parts.iter().any(|p| !p.moving).then(|| {
            self.pose_parts(options, |_, part| {
                (!part.moving).then(|| part.motion.at(0.0))
            })
        })
    }

    /// One part alone at rest, in its own space (centred and scaled, not posed): what a
    /// moving object's own tree is built over. Posing it by the part's motion gives its
    /// faces in the posed scene, with the same face ids and materials.
    pub fn part_at_rest(&self, index: usize, options: &SceneOptions) -> Result<Scene, LoadError> {
        self.pose_parts(options, |i, _| (i == index).then_some(RigidPose::IDENTITY))
    }

    /// The scene of the parts `pose_of` gives a pose, face and material ids numbered as
    /// if every part were there.
    fn pose_parts(
        &self,
        options: &SceneOptions,
        pose_of: impl Fn(usize, &Part) -> Option<RigidPose>,
    ) -> Result<Scene, LoadError> {
        let mut builder = SceneBuilder::new(self.name.clone());
        let mut first_id = 0u32;
        for (index, part) in self.parts.iter().enumerate() {
            let materials = builder.extend_materials(part.scene.materials().iter().cloned());
            if let Some(pose) = pose_of(index, part) {
                add_part(&mut builder, part, &pose, first_id, materials);
            }
            first_id += part.scene.stats().faces as u32;
        }
        builder.finish(options)
    }

    /// Reads a description file (see the module docs).
    pub fn load(path: &Path, options: &SceneOptions) -> Result<Self, LoadError> {
        let file = path.display().to_string();
        let error = |line, kind| LoadError::new(file.clone(), line, kind);
        let size = std::fs::metadata(path)
            .map_err(|e| error(None, LoadErrorKind::Io(e)))?
            .len();
        if size > MAX_DESCRIPTION_BYTES {
            let what = format!("the description is {size} bytes; at most {MAX_DESCRIPTION_BYTES}");
            return Err(error(None, LoadErrorKind::Description(what)));
        }
        let text = std::fs::read_to_string(path).map_err(|e| error(None, LoadErrorKind::Io(e)))?;
        let description: Description = serde_json::from_str(&text).map_err(|e| {
            let line = (e.line() > 0).then_some(e.line());
            error(line, LoadErrorKind::Description(e.to_string()))
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let name = path.file_stem().map_or_else(
            || "animated".to_owned(),
            |s| s.to_string_lossy().into_owned(),
        );
        let mut parts = Vec::new();
        for entry in description.statics {
            let entry = entry.into_placed();
            let scene = load_part(dir, &entry.scene, options, &file)?;
            let scale = check_scale(entry.scale, &entry.scene, &file)?;
            let at = vector(entry.at, &entry.scene, &file)?;
            parts.push(Part::fixed(scene, scale, at));
        }
        for object in description.objects {
            let scene = load_part(dir, &object.scene, options, &file)?;
            let motion = object.motion.into_motion();
            if !motion.is_valid() {
                let what = format!(
                    "{}: a motion needs finite numbers, positive periods and keyframes in \
                     increasing time",
                    object.scene
                );
                return Err(error(None, LoadErrorKind::Description(what)));
            }
            let scale = check_scale(object.scale, &object.scene, &file)?;
            parts.push(Part::moving(scene, scale, motion));
        }
        if parts.is_empty() {
            return Err(error(None, LoadErrorKind::NoFaces));
        }
        Ok(Self::new(name, parts))
    }
}

/// Adds a part's faces, posed, with face ids from `first_id` and materials from
/// `first_material`. A triangulated face is added once, as it was given.
fn add_part(
    builder: &mut SceneBuilder,
    part: &Part,
    pose: &RigidPose,
    first_id: u32,
    first_material: u32,
) {
    let mut last_face = None;
    for polygon in part.scene.polygons() {
        if last_face == Some(polygon.face()) {
            // Another triangle of a face already added whole.
            continue;
        }
        let given = match part.scene.triangulated_ring(polygon.face()) {
            Some(ring) => {
                last_face = Some(polygon.face());
                ring
            }
            None => polygon.vertices(),
        };
        let points = given.iter().map(|&p| part.place(pose, p)).collect();
        let material = MaterialId(first_material + polygon.material().0);
        builder.face_with_id(points, FaceId(first_id + polygon.face().0), material);
    }
}

/// Loads a part's scene: a built-in name, or a file relative to the description.
fn load_part(
    dir: &Path,
    scene: &str,
    options: &SceneOptions,
    file: &str,
) -> Result<Scene, LoadError> {
    if scene.ends_with(".json") {
        let what = format!("{scene}: a part cannot be another animated scene");
        return Err(LoadError::new(file, None, LoadErrorKind::Description(what)));
    }
    let static_options = SceneOptions {
        time: 0.0,
        ..*options
    };
    if let Some(built) = super::builtin(scene, &static_options) {
        return built;
    }
    super::load_obj(&dir.join(scene), &static_options)
}

fn check_scale(scale: f64, scene: &str, file: &str) -> Result<f64, LoadError> {
    if scale.is_finite() && scale > 0.0 {
        Ok(scale)
    } else {
        let what = format!("{scene}: scale must be a positive number, found {scale}");
        Err(LoadError::new(file, None, LoadErrorKind::Description(what)))
    }
}

fn vector(v: [f64; 3], scene: &str, file: &str) -> Result<DVec3, LoadError> {
    let v = DVec3::from_array(v);
    if v.is_finite() {
        Ok(v)
    } else {
        let what = format!("{scene}: coordinates must be finite");
        Err(LoadError::new(file, None, LoadErrorKind::Description(what)))
    }
}

/// The description file, as read.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Description {
    #[serde(rename = "static", default)]
    statics: Vec<StaticEntry>,
    #[serde(default)]
    objects: Vec<ObjectEntry>,
}

/// A static part: a scene name, or a scene with a scale and a place.
#[derive(Deserialize)]
#[serde(untagged)]
enum StaticEntry {
    Name(String),
    Placed(Placed),
}

impl StaticEntry {
    fn into_placed(self) -> Placed {
        match self {
            StaticEntry::Name(scene) => Placed {
                scene,
                scale: 1.0,
                at: [0.0; 3],
            },
            StaticEntry::Placed(placed) => placed,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Placed {
    scene: String,
    #[serde(default = "one")]
    scale: f64,
    #[serde(default)]
    at: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectEntry {
    scene: String,
    #[serde(default = "one")]
    scale: f64,
    motion: MotionEntry,
}

fn one() -> f64 {
    1.0
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
enum MotionEntry {
    Orbit {
        centre: [f64; 3],
        #[serde(default = "up")]
        axis: [f64; 3],
        radius: f64,
        period: f64,
        #[serde(default)]
        phase: f64,
    },
    Spin {
        centre: [f64; 3],
        #[serde(default = "up")]
        axis: [f64; 3],
        period: f64,
        #[serde(default)]
        phase: f64,
    },
    Keyframes(Vec<KeyframeEntry>),
}

fn up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct KeyframeEntry {
    time: f64,
    #[serde(default)]
    at: [f64; 3],
    #[serde(default = "up")]
    axis: [f64; 3],
    #[serde(default)]
    degrees: f64,
}

impl MotionEntry {
    fn into_motion(self) -> Motion {
        let v = DVec3::from_array;
        match self {
            MotionEntry::Orbit {
                centre,
                axis,
                radius,
                period,
                phase,
            } => Motion::Orbit {
                centre: v(centre),
                axis: v(axis),
                radius,
                period,
                phase,
            },
            MotionEntry::Spin {
                centre,
                axis,
                period,
                phase,
            } => Motion::Spin {
                centre: v(centre),
                axis: v(axis),
                period,
                phase,
            },
            MotionEntry::Keyframes(frames) => Motion::Keyframes(
                frames
                    .into_iter()
                    .map(|k| Keyframe {
                        time: k.time,
                        pose: RigidPose {
                            rotation: DQuat::from_axis_angle(
                                v(k.axis).normalize_or(DVec3::Y),
                                k.degrees.to_radians(),
                            ),
                            translation: v(k.at),
                        },
                    })
                    .collect(),
            ),
        }
    }
}

/// The built-in animated scenes: name and description.
pub const ANIMATED_SCENES: &[(&str, &str)] = &[
    (
        "orbit",
        "two bunnies and two teapots orbiting and spinning through three piercing rectangles \
         and three cyclically overlapping bars on a floor, 12 s a period",
    ),
    (
        "straddle",
        "a long bar sliding through a wall, a second bar crossing it: each object's centre \
         lies on one side of a plane it straddles (where centre placement misorders), 4 s",
    ),
];

/// The generated animated scenes: pattern and description.
pub const GENERATED_ANIMATED_SCENES: &[(&str, &str)] = &[(
    "swarm:N[:S]",
    "N spheres (subdivided S times, 2 by default) orbiting through orbit's setting: what \
     the update time is measured against",
)];

/// The seconds `straddle`'s bars take to slide through the wall.
pub const STRADDLE_DURATION: f64 = 4.0;

/// The seconds after which every motion of `orbit` is where it started.
pub const ORBIT_PERIOD: f64 = 12.0;

/// A built-in animated scene by name, or `None` if there is none of that name.
#[must_use]
pub fn builtin(name: &str, options: &SceneOptions) -> Option<Result<AnimatedScene, LoadError>> {
    match name {
        "orbit" => Some(orbit(options)),
        "straddle" => Some(straddle(options)),
        _ => swarm(name, options),
    }
}

/// `straddle`: a wall, a bar through it and a bar through that bar. At time 0 the first
/// bar's centre is in front of the wall while a third of it reaches behind, and the second
/// bar's centre lies on one side of the first bar's faces while its ends pass both sides.
fn straddle(options: &SceneOptions) -> Result<AnimatedScene, LoadError> {
    let mut wall = SceneBuilder::new("wall");
    let grey = wall.material("wall", [0.7, 0.7, 0.65]);
    let at = |x: f64, y: f64| DVec3::new(x, y, 0.0);
    wall.face(
        vec![at(-2.0, 0.0), at(2.0, 0.0), at(2.0, 3.0), at(-2.0, 3.0)],
        grey,
    );
    let slide = |from: DVec3, to: DVec3, degrees: f64| {
        let turn = DQuat::from_axis_angle(DVec3::Y, degrees.to_radians());
        Motion::Keyframes(vec![
            Keyframe {
                time: 0.0,
                pose: RigidPose {
                    rotation: DQuat::IDENTITY,
                    translation: from,
                },
            },
            Keyframe {
                time: STRADDLE_DURATION,
                pose: RigidPose {
                    rotation: turn,
                    translation: to,
                },
            },
        ])
    };
    let bar = |name: &str, colour: [f32; 3], half: DVec3| -> Result<Scene, LoadError> {
        let mut bar = SceneBuilder::new(name);
        let material = bar.material(name, colour);
        bar.cuboid(
            DVec3::ZERO,
            [half * DVec3::X, half * DVec3::Y, half * DVec3::Z],
            material,
        );
        bar.finish(options)
    };
    let through_wall = bar("bar", [0.8, 0.3, 0.2], DVec3::new(0.3, 0.3, 1.5))?;
    let across = bar("crossbar", [0.2, 0.4, 0.8], DVec3::new(1.5, 0.2, 0.2))?;
    let parts = vec![
        Part::fixed(wall.finish(options)?, 1.0, DVec3::ZERO),
        Part::moving(
            through_wall,
            1.0,
            slide(DVec3::new(0.0, 1.5, 0.6), DVec3::new(0.3, 1.5, -0.6), 30.0),
        ),
        Part::moving(
            across,
            1.0,
            slide(
                DVec3::new(0.4, 1.65, 1.3),
                DVec3::new(-0.2, 1.65, -0.4),
                -40.0,
            ),
        ),
    ];
    Ok(AnimatedScene::new("straddle", parts))
}

/// The centre the objects of `orbit` and `swarm` move around.
const ORBIT_CENTRE: DVec3 = DVec3::new(0.0, 2.0, 0.0);

/// The static setting of `orbit` and `swarm`: a floor, three rectangles piercing each
/// other pairwise at the centre, and three bars overlapping cyclically below it.
fn orbit_setting(options: &SceneOptions, name: &str) -> Result<Vec<Part>, LoadError> {
    let load = |scene: &str| load_part(Path::new("."), scene, options, name);
    let mut floor = SceneBuilder::new("floor");
    let grey = floor.material("floor", [0.55, 0.55, 0.5]);
    let corner = |x: f64, z: f64| DVec3::new(x, 0.0, z);
    floor.face(
        vec![
            corner(-4.5, -4.5),
            corner(-4.5, 4.5),
            corner(4.5, 4.5),
            corner(4.5, -4.5),
        ],
        grey,
    );
    Ok(vec![
        Part::fixed(floor.finish(options)?, 1.0, DVec3::ZERO),
        Part::fixed(load("crossing")?, 1.4, ORBIT_CENTRE),
        Part::fixed(load("cyclic")?, 0.8, DVec3::new(0.0, 0.6, 0.0)),
    ])
}

/// A moving object of about `size` across (its bounding box's diagonal).
fn sized(scene: Scene, size: f64, motion: Motion) -> Part {
    let diagonal = (scene.bounds().max() - scene.bounds().min()).length();
    Part::moving(scene, size / diagonal.max(f64::MIN_POSITIVE), motion)
}

/// An orbit about [`ORBIT_CENTRE`] making `turns` turns a period of `orbit`.
fn orbit_motion(axis: DVec3, radius: f64, turns: f64, phase: f64) -> Motion {
    Motion::Orbit {
        centre: ORBIT_CENTRE,
        axis,
        radius,
        period: ORBIT_PERIOD / turns,
        phase,
    }
}

/// `orbit`: the static setting has piercing and cyclic geometry; the objects pass through
/// its planes and through each other over one period.
fn orbit(options: &SceneOptions) -> Result<AnimatedScene, LoadError> {
    let load = |name: &str| load_part(Path::new("."), name, options, "orbit");
    // Each mesh read once, used twice.
    let (bunny, teapot) = (load("bunny")?, load("teapot")?);
    let mut parts = orbit_setting(options, "orbit")?;
    parts.extend([
        sized(bunny.clone(), 2.4, orbit_motion(DVec3::Y, 2.2, 1.0, 0.0)),
        sized(
            bunny,
            2.0,
            orbit_motion(DVec3::new(1.0, 1.0, 0.0), 1.9, 2.0, 0.5),
        ),
        sized(teapot.clone(), 2.2, orbit_motion(DVec3::X, 1.6, 1.0, 0.25)),
        sized(
            teapot,
            1.8,
            Motion::Spin {
                centre: ORBIT_CENTRE,
                axis: DVec3::new(0.0, 1.0, 1.0),
                period: ORBIT_PERIOD / 3.0,
                phase: 0.0,
            },
        ),
    ]);
    Ok(AnimatedScene::new("orbit", parts))
}

/// The most objects `swarm:N` takes, and the finest sphere.
const SWARM_LIMITS: (usize, u32) = (4096, 5);

/// `swarm:N[:S]`: `orbit`'s setting with `N` spheres (each subdivided `S` times, 2 by
/// default: 20 * 4^S triangles) on orbits of varied axes, radii and phases, through the
/// static planes and each other. `None` if the name is not of that form.
fn swarm(name: &str, options: &SceneOptions) -> Option<Result<AnimatedScene, LoadError>> {
    let parameters = name.strip_prefix("swarm:")?;
    let bad = |why: String| LoadError::new(name, None, LoadErrorKind::BadParameter(why));
    let fields: Vec<&str> = parameters.split(':').collect();
    let (max_count, max_subdivisions) = SWARM_LIMITS;
    let count = fields[0]
        .parse::<usize>()
        .ok()
        .filter(|n| (1..=max_count).contains(n));
    let Some(count) = count else {
        return Some(Err(bad(format!(
            "the number of spheres must be an integer from 1 to {max_count}"
        ))));
    };
    let subdivisions = match fields.get(1) {
        None => Some(2),
        Some(s) => s.parse::<u32>().ok().filter(|&s| s <= max_subdivisions),
    };
    let Some(subdivisions) = subdivisions.filter(|_| fields.len() <= 2) else {
        return Some(Err(bad(format!(
            "the subdivisions (after a second colon, and nothing after them) must be an \
             integer up to {max_subdivisions}"
        ))));
    };
    Some((|| {
        let mut sphere = super::generate::sphere(subdivisions);
        sphere.rename("sphere");
        let sphere = sphere.finish(options)?;
        let mut parts = orbit_setting(options, name)?;
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        for i in 0..count {
            // Axes spread over the sphere of directions (a Fibonacci lattice).
            let fraction = (i as f64 + 0.5) / count as f64;
            let (y, around) = (1.0 - 2.0 * fraction, golden * i as f64);
            let r = (1.0 - y * y).sqrt();
            let axis = DVec3::new(r * around.cos(), y, r * around.sin());
            let radius = 1.2 + 1.6 * ((i as f64 * 0.618_034) % 1.0);
            let turns = 1.0 + (i % 3) as f64;
            parts.push(sized(
                sphere.clone(),
                0.9,
                orbit_motion(axis, radius, turns, fraction),
            ));
        }
        Ok(AnimatedScene::new(name, parts))
    })())
}
