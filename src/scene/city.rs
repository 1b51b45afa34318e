//! `city:N`: a depth-complex scene, an `N x N` grid of city blocks seen from a street,
//! where most polygons are hidden from any eye.

use glam::DVec3;

use super::SceneBuilder;
use super::builder::cuboid_quads;
use crate::geom::MaterialId;
use crate::rng::SplitMix64;

/// A block's side, in scene units (metres, say).
const BLOCK: f64 = 40.0;
/// A street's width.
const STREET: f64 = 12.0;
/// The yard between the four buildings of a block.
const YARD: f64 = 4.0;
/// A storey's height.
const STOREY: f64 = 3.5;
/// Fewest and most storeys.
const STOREYS: (usize, usize) = (3, 24);
/// How far a bay stands out of its wall, how wide and how high it is.
const BAY: (f64, f64, f64) = (0.8, 4.0, 2.4);
/// Eye height of the default camera.
const EYE_HEIGHT: f64 = 1.7;

/// The materials of a city.
struct Palette {
    walls: Vec<MaterialId>,
    roof: MaterialId,
    bay: MaterialId,
}

/// `city:N[:SEED]`: an `N x N` grid of blocks between streets, on a ground plane. Each
/// block holds four buildings of 3 to 24 storeys (drawn from `seed`), each its four walls
/// and a flat roof, with a bay (an open box standing out of the wall) in the middle of
/// each wall every third storey. `city:24` has about 200,000 polygons. The default camera
/// stands in the middle street at eye height, looking down it.
#[must_use]
pub fn city(n: usize, seed: u64) -> SceneBuilder {
    let n = n.max(1);
    let mut rng = SplitMix64::new(seed);
    let mut b = SceneBuilder::new("city");
    let ground = b.material("street", [0.62, 0.62, 0.6]);
    let walls = [
        [0.78, 0.72, 0.62],
        [0.62, 0.64, 0.70],
        [0.70, 0.55, 0.48],
        [0.85, 0.82, 0.74],
    ];
    let palette = Palette {
        walls: walls
            .iter()
            .enumerate()
            .map(|(i, &c)| b.material(format!("wall{i}"), c))
            .collect(),
        roof: b.material("roof", [0.35, 0.30, 0.28]),
        bay: b.material("bay", [0.25, 0.33, 0.42]),
    };
    let pitch = BLOCK + STREET;
    let extent = n as f64 * pitch + STREET;
    let at = |x: f64, z: f64| DVec3::new(x, 0.0, z);
    b.face(
        vec![
            at(0.0, 0.0),
            at(0.0, extent),
            at(extent, extent),
            at(extent, 0.0),
        ],
        ground,
    );
    let lot = (BLOCK - YARD) / 2.0;
    for i in 0..n {
        for j in 0..n {
            let corner = at(STREET + i as f64 * pitch, STREET + j as f64 * pitch);
            for (a, c) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                let inset = rng.range(1.0, 4.0);
                let min =
                    corner + DVec3::new(a * (lot + YARD) + inset, 0.0, c * (lot + YARD) + inset);
                let storeys = rng.below(STOREYS.1 - STOREYS.0 + 1) + STOREYS.0;
                let wall = palette.walls[rng.below(palette.walls.len())];
                building(&mut b, (min, lot - 2.0 * inset), storeys, wall, &palette);
            }
        }
    }
    // In the middle street running along z, at one end, looking down it, a little to one
    // side and down (straight along it, a headlight would light only what faces it).
    let street = (n / 2) as f64 * pitch + STREET / 2.0;
    let eye = DVec3::new(street, EYE_HEIGHT, STREET / 2.0);
    let target = DVec3::new(street + STREET / 4.0, 0.0, STREET / 2.0 + 3.0 * pitch);
    b.set_default_view(eye, target);
    b
}

/// A building on a square footprint (`min` corner, side): walls and a flat roof, and a
/// bay in the middle of each wall every third storey.
fn building(
    b: &mut SceneBuilder,
    (min, side): (DVec3, f64),
    storeys: usize,
    wall: MaterialId,
    palette: &Palette,
) {
    let height = storeys as f64 * STOREY;
    let half = DVec3::new(side / 2.0, height / 2.0, side / 2.0);
    let centre = min + half;
    // Open at the bottom, where it stands on the ground.
    let shell = |outward: DVec3| if outward.y > 0.0 { palette.roof } else { wall };
    open_box(b, centre, half, DVec3::NEG_Y, shell);
    let (depth, width, tall) = BAY;
    for storey in (1..storeys).step_by(3) {
        let y = storey as f64 * STOREY + (STOREY - tall) / 2.0 + tall / 2.0;
        for outward in [DVec3::X, DVec3::NEG_X, DVec3::Z, DVec3::NEG_Z] {
            let along = DVec3::new(outward.z.abs(), 0.0, outward.x.abs());
            let face = centre + outward * (side / 2.0 + depth / 2.0);
            let bay_centre = DVec3::new(face.x, y, face.z);
            let bay_half =
                along * (width / 2.0) + DVec3::Y * (tall / 2.0) + outward.abs() * (depth / 2.0);
            // Open at the back, where it meets the wall.
            open_box(b, bay_centre, bay_half, -outward, |_| palette.bay);
        }
    }
}

/// The faces of an axis-aligned box (centre, half extents) but the one facing `open`,
/// each in the material `material` gives for the way it faces.
fn open_box(
    b: &mut SceneBuilder,
    centre: DVec3,
    half: DVec3,
    open: DVec3,
    material: impl Fn(DVec3) -> MaterialId,
) {
    let axes = [DVec3::X * half.x, DVec3::Y * half.y, DVec3::Z * half.z];
    for quad in cuboid_quads(centre, axes) {
        let outward = (quad.iter().copied().sum::<DVec3>() / 4.0 - centre).normalize_or_zero();
        if outward.dot(open) > 0.5 {
            continue;
        }
        b.face(quad.to_vec(), material(outward.round()));
    }
}
