//! Scenes built to break hidden-surface methods, each parameterised:
//! `cyclic:N`, `pierce:N`, `coplanar:N`, `slivers:N`, `near-coplanar:K`, `far:E`,
//! `depth-range`. (`soup:N` and `staircase:N` are in [`generate`](super::generate).)

use glam::{DQuat, DVec3};

use super::builder::cuboid_quads;
use super::{Opacity, SceneBuilder};
use crate::rng::SplitMix64;

/// The hard-case families: name, parameter and what each breaks.
pub const HARD_SCENES: &[(&str, &str)] = &[
    (
        "cyclic:N",
        "N bars (3 to 12) overlapping in a cycle: no order of whole bars is right",
    ),
    (
        "pierce:N",
        "N quads through a common region, every pair piercing",
    ),
    (
        "coplanar:N",
        "N overlapping quads in one plane: a z-buffer z-fights",
    ),
    (
        "slivers:N",
        "N needle triangles, some thinner than a pixel, crossing at shallow angles",
    ),
    (
        "near-coplanar:K",
        "two quads crossing at 10^-K radians (K from 1 to 12)",
    ),
    (
        "far:E",
        "the crossing rectangles, 10^E units from the origin (E up to 12)",
    ),
    (
        "depth-range",
        "a 1 m box 3 m from the eye in front of a 100 km box 500 km away",
    ),
];

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// `n` bars along the edges of a regular n-gon in the x-y plane, each rising towards +z
/// from its tail to its head, so that at every corner the head of one bar lies over the
/// tail of the next: a cycle of `n` overlaps.
pub fn cyclic(n: usize) -> SceneBuilder {
    cyclic_bars(SceneBuilder::new("cyclic"), n, Opacity::OPAQUE)
}

/// The `n` bars of [`cyclic`], in this opacity, added to `b`.
pub(crate) fn cyclic_bars(mut b: SceneBuilder, n: usize, opacity: Opacity) -> SceneBuilder {
    let n = n.clamp(3, 12);
    let radius = 2.0;
    let rise = 0.45;
    let corner = |k: usize| {
        let a = std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::TAU / n as f64;
        v(radius * a.cos(), radius * a.sin(), 0.0)
    };
    for i in 0..n {
        let hue = i as f32 / n as f32;
        let material = b.translucent_material(format!("bar{i}"), hue_colour(hue), opacity);
        let tail = corner(i) - DVec3::Z * rise;
        let head = corner(i + 1) + DVec3::Z * rise;
        let along = (head - tail).normalize();
        let across = along.cross(DVec3::Z).normalize();
        let up = across.cross(along);
        let half_length = 0.5 * (head - tail).length() + 0.6;
        b.cuboid(
            0.5 * (head + tail),
            [along * half_length, across * 0.3, up * 0.12],
            material,
        );
    }
    b
}

/// `n` 2x1 quads centred near the origin, each turned by a seeded random rotation: every
/// pair pierces the other.
pub fn pierce(n: usize) -> SceneBuilder {
    let mut b = SceneBuilder::new("pierce");
    let mut rng = SplitMix64::new(7);
    for i in 0..n.max(2) {
        let material = b.material(format!("blade{i}"), hue_colour(i as f32 / n.max(2) as f32));
        let axis = DVec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        let rotation = DQuat::from_axis_angle(
            axis.normalize_or(DVec3::Y),
            rng.range(0.0, std::f64::consts::PI),
        );
        let centre = DVec3::new(
            rng.range(-0.2, 0.2),
            rng.range(-0.2, 0.2),
            rng.range(-0.2, 0.2),
        );
        let corners = [
            v(-1., -0.5, 0.),
            v(1., -0.5, 0.),
            v(1., 0.5, 0.),
            v(-1., 0.5, 0.),
        ];
        b.face(
            corners.iter().map(|&c| centre + rotation * c).collect(),
            material,
        );
    }
    b
}

/// `n` unit quads in the plane z = 0, each shifted a third of a unit from the last, so
/// that each overlaps its neighbours: exactly coplanar, where a z-buffer's depth ties
/// decide nothing and the BSP's documented order decides everything.
pub fn coplanar(n: usize) -> SceneBuilder {
    let mut b = SceneBuilder::new("coplanar");
    for i in 0..n.max(2) {
        let material = b.material(format!("sheet{i}"), hue_colour(i as f32 / n.max(2) as f32));
        let (x, y) = (i as f64 / 3.0, (i % 3) as f64 / 4.0);
        b.face(
            vec![
                v(x, y, 0.),
                v(x + 1., y, 0.),
                v(x + 1., y + 1., 0.),
                v(x, y + 1., 0.),
            ],
            material,
        );
    }
    b
}

/// `n` needles: triangles one unit long and from 1e-2 down to 1e-5 wide, fanned across
/// each other at shallow angles and shallow tilts.
pub fn slivers(n: usize) -> SceneBuilder {
    let mut b = SceneBuilder::new("slivers");
    let mut rng = SplitMix64::new(3);
    let material = b.material("needle", [0.8, 0.7, 0.3]);
    for _ in 0..n.max(1) {
        let width = 10f64.powf(rng.range(-5.0, -2.0));
        let angle = rng.range(-0.3, 0.3);
        let tilt = rng.range(-0.2, 0.2);
        let dir = v(angle.cos(), angle.sin(), tilt);
        let side = v(-angle.sin(), angle.cos(), 0.0) * width;
        let start = v(
            rng.range(-0.5, 0.5),
            rng.range(-0.5, 0.5),
            rng.range(-0.1, 0.1),
        );
        b.face(vec![start - side, start + side, start + dir], material);
    }
    b
}

