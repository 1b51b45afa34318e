//! Building a tree: an explicit work stack, never recursion, so a scene that makes a tree
//! thousands of levels deep builds in constant call-stack depth.

use std::collections::HashSet;

use glam::DVec3;

use super::{BspTree, Heuristic, Node, NodeId};
use crate::geom::{Classification, Facing, Plane, Polygon, Split, Tolerance};
use crate::rng::SplitMix64;
use crate::scene::Scene;

/// How to build a tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuildOptions {
    /// How each node's splitting plane is chosen.
    pub heuristic: Heuristic,
    /// The distance within which a vertex counts as on a plane.
    pub tolerance: Tolerance,
    /// The seed for the heuristics that draw random candidates.
    pub seed: u64,
    /// Use this input polygon's plane at the root instead of asking the heuristic: an
    /// index into the polygons given to the build (out of range means the last one).
    pub root_splitter: Option<usize>,
    /// Stop with [`BuildError::TooManyFragments`] once splitting would make more
    /// fragments than this, instead of exhausting memory.
    pub max_fragments: usize,
}

impl BuildOptions {
    /// The default fragment limit: ten million fragments, a few gigabytes of tree.
    pub const DEFAULT_MAX_FRAGMENTS: usize = 10_000_000;

    /// Default options with the given tolerance: fewest splits, seed 0.
    #[must_use]
    pub fn new(tolerance: Tolerance) -> Self {
        Self {
            heuristic: Heuristic::default(),
            tolerance,
            seed: 0,
            root_splitter: None,
            max_fragments: Self::DEFAULT_MAX_FRAGMENTS,
        }
    }

    /// Default options for a scene: its tolerance, fewest splits, seed 0.
    #[must_use]
    pub fn for_scene(scene: &Scene) -> Self {
        Self::new(scene.tolerance())
    }

    /// These options with another heuristic.
    #[must_use]
    pub fn with_heuristic(mut self, heuristic: Heuristic) -> Self {
        self.heuristic = heuristic;
        self
    }
}

/// Why a build stopped.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BuildError {
    /// Splitting would have made more fragments than [`BuildOptions::max_fragments`].
    #[error(
        "the tree would have more than {limit} fragments (the --max-fragments limit); \
         try another heuristic or raise the limit"
    )]
    TooManyFragments {
        /// The limit that was reached.
        limit: usize,
    },
}

/// How far a build has got, for progress bars.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuildProgress {
    /// Fragments placed in finished nodes.
    pub placed: usize,
    /// Fragments made so far, placed or waiting (grows as polygons are split).
    pub total: usize,
}

/// A polygon waiting to be placed, with its bounding sphere for quick rejection.
struct Item {
    polygon: Polygon,
    center: DVec3,
    radius: f64,
}

impl Item {
    fn new(polygon: Polygon) -> Self {
        let (center, radius) = polygon.bounding_sphere();
        Self {
            polygon,
            center,
            radius,
        }
    }

    /// The classification, answered from the bounding sphere when the whole sphere is
    /// farther than the tolerance from the plane (the common case), else from the vertices.
    #[inline]
    fn classify(&self, plane: &Plane, tolerance: Tolerance) -> Classification {
        let distance = plane.signed_distance(self.center);
        let reach = self.radius + tolerance.get();
        if distance > reach {
            Classification::Front
        } else if distance < -reach {
            Classification::Back
        } else {
            self.polygon.classify(plane, tolerance)
        }
    }
}

/// A subtree still to build: its polygons and where to attach it.
struct Task {
    items: Vec<Item>,
    parent: Option<(NodeId, Side)>,
    depth: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    Front,
    Back,
}

impl BspTree {
    /// Builds a tree over the polygons.
    pub fn build(polygons: Vec<Polygon>, options: &BuildOptions) -> Result<BspTree, BuildError> {
        Self::build_with_progress(polygons, options, |_| {})
    }

    /// Builds a tree over a scene's polygons.
    pub fn build_scene(scene: &Scene, options: &BuildOptions) -> Result<BspTree, BuildError> {
        Self::build(scene.polygons().to_vec(), options)
    }

