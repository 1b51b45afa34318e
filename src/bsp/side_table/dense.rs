//! Dense tallies: a rollout node's counts for every plane of its table at once.
//!
//! Near the top of a rollout a node holds most of the table's polygons, so nearly every
//! plane of the table is one of its candidates. There a count per plane in flat arrays,
//! corrected by each polygon the node lacks against its parent (that polygon's codes
//! against every plane, one byte each, read in one sweep), costs a few instructions per
//! plane. The sparse candidate lists of `Rollout::choose` look each candidate up in its
//! row instead, a cache line per candidate and polygon; they stay the cheaper choice
//! lower down, where a node holds few of the table's planes.

use super::{BACK, BOTH, FRONT};

/// Per plane of a side table, what it does to one rollout node's polygons.
#[derive(Clone, Debug, Default)]
pub(super) struct DenseTally {
    /// Polygons wholly in front, less those wholly behind: the sparse lists'
    /// `front - back`, since a spanning polygon counts on both sides.
    lean: Vec<i32>,
    /// Polygons the plane spans.
    spans: Vec<i32>,
    /// The node's polygons whose own plane it is: the node's candidates are the planes
    /// where this is positive.
    own: Vec<i32>,
}

/// The weighted rule's least cost among a dense tally's candidates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Cheapest {
    /// The first plane (in table order) of least cost.
    pub plane: u32,
    pub cost: f64,
    /// Whether any candidate splits a polygon (if none does, nothing below will).
    pub any_splits: bool,
}

impl DenseTally {
    /// Empties the tally for reuse, keeping its storage.
    pub fn reset(&mut self, planes: usize) {
        for counts in [&mut self.lean, &mut self.spans, &mut self.own] {
            counts.clear();
            counts.resize(planes, 0);
        }
    }

    /// Makes this tally a copy of `other`, keeping its storage.
    pub fn copy_from(&mut self, other: &DenseTally) {
        self.lean.clone_from(&other.lean);
        self.spans.clone_from(&other.spans);
        self.own.clone_from(&other.own);
    }

    /// A tally from per-plane counts of wholly in front, behind and spanning polygons,
    /// and of polygons in each plane.
    pub fn from_counts(counts: impl Iterator<Item = ([usize; 3], usize)>) -> Self {
        let mut tally = Self::default();
        for ([front, back, spans], own) in counts {
            tally.lean.push(front as i32 - back as i32);
            tally.spans.push(spans as i32);
            tally.own.push(own as i32);
        }
        tally
    }

    /// Counts one more polygon, with side codes `codes` (one per plane) and own plane
    /// `own_plane`.
    pub fn add(&mut self, codes: &[u8], own_plane: u32) {
        self.apply::<1>(codes, own_plane);
    }

    /// Counts one polygon less (see [`DenseTally::add`]).
    pub fn remove(&mut self, codes: &[u8], own_plane: u32) {
        self.apply::<-1>(codes, own_plane);
    }

    /// Branch-free over the planes, so that the loop runs in vector registers.
    fn apply<const SIGN: i32>(&mut self, codes: &[u8], own_plane: u32) {
        let n = self.lean.len();
        let (lean, spans, codes) = (&mut self.lean[..n], &mut self.spans[..n], &codes[..n]);
        for ((lean, spans), &code) in lean.iter_mut().zip(spans.iter_mut()).zip(codes) {
            let front = i32::from(code == FRONT);
            let back = i32::from(code == BACK);
            *lean += SIGN * (front - back);
            *spans += SIGN * i32::from(code == BOTH);
        }
        self.own[own_plane as usize] += SIGN;
    }

    /// How many polygons `plane` spans.
    pub fn splits(&self, plane: u32) -> usize {
        self.spans[plane as usize] as usize
    }

    /// Plane `plane`'s weighted cost `weight * splits + |front - back|`: the same `f64`
    /// expression as the sparse lists', so the two agree exactly.
    pub fn cost(&self, plane: u32, weight: f64) -> f64 {
        let p = plane as usize;
        weight * f64::from(self.spans[p]) + f64::from(self.lean[p].unsigned_abs())
    }

    /// The least weighted cost `weight * splits + |front - back|` among the candidates,
    /// and the first plane that has it; `None` if there are no candidates.
    pub fn cheapest(&self, weight: f64) -> Option<Cheapest> {
        let mut best: Option<Cheapest> = None;
        let mut any_splits = false;
        for (plane, (&own, &spans)) in self.own.iter().zip(&self.spans).enumerate() {
            if own <= 0 {
                continue;
            }
            any_splits |= spans > 0;
            let cost = self.cost(plane as u32, weight);
            if best.is_none_or(|b| cost < b.cost) {
                best = Some(Cheapest {
                    plane: plane as u32,
                    cost,
                    any_splits: false,
                });
            }
        }
        best.map(|b| Cheapest { any_splits, ..b })
    }

    /// Every candidate whose cost is exactly `cost` (see [`DenseTally::cheapest`]).
    pub fn costing(&self, cost: f64, weight: f64) -> Vec<u32> {
        (0..self.own.len())
            .filter(|&p| self.own[p] > 0 && self.cost(p as u32, weight) == cost)
            .map(|p| p as u32)
            .collect()
    }
}
