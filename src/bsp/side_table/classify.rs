//! Classifying a side table's polygons against its planes: 64 polygons at a time, their
//! bounding spheres held coordinate by coordinate, so that one plane's distances to all 64
//! are computed in vector registers and only the polygons whose sphere meets the plane
//! are asked for their vertices.

use rayon::prelude::*;

use super::{BACK, BOTH, FRONT, ON};
use crate::geom::{Plane, PointSides, Polygon, Tolerance, sides_of};

/// The side code of `polygon` (with its bounding sphere) against `plane`, one pair at a
/// time: what [`classify_block`] computes for a block at once, and is tested against.
#[cfg(test)]
pub(super) fn classify(
    polygon: &Polygon,
    (center, radius): (glam::DVec3, f64),
    plane: &Plane,
    tolerance: Tolerance,
) -> u8 {
    // A bounding sphere clear of the plane decides without the vertices.
    let distance = plane.signed_distance(center);
    let reach = radius + tolerance.get();
    if distance > reach {
        FRONT
    } else if distance < -reach {
        BACK
    } else {
        code(sides_of(polygon.vertices(), plane, tolerance))
    }
}

/// The side code of a classification.
pub(super) fn code(sides: PointSides) -> u8 {
    match sides {
        PointSides::Front => FRONT,
        PointSides::Back => BACK,
        PointSides::On => ON,
        PointSides::Both => BOTH,
    }
}

/// Every polygon's side codes against every plane (its column, polygon by polygon), and
/// the side table's bitsets (see `SideTable::row`): 64 polygons at a time (blocks in
/// parallel), each block giving every plane one word of each bitset.
pub(super) fn classify_all(
    polygons: &[&Polygon],
    planes: &[Plane],
    tolerance: Tolerance,
) -> (Vec<u8>, Vec<u64>) {
    let words = polygons.len().div_ceil(64).max(1);
    let mut codes = vec![0u8; polygons.len() * planes.len()];
    let mut bits = vec![0u64; planes.len() * 3 * words];
    if planes.is_empty() {
        return (codes, bits);
    }
    let blocks: Vec<Vec<[u64; 3]>> = codes
        .par_chunks_mut(64 * planes.len())
        .zip(polygons.par_chunks(64))
        .map(|(codes, block)| classify_block_fastest(block, planes, tolerance, codes))
        .collect();
    for (w, block) in blocks.iter().enumerate() {
        for (plane, word) in block.iter().enumerate() {
            bits[plane * 3 * words + 3 * w..][..3].copy_from_slice(word);
        }
    }
    (codes, bits)
}

/// A side code not yet decided: the bounding sphere meets the plane.
const UNSURE: u8 = 4;

/// [`classify_block`], compiled for AVX2 where the processor has it: four distances to a
/// vector instead of two. The arithmetic is IEEE without fused operations either way, so
/// the codes are the same.
fn classify_block_fastest(
    block: &[&Polygon],
    planes: &[Plane],
    tolerance: Tolerance,
    codes: &mut [u8],
) -> Vec<[u64; 3]> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { classify_block_avx2(block, planes, tolerance, codes) };
    }
    classify_block(block, planes, tolerance, codes)
}

/// [`classify_block`] compiled for AVX2: to be called only where the processor has it
/// (which is why calling it takes `unsafe`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn classify_block_avx2(
    block: &[&Polygon],
    planes: &[Plane],
    tolerance: Tolerance,
    codes: &mut [u8],
) -> Vec<[u64; 3]> {
    classify_block(block, planes, tolerance, codes)
}

