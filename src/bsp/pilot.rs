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
//!
//! `fast-pilot:W` judges the same way with rollouts that build no tree (see
//! `side_table`), and hands down to the chosen plane's sides what its rollout counted
//! there ([`Known`]).

use std::ops::ControlFlow;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::draft::Draft;
use super::side_table::{RolloutTree, SideTable};
use super::{BuildOptions, Heuristic};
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

/// What a finished rollout counted for a subtree of the tree being built.
#[derive(Clone, Debug)]
pub(crate) struct Known {
    /// The subtree's splits, when built by the weighted rule.
    pub splits: usize,
    /// Where a `fast-pilot:W` rollout counted it: that rollout's tree and the subtree's
    /// root in it, which also knows every subtree below.
    pub below: Option<(Arc<RolloutTree>, u32)>,
}

impl Known {
    /// Whether the rollout that counted this subtree split polygons at its root.
    pub(crate) fn root_splits(&self) -> bool {
        self.below
            .as_ref()
            .is_some_and(|(tree, node)| tree.own_splits(*node) > 0)
    }

    /// What is known of the subtrees in front of and behind this subtree's root, if its
    /// root is split by `plane`: nothing, unless the rollout split it by that plane too.
    pub(crate) fn sides(&self, plane: &Plane) -> [Option<Known>; 2] {
        if self.splits == 0 {
            // No splits in the subtree: none in either side.
            return [0, 1].map(|_| {
                Some(Known {
                    splits: 0,
                    below: None,
                })
            });
        }
        match &self.below {
            Some((tree, node)) if tree.plane(*node) == plane => {
                [true, false].map(|in_front| Some(side_of(tree, *node, in_front)))
            }
            _ => [None, None],
        }
    }
}

/// What a rollout's tree knows of the subtree on one side of `node`.
fn side_of(tree: &Arc<RolloutTree>, node: u32, in_front: bool) -> Known {
    match tree.side(node, in_front) {
        Some(child) => Known {
            splits: tree.total(child),
            below: Some((tree.clone(), child)),
        },
        // Left out of the rollout's tree: it makes no splits.
        None => Known {
            splits: 0,
            below: None,
        },
    }
}

/// The `fast-pilot:W` pick among `polygons` (in input order): the weighted cost's best
/// [`Heuristic::FAST_PILOT_WIDTH`] planes, judged by rollouts on a side table. The pick's index
/// is a position in `polygons`, of the winning plane's first polygon; its sides are what
/// the winning rollout counted in front and behind. Ties go to the plane the weighted
/// cost ranks higher.
///
/// `known` is what the parent's rollout counted for this node, if it did: a rollout
/// builds each node as this node's own rollouts would, so the weighted cost's first
/// plane then needs no rollout of its own.
pub(crate) fn best_by_table_rollout(
    polygons: &[&Polygon],
    weight: f64,
    tolerance: Tolerance,
    known: Option<&Known>,
) -> (usize, [Option<Known>; 2]) {
    let table = SideTable::new(polygons, weight, tolerance);
    let ranked = table.ranked(Heuristic::FAST_PILOT_WIDTH);
    let Some(&first) = ranked.first() else {
        return (0, [None, None]);
    };
    // The weighted choice splits nothing: a free cut, taken without rollouts.
    if table.splits(first) == 0 {
        let sides = known.map_or([None, None], |k| k.sides(table.plane(first)));
        return (table.first_polygon(first), sides);
    }
    // Only a count of the same plane's subtree is of use.
    let known = known.filter(|k| {
        k.below
            .as_ref()
            .is_some_and(|(tree, node)| tree.plane(*node) == table.plane(first))
    });
    if cfg!(debug_assertions)
        && let Some(known) = known
    {
        let counted = table.rollout(first, &|| Some(usize::MAX));
        debug_assert_eq!(
            counted.map(|tree| tree.total(RolloutTree::ROOT)),
            Some(known.splits),
            "a stale rollout count"
        );
    }
    // As in `best_by_rollout`: a rollout stops once it can only lose to one finished.
    let best = Best::new(known.map(|k| k.splits));
    let outcomes: Vec<Option<(usize, [Option<Known>; 2])>> = ranked
        .par_iter()
        .enumerate()
        .map(|(i, &plane)| match known {
            Some(known) if i == 0 => Some((known.splits, known.sides(table.plane(plane)))),
            _ => {
                let allowance = || best.allowance(i);
                allowance()?;
                let tree = Arc::new(table.rollout(plane, &allowance)?);
                let total = tree.total(RolloutTree::ROOT);
                best.offer(total, i);
                let root = RolloutTree::ROOT;
                let sides = [true, false].map(|in_front| Some(side_of(&tree, root, in_front)));
                Some((total, sides))
            }
        })
        .collect();
    let winner = outcomes
        .into_iter()
        .enumerate()
        .filter_map(|(i, outcome)| outcome.map(|(total, sides)| (total, i, sides)))
        .min_by_key(|&(total, i, _)| (total, i));
    match winner {
        Some((_, i, sides)) => (table.first_polygon(ranked[i]), sides),
        None => (0, [None, None]),
    }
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
        counts[slot + 1] = Draft::build(side, &limited, &mut |_| ControlFlow::Continue(()))
            .ok()?
            .splits();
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
