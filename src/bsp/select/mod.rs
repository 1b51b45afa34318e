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

mod memory;
mod view;

pub(crate) use memory::ScoreMemory;
pub(crate) use view::{Geometry, NodeView};

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::Heuristic;
use super::heuristic::PlaneScore;
use crate::geom::Tolerance;
use crate::rng::SplitMix64;

/// Polygons per bounding-sphere group at the hierarchy's lower level (and groups per
/// group at the upper level).
pub(crate) const LEAF_GROUP: usize = 16;

/// Nodes where candidates times polygons is below this are scored on one thread: below
/// it waking the other core costs more than it saves.
const PARALLEL_MIN_WORK: usize = 2_000_000;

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
        self.heuristic.cost(&lowest) > best
    }
}

/// Why scoring a candidate stopped early.
enum Abandoned {
    /// It split more than the limit; the last polygons it split.
    Splits([u32; WITNESSES]),
    /// Its cost could only end above the best so far.
    Cost,
}

/// How many witnesses are kept per candidate.
const WITNESSES: usize = 16;
/// An empty witness slot.
const NO_WITNESS: u32 = u32::MAX;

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
        (heuristic.cost(&score), view.order[position], position)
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
    let on_cost = heuristic.ends_candidates_on_cost();
    // The split limit from the best cost found so far, shared between threads.
    let shared_limit = AtomicU64::new(u64::MAX);
    let evaluate = |local: &mut Option<Scored>, &position: &usize| {
        let limit = shared_limit
            .load(Ordering::Relaxed)
            .min(local.map_or(u64::MAX, |(c, _, _)| heuristic.split_limit(c) as u64))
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
                let scored = (heuristic.cost(&score), view.order[position], position);
                let best = local.map_or(scored, |b| better(b, scored));
                let limit = heuristic.split_limit(best.0) as u64;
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

/// How many of the node's polygons the plane of the polygon at `position` splits.
pub(crate) fn splits_at(
    view: &NodeView,
    geometry: &Geometry,
    position: usize,
    tolerance: Tolerance,
) -> usize {
    let unlimited = Limit {
        heuristic: Heuristic::FewestSplits,
        splits: usize::MAX,
        cost: None,
    };
    let plane = geometry.plane(view.items[position]);
    match view.score(geometry, plane, tolerance, &unlimited) {
        Ok(score) => score.splits,
        Err(_) => unreachable!("an unlimited score is never abandoned"),
    }
}