/// Classifies a block of at most 64 polygons against every plane into their columns
/// (`codes`, one after another), and gives each plane's front, back and spanning words.
///
/// The bounding spheres are held coordinate by coordinate, so that one plane's distances
/// to the whole block are computed in vector registers; the vertices are looked at only
/// where a sphere meets the plane. The sphere test and the vertex test are [`classify`]'s.
#[inline(always)] // into `classify_block_avx2`
fn classify_block(
    block: &[&Polygon],
    planes: &[Plane],
    tolerance: Tolerance,
    codes: &mut [u8],
) -> Vec<[u64; 3]> {
    const LANES: usize = 64;
    let (mut x, mut y, mut z) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
    // Lanes past the block's end are never clear of a plane, and are not written.
    let mut reach = [f64::INFINITY; LANES];
    for (j, polygon) in block.iter().enumerate() {
        let (center, radius) = polygon.bounding_sphere();
        (x[j], y[j], z[j]) = (center.x, center.y, center.z);
        reach[j] = radius + tolerance.get();
    }
    let count = planes.len();
    let mut words = Vec::with_capacity(count);
    let mut lane_codes = [0u8; LANES];
    for (p, plane) in planes.iter().enumerate() {
        let (n, d) = (plane.normal(), plane.d());
        for j in 0..LANES {
            // The same sum, in the same order, as `Plane::signed_distance`.
            let distance = n.x * x[j] + n.y * y[j] + n.z * z[j] + d;
            lane_codes[j] = if distance > reach[j] {
                FRONT
            } else if distance < -reach[j] {
                BACK
            } else {
                UNSURE
            };
        }
        // The few spheres that meet the plane: their polygons' vertices decide.
        let mut unsure = lanes_equal(&lane_codes, UNSURE);
        unsure &= if block.len() == LANES {
            u64::MAX
        } else {
            (1 << block.len()) - 1
        };
        while unsure != 0 {
            let j = unsure.trailing_zeros() as usize;
            unsure &= unsure - 1;
            lane_codes[j] = code(sides_of(block[j].vertices(), plane, tolerance));
        }
        for (j, &code) in lane_codes[..block.len()].iter().enumerate() {
            codes[j * count + p] = code;
        }
        let word = [FRONT, BACK, BOTH].map(|kind| lanes_equal(&lane_codes, kind));
        words.push(word);
    }
    words
}

/// A piece's vertices coordinate by coordinate in groups of four, for classifying it
/// against many planes: the last group is padded with the first vertex, which changes no
/// classification, so that every group is tested whole and without branches.
#[derive(Default)]
pub(super) struct PieceShape {
    groups: Vec<[[f64; 4]; 3]>,
}

impl PieceShape {
    /// Takes the vertices of one piece (at least one).
    pub(super) fn set(&mut self, vertices: &[glam::DVec3]) {
        self.groups.clear();
        for chunk in vertices.chunks(4) {
            let mut group = [[vertices[0].x; 4], [vertices[0].y; 4], [vertices[0].z; 4]];
            for (k, v) in chunk.iter().enumerate() {
                (group[0][k], group[1][k], group[2][k]) = (v.x, v.y, v.z);
            }
            self.groups.push(group);
        }
    }

    /// The piece's side code against `plane`: [`sides_of`]'s, with the same sums.
    #[inline]
    pub(super) fn code(&self, plane: &Plane, tolerance: Tolerance) -> u8 {
        let (n, d, eps) = (plane.normal(), plane.d(), tolerance.get());
        let (mut front, mut back) = (false, false);
        for [x, y, z] in &self.groups {
            for k in 0..4 {
                let distance = n.x * x[k] + n.y * y[k] + n.z * z[k] + d;
                front |= distance > eps;
                back |= distance < -eps;
            }
        }
        [ON, FRONT, BACK, BOTH][usize::from(front) | usize::from(back) << 1]
    }
}

/// The lanes (of 64) whose code is `value`, as bits.
#[inline(always)]
fn lanes_equal(codes: &[u8; 64], value: u8) -> u64 {
    let mut lanes = 0;
    for (chunk, bytes) in codes.chunks_exact(8).enumerate() {
        let mut word = [0u8; 8];
        word.copy_from_slice(bytes);
        lanes |= bytes_equal(u64::from_le_bytes(word), value) << (8 * chunk);
    }
    lanes
}

/// The positions of the bytes of `bytes` equal to `value`, in order: eight bytes tested
/// at once, where a test per byte would branch on each.
pub(super) fn positions_of(bytes: &[u8], value: u8) -> Vec<u32> {
    let mut positions = Vec::new();
    for (chunk, part) in bytes.chunks(8).enumerate() {
        let mut word = [!value; 8];
        word[..part.len()].copy_from_slice(part);
        let mut found = bytes_equal(u64::from_le_bytes(word), value);
        while found != 0 {
            positions.push(chunk as u32 * 8 + found.trailing_zeros());
            found &= found - 1;
        }
    }
    positions
}