    /// Builds a tree, calling `progress` after each node.
    pub fn build_with_progress(
        polygons: Vec<Polygon>,
        options: &BuildOptions,
        mut progress: impl FnMut(BuildProgress),
    ) -> Result<BspTree, BuildError> {
        let input_polygons = polygons.len();
        let mut tree = BspTree {
            nodes: Vec::new(),
            fragments: Vec::with_capacity(input_polygons),
            tolerance: options.tolerance,
            heuristic: options.heuristic,
            input_polygons,
        };
        if polygons.is_empty() {
            return Ok(tree);
        }
        if input_polygons > options.max_fragments {
            return Err(BuildError::TooManyFragments {
                limit: options.max_fragments,
            });
        }
        let mut total = input_polygons;
        let mut stack = vec![Task {
            items: polygons.into_iter().map(Item::new).collect(),
            parent: None,
            depth: 0,
        }];
        while let Some(task) = stack.pop() {
            let id = NodeId(tree.nodes.len() as u32);
            let splitter = match (id.0, options.root_splitter) {
                (0, Some(forced)) => forced.min(task.items.len() - 1),
                _ => choose_splitter(&task.items, options, u64::from(id.0)),
            };
            let plane = *task.items[splitter].polygon.plane();
            let Task {
                items,
                parent,
                depth,
            } = task;
            let parts = partition(items, &plane, options.tolerance);
            total += parts.splits;
            if total > options.max_fragments {
                return Err(BuildError::TooManyFragments {
                    limit: options.max_fragments,
                });
            }
            tree.add_node(id, plane, parts.same, parts.opposite, parent, depth);
            for (items, side) in [(parts.back, Side::Back), (parts.front, Side::Front)] {
                if !items.is_empty() {
                    stack.push(Task {
                        items,
                        parent: Some((id, side)),
                        depth: depth + 1,
                    });
                }
            }
            progress(BuildProgress {
                placed: tree.fragments.len(),
                total,
            });
        }
        Ok(tree)
    }

    fn add_node(
        &mut self,
        id: NodeId,
        plane: Plane,
        same: Vec<Polygon>,
        opposite: Vec<Polygon>,
        parent: Option<(NodeId, Side)>,
        depth: u32,
    ) {
        let start = self.fragments.len() as u32;
        self.fragments.extend(same);
        let same_end = self.fragments.len() as u32;
        self.fragments.extend(opposite);
        self.nodes.push(Node {
            plane,
            start,
            same_end,
            end: self.fragments.len() as u32,
            front: None,
            back: None,
            depth,
        });
        if let Some((parent, side)) = parent {
            let parent = &mut self.nodes[parent.index()];
            match side {
                Side::Front => parent.front = Some(id),
                Side::Back => parent.back = Some(id),
            }
        }
    }
}

/// A node's polygons sorted by side of its plane, input order kept within each list.
struct Partition {
    same: Vec<Polygon>,
    opposite: Vec<Polygon>,
    front: Vec<Item>,
    back: Vec<Item>,
    splits: usize,
}

fn partition(items: Vec<Item>, plane: &Plane, tolerance: Tolerance) -> Partition {
    let mut parts = Partition {
        same: Vec::new(),
        opposite: Vec::new(),
        front: Vec::new(),
        back: Vec::new(),
        splits: 0,
    };
    for item in items {
        match item.classify(plane, tolerance) {
            Classification::Front => parts.front.push(item),
            Classification::Back => parts.back.push(item),
            Classification::Coplanar(Facing::Same) => parts.same.push(item.polygon),
            Classification::Coplanar(Facing::Opposite) => parts.opposite.push(item.polygon),
            Classification::Spanning => match item.polygon.split(plane, tolerance) {
                Split::Spanning { front, back } => {
                    parts.front.push(Item::new(front));
                    parts.back.push(Item::new(back));
                    parts.splits += 1;
                }
                Split::Front => parts.front.push(item),
                Split::Back => parts.back.push(item),
                Split::Coplanar(Facing::Same) => parts.same.push(item.polygon),
                Split::Coplanar(Facing::Opposite) => parts.opposite.push(item.polygon),
            },
        }
    }
    parts
}

/// How a candidate plane divides a node's polygons.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct PlaneScore {
    splits: usize,
    /// Fragments in front, counting both pieces of split polygons on their sides.
    front: usize,
    back: usize,
}

