//! What scoring remembers from node to node: witnesses, split bounds, exact scores to
//! carry down, and sampling priorities (see the module docs of `select`).

use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

use rustc_hash::FxHashSet;

use super::view::{Geometry, NodeView};
use super::{NO_WITNESS, WITNESSES};
use crate::bsp::heuristic::PlaneScore;
use crate::geom::{Plane, PointSides, Tolerance, sides_of};
use crate::rng::SplitMix64;

/// What scoring remembers from node to node, for every polygon of the build (by the
/// builder's index): polygons known to span its plane (its witnesses), an upper bound on
/// how many its plane splits, its plane's exact score in the last node that scored it, and
/// where it sits in the current node's view.
pub(crate) struct ScoreMemory {
    witness: Vec<[AtomicU32; WITNESSES]>,
    node: Vec<u32>,
    position: Vec<u32>,
    /// The node whose membership `node` and `position` describe (or [`NOT_A_NODE`]).
    current: u32,
    /// The node being scored.
    current_node: u32,
    /// Per input polygon, the last node that took one of its fragments as a candidate.
    face_seen: Vec<u32>,
    /// The exact planes (as bits) the current node has a candidate for.
    planes_seen: FxHashSet<[u64; 4]>,
    /// Per polygon, the exact split count of its plane when last fully scored: an upper
    /// bound on the count in any node below.
    split_bound: Vec<AtomicU32>,
    /// Per polygon, its plane's exact score in the node `exact_node` names.
    exact_node: Vec<AtomicU32>,
    exact_counts: Vec<AtomicU64>,
    /// The current node's parent and the polygons the parent had that the current node
    /// has not, when that is all that changed (the parent split nothing).
    pub(super) derive: Option<(u32, Vec<u32>)>,
    /// The current node's candidates (view positions): the first polygon of each exact
    /// plane, so that each distinct plane is scored once.
    pub(super) one_per_face: Vec<usize>,
    /// Per polygon, a random priority drawn from the build's seed: `sampled:K` takes a
    /// node's K polygons of lowest priority as its candidates.
    priority: Vec<u64>,
    seed: u64,
}

/// The sampling priority of the build's `index`-th polygon (pieces get the next indices).
fn draw_priority(seed: u64, index: u64) -> u64 {
    SplitMix64::for_stream(seed, index).next_u64()
}

/// A `current` node that no polygon is ever in: no witness applies.
const NOT_A_NODE: u32 = u32::MAX - 1;

impl ScoreMemory {
    /// Room for `n` polygons, none with a witness yet, with priorities drawn from `seed`.
    #[cfg(test)]
    pub(crate) fn new(n: usize, seed: u64) -> Self {
        Self::with_faces(n, n, seed)
    }

    /// Room for `n` polygons whose input indices run below `faces` (more than `n` when
    /// they are part of a larger build's input, see `fork`), none with a witness yet,
    /// with priorities drawn from `seed`.
    pub(crate) fn with_faces(n: usize, faces: usize, seed: u64) -> Self {
        Self {
            priority: (0..n as u64).map(|i| draw_priority(seed, i)).collect(),
            seed,
            witness: (0..n).map(|_| no_witnesses()).collect(),
            node: vec![u32::MAX; n],
            position: vec![0; n],
            current: u32::MAX,
            current_node: u32::MAX,
            face_seen: vec![u32::MAX; faces],
            planes_seen: FxHashSet::default(),
            split_bound: (0..n).map(|_| AtomicU32::new(u32::MAX)).collect(),
            exact_node: (0..n).map(|_| AtomicU32::new(NOT_A_NODE)).collect(),
            exact_counts: (0..n).map(|_| AtomicU64::new(0)).collect(),
            derive: None,
            one_per_face: Vec::new(),
        }
    }

    /// Room for one more polygon: a piece of `parent`, whose plane it shares and whose
    /// split bound it inherits.
    pub(crate) fn push_piece(&mut self, parent: u32) {
        self.witness.push(no_witnesses());
        self.node.push(u32::MAX);
        self.position.push(0);
        let bound = self.split_bound[parent as usize].load(Ordering::Relaxed);
        self.split_bound.push(AtomicU32::new(bound));
        self.exact_node.push(AtomicU32::new(NOT_A_NODE));
        self.exact_counts.push(AtomicU64::new(0));
        let index = self.priority.len() as u64;
        self.priority.push(draw_priority(self.seed, index));
    }

