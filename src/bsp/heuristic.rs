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
    /// `pilot:W` made cheap, in two ways. A node whose weighted choice splits nothing
    /// takes it without rollouts: the *free cuts* of Paterson and Yao's (1990) partitions,
    /// which cost nothing now (on the bunny and the teapot, skipping their rollouts cost
    /// no fragment; on `cyclic` it does, 48 fragments against pilot's 36).
    /// The other nodes judge the weighted cost's
    /// best [`Heuristic::FAST_PILOT_WIDTH`] planes by rollouts counted on a *side table*: each
    /// of the node's polygons is classified against each of its distinct planes once,
    /// 64 polygons at a time, into bitsets and a byte per pair, and a rollout node scores
    /// a plane by population counts and table look-ups instead of by geometry (only the
    /// pieces its splits make are classified again). The rollouts follow the weighted
    /// rule with ties to input order, as the builder does, and keep their subtrees'
    /// counts for the nodes below. On the bunny 398 of 5,492 nodes judge rollouts, and
    /// `fast-pilot:11` makes 5,501 fragments (`pilot:11` 5,492) in about a sixtieth of
    /// its time: 3.3 to 4.4 times a `weighted:11` build in the same criterion run (seven
    /// runs, 2026-12-21, a busy machine). On the teapot it makes 1,123 (`pilot:8` 1,126).
    FastPilot {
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

/// A heuristic family: a rule with its parameter (if it takes one) left open.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HeuristicFamily {
    /// The name, as `--heuristic` spells it before any `:`.
    pub name: &'static str,
    /// The parameter after the `:`, if the family takes one.
    pub parameter: Option<Parameter>,
    /// Whether the family draws random numbers from the build's seed.
    pub seeded: bool,
    /// What it does, in a few words.
    pub about: &'static str,
}

/// The kind of parameter a heuristic family takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameter {
    /// Candidates per node (`sampled:K`): a whole number from 1.
    Candidates,
    /// The cost of one split in units of imbalance (`weighted:W`, `pilot:W`): a finite
    /// number from 0.
    Weight,
}

impl Parameter {
    /// The letter the command line's help writes for it.
    #[must_use]
    pub fn letter(self) -> char {
        match self {
            Parameter::Candidates => 'K',
            Parameter::Weight => 'W',
        }
    }

    /// A value as this parameter takes it, or `None` if it is not one.
    #[must_use]
    pub fn accepts(self, value: f64) -> bool {
        match self {
            Parameter::Candidates => {
                value >= 1.0 && value <= f64::from(u32::MAX) && value.fract() == 0.0
            }
            Parameter::Weight => value.is_finite() && value >= 0.0,
        }
    }
}

impl Heuristic {
    /// How many of the weighted cost's best candidates `pilot:W` judges by rollouts.
    pub const PILOT_WIDTH: usize = 8;

    /// How many of the weighted cost's best candidates `fast-pilot:W` judges by
    /// rollouts: two fewer than `pilot:W`. On the bunny and the teapot, six make 5,501
    /// and 1,123 fragments (1.497 and 1.132 a polygon); seven made 5,490 and 1,117 and
    /// eight 5,492 and 1,117, for a sixth and a third more rollouts, and a build 5.3 to
    /// 5.8 times `weighted:11`'s with seven against 4.8 with six (2026-12-21, criterion,
    /// both in turn, twice). Six cost more where many candidates are close: 3,316 fragments of
    /// `soup:300` and 5,623 of `slivers:300`, against 3,223 and 5,483 with seven.
    pub const FAST_PILOT_WIDTH: usize = 6;

    /// The smallest node whose `fast-pilot:W` choice starts from a side table rather
    /// than the builder's own weighted choice: nearly every node this large needs
    /// rollouts, and the table ranks the candidates anyway.
    pub const FAST_PILOT_TABLE_FIRST: usize = 1024;

    /// The largest node `pilot:W` leaves to the weighted rule: rollouts cost more than
    /// they save in small nodes.
    pub const PILOT_MIN_POLYGONS: usize = 16;

