//! The polygons of one node as the scorer sees them: flat geometry in node order, and a
//! two-level hierarchy of bounding boxes so that a plane clear of a box counts all its
//! polygons at once.

use glam::DVec3;

use super::{Abandoned, LEAF_GROUP, Limit, NO_WITNESS, WITNESSES};
use crate::bsp::heuristic::PlaneScore;
use crate::geom::{Plane, PointSides, Polygon, Tolerance, sides_of};

/// A box bounding a run of the node's polygons (centre and half-size): `start..end`
/// indexes polygons for a lower-level group and lower-level groups for an upper-level
/// one; `count` is always the number of polygons inside.
#[derive(Clone, Copy, Debug)]
struct Group {
    center: DVec3,
    half: DVec3,
    start: u32,
    end: u32,
    count: u32,
}

/// The planes and vertices of every polygon of the build (by the builder's index), in
/// flat arrays: scoring reads them in node order, which is memory order, instead of
/// following each polygon's own allocation.
#[derive(Default)]
pub(crate) struct Geometry {
    planes: Vec<Plane>,
    points: Vec<DVec3>,
    ranges: Vec<(u32, u32)>,
}

impl Geometry {
    /// Appends a polygon's plane and vertices; its index is the number added before.
    pub(crate) fn push(&mut self, polygon: &Polygon) {
        let start = self.points.len() as u32;
        self.points.extend_from_slice(polygon.vertices());
        self.ranges.push((start, self.points.len() as u32));
        self.planes.push(*polygon.plane());
    }

    pub(super) fn vertices(&self, item: u32) -> &[DVec3] {
        let (start, end) = self.ranges[item as usize];
        &self.points[start as usize..end as usize]
    }

    pub(super) fn plane(&self, item: u32) -> &Plane {
        &self.planes[item as usize]
    }
}

/// The polygons of one node as the scorer sees them: in node order, with their bounding
/// spheres and the two-level sphere hierarchy. The buffers are kept from node to node.
#[derive(Default)]
pub(crate) struct NodeView {
    pub(super) items: Vec<u32>,
    /// The input index of each polygon (pieces inherit their face's): ties go to the lower.
    pub(super) order: Vec<u32>,
    centers: Vec<DVec3>,
    radii: Vec<f64>,
    leaves: Vec<Group>,
    tops: Vec<Group>,
}

impl NodeView {
    /// Fills the view with the polygons `items` (indices into the builder's arrays).
    pub(crate) fn fill(&mut self, items: &[u32], spheres: &[(DVec3, f64)], order: &[u32]) {
        self.items.clear();
        self.items.extend_from_slice(items);
        self.order.clear();
        self.order.extend(items.iter().map(|&i| order[i as usize]));
        self.centers.clear();
        self.centers
            .extend(items.iter().map(|&i| spheres[i as usize].0));
        self.radii.clear();
        self.radii
            .extend(items.iter().map(|&i| spheres[i as usize].1));
        let (centers, radii) = (&self.centers, &self.radii);
        fill_groups(&mut self.leaves, centers.len(), |r| {
            let count = r.len() as u32;
            (
                bound(r.map(|i| (centers[i], DVec3::splat(radii[i])))),
                count,
            )
        });
        let leaves = &self.leaves;
        fill_groups(&mut self.tops, leaves.len(), |r| {
            let count = leaves[r.clone()].iter().map(|g| g.count).sum();
            (bound(r.map(|i| (leaves[i].center, leaves[i].half))), count)
        });
    }

    pub(crate) fn len(&self) -> usize {
        self.items.len()
    }

    /// Which sides of `plane` the polygon at a view position reaches.
    #[inline]
    pub(super) fn sides(
        &self,
        geometry: &Geometry,
        position: usize,
        plane: &Plane,
        tolerance: Tolerance,
    ) -> PointSides {
        sides_of(geometry.vertices(self.items[position]), plane, tolerance)
    }