    /// The view positions of the node's `k` polygons of lowest priority, in view order.
    ///
    /// Every polygon's priority is an independent random draw, so these are a uniformly
    /// random k-subset of the node's polygons, as if drawn afresh, but a child keeps those
    /// of its parent's candidates that it holds. Most of a deep node's candidates were
    /// therefore scored in its parent, and their scores carry down (see the module docs).
    pub(super) fn lowest_priorities(&self, view: &NodeView, k: usize) -> Vec<usize> {
        let mut keyed: Vec<(u64, usize)> = view
            .items
            .iter()
            .enumerate()
            .map(|(position, &item)| (self.priority[item as usize], position))
            .collect();
        if k < keyed.len() {
            keyed.select_nth_unstable(k);
            keyed.truncate(k);
        }
        let mut chosen: Vec<usize> = keyed.into_iter().map(|(_, position)| position).collect();
        chosen.sort_unstable();
        chosen
    }

    pub(super) fn split_bound(&self, item: u32) -> u32 {
        self.split_bound[item as usize].load(Ordering::Relaxed)
    }

    /// Records which polygons make up the node about to be scored, where they sit, and
    /// the first of each input face (`order` gives each polygon's face).
    ///
    /// `derive` is the parent's node id and the polygons it had that this node has not,
    /// when the parent's partition split nothing (see the module docs).
    pub(crate) fn enter(
        &mut self,
        node: u32,
        items: &[u32],
        (order, geometry): (&[u32], &Geometry),
        exhaustive: bool,
        derive: Option<(u32, Vec<u32>)>,
    ) {
        self.one_per_face.clear();
        self.planes_seen.clear();
        self.derive = derive;
        self.current_node = node;
        self.current = node;
        for (position, &item) in items.iter().enumerate() {
            self.node[item as usize] = node;
            self.position[item as usize] = position as u32;
            if !exhaustive {
                continue;
            }
            // Pieces of one polygon share its plane: one look per input polygon, then
            // one candidate per exact plane (a planar face triangulated into many
            // triangles gives them all the same plane).
            let face = order[item as usize] as usize;
            if self.face_seen[face] != node {
                self.face_seen[face] = node;
                let plane = geometry.plane(item);
                let n = plane.normal();
                let bits = [
                    n.x.to_bits(),
                    n.y.to_bits(),
                    n.z.to_bits(),
                    plane.d().to_bits(),
                ];
                if self.planes_seen.insert(bits) {
                    self.one_per_face.push(position);
                }
            }
        }
    }

    /// How many of `item`'s witnesses in the current node span `plane`.
    pub(super) fn spanning_witnesses(
        &self,
        item: u32,
        view: &NodeView,
        geometry: &Geometry,
        plane: &Plane,
        tolerance: Tolerance,
    ) -> usize {
        self.witness[item as usize]
            .iter()
            .filter(|w| {
                let w = w.load(Ordering::Relaxed);
                w != NO_WITNESS
                    && self.node[w as usize] == self.current
                    && view.spans(
                        geometry,
                        self.position[w as usize] as usize,
                        plane,
                        tolerance,
                    )
            })
            .count()
    }

    /// The exact score of `item`'s plane in the current node, worked out from its score
    /// in the parent, if the parent scored it and only removed polygons since.
    pub(super) fn derived_score(
        &self,
        item: u32,
        geometry: &Geometry,
        plane: &Plane,
        tolerance: Tolerance,
    ) -> Option<PlaneScore> {
        let (parent, removed) = self.derive.as_ref()?;
        if self.exact_node[item as usize].load(Ordering::Relaxed) != *parent {
            return None;
        }
        let mut score = unpack_score(self.exact_counts[item as usize].load(Ordering::Relaxed));
        for &x in removed {
            match sides_of(geometry.vertices(x), plane, tolerance) {
                PointSides::Front => score.front -= 1,
                PointSides::Back => score.back -= 1,
                PointSides::On => {}
                PointSides::Both => {
                    score.splits -= 1;
                    score.front -= 1;
                    score.back -= 1;
                }
            }
        }
        Some(score)
    }

