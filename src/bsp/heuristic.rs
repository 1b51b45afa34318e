//! How a node's splitting plane is chosen.

use std::fmt;
use std::str::FromStr;

/// The rule that picks each node's splitting plane among the planes of its polygons
/// (an *auto-partition*: every splitter is the plane of some input polygon).
///
/// Every rule is deterministic: the same polygons, heuristic and seed give the same tree.
/// Ties between candidates always go to the one earlier in the node's polygon order.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Heuristic {
    /// Exhaustive: for each distinct plane among the node's polygons, count the polygons it
    /// would split; take the fewest, ties to the better balance (smaller
    /// `|front - back|`). The classic criterion of Fuchs, Kedem and Naylor (1980).
    #[default]
    FewestSplits,
    /// Fewest splits among `k` candidates drawn with a seeded generator, ties to the
    /// better balance. Fuchs, Kedem and Naylor observed that a few random candidates give
    /// near-minimal trees.
    ///
    /// The draw is by priority: every polygon (and every piece a split makes) gets one
    /// random priority from the seed, and a node's candidates are its `k` polygons of
    /// lowest priority. At each node that is a uniformly random `k`-subset, as a fresh draw
    /// would be; unlike a fresh draw, a child keeps the candidates of its parent that it
    /// holds. So their scores carry down (a few tests instead of a scan), and the trees
    /// come out shallower: a kept pool soon runs out of planes that only peel a polygon or
    /// two off the node, where fresh draws keep finding new ones. On the bunny, `k = 32`
    /// builds in half the time of fresh draws, with mean depth 80 instead of 485 and 7,548
    /// fragments instead of 7,648; on the teapot it makes 2,047 instead of 1,849 (over five
    /// seeds 3 % fewer on the bunny, 5 % more on the teapot). Nodes of at most `k` polygons
    /// score every distinct plane.
    Sampled {
        /// How many candidates to draw per node.
        k: u32,
    },
    /// Minimise `weight * splits + |front - back|`: the cost the Doom node builders use
    /// (their split-cost factors: ZDBSP 8, AJBSP 11, BSP 5.2 17).
    Weighted {
        /// The cost of one split in units of imbalance.
        weight: f64,
    },
    /// The weighted cost's best few candidates, each judged by the tree it leads to: the
    /// node is split by the candidate and both sides are built with `weighted:W` (a
    /// *rollout*); the candidate whose completed subtree has the fewest fragments wins.
    /// This is the pilot method of Duin and Voß (1999), the rollout algorithms of
    /// Bertsekas, Tsitsiklis and Wu (1997). Since the weighted rule's own choice is among
    /// the candidates, the tree never has more fragments than `weighted:W` makes. It is
    /// the slow choice for the fewest fragments: a few hundred times the weighted build
    /// (teapot 1,481 fragments in about 6 s with W = 8, bunny 5,492 in about 23 s with
    /// W = 11, on two cores). Nodes of at most [`Heuristic::PILOT_MIN_POLYGONS`] polygons
    /// use the weighted rule directly; [`Heuristic::PILOT_WIDTH`] candidates are judged.
    Pilot {
        /// The cost of one split in units of imbalance, for ranking candidates and for
        /// the rollouts.
        weight: f64,
    },
    /// Minimise `|front - back|`, ties to fewer splits: the most balanced tree.
    Balanced,
    /// The first polygon's plane, as csg.js does. No search at all.
    First,
    /// A uniformly random polygon's plane: the randomized auto-partition analysed by
    /// Paterson and Yao (1990), expected `O(n^2)` fragments in 3D.
    Random,
}

impl Heuristic {
    /// How many of the weighted cost's best candidates `pilot:W` judges by rollouts.
    pub const PILOT_WIDTH: usize = 8;

    /// The largest node `pilot:W` leaves to the weighted rule: rollouts cost more than
    /// they save in small nodes.
    pub const PILOT_MIN_POLYGONS: usize = 16;

    /// Whether the heuristic scores candidate planes at all (`first` and `random` do not).
    #[must_use]
    pub fn scores_candidates(self) -> bool {
        !matches!(self, Heuristic::First | Heuristic::Random)
    }

