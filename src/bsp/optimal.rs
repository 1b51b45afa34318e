//! The fewest fragments any auto-partition of a small scene can have, by branch and bound.
//!
//! An auto-partition splits by the polygons' own planes, as every heuristic here does. The
//! exact minimum over all of them is found by trying, at each region, every distinct plane
//! of its polygons as the splitter and recursing into both sides, pruned by a lower bound:
//! a region of `n` polygons makes at least `n` fragments, so a splitter whose region makes
//! `c` in its plane and sends `f` and `b` polygons (split pieces counted) to the sides costs
//! at least `c + f + b`, and a branch that cannot beat the best found so far is dropped.
//! Splitters are tried fewest splits first, so that good trees (and tight bounds) come early;
//! the search starts bounded by a heuristic's tree, and remembers each region it solved (or
//! found no better than a bound), since different cuts reach the same pieces.
//! The work grows exponentially with the polygons: it is meant for up to about 25, and
//! stops with [`OptimalError::Budget`] after a given number of regions.

use std::collections::HashMap;

use crate::geom::{Classification, Polygon, Split, Tolerance};

/// Why no optimum was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OptimalError {
    /// The search visited its budget of regions without finishing.
    #[error("the search for the fewest fragments stopped after {regions} regions, unfinished")]
    Budget {
        /// Regions visited.
        regions: u64,
    },
}

/// The optimum and what finding it took.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Optimum {
    /// The fewest fragments of any auto-partition.
    pub fragments: usize,
    /// Regions (sets of fragments) the search looked at.
    pub regions: u64,
}

/// The fewest fragments of any auto-partition of `polygons`, looking at no more than
/// `budget` regions. `known` is the fragments of a tree already built (by a heuristic),
/// the bound the search starts from; `None` starts unbounded.
pub fn fewest_fragments(
    polygons: &[Polygon],
    tolerance: Tolerance,
    known: Option<usize>,
    budget: u64,
) -> Result<Optimum, OptimalError> {
    let mut search = Search {
        tolerance,
        regions: 0,
        budget,
        memo: HashMap::new(),
    };
    // A tree with `known` fragments exists, so the best has at most that many: search for
    // fewer than one more.
    let bound = known.map_or(usize::MAX, |k| k.saturating_add(1));
    let fragments = search
        .best(polygons.to_vec(), bound)?
        .or(known)
        .unwrap_or(polygons.len());
    Ok(Optimum {
        fragments,
        regions: search.regions,
    })
}

/// A region's fragments, as a key: each fragment's face and the bits of its vertices,
/// sorted (the same pieces reached by different cuts are the same region).
type RegionKey = Vec<(u32, Vec<[u64; 3]>)>;

/// What is known of a region's optimum.
#[derive(Clone, Copy, Debug)]
enum Known {
    /// Exactly this many fragments.
    Exactly(usize),
    /// At least this many (a search bounded by it found nothing below).
    AtLeast(usize),
}

struct Search {
    tolerance: Tolerance,
    regions: u64,
    budget: u64,
    memo: HashMap<RegionKey, Known>,
}

fn region_key(region: &[Polygon]) -> RegionKey {
    let mut key: RegionKey = region
        .iter()
        .map(|p| {
            let vertices = p
                .vertices()
                .iter()
                .map(|v| v.to_array().map(f64::to_bits))
                .collect();
            (p.face().0, vertices)
        })
        .collect();
    key.sort_unstable();
    key
}

/// One splitter tried at a region: the polygons in its plane, and those on each side.
struct Cut {
    in_plane: usize,
    front: Vec<Polygon>,
    back: Vec<Polygon>,
}

impl Cut {
    fn lower_bound(&self) -> usize {
        self.in_plane + self.front.len() + self.back.len()
    }
}

impl Search {
    /// The fewest fragments for `region`, if fewer than `bound`; remembered per region.
    fn best(&mut self, region: Vec<Polygon>, bound: usize) -> Result<Option<usize>, OptimalError> {
        if region.len() >= bound {
            return Ok(None);
        }
        if region.len() <= 1 {
            return Ok(Some(region.len()));
        }
        let key = region_key(&region);
        match self.memo.get(&key) {
            Some(Known::Exactly(n)) => return Ok((*n < bound).then_some(*n)),
            Some(Known::AtLeast(n)) if *n >= bound => return Ok(None),
            _ => {}
        }
        let found = self.search(region, bound)?;
        let known = match found {
            Some(n) => Known::Exactly(n),
            None => Known::AtLeast(bound),
        };
        self.memo.insert(key, known);
        Ok(found)
    }

    /// [`best`](Self::best) without the memory: every cut tried.
    fn search(
        &mut self,
        region: Vec<Polygon>,
        bound: usize,
    ) -> Result<Option<usize>, OptimalError> {
        self.regions += 1;
        if self.regions > self.budget {
            return Err(OptimalError::Budget {
                regions: self.budget,
            });
        }
        let mut cuts = self.cuts(&region);
        cuts.sort_by_key(Cut::lower_bound);
        let mut best = bound;
        for cut in cuts {
            if cut.lower_bound() >= best {
                break;
            }
            let Some(front) = self.best(cut.front, best - cut.in_plane - cut.back.len())? else {
                continue;
            };
            let Some(back) = self.best(cut.back, best - cut.in_plane - front)? else {
                continue;
            };
            best = best.min(cut.in_plane + front + back);
            if best == region.len() {
                // No split at all: nothing can do better.
                break;
            }
        }
        Ok((best < bound).then_some(best))
    }

    /// A cut per distinct plane of the region's polygons.
    fn cuts(&self, region: &[Polygon]) -> Vec<Cut> {
        let mut cuts = Vec::new();
        for (i, splitter) in region.iter().enumerate() {
            let plane = splitter.plane();
            // A plane already tried (an earlier polygon lies in it) makes the same cut.
            let tried = region[..i].iter().any(|p| {
                matches!(
                    p.classify(plane, self.tolerance),
                    Classification::Coplanar(_)
                )
            });
            if tried {
                continue;
            }
            let mut cut = Cut {
                in_plane: 0,
                front: Vec::new(),
                back: Vec::new(),
            };
            for polygon in region {
                match polygon.split(plane, self.tolerance) {
                    Split::Coplanar(_) => cut.in_plane += 1,
                    Split::Front => cut.front.push(polygon.clone()),
                    Split::Back => cut.back.push(polygon.clone()),
                    Split::Spanning { front, back } => {
                        cut.front.push(front);
                        cut.back.push(back);
                    }
                }
            }
            cuts.push(cut);
        }
        cuts
    }
}