    /// Remembers `item`'s exact score in the current node (when the counts fit).
    pub(super) fn remember(&self, item: u32, score: &PlaneScore) {
        self.split_bound[item as usize].fetch_min(score.splits as u32, Ordering::Relaxed);
        let fits = score.splits.max(score.front).max(score.back) <= PACKED_MAX;
        let node = if fits { self.current_node } else { NOT_A_NODE };
        self.exact_counts[item as usize].store(pack_score(score), Ordering::Relaxed);
        self.exact_node[item as usize].store(node, Ordering::Relaxed);
    }

    pub(super) fn record(&self, item: u32, witnesses: &[u32; WITNESSES]) {
        for (slot, &w) in self.witness[item as usize].iter().zip(witnesses) {
            slot.store(w, Ordering::Relaxed);
        }
    }
}

/// Split, front and back counts in one word: 21 bits each (up to two million polygons
/// per node; beyond that nothing is remembered, see [`ScoreMemory::remember`]).
fn pack_score(score: &PlaneScore) -> u64 {
    (score.splits as u64) << 42 | (score.front as u64) << 21 | score.back as u64
}

fn unpack_score(word: u64) -> PlaneScore {
    let field = |shift: u32| ((word >> shift) & 0x1F_FFFF) as usize;
    PlaneScore {
        splits: field(42),
        front: field(21),
        back: field(0),
    }
}

/// The largest count [`pack_score`] holds.
const PACKED_MAX: usize = 0x1F_FFFF;

fn no_witnesses() -> [AtomicU32; WITNESSES] {
    std::array::from_fn(|_| AtomicU32::new(NO_WITNESS))
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;

    /// A view of the builder's polygons `items` (no geometry needed for sampling).
    fn view_of(items: &[u32]) -> NodeView {
        let n = items.iter().max().map_or(0, |&m| m as usize + 1);
        let spheres = vec![(DVec3::ZERO, 1.0); n];
        let order: Vec<u32> = (0..n as u32).collect();
        let mut view = NodeView::default();
        view.fill(items, &spheres, &order);
        view
    }

    #[test]
    fn priority_samples_are_k_distinct_positions_and_repeatable() {
        let items: Vec<u32> = (0..100).collect();
        let view = view_of(&items);
        let memory = ScoreMemory::new(items.len(), 7);
        let sample = memory.lowest_priorities(&view, 10);
        assert_eq!(sample.len(), 10);
        assert!(sample.windows(2).all(|w| w[0] < w[1]), "{sample:?}");
        assert!(sample.iter().all(|&p| p < items.len()));
        assert_eq!(
            sample,
            ScoreMemory::new(items.len(), 7).lowest_priorities(&view, 10)
        );
        assert_ne!(
            sample,
            ScoreMemory::new(items.len(), 8).lowest_priorities(&view, 10)
        );
    }

    #[test]
    fn priority_samples_are_uniform_over_seeds() {
        // 4 of 16 positions, 4,000 seeds: each position is expected 1,000 times, with a
        // binomial standard deviation of sqrt(4000 * 0.25 * 0.75) = 27.
        let items: Vec<u32> = (0..16).collect();
        let view = view_of(&items);
        let mut hits = [0u32; 16];
        for seed in 0..4000 {
            for p in ScoreMemory::new(16, seed).lowest_priorities(&view, 4) {
                hits[p] += 1;
            }
        }
        assert!(hits.iter().all(|&h| (850..=1150).contains(&h)), "{hits:?}");
    }

    #[test]
    fn a_child_keeps_the_candidates_of_its_parent_that_it_holds() {
        let parent: Vec<u32> = (0..64).collect();
        let memory = ScoreMemory::new(parent.len(), 3);
        let chosen: Vec<u32> = memory
            .lowest_priorities(&view_of(&parent), 8)
            .into_iter()
            .map(|p| parent[p])
            .collect();
        // The child loses the parent's best candidate and a few others.
        let child: Vec<u32> = parent
            .iter()
            .copied()
            .filter(|&i| i != chosen[0] && i % 5 != 0)
            .collect();
        let child_view = view_of(&child);
        let child_chosen: Vec<u32> = memory
            .lowest_priorities(&child_view, 8)
            .into_iter()
            .map(|p| child[p])
            .collect();
        for item in chosen.iter().filter(|i| child.contains(i)) {
            assert!(
                child_chosen.contains(item),
                "{item} of {chosen:?} not in {child_chosen:?}"
            );
        }
        assert_eq!(child_chosen.len(), 8);
    }
}
