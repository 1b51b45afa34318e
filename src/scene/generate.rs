//! Generated scene families, parameterised by size: `sphere:N`, `terrain:N`, `soup:N`,
//! `staircase:N`. Each is deterministic (a seeded generator where random).

use glam::DVec3;

use super::hard::hue_colour;
use super::{LoadError, LoadErrorKind, SceneBuilder};
use crate::rng::SplitMix64;

/// The generated families: name, parameter and description.
pub const GENERATED_SCENES: &[(&str, &str)] = &[
    (
        "sphere:N",
        "a closed icosphere subdivided N times (20 * 4^N triangles)",
    ),
    ("terrain:N", "an N x N height-field grid (2 N^2 triangles)"),
    (
        "soup:N[:SEED]",
        "N random, mutually piercing triangles in a cube (the worst case)",
    ),
    (
        "city:N[:SEED]",
        "an N x N grid of city blocks, buildings of 3 to 24 storeys with bays; seen from a \
         street (city:24: about 200,000 polygons)",
    ),
    (
        "staircase:N",
        "N quads along a convex arc: every tree over them is N levels deep",
    ),
];

/// The generated scene for `name:parameters`, `None` if the family is unknown.
pub(crate) fn generated(spec: &str) -> Option<Result<SceneBuilder, LoadError>> {
    let (family, parameters) = spec.split_once(':')?;
    let numbers: Vec<&str> = parameters.split(':').collect();
    let count = |i: usize, max: u64| -> Result<u64, LoadError> {
        numbers
            .get(i)
            .and_then(|s| s.parse::<u64>().ok())
            .filter(|&n| n <= max)
            .ok_or_else(|| {
                bad(
                    spec,
                    &format!("parameter {} must be an integer up to {max}", i + 1),
                )
            })
    };
    let built = match family {
        "sphere" => count(0, 9).map(|n| sphere(n as u32)),
        "terrain" => count(0, 2000).map(|n| terrain(n.max(1) as usize)),
        "soup" => count(0, 10_000_000).and_then(|n| {
            let seed = if numbers.len() > 1 {
                count(1, u64::MAX)?
            } else {
                1
            };
            Ok(soup(n.max(1) as usize, seed))
        }),
        "staircase" => count(0, 10_000_000).map(|n| staircase(n.max(1) as usize)),
        "city" => count(0, 200).and_then(|n| {
            let seed = if numbers.len() > 1 {
                count(1, u64::MAX)?
            } else {
                1
            };
            Ok(super::city::city(n.max(1) as usize, seed))
        }),
        "cyclic" => count(0, 12).map(|n| super::hard::cyclic(n as usize)),
        "pierce" => count(0, 10_000).map(|n| super::hard::pierce(n as usize)),
        "coplanar" => count(0, 10_000).map(|n| super::hard::coplanar(n as usize)),
        "slivers" => count(0, 1_000_000).map(|n| super::hard::slivers(n as usize)),
        "near-coplanar" => count(0, 12).map(|k| super::hard::near_coplanar(k as u32)),
        "far" => count(0, 12).map(|e| super::hard::far(e as u32)),
        _ => return None,
    };
    Some(built.map(|mut b| {
        b.rename(spec);
        b
    }))
}

fn bad(spec: &str, why: &str) -> LoadError {
    LoadError::new(spec, None, LoadErrorKind::BadParameter(why.to_owned()))
}

/// An icosahedron with each triangle cut into four `subdivisions` times, pushed onto
/// the unit sphere: a closed, convex mesh.
pub fn sphere(subdivisions: u32) -> SceneBuilder {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut vertices: Vec<DVec3> = [
        (-1., t, 0.),
        (1., t, 0.),
        (-1., -t, 0.),
        (1., -t, 0.),
        (0., -1., t),
        (0., 1., t),
        (0., -1., -t),
        (0., 1., -t),
        (t, 0., -1.),
        (t, 0., 1.),
        (-t, 0., -1.),
        (-t, 0., 1.),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[usize; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut midpoints = std::collections::HashMap::new();
        let mut midpoint = |a: usize, b: usize, vertices: &mut Vec<DVec3>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                vertices.push(((vertices[a] + vertices[b]) * 0.5).normalize());
                vertices.len() - 1
            })
        };
        let mut next = Vec::with_capacity(faces.len() * 4);
        for [a, b, c] in faces {
            let ab = midpoint(a, b, &mut vertices);
            let bc = midpoint(b, c, &mut vertices);
            let ca = midpoint(c, a, &mut vertices);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    let mut b = SceneBuilder::new("sphere");
    let material = b.material("sphere", [0.85, 0.55, 0.3]);
    for [a, c, d] in faces {
        b.face(vec![vertices[a], vertices[c], vertices[d]], material);
    }
    b
}