    /// Every family, in the order menus list them: the one table the parser, the names,
    /// the command line's help and the viewer's picker are made from.
    pub const FAMILIES: [HeuristicFamily; 8] = [
        HeuristicFamily {
            name: "fewest-splits",
            parameter: None,
            seeded: false,
            about: "every plane, fewest splits",
        },
        HeuristicFamily {
            name: "sampled",
            parameter: Some(Parameter::Candidates),
            seeded: true,
            about: "K random candidates per node, fewest splits",
        },
        HeuristicFamily {
            name: "weighted",
            parameter: Some(Parameter::Weight),
            seeded: false,
            about: "every plane, least W * splits + imbalance",
        },
        HeuristicFamily {
            name: "pilot",
            parameter: Some(Parameter::Weight),
            seeded: false,
            about: "the weighted cost's best candidates judged by rollouts (fewest fragments, slow)",
        },
        HeuristicFamily {
            name: "fast-pilot",
            parameter: Some(Parameter::Weight),
            seeded: false,
            about: "pilot:W's rollouts only where every plane splits, counted on a side table",
        },
        HeuristicFamily {
            name: "balanced",
            parameter: None,
            seeded: false,
            about: "every plane, least imbalance",
        },
        HeuristicFamily {
            name: "first",
            parameter: None,
            seeded: false,
            about: "the first polygon's plane",
        },
        HeuristicFamily {
            name: "random",
            parameter: None,
            seeded: true,
            about: "a random polygon's plane",
        },
    ];

    /// The heuristic's family.
    #[must_use]
    pub fn family(self) -> &'static HeuristicFamily {
        let index = match self {
            Heuristic::FewestSplits => 0,
            Heuristic::Sampled { .. } => 1,
            Heuristic::Weighted { .. } => 2,
            Heuristic::Pilot { .. } => 3,
            Heuristic::FastPilot { .. } => 4,
            Heuristic::Balanced => 5,
            Heuristic::First => 6,
            Heuristic::Random => 7,
        };
        &Self::FAMILIES[index]
    }

    /// The heuristic's parameter, if its family takes one.
    #[must_use]
    pub fn parameter(self) -> Option<f64> {
        match self {
            Heuristic::Sampled { k } => Some(f64::from(k)),
            Heuristic::Weighted { weight }
            | Heuristic::Pilot { weight }
            | Heuristic::FastPilot { weight } => Some(weight),
            _ => None,
        }
    }

    /// The heuristic of the family called `name` with `parameter`, if the family takes
    /// one: `None` for an unknown family, or a parameter missing, unwanted or out of range.
    #[must_use]
    pub fn of_family(name: &str, parameter: Option<f64>) -> Option<Heuristic> {
        let family = Self::FAMILIES.iter().find(|f| f.name == name)?;
        match (family.parameter, parameter) {
            (None, None) => {}
            (Some(kind), Some(value)) if kind.accepts(value) => {}
            _ => return None,
        }
        let value = parameter.unwrap_or_default();
        Some(match family.name {
            "fewest-splits" => Heuristic::FewestSplits,
            "sampled" => Heuristic::Sampled { k: value as u32 },
            "weighted" => Heuristic::Weighted { weight: value },
            "pilot" => Heuristic::Pilot { weight: value },
            "fast-pilot" => Heuristic::FastPilot { weight: value },
            "balanced" => Heuristic::Balanced,
            "first" => Heuristic::First,
            _ => Heuristic::Random,
        })
    }

    /// The families as the command line spells them: `fewest-splits, sampled:K, ...`.
    #[must_use]
    pub fn spellings() -> Vec<String> {
        Self::FAMILIES
            .iter()
            .map(|f| match f.parameter {
                Some(p) => format!("{}:{}", f.name, p.letter()),
                None => f.name.to_owned(),
            })
            .collect()
    }

    /// Whether a node of `n` polygons scores every distinct plane among them.
    #[must_use]
    pub fn is_exhaustive(self, n: usize) -> bool {
        match self {
            Heuristic::FewestSplits
            | Heuristic::Weighted { .. }
            | Heuristic::Pilot { .. }
            | Heuristic::FastPilot { .. }
            | Heuristic::Balanced => true,
            Heuristic::Sampled { k } => k as usize >= n,
            Heuristic::First | Heuristic::Random => false,
        }
    }

    /// Whether the heuristic builds trees to judge candidates (`pilot:W`,
    /// `fast-pilot:W`): many times the cost of the rule it looks ahead with, so tests
    /// leave such heuristics to small scenes.
    #[must_use]
    pub fn looks_ahead(self) -> bool {
        matches!(self, Heuristic::Pilot { .. } | Heuristic::FastPilot { .. })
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
            Heuristic::FastPilot { weight: 11.0 },
            Heuristic::Balanced,
            Heuristic::First,
            Heuristic::Random,
        ]
    }

    /// The cost the heuristic minimises for a candidate plane, compared
    /// lexicographically: splits then imbalance, imbalance then splits, or the weighted sum.
    pub(crate) fn cost(self, score: &PlaneScore) -> (f64, f64) {
        let (splits, imbalance) = (score.splits as f64, score.imbalance() as f64);
        match self {
            Heuristic::Balanced => (imbalance, splits),
            Heuristic::Weighted { weight }
            | Heuristic::Pilot { weight }
            | Heuristic::FastPilot { weight } => (weight * splits + imbalance, 0.0),
            _ => (splits, imbalance),
        }
    }

    /// The most splits a candidate may have and still not be strictly worse than a
    /// candidate whose cost is `best`.
    pub(crate) fn split_limit(self, best: (f64, f64)) -> usize {
        match self {
            Heuristic::Balanced => usize::MAX,
            Heuristic::Weighted { weight }
            | Heuristic::Pilot { weight }
            | Heuristic::FastPilot { weight }
                if weight > 0.0 =>
            {
                weighted_split_limit(weight, best.0)
            }
            Heuristic::Weighted { .. } | Heuristic::Pilot { .. } | Heuristic::FastPilot { .. } => {
                usize::MAX
            }
            _ => best.0 as usize,
        }
    }

    /// Whether a candidate is abandoned once its cost can only end above the best. Not
    /// for weighted costs: there most candidates would end on cost, and one that does
    /// leaves no exact score to carry down to the children, which made the bunny's
    /// `weighted:11` build half again slower.
    pub(crate) fn ends_candidates_on_cost(self) -> bool {
        !matches!(
            self,
            Heuristic::Weighted { .. } | Heuristic::Pilot { .. } | Heuristic::FastPilot { .. }
        )
    }
}