/// The bytes of `bytes` equal to `value`: bit `i` for byte `i` (eight at once, in one
/// word, where a loop over the bytes would branch or shift each).
fn bytes_equal(bytes: u64, value: u8) -> u64 {
    const LOW7: u64 = 0x7F7F_7F7F_7F7F_7F7F;
    let x = bytes ^ (u64::from(value) * 0x0101_0101_0101_0101);
    // Bit 7 of each byte of `zero` is set exactly where that byte of `x` is zero: adding
    // 0x7F to its low bits carries into bit 7 unless they are all clear.
    let zero = !(((x & LOW7) + LOW7) | x | LOW7);
    // Gather the eight bits 7, 15, ..., 63 into the top byte, in order, then shift down.
    (zero >> 7).wrapping_mul(0x0102_0408_1020_4080) >> 56
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{SceneOptions, builtin};

    #[test]
    fn the_vector_build_of_a_block_classifies_as_the_portable_one() {
        let Some(Ok(scene)) = builtin("teapot", &SceneOptions::default()) else {
            panic!("no teapot");
        };
        let tolerance = scene.tolerance();
        let block: Vec<&Polygon> = scene.polygons().iter().take(64).collect();
        let planes: Vec<Plane> = scene.polygons().iter().map(|p| *p.plane()).collect();
        let mut portable = vec![0u8; block.len() * planes.len()];
        let mut fastest = portable.clone();
        let words = classify_block(&block, &planes, tolerance, &mut portable);
        assert_eq!(
            classify_block_fastest(&block, &planes, tolerance, &mut fastest),
            words
        );
        assert_eq!(portable, fastest);
        // Every kind of code was made, so each lane test was exercised.
        for kind in [FRONT, BACK, ON, BOTH] {
            assert!(portable.contains(&kind), "no code {kind}");
        }
    }

    #[test]
    fn a_piece_shape_classifies_as_its_vertices_do() {
        let Some(Ok(scene)) = builtin("teapot", &SceneOptions::default()) else {
            panic!("no teapot");
        };
        let tolerance = scene.tolerance();
        let planes: Vec<Plane> = scene.polygons().iter().map(|p| *p.plane()).collect();
        let mut shape = PieceShape::default();
        let mut seen = [false; 4];
        // Triangles, quadrilaterals and a ring of nine: one group, a full one, and three.
        let rings: Vec<Vec<glam::DVec3>> = scene
            .polygons()
            .iter()
            .take(40)
            .map(|p| p.vertices().to_vec())
            .chain([scene.polygons()[..3]
                .iter()
                .flat_map(|p| p.vertices().to_vec())
                .collect()])
            .collect();
        for ring in &rings {
            shape.set(ring);
            for plane in &planes {
                let expected = code(sides_of(ring, plane, tolerance));
                assert_eq!(shape.code(plane, tolerance), expected);
                seen[expected as usize] = true;
            }
        }
        assert_eq!(seen, [true; 4], "every code was made");
    }

    #[test]
    fn positions_of_finds_every_equal_byte_and_no_other() {
        // Lengths on either side of a word, and a last part word.
        for len in [0, 1, 7, 8, 9, 23] {
            let bytes: Vec<u8> = (0..len).map(|i| [3, 0, 3, 1, 2][i % 5]).collect();
            let expected: Vec<u32> = (0..len as u32)
                .filter(|&i| bytes[i as usize] == 3)
                .collect();
            assert_eq!(positions_of(&bytes, 3), expected);
        }
    }

    #[test]
    fn bytes_equal_marks_exactly_the_equal_bytes() {
        for bytes in [0u64, u64::MAX, 0x0001_0203_0405_0607, 0x8000_0080_7F01_00FF] {
            for value in [0u8, 1, 3, 4, 0x7F, 0x80, 0xFF] {
                let expected = bytes
                    .to_le_bytes()
                    .iter()
                    .enumerate()
                    .filter(|&(_, &b)| b == value)
                    .fold(0, |bits, (i, _)| bits | 1 << i);
                assert_eq!(bytes_equal(bytes, value), expected, "{bytes:x} {value}");
            }
        }
    }
}
