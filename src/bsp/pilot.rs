//! `pilot:W`: judging a node's best few candidates by the subtrees they lead to.
//!
//! The weighted cost `W * splits + |front - back|` looks one level deep: it cannot tell a
//! split that makes two sides easy to finish from one that leaves a tangle behind. The
//! pilot method (Duin and Voß, 1999; the rollout algorithms of Bertsekas, Tsitsiklis and
//! Wu, 1997) finishes the job for each of the few candidates the cost likes best: it
//! splits the node by the candidate and builds both sides with the plain weighted rule,
//! then keeps the candidate whose finished subtree has the fewest fragments.
//!
//! Because the weighted rule's own choice is among the candidates and the weighted rule
//! builds each subtree the same way wherever it starts, the finished tree never has more
//! fragments than `weighted:W` alone would make (each node picks a subtree at most as
//! large as the weighted rule's, and its children then do the same).

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::{BspTree, BuildOptions, Heuristic};
use crate::geom::{Plane, Polygon, Split, Tolerance};

/// The candidate a rollout picked, and what its rollout made on each side.
pub(crate) struct Pick {
    /// An index into the candidates.
    pub index: usize,
    /// Splits the weighted rule made in front and behind, when known (the sides' own
    /// pilot choices can then skip their first candidate's rollout).
    pub sides: Option<[usize; 2]>,
}

/// The best rollout so far, as one word: its splits in the high half, its candidate's
/// index in the low half, so that the minimum is the winner (fewest splits, then the
/// earlier candidate).
struct Best(AtomicU64);

impl Best {
    fn new(known: Option<usize>) -> Self {
        Self(AtomicU64::new(
            known.map_or(u64::MAX, |total| rollout_word(total, 0)),
        ))
    }

    fn offer(&self, total: usize, index: usize) {
        self.0
            .fetch_min(rollout_word(total, index), Ordering::Relaxed);
    }

    /// The most splits candidate `index` may make and still win, or `None` if it cannot
    /// win at all: it must beat the best so far, or tie it from an earlier place.
    fn allowance(&self, index: usize) -> Option<usize> {
        let word = self.0.load(Ordering::Relaxed);
        if word == u64::MAX {
            return Some(usize::MAX);
        }
        let (total, holder) = ((word >> 32) as usize, (word & 0xFFFF_FFFF) as usize);
        if index < holder {
            Some(total)
        } else {
            total.checked_sub(1)
        }
    }
}

/// A rollout's splits and candidate index as one word (see [`Best`]).
fn rollout_word(total: usize, index: usize) -> u64 {
    (total.min(u32::MAX as usize - 1) as u64) << 32 | index as u64
}

/// The candidate whose rollout makes the fewest splits, ties to the earlier candidate
/// (the one the weighted cost ranks higher).
///
/// `known` is what the first candidate's rollout makes, when the parent's rollout has
/// already counted it: the weighted rule's choice, built with the weighted rule, is the
/// weighted rule's own tree of these polygons.
pub(crate) fn best_by_rollout(
    polygons: &[&Polygon],
    candidates: &[Plane],
    weight: f64,
    options: &BuildOptions,
    known: Option<usize>,
) -> Pick {
    // A rollout finishes the node's subtree as the build itself would: inside one
    // cluster, by the heuristic alone (no free planes).
    let rollout_options = BuildOptions {
        heuristic: Heuristic::Weighted { weight },
        root_splitter: None,
        separate: false,
        ..*options
    };
    if cfg!(debug_assertions)
        && let (Some(total), Some(first)) = (known, candidates.first())
    {
        let counted = rollout(
            polygons,
            first,
            options.tolerance,
            &rollout_options,
            &|| Some(usize::MAX),
        );
        debug_assert_eq!(
            counted.map(|s| s.iter().sum()),
            Some(total),
            "a stale rollout count"
        );
    }
    // A rollout is abandoned (through the build's fragment limit) once it cannot win.
    // Only rollouts that would lose to one actually finished are cut short, so the
    // winner does not depend on which finished first.
    let best = Best::new(known);
    let outcomes: Vec<Option<(usize, Option<[usize; 3]>)>> = candidates
        .par_iter()
        .enumerate()
        .map(|(i, plane)| match known {
            // Nothing makes fewer than no splits: the sides made none either.
            Some(0) if i == 0 => Some((0, Some([0, 0, 0]))),
            Some(total) if i == 0 => Some((total, None)),
            _ => {
                let allowance = || best.allowance(i);
                allowance()?;
                let sides = rollout(
                    polygons,
                    plane,
                    options.tolerance,
                    &rollout_options,
                    &allowance,
                )?;
                let total = sides.iter().sum::<usize>();
                best.offer(total, i);
                Some((total, Some(sides)))
            }
        })
        .collect();
    outcomes
        .iter()
        .enumerate()
        .filter_map(|(i, outcome)| outcome.map(|(total, sides)| (total, i, sides)))
        .min_by_key(|&(total, i, _)| (total, i))
        .map_or(
            Pick {
                index: 0,
                sides: None,
            },
            |(_, index, sides)| Pick {
                index,
                sides: sides.map(|[_, front, back]| [front, back]),
            },
        )
}

/// Splitting `polygons` by `plane` and building both sides with the rollout heuristic:
/// the splits the plane makes, then those of the front and the back builds; `None` once
/// their sum exceeds what `allowance` allows.
fn rollout(
    polygons: &[&Polygon],
    plane: &Plane,
    tolerance: Tolerance,
    options: &BuildOptions,
    allowance: &dyn Fn() -> Option<usize>,
) -> Option<[usize; 3]> {
    let (front, back, splits) = split_all(polygons, plane, tolerance);
    let mut counts = [splits, 0, 0];
    for (slot, side) in [front, back].into_iter().enumerate() {
        let so_far: usize = counts.iter().sum();
        let budget = allowance()?.checked_sub(so_far)?;
        if side.is_empty() {
            continue;
        }
        let limited = BuildOptions {
            max_fragments: side.len().saturating_add(budget),
            ..*options
        };
        counts[slot + 1] = BspTree::build(side, &limited).ok()?.splits();
    }
    Some(counts)
}

/// The polygons in front of and behind `plane` (spanning ones cut in two), and how many
/// were cut. Polygons in the plane belong to neither side.
fn split_all(
    polygons: &[&Polygon],
    plane: &Plane,
    tolerance: Tolerance,
) -> (Vec<Polygon>, Vec<Polygon>, usize) {
    let (mut front, mut back, mut splits) = (Vec::new(), Vec::new(), 0);
    for polygon in polygons {
        match polygon.split(plane, tolerance) {
            Split::Front => front.push((*polygon).clone()),
            Split::Back => back.push((*polygon).clone()),
            Split::Coplanar(_) => {}
            Split::Spanning { front: f, back: b } => {
                splits += 1;
                front.push(f);
                back.push(b);
            }
        }
    }
    (front, back, splits)
}