    /// Whether a node of `n` polygons scores every distinct plane among them.
    #[must_use]
    pub fn is_exhaustive(self, n: usize) -> bool {
        match self {
            Heuristic::FewestSplits
            | Heuristic::Weighted { .. }
            | Heuristic::Pilot { .. }
            | Heuristic::Balanced => true,
            Heuristic::Sampled { k } => k as usize >= n,
            Heuristic::First | Heuristic::Random => false,
        }
    }

    /// The heuristics with the parameters a comparison table shows, in a fixed order.
    #[must_use]
    pub fn catalogue() -> Vec<Heuristic> {
        vec![
            Heuristic::FewestSplits,
            Heuristic::Sampled { k: 8 },
            Heuristic::Sampled { k: 32 },
            Heuristic::Sampled { k: 128 },
            Heuristic::Weighted { weight: 8.0 },
            Heuristic::Weighted { weight: 11.0 },
            Heuristic::Weighted { weight: 17.0 },
            Heuristic::Pilot { weight: 8.0 },
            Heuristic::Pilot { weight: 11.0 },
            Heuristic::Balanced,
            Heuristic::First,
            Heuristic::Random,
        ]
    }
}

impl fmt::Display for Heuristic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Heuristic::FewestSplits => write!(f, "fewest-splits"),
            Heuristic::Sampled { k } => write!(f, "sampled:{k}"),
            Heuristic::Weighted { weight } => write!(f, "weighted:{weight}"),
            Heuristic::Pilot { weight } => write!(f, "pilot:{weight}"),
            Heuristic::Balanced => write!(f, "balanced"),
            Heuristic::First => write!(f, "first"),
            Heuristic::Random => write!(f, "random"),
        }
    }
}

/// A heuristic name that [`Heuristic::from_str`] does not know.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown heuristic {0:?}: expected fewest-splits, sampled:K, weighted:W, pilot:W, balanced, first \
     or random"
)]
pub struct ParseHeuristicError(String);

impl FromStr for Heuristic {
    type Err = ParseHeuristicError;

    /// Parses the names [`Display`](fmt::Display) writes: `fewest-splits`, `sampled:K`
    /// (K a positive integer), `weighted:W` and `pilot:W` (W a finite non-negative
    /// number), `balanced`, `first`, `random`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || ParseHeuristicError(s.to_owned());
        let (name, parameter) = match s.split_once(':') {
            Some((name, p)) => (name, Some(p)),
            None => (s, None),
        };
        match (name, parameter) {
            ("fewest-splits", None) => Ok(Heuristic::FewestSplits),
            ("balanced", None) => Ok(Heuristic::Balanced),
            ("first", None) => Ok(Heuristic::First),
            ("random", None) => Ok(Heuristic::Random),
            ("sampled", Some(k)) => match k.parse::<u32>() {
                Ok(k) if k > 0 => Ok(Heuristic::Sampled { k }),
                _ => Err(bad()),
            },
            ("weighted", Some(w)) => split_weight(w)
                .map(|weight| Heuristic::Weighted { weight })
                .ok_or_else(bad),
            ("pilot", Some(w)) => split_weight(w)
                .map(|weight| Heuristic::Pilot { weight })
                .ok_or_else(bad),
            _ => Err(bad()),
        }
    }
}

/// A split weight: a finite, non-negative number.
fn split_weight(text: &str) -> Option<f64> {
    text.parse::<f64>()
        .ok()
        .filter(|w| w.is_finite() && *w >= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for h in Heuristic::catalogue() {
            assert_eq!(h.to_string().parse::<Heuristic>(), Ok(h));
        }
        assert_eq!(
            "weighted:8".parse(),
            Ok(Heuristic::Weighted { weight: 8.0 })
        );
    }

    #[test]
    fn rejects_bad_names_and_parameters() {
        for bad in [
            "",
            "fewest",
            "sampled",
            "sampled:0",
            "sampled:-1",
            "weighted:nan",
            "pilot",
            "pilot:-1",
            "first:3",
        ] {
            assert!(bad.parse::<Heuristic>().is_err(), "{bad}");
        }
    }
}