    /// Counts what `plane` does, giving up once it splits more than `limit.splits` (then
    /// the builder indices of the last polygons it split come back, as witnesses) or once
    /// its cost can only end strictly above `limit.cost`.
    pub(super) fn score(
        &self,
        geometry: &Geometry,
        plane: &Plane,
        tolerance: Tolerance,
        limit: &Limit,
    ) -> Result<PlaneScore, Abandoned> {
        let mut last_split = [NO_WITNESS; WITNESSES];
        let eps = tolerance.get();
        let mut score = PlaneScore {
            splits: 0,
            front: 0,
            back: 0,
        };
        let mut unseen = self.items.len();
        for top in &self.tops {
            if wholly(plane, top, eps, &mut score) {
                unseen -= top.count as usize;
                continue;
            }
            for group in &self.leaves[top.start as usize..top.end as usize] {
                unseen -= group.count as usize;
                if wholly(plane, group, eps, &mut score) {
                    continue;
                }
                // Spheres clear of the plane are counted without branching (which side
                // is as good as random); the rest are noted for a vertex test.
                let start = group.start as usize;
                let mut unsure = [0u8; LEAF_GROUP];
                let mut unsure_count = 0;
                for i in start..group.end as usize {
                    let d = plane.signed_distance(self.centers[i]);
                    let reach = self.radii[i] + eps;
                    let (front, back) = (d > reach, d < -reach);
                    score.front += usize::from(front);
                    score.back += usize::from(back);
                    unsure[unsure_count] = (i - start) as u8;
                    unsure_count += usize::from(!front && !back);
                }
                for &offset in &unsure[..unsure_count] {
                    let i = start + usize::from(offset);
                    match self.sides(geometry, i, plane, tolerance) {
                        PointSides::Front => score.front += 1,
                        PointSides::Back => score.back += 1,
                        PointSides::On => {}
                        PointSides::Both => {
                            last_split[score.splits % WITNESSES] = self.items[i];
                            score.splits += 1;
                            if score.splits > limit.splits {
                                return Err(Abandoned::Splits(last_split));
                            }
                            score.front += 1;
                            score.back += 1;
                        }
                    }
                }
                if limit.cannot_beat(&score, unseen) {
                    return Err(Abandoned::Cost);
                }
            }
        }
        Ok(score)
    }

    /// Whether the polygon at `position` spans `plane`.
    pub(super) fn spans(
        &self,
        geometry: &Geometry,
        position: usize,
        plane: &Plane,
        tolerance: Tolerance,
    ) -> bool {
        self.sides(geometry, position, plane, tolerance) == PointSides::Both
    }
}

/// If the group's sphere lies wholly on one side, counts its polygons there.
#[inline]
fn wholly(plane: &Plane, group: &Group, eps: f64, score: &mut PlaneScore) -> bool {
    let d = plane.signed_distance(group.center);
    // The box's extent along the normal: exact for a box, tighter than a sphere.
    let reach = plane.normal().abs().dot(group.half) + eps;
    let count = group.count as usize;
    if d > reach {
        score.front += count;
        true
    } else if d < -reach {
        score.back += count;
        true
    } else {
        false
    }
}

/// Splits `0..len` into runs of [`LEAF_GROUP`] and bounds each with `make`, which gives
/// the run's box (centre, half-size) and polygon count.
fn fill_groups(
    out: &mut Vec<Group>,
    len: usize,
    make: impl Fn(std::ops::Range<usize>) -> ((DVec3, DVec3), u32),
) {
    out.clear();
    out.extend((0..len.div_ceil(LEAF_GROUP)).map(|g| {
        let range = g * LEAF_GROUP..((g + 1) * LEAF_GROUP).min(len);
        let (start, end) = (range.start as u32, range.end as u32);
        let ((center, half), count) = make(range);
        Group {
            center,
            half,
            start,
            end,
            count,
        }
    }));
}

/// The box (centre, half-size) holding the given boxes.
fn bound(boxes: impl Iterator<Item = (DVec3, DVec3)>) -> (DVec3, DVec3) {
    let (lo, hi) = boxes.fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), (c, h)| (lo.min(c - h), hi.max(c + h)),
    );
    ((lo + hi) * 0.5, (hi - lo) * 0.5)
}