/// An `n x n` grid of quads over `[-1, 1]^2`, each cut into two triangles, with a smooth
/// deterministic height: a mesh with many distinct, mostly non-parallel planes.
pub fn terrain(n: usize) -> SceneBuilder {
    let height = |x: f64, z: f64| {
        0.15 * (3.1 * x).sin() * (2.3 * z).cos() + 0.08 * (7.0 * x + 5.0 * z).sin()
    };
    let point = |i: usize, j: usize| {
        let (x, z) = (
            -1.0 + 2.0 * i as f64 / n as f64,
            -1.0 + 2.0 * j as f64 / n as f64,
        );
        DVec3::new(x, height(x, z), z)
    };
    let mut b = SceneBuilder::new("terrain");
    let material = b.material("grass", [0.45, 0.7, 0.35]);
    for i in 0..n {
        for j in 0..n {
            let (p00, p10, p11, p01) = (
                point(i, j),
                point(i + 1, j),
                point(i + 1, j + 1),
                point(i, j + 1),
            );
            b.face(vec![p00, p01, p11], material);
            b.face(vec![p00, p11, p10], material);
        }
    }
    b
}

/// `n` random triangles in the unit cube, each about as large as the cube's side over the
/// cube root of `n` times four, so that they pierce each other: the case where
/// auto-partitions make quadratically many fragments.
pub fn soup(n: usize, seed: u64) -> SceneBuilder {
    let mut rng = SplitMix64::new(seed);
    let size = 4.0 / (n as f64).cbrt();
    let mut b = SceneBuilder::new("soup");
    let materials: Vec<_> = (0..6)
        .map(|i| {
            let hue = i as f32 / 6.0;
            b.material(format!("soup{i}"), hue_colour(hue))
        })
        .collect();
    for i in 0..n {
        let centre = DVec3::new(rng.unit(), rng.unit(), rng.unit());
        let corner = |rng: &mut SplitMix64| {
            centre
                + DVec3::new(
                    rng.range(-0.5, 0.5),
                    rng.range(-0.5, 0.5),
                    rng.range(-0.5, 0.5),
                ) * size
        };
        let points = vec![corner(&mut rng), corner(&mut rng), corner(&mut rng)];
        b.face(points, materials[i % materials.len()]);
    }
    b
}

/// A staircase of `n` steps, each a tread and a riser (`2n` quads), climbing along +x and
/// +y. Every step lies on one side of every earlier step's planes, so building in input
/// order (the `first` heuristic) makes a list `2n` levels deep, while fewest-splits, which
/// breaks its ties by balance, makes a shallow tree.
pub fn staircase(n: usize) -> SceneBuilder {
    let mut b = SceneBuilder::new("staircase");
    let tread = b.material("tread", [0.75, 0.65, 0.5]);
    let riser = b.material("riser", [0.55, 0.45, 0.35]);
    let (run, rise, width) = (1.0, 0.6, 3.0);
    for k in 0..n {
        let (x0, x1) = (k as f64 * run, (k + 1) as f64 * run);
        let (y0, y1) = (k as f64 * rise, (k + 1) as f64 * rise);
        let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        // Counter-clockwise seen from above, and from the -x side the climber faces.
        let tread_quad = [
            p(x0, y0, 0.),
            p(x0, y0, width),
            p(x1, y0, width),
            p(x1, y0, 0.),
        ];
        let riser_quad = [
            p(x1, y0, 0.),
            p(x1, y0, width),
            p(x1, y1, width),
            p(x1, y1, 0.),
        ];
        for (quad, material) in [(tread_quad, tread), (riser_quad, riser)] {
            b.face(quad.to_vec(), material);
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Classification;
    use crate::scene::SceneOptions;

    #[test]
    fn families_have_their_sizes() {
        let opts = SceneOptions::default();
        let sphere = sphere(2).finish(&opts).unwrap();
        assert_eq!(sphere.polygons().len(), 320);
        // Closed: every triangle faces outwards.
        for p in sphere.polygons() {
            assert!(p.plane().signed_distance(DVec3::ZERO) < 0.0);
        }
        assert_eq!(terrain(4).finish(&opts).unwrap().polygons().len(), 32);
        assert_eq!(soup(50, 3).finish(&opts).unwrap().stats().faces, 50);
        let stairs = staircase(10).finish(&opts).unwrap();
        assert_eq!(stairs.polygons().len(), 20);
        // Every later quad lies on one side of each earlier quad's plane.
        let eps = stairs.tolerance();
        for (i, p) in stairs.polygons().iter().enumerate() {
            for q in &stairs.polygons()[i + 1..] {
                let c = q.classify(p.plane(), eps);
                assert!(
                    matches!(c, Classification::Front | Classification::Back),
                    "{c:?}"
                );
            }
        }
    }

    #[test]
    fn parses_specs() {
        assert!(generated("sphere:1").unwrap().is_ok());
        assert!(generated("soup:10:7").unwrap().is_ok());
        assert!(generated("sphere:x").unwrap().is_err());
        assert!(generated("sphere:99").unwrap().is_err());
        assert!(generated("nothing:1").is_none());
        assert!(generated("plain").is_none());
    }
}