/// What a candidate plane does to a node's polygons: the figures its cost is made of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PlaneScore {
    pub splits: usize,
    /// Fragments in front, counting both pieces of split polygons on their sides.
    pub front: usize,
    pub back: usize,
}

impl PlaneScore {
    pub(crate) fn imbalance(&self) -> usize {
        self.front.abs_diff(self.back)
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

impl fmt::Display for Heuristic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self.family().name;
        match self.parameter() {
            Some(p) => write!(f, "{name}:{p}"),
            None => f.write_str(name),
        }
    }
}

/// A heuristic serializes as its name, as `--heuristic` spells it.
impl serde::Serialize for Heuristic {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

/// A heuristic name that [`Heuristic::from_str`] does not know.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown heuristic {name:?}: expected {}", list_of(&Heuristic::spellings()))]
pub struct ParseHeuristicError {
    name: String,
}

/// `a, b or c`.
fn list_of(items: &[String]) -> String {
    match items.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        Some((last, _)) => last.clone(),
        None => String::new(),
    }
}

impl FromStr for Heuristic {
    type Err = ParseHeuristicError;

    /// Parses the names [`Display`](fmt::Display) writes: `fewest-splits`, `sampled:K`
    /// (K a positive integer), `weighted:W`, `pilot:W` and `fast-pilot:W` (W a finite non-negative
    /// number), `balanced`, `first`, `random`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (name, parameter) = match s.split_once(':') {
            Some((name, p)) => match p.parse::<f64>() {
                Ok(value) => (name, Some(value)),
                Err(_) => (name, Some(f64::NAN)),
            },
            None => (s, None),
        };
        Heuristic::of_family(name, parameter)
            .ok_or_else(|| ParseHeuristicError { name: s.to_owned() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
