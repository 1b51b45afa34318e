//! Choosing a node's splitting plane: scoring candidate planes, fast.
//!
//! Counting what a plane does to a node's polygons is the build's hot loop (the exhaustive
//! heuristics make it quadratic per level), so it is made cheap in these ways:
//!
//! 1. **Bounds first.** The node's polygons are kept in a spatially coherent order
//!    (Morton order of their centres, set once at the root and kept by every partition),
//!    and grouped into a two-level hierarchy of bounding boxes: groups of [`LEAF_GROUP`]
//!    polygons, and groups of [`LEAF_GROUP`] of those. A box wholly on one side of the
//!    plane counts all its polygons at once; only polygons in boxes the plane cuts are
//!    tested, and of those only the ones whose own bounding sphere it cuts have their
//!    vertices tested (read from one flat array, in memory order).
//! 2. **Early out, with witnesses.** A candidate is abandoned as soon as it splits more
//!    polygons than the best candidate so far allows. The last polygons it split before
//!    giving up are remembered as its *witnesses*; in later nodes they are tested first,
//!    and when more of them still span the plane than the bound allows, the candidate
//!    ends at once. A candidate also ends once its cost can only end above the best
//!    (the polygons still to count can narrow its imbalance by at most their number).
//!    Early outs only ever reject a candidate that really is worse: results do not
//!    change.
//! 3. **Each distinct plane once.** Fragments of one polygon share its plane exactly,
//!    and so do the triangles of a planar face: one candidate per exact plane is scored.
//! 4. **Likely winners first.** A plane can only split fewer polygons in a child node than
//!    in its parent (every polygon it spans there is a piece of one it spanned above), so a
//!    candidate's last exact count is an upper bound on its count now. The candidate with
//!    the lowest bound is scored first, and its cost becomes the others' early-out limit.
//! 5. **Scores carried down.** When a node's partition splits nothing, each child holds
//!    some of the parent's polygons and nothing new. If only a few were taken away (the
//!    usual case deep in a list-like tree, say on a convex mesh where every plane splits
//!    nothing), a candidate's exact score in the child is its parent score minus what the
//!    removed polygons contributed: a handful of tests instead of a scan.
//! 6. **Samples that persist.** `sampled:K` draws each node's candidates by a priority
//!    fixed per polygon for the whole build (see [`Heuristic::Sampled`]), so a child's
//!    candidates are mostly its parent's, and witnesses, bounds and carried-down scores
//!    work for it as they do for the exhaustive heuristics.
//! 7. **Both cores.** Large nodes score their candidates in parallel (rayon). The bound
//!    for early outs is shared, but a candidate is only ever abandoned when it is strictly
//!    worse than one actually scored, and the winner is the minimum of
//!    (cost, input order), so the result never depends on thread timing.

use std::collections::HashSet;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

use glam::DVec3;
use rayon::prelude::*;

use super::Heuristic;
use crate::geom::{Plane, PointSides, Polygon, Tolerance, sides_of};
use crate::rng::SplitMix64;

/// Polygons per bounding-sphere group at the hierarchy's lower level (and groups per
/// group at the upper level).
pub(crate) const LEAF_GROUP: usize = 16;

/// Nodes where candidates times polygons is below this are scored on one thread: below
/// it waking the other core costs more than it saves.
const PARALLEL_MIN_WORK: usize = 2_000_000;

/// What a candidate plane does to a node's polygons.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PlaneScore {
    pub splits: usize,
    /// Fragments in front, counting both pieces of split polygons on their sides.
    pub front: usize,
    pub back: usize,
}

impl PlaneScore {
    fn imbalance(&self) -> usize {
        self.front.abs_diff(self.back)
    }
}

/// When to stop scoring a candidate: the best cost so far, and the split count above
/// which a candidate is worse whatever else it does.
struct Limit {
    heuristic: Heuristic,
    splits: usize,
    cost: Option<(f64, f64)>,
}

impl Limit {
    /// Whether a candidate whose partial count is `score`, with `unseen` polygons still to
    /// count, must end strictly costlier than the best so far. Unseen polygons can only
    /// add splits, and can bring the sides at most `unseen` closer (a split one adds to
    /// both), so the imbalance ends at least `|front - back| - unseen`.
    fn cannot_beat(&self, score: &PlaneScore, unseen: usize) -> bool {
        let Some(best) = self.cost else {
            return false;
        };
        let lowest = PlaneScore {
            splits: score.splits,
            front: score.imbalance().saturating_sub(unseen),
            back: 0,
        };
        cost(self.heuristic, &lowest) > best
    }
}

/// Why scoring a candidate stopped early.
enum Abandoned {
    /// It split more than the limit; the last polygons it split.
    Splits([u32; WITNESSES]),
    /// Its cost could only end above the best so far.
    Cost,
}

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