/// Two 2x2 quads crossing along the x axis at an angle of `10^-k` radians: the second is
/// the first turned about the x axis. Below the tolerance they count as one plane.
pub fn near_coplanar(k: u32) -> SceneBuilder {
    let mut b = SceneBuilder::new("near-coplanar");
    let angle = 10f64.powi(-(k.clamp(1, 12) as i32));
    let flat = [
        v(-1., 0., -1.),
        v(1., 0., -1.),
        v(1., 0., 1.),
        v(-1., 0., 1.),
    ];
    let turn = DQuat::from_rotation_x(angle);
    let red = b.material("flat", [0.9, 0.3, 0.25]);
    b.face(flat.to_vec(), red);
    let blue = b.material("turned", [0.25, 0.4, 0.9]);
    // Wound the other way round, so that it faces down where the flat one faces up.
    b.face(flat.iter().rev().map(|&c| turn * c).collect(), blue);
    b
}

/// The `crossing` rectangles moved `10^e` units from the origin along (1, 1, 1).
pub fn far(e: u32) -> SceneBuilder {
    let offset = DVec3::splat(10f64.powi(e.min(12) as i32));
    let mut b = SceneBuilder::new("far");
    let (long, short) = (1.618, 1.0);
    let rectangles = [
        [
            v(-long, -short, 0.),
            v(long, -short, 0.),
            v(long, short, 0.),
            v(-long, short, 0.),
        ],
        [
            v(0., -long, -short),
            v(0., long, -short),
            v(0., long, short),
            v(0., -long, short),
        ],
        [
            v(-short, 0., -long),
            v(-short, 0., long),
            v(short, 0., long),
            v(short, 0., -long),
        ],
    ];
    for (i, corners) in rectangles.iter().enumerate() {
        let material = b.material(format!("rect{i}"), hue_colour(i as f32 / 3.0));
        b.face(corners.iter().map(|&c| c + offset).collect(), material);
    }
    b
}

/// A 1 m cube 3 m in front of the origin (where the eye goes) and a 100 km cube 500 km
/// behind it: with the near plane at 1 mm, a depth range of nine orders of magnitude,
/// where 32-bit depth cannot tell the big cube's faces apart. (A smaller near cube would
/// be thinner than the default tolerance, a millionth of this scene's 170 km diagonal.)
pub fn depth_range() -> SceneBuilder {
    let mut b = SceneBuilder::new("depth-range");
    let small = b.material("near", [0.9, 0.5, 0.2]);
    let big = b.material("far", [0.3, 0.5, 0.9]);
    let near_box = cuboid_quads(
        v(0.3, 0.2, -3.0),
        [DVec3::X * 0.5, DVec3::Y * 0.5, DVec3::Z * 0.5],
    );
    for quad in near_box {
        b.face(quad.to_vec(), small);
    }
    let turn = DQuat::from_rotation_y(0.5) * DQuat::from_rotation_x(0.3);
    let half = 5.0e4;
    let far_box = cuboid_quads(
        v(0.0, 0.0, -5.0e5),
        [
            turn * DVec3::X * half,
            turn * DVec3::Y * half,
            turn * DVec3::Z * half,
        ],
    );
    for quad in far_box {
        b.face(quad.to_vec(), big);
    }
    b
}

/// A saturated colour for a hue in `[0, 1)`.
pub(crate) fn hue_colour(hue: f32) -> [f32; 3] {
    let channel = |offset: f32| {
        let x = (hue + offset).fract() * 6.0;
        (2.0 - (x - 3.0).abs()).clamp(0.0, 1.0) * 0.7 + 0.2
    };
    [channel(0.0), channel(2.0 / 3.0), channel(1.0 / 3.0)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Classification;
    use crate::scene::SceneOptions;

    #[test]
    fn hard_scenes_have_what_they_promise() {
        let opts = SceneOptions::default();
        assert_eq!(cyclic(5).finish(&opts).unwrap().polygons().len(), 30);
        let pierce = pierce(6).finish(&opts).unwrap();
        let spanning = pierce.polygons().iter().filter(|p| {
            pierce.polygons()[0].classify(p.plane(), pierce.tolerance()) == Classification::Spanning
        });
        assert!(spanning.count() >= 3, "the first blade pierces most others");
        let flat = coplanar(4).finish(&opts).unwrap();
        for p in flat.polygons() {
            assert!(matches!(
                p.classify(flat.polygons()[0].plane(), flat.tolerance()),
                Classification::Coplanar(_)
            ));
        }
        let slivers = slivers(50).finish(&opts).unwrap();
        assert!(
            slivers.polygons().len() >= 45,
            "few are thinner than the tolerance"
        );
        let far = far(9).finish(&opts).unwrap();
        assert!(far.bounds().min().x > 1e9 - 2.0);
        let depth = depth_range().finish(&opts).unwrap();
        assert_eq!(depth.polygons().len(), 12);
    }

    #[test]
    fn near_coplanar_quads_merge_only_below_the_tolerance() {
        let opts = SceneOptions::default();
        for (k, coplanar) in [(3, false), (9, true)] {
            let s = near_coplanar(k).finish(&opts).unwrap();
            let c = s.polygons()[1].classify(s.polygons()[0].plane(), s.tolerance());
            assert_eq!(
                matches!(c, Classification::Coplanar(_)),
                coplanar,
                "k = {k}: {c:?}"
            );
        }
    }
}