impl PlaneScore {
    fn imbalance(&self) -> usize {
        self.front.abs_diff(self.back)
    }
}

/// Counts what `plane` would do to the polygons, giving up (`None`) as soon as it would
/// split more than `split_limit` of them.
fn score_plane(
    plane: &Plane,
    items: &[Item],
    tolerance: Tolerance,
    split_limit: usize,
) -> Option<PlaneScore> {
    let mut score = PlaneScore {
        splits: 0,
        front: 0,
        back: 0,
    };
    for item in items {
        match item.classify(plane, tolerance) {
            Classification::Front => score.front += 1,
            Classification::Back => score.back += 1,
            Classification::Coplanar(_) => {}
            Classification::Spanning => {
                score.splits += 1;
                if score.splits > split_limit {
                    return None;
                }
                score.front += 1;
                score.back += 1;
            }
        }
    }
    Some(score)
}

/// The cost a heuristic minimises, as a pair compared lexicographically, and the most
/// splits a candidate may have and still beat `best`.
fn cost(heuristic: Heuristic, score: &PlaneScore) -> (f64, f64) {
    let (splits, imbalance) = (score.splits as f64, score.imbalance() as f64);
    match heuristic {
        Heuristic::Balanced => (imbalance, splits),
        Heuristic::Weighted { weight } => (weight * splits + imbalance, 0.0),
        _ => (splits, imbalance),
    }
}

fn split_limit(heuristic: Heuristic, best: (f64, f64)) -> usize {
    match heuristic {
        Heuristic::Balanced => usize::MAX,
        Heuristic::Weighted { weight } if weight > 0.0 => (best.0 / weight).floor() as usize,
        Heuristic::Weighted { .. } => usize::MAX,
        _ => best.0 as usize,
    }
}

/// The index of the polygon whose plane splits this node.
fn choose_splitter(items: &[Item], options: &BuildOptions, node: u64) -> usize {
    let n = items.len();
    if n == 1 {
        return 0;
    }
    let mut rng = SplitMix64::for_stream(options.seed, node);
    let candidates: Vec<usize> = match options.heuristic {
        Heuristic::First => return 0,
        Heuristic::Random => return rng.below(n),
        Heuristic::Sampled { k } if (k as usize) < n => sample_indices(n, k as usize, &mut rng),
        _ => distinct_planes(items),
    };
    best_candidate(items, &candidates, options)
}

/// The candidate with the lowest cost; ties to the earliest. Candidates are scored in
/// order, each abandoned once it cannot beat the best so far.
fn best_candidate(items: &[Item], candidates: &[usize], options: &BuildOptions) -> usize {
    let mut best: Option<((f64, f64), usize)> = None;
    for &index in candidates {
        let limit = best.map_or(usize::MAX, |(c, _)| split_limit(options.heuristic, c));
        let plane = items[index].polygon.plane();
        let Some(score) = score_plane(plane, items, options.tolerance, limit) else {
            continue;
        };
        let c = cost(options.heuristic, &score);
        if best.is_none_or(|(b, _)| c < b) {
            best = Some((c, index));
        }
    }
    best.map_or(0, |(_, index)| index)
}

/// The first polygon of each distinct plane. Fragments of one face share its plane
/// exactly, so exact equality finds the common duplicates without a tolerance.
fn distinct_planes(items: &[Item]) -> Vec<usize> {
    let mut seen = HashSet::with_capacity(items.len());
    (0..items.len())
        .filter(|&i| {
            let p = items[i].polygon.plane();
            let n = p.normal();
            seen.insert([n.x.to_bits(), n.y.to_bits(), n.z.to_bits(), p.d().to_bits()])
        })
        .collect()
}

/// `k` distinct indices below `n`, drawn uniformly, returned in increasing order.
fn sample_indices(n: usize, k: usize, rng: &mut SplitMix64) -> Vec<usize> {
    // Floyd's algorithm: k draws, no O(n) shuffle.
    let mut chosen = HashSet::with_capacity(k);
    for j in n - k..n {
        let t = rng.below(j + 1);
        if !chosen.insert(t) {
            chosen.insert(j);
        }
    }
    let mut out: Vec<usize> = chosen.into_iter().collect();
    out.sort_unstable();
    out
}