/// How many witnesses are kept per candidate.
const WITNESSES: usize = 16;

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
    planes_seen: HashSet<[u64; 4], BuildHasherDefault<FxHasher>>,
    /// Per polygon, the exact split count of its plane when last fully scored: an upper
    /// bound on the count in any node below.
    split_bound: Vec<AtomicU32>,
    /// Per polygon, its plane's exact score in the node `exact_node` names.
    exact_node: Vec<AtomicU32>,
    exact_counts: Vec<AtomicU64>,
    /// The current node's parent and the polygons the parent had that the current node
    /// has not, when that is all that changed (the parent split nothing).
    derive: Option<(u32, Vec<u32>)>,
    /// The current node's candidates (view positions): the first polygon of each exact
    /// plane, so that each distinct plane is scored once.
    one_per_face: Vec<usize>,
    /// Per polygon, a random priority drawn from the build's seed: `sampled:K` takes a
    /// node's K polygons of lowest priority as its candidates.
    priority: Vec<u64>,
    seed: u64,
}

/// The sampling priority of the build's `index`-th polygon (pieces get the next indices).
fn draw_priority(seed: u64, index: u64) -> u64 {
    SplitMix64::for_stream(seed, index).next_u64()
}

const NO_WITNESS: u32 = u32::MAX;
/// A `current` node that no polygon is ever in: no witness applies.
const NOT_A_NODE: u32 = u32::MAX - 1;

impl ScoreMemory {
    /// Room for `n` polygons, none with a witness yet, with priorities drawn from `seed`.
    pub(crate) fn new(n: usize, seed: u64) -> Self {
        Self {
            priority: (0..n as u64).map(|i| draw_priority(seed, i)).collect(),
            seed,
            witness: (0..n).map(|_| no_witnesses()).collect(),
            node: vec![u32::MAX; n],
            position: vec![0; n],
            current: u32::MAX,
            current_node: u32::MAX,
            face_seen: vec![u32::MAX; n],
            planes_seen: HashSet::default(),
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
    fn lowest_priorities(&self, view: &NodeView, k: usize) -> Vec<usize> {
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

    fn split_bound(&self, item: u32) -> u32 {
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
    fn spanning_witnesses(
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
    fn derived_score(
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
        let mut score = unpack(self.exact_counts[item as usize].load(Ordering::Relaxed));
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
    fn remember(&self, item: u32, score: &PlaneScore) {
        self.split_bound[item as usize].fetch_min(score.splits as u32, Ordering::Relaxed);
        let fits = score.splits.max(score.front).max(score.back) <= PACKED_MAX;
        let node = if fits { self.current_node } else { NOT_A_NODE };
        self.exact_counts[item as usize].store(pack(score), Ordering::Relaxed);
        self.exact_node[item as usize].store(node, Ordering::Relaxed);
    }

    fn record(&self, item: u32, witnesses: &[u32; WITNESSES]) {
        for (slot, &w) in self.witness[item as usize].iter().zip(witnesses) {
            slot.store(w, Ordering::Relaxed);
        }
    }
}

/// Split, front and back counts in one word: 21 bits each (up to two million polygons
/// per node; beyond that nothing is remembered, see [`ScoreMemory::remember`]).
fn pack(score: &PlaneScore) -> u64 {
    (score.splits as u64) << 42 | (score.front as u64) << 21 | score.back as u64
}

fn unpack(word: u64) -> PlaneScore {
    let field = |shift: u32| ((word >> shift) & 0x1F_FFFF) as usize;
    PlaneScore {
        splits: field(42),
        front: field(21),
        back: field(0),
    }
}

/// The largest count [`pack`] holds.
const PACKED_MAX: usize = 0x1F_FFFF;

/// The Fx hash (rustc's): plenty for plane bits, and much cheaper than SipHash.
#[derive(Default)]
struct FxHasher(u64);

impl Hasher for FxHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

fn no_witnesses() -> [AtomicU32; WITNESSES] {
    std::array::from_fn(|_| AtomicU32::new(NO_WITNESS))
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

    fn vertices(&self, item: u32) -> &[DVec3] {
        let (start, end) = self.ranges[item as usize];
        &self.points[start as usize..end as usize]
    }

    fn plane(&self, item: u32) -> &Plane {
        &self.planes[item as usize]
    }
}

/// The polygons of one node as the scorer sees them: in node order, with their bounding
/// spheres and the two-level sphere hierarchy. The buffers are kept from node to node.
#[derive(Default)]
pub(crate) struct NodeView {
    items: Vec<u32>,
    /// The input index of each polygon (pieces inherit their face's): ties go to the lower.
    order: Vec<u32>,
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
    fn sides(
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
    fn score(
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
    fn spans(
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

/// The cost a heuristic minimises, compared lexicographically.
fn cost(heuristic: Heuristic, score: &PlaneScore) -> (f64, f64) {
    let (splits, imbalance) = (score.splits as f64, score.imbalance() as f64);
    match heuristic {
        Heuristic::Balanced => (imbalance, splits),
        Heuristic::Weighted { weight } | Heuristic::Pilot { weight } => {
            (weight * splits + imbalance, 0.0)
        }
        _ => (splits, imbalance),
    }
}

/// The most splits a candidate may have and still not be strictly worse than a candidate
/// whose cost is `best`.
fn split_limit(heuristic: Heuristic, best: (f64, f64)) -> usize {
    match heuristic {
        Heuristic::Balanced => usize::MAX,
        Heuristic::Weighted { weight } | Heuristic::Pilot { weight } if weight > 0.0 => {
            weighted_split_limit(weight, best.0)
        }
        Heuristic::Weighted { .. } | Heuristic::Pilot { .. } => usize::MAX,
        _ => best.0 as usize,
    }
}

/// The most splits `s` whose weighted cost can still reach `best`: the largest `s` with
/// `weight * s <= best` as the cost is computed, in floating point (a candidate's cost
/// `weight * s + imbalance` is never below `weight * s`). `best / weight` alone can round
/// below a whole number that the costs reach exactly (with a weight like 0.85), and then a
/// candidate that ties would be dropped in one build and kept in another.
fn weighted_split_limit(weight: f64, best: f64) -> usize {
    let estimate = (best / weight).floor();
    // Beyond 2^52 whole numbers are no longer exact: no limit at all is the safe answer.
    if !(0.0..4.5e15).contains(&estimate) {
        return if estimate < 0.0 { 0 } else { usize::MAX };
    }
    let fits = |s: usize| weight * s as f64 <= best;
    let mut limit = estimate as usize;
    while limit > 0 && !fits(limit) {
        limit -= 1;
    }
    while fits(limit + 1) {
        limit += 1;
    }
    limit
}

/// The position in the view of the polygon whose plane splits the node.
pub(crate) fn choose_splitter(
    view: &NodeView,
    geometry: &Geometry,
    memory: &ScoreMemory,
    heuristic: Heuristic,
    tolerance: Tolerance,
) -> usize {
    let n = view.len();
    if n <= 1 {
        return 0;
    }
    let candidates: Vec<usize> = match heuristic {
        Heuristic::Sampled { k } if (k as usize) < n => memory.lowest_priorities(view, k as usize),
        _ => memory.one_per_face.clone(),
    };
    best_candidate(view, geometry, memory, &candidates, heuristic, tolerance)
}

/// The view positions of the node's `count` best candidates by `heuristic`'s cost (every
/// distinct plane scored exactly), best first, ties to the earlier in input order.
pub(crate) fn ranked_candidates(
    view: &NodeView,
    geometry: &Geometry,
    memory: &ScoreMemory,
    heuristic: Heuristic,
    tolerance: Tolerance,
    count: usize,
) -> Vec<usize> {
    let unlimited = Limit {
        heuristic,
        splits: usize::MAX,
        cost: None,
    };
    let score = |&position: &usize| {
        let item = view.items[position];
        let plane = geometry.plane(item);
        let score = match view.score(geometry, plane, tolerance, &unlimited) {
            Ok(score) => score,
            Err(_) => unreachable!("an unlimited score is never abandoned"),
        };
        memory.remember(item, &score);
        (cost(heuristic, &score), view.order[position], position)
    };
    let candidates = &memory.one_per_face;
    let mut scored: Vec<Scored> = if candidates.len() * view.len() >= PARALLEL_MIN_WORK {
        candidates.par_iter().map(score).collect()
    } else {
        candidates.iter().map(score).collect()
    };
    scored.sort_by(rank);
    scored.into_iter().take(count).map(|(_, _, p)| p).collect()
}

/// The choice of the heuristics that score nothing, straight from the node's polygons
/// (`items`, with each one's input index in `order`): `None` for the others.
pub(crate) fn unscored_choice(
    items: &[u32],
    order: &[u32],
    heuristic: Heuristic,
    seed: u64,
    node: u32,
) -> Option<usize> {
    match heuristic {
        // The first polygon in input order, as csg.js takes its list's first.
        Heuristic::First => (0..items.len()).min_by_key(|&i| order[items[i] as usize]),
        Heuristic::Random => Some(SplitMix64::for_stream(seed, u64::from(node)).below(items.len())),
        _ => None,
    }
}

/// A scored candidate: its cost, then its input order for ties, then its position.
type Scored = ((f64, f64), u32, usize);

/// How candidates rank: by cost, then input order. Every build shares this tie rule, which
/// is what lets `pilot:W` trust a rollout to build a node as the tree itself would.
fn rank(a: &Scored, b: &Scored) -> std::cmp::Ordering {
    (a.0, a.1)
        .partial_cmp(&(b.0, b.1))
        .unwrap_or(std::cmp::Ordering::Equal)
}

fn better(a: Scored, b: Scored) -> Scored {
    if rank(&a, &b) == std::cmp::Ordering::Greater {
        b
    } else {
        a
    }
}

/// The candidate with the lowest cost, ties to the earliest in input order.
fn best_candidate(
    view: &NodeView,
    geometry: &Geometry,
    memory: &ScoreMemory,
    candidates: &[usize],
    heuristic: Heuristic,
    tolerance: Tolerance,
) -> usize {
    // Not for weighted costs: there most candidates end on cost, and one that does leaves
    // no exact score to carry down to the children, which made the bunny's weighted:11
    // build half again slower.
    let on_cost = !matches!(
        heuristic,
        Heuristic::Weighted { .. } | Heuristic::Pilot { .. }
    );
    // The split limit from the best cost found so far, shared between threads.
    let shared_limit = AtomicU64::new(u64::MAX);
    let evaluate = |local: &mut Option<Scored>, &position: &usize| {
        let limit = shared_limit
            .load(Ordering::Relaxed)
            .min(local.map_or(u64::MAX, |(c, _, _)| split_limit(heuristic, c) as u64))
            as usize;
        let plane = geometry.plane(view.items[position]);
        let item = view.items[position];
        let derived = memory.derived_score(item, geometry, plane, tolerance);
        if derived.is_none()
            && limit < WITNESSES
            && memory.spanning_witnesses(item, view, geometry, plane, tolerance) > limit
        {
            return;
        }
        let result = match derived {
            Some(score) => Ok(score),
            None => {
                let limit = Limit {
                    heuristic,
                    splits: limit,
                    cost: local.map(|(c, _, _)| c).filter(|_| on_cost),
                };
                view.score(geometry, plane, tolerance, &limit)
            }
        };
        match result {
            Ok(score) => {
                memory.remember(item, &score);
                let scored = (cost(heuristic, &score), view.order[position], position);
                let best = local.map_or(scored, |b| better(b, scored));
                let limit = split_limit(heuristic, best.0) as u64;
                // Write only when it tightens: a contended write per candidate costs more
                // than the scoring it saves.
                if limit < shared_limit.load(Ordering::Relaxed) {
                    shared_limit.fetch_min(limit, Ordering::Relaxed);
                }
                *local = Some(best);
            }
            Err(Abandoned::Splits(split)) => memory.record(item, &split),
            Err(Abandoned::Cost) => {}
        }
    };
    let mut ordered = candidates.to_vec();
    ordered.sort_by_key(|&p| (memory.split_bound(view.items[p]), p));
    let Some((&first, rest)) = ordered.split_first() else {
        return 0;
    };
    let mut winner = None;
    evaluate(&mut winner, &first);
    // Carried-down scores cost a few tests each, scans up to the whole node.
    let work_per_candidate = memory
        .derive
        .as_ref()
        .map_or(view.len(), |(_, removed)| removed.len());
    let rest = if rest.len() * work_per_candidate >= PARALLEL_MIN_WORK {
        rest.par_iter()
            .fold(
                || None,
                |mut local, c| {
                    evaluate(&mut local, c);
                    local
                },
            )
            .reduce(
                || None,
                |a, b| match (a, b) {
                    (Some(a), Some(b)) => Some(better(a, b)),
                    (a, None) => a,
                    (None, b) => b,
                },
            )
    } else {
        let mut local = None;
        for c in rest {
            evaluate(&mut local, c);
        }
        local
    };
    let winner = match (winner, rest) {
        (Some(a), Some(b)) => Some(better(a, b)),
        (a, b) => a.or(b),
    };
    winner.map_or(0, |(_, _, position)| position)
}

#[cfg(test)]
mod tests {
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
    fn the_weighted_split_limit_keeps_every_candidate_that_can_tie() {
        for weight in [0.1, 0.8538002963816955, 1.0, 8.0, 11.0, 17.3, 1e-3] {
            for splits in 0..200usize {
                for imbalance in 0..40usize {
                    let best = weight * splits as f64 + imbalance as f64;
                    let limit = weighted_split_limit(weight, best);
                    assert!(limit >= splits, "{weight} {splits} {imbalance}: {limit}");
                    assert!(
                        weight * (limit + 1) as f64 > best,
                        "{weight}: {limit} too high"
                    );
                }
            }
        }
        assert_eq!(weighted_split_limit(1e-300, 5.0), usize::MAX);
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
