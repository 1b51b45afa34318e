//! Free planes where a scene falls apart.
//!
//! Before any polygon is chosen as a splitter, the scene is divided by planes normal to the
//! axes through gaps between the polygons' bounding boxes, for as long as such gaps are
//! left (the most even gap first). Such a plane cuts no polygon, and once two groups sit on
//! either side of one, no plane of one group can split a polygon of the other. Each part no
//! gap divides further, a *cluster*, is then built on its own by the heuristic: the
//! clusters in parallel, each the same tree on any number of threads.
//!
//! A height field falls apart into its grid cells this way, so it is never split at all;
//! a city falls apart into its buildings; a closed mesh such as the bunny stays one
//! cluster and is built exactly as without separation. These free planes are the only
//! nodes of a tree that hold no fragment.

use std::ops::ControlFlow;

use rayon::prelude::*;

use super::draft::{Draft, DraftNode};
use super::{BuildError, BuildOptions, BuildProgress, NodeId};
use crate::geom::{Aabb, Classification, Facing, Plane, Polygon, Tolerance, balanced_gap};

/// A scene divided by free planes: the planes, and the clusters between them.
pub(super) struct Separation {
    /// The free planes, each before the planes below it.
    separators: Vec<Separator>,
    /// The polygons of each cluster, in input order.
    clusters: Vec<Vec<Polygon>>,
    /// The depth in the tree of each cluster's root.
    cluster_depths: Vec<u32>,
}

/// One free plane: the polygons lying in it (there may be some: a wall along a street)
/// and what lies on each side.
struct Separator {
    plane: Plane,
    same: Vec<Polygon>,
    opposite: Vec<Polygon>,
    front: Option<Part>,
    back: Option<Part>,
    depth: u32,
}

/// What lies on one side of a free plane.
#[derive(Clone, Copy, Debug)]
enum Part {
    Separator(usize),
    Cluster(usize),
}

/// A group of polygons still to divide (their input indices), and where it hangs.
struct Group {
    items: Vec<u32>,
    parent: Option<(usize, bool)>,
    depth: u32,
}

/// One free plane through a group, and the group's polygons sorted by it.
struct Division {
    plane: Plane,
    front: Vec<u32>,
    back: Vec<u32>,
    same: Vec<u32>,
    opposite: Vec<u32>,
}

impl Separation {
    /// Divides the polygons by free planes for as long as there are gaps.
    pub(super) fn of(polygons: Vec<Polygon>, tolerance: Tolerance) -> Self {
        let boxes: Vec<Aabb> = polygons
            .iter()
            .map(|p| Aabb::from_points(p.vertices().iter().copied()).unwrap_or(Aabb::everywhere()))
            .collect();
        let mut slots: Vec<Option<Polygon>> = polygons.into_iter().map(Some).collect();
        let mut separation = Self {
            separators: Vec::new(),
            clusters: Vec::new(),
            cluster_depths: Vec::new(),
        };
        let mut frontier = Vec::new();
        if !slots.is_empty() {
            frontier.push(Group {
                items: (0..slots.len() as u32).collect(),
                parent: None,
                depth: 0,
            });
        }
        // Level by level, each level's groups divided in parallel, then placed in order (so
        // the result does not depend on the threads). A loop, not recursion: a chain of
        // uneven gaps may be as long as the scene.
        while !frontier.is_empty() {
            let divisions: Vec<Option<Division>> = frontier
                .par_iter_mut()
                .map(|group| divide(&mut group.items, &boxes, &slots, tolerance))
                .collect();
            let mut next = Vec::new();
            for (group, division) in frontier.into_iter().zip(divisions) {
                let part = match division {
                    Some(division) => {
                        separation.add_separator(division, &group, &mut slots, &mut next)
                    }
                    None => separation.add_cluster(group.items, group.depth, &mut slots),
                };
                if let Some((parent, in_front)) = group.parent {
                    let parent = &mut separation.separators[parent];
                    *(if in_front {
                        &mut parent.front
                    } else {
                        &mut parent.back
                    }) = Some(part);
                }
            }
            frontier = next;
        }
        separation
    }

    /// A free plane through `group`, with the polygons lying in it; its sides become
    /// groups of the next level.
    fn add_separator(
        &mut self,
        division: Division,
        group: &Group,
        slots: &mut [Option<Polygon>],
        next: &mut Vec<Group>,
    ) -> Part {
        let id = self.separators.len();
        let mut take = |items: &[u32]| -> Vec<Polygon> {
            items
                .iter()
                .filter_map(|&i| slots[i as usize].take())
                .collect()
        };
        self.separators.push(Separator {
            plane: division.plane,
            same: take(&division.same),
            opposite: take(&division.opposite),
            front: None,
            back: None,
            depth: group.depth,
        });
        for (items, in_front) in [(division.back, false), (division.front, true)] {
            if !items.is_empty() {
                next.push(Group {
                    items,
                    parent: Some((id, in_front)),
                    depth: group.depth + 1,
                });
            }
        }
        Part::Separator(id)
    }

    /// A group no gap divides, as a cluster: its polygons in input order.
    fn add_cluster(
        &mut self,
        mut items: Vec<u32>,
        depth: u32,
        slots: &mut [Option<Polygon>],
    ) -> Part {
        items.sort_unstable();
        let polygons = items
            .iter()
            .filter_map(|&i| slots[i as usize].take())
            .collect();
        self.clusters.push(polygons);
        self.cluster_depths.push(depth);
        Part::Cluster(self.clusters.len() - 1)
    }

    /// How many free planes divide the scene.
    pub(super) fn planes(&self) -> usize {
        self.separators.len()
    }

    /// The polygons of a scene no free plane divides: its one cluster, or none.
    pub(super) fn into_polygons(self) -> Vec<Polygon> {
        debug_assert_eq!(self.planes(), 0, "only an undivided scene is one cluster");
        self.clusters.into_iter().flatten().collect()
    }

    /// Builds every cluster (in parallel, in chunks of about a 64th of the scene, calling
    /// `control` between chunks) and joins their trees under the free planes.
    pub(super) fn build(
        self,
        options: &BuildOptions,
        control: &mut dyn FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Result<Draft, BuildError> {
        let input: usize =
            self.clusters.iter().map(Vec::len).sum::<usize>() + self.separator_fragments();
        let chunk_size = (input / 64).max(1);
        let mut built = ClusterBuilds {
            options,
            made: input,
            placed: self.separator_fragments(),
            trees: Vec::with_capacity(self.clusters.len()),
        };
        let mut clusters = self.clusters.into_iter().enumerate().peekable();
        while clusters.peek().is_some() {
            let mut chunk = Vec::new();
            let mut size = 0;
            while let Some((index, cluster)) =
                clusters.next_if(|(_, c)| chunk.is_empty() || size + c.len() <= chunk_size)
            {
                size += cluster.len();
                chunk.push((index, cluster));
            }
            built.chunk(chunk, control)?;
        }
        let trees = built.trees;
        Ok(join(
            self.separators,
            trees,
            &self.cluster_depths,
            options,
            input,
        ))
    }

    fn separator_fragments(&self) -> usize {
        self.separators
            .iter()
            .map(|s| s.same.len() + s.opposite.len())
            .sum()
    }
}

/// A group's most even free plane and its polygons sorted by it; `None` when no gap
/// divides the group, or (against rounding) a polygon would straddle the plane.
fn divide(
    items: &mut [u32],
    boxes: &[Aabb],
    slots: &[Option<Polygon>],
    tolerance: Tolerance,
) -> Option<Division> {
    if items.len() < 2 {
        return None;
    }
    let extent = |&i: &u32, axis: usize| {
        let b = &boxes[i as usize];
        (b.min()[axis], b.max()[axis])
    };
    // Boxes may overlap by the tolerance: the plane, halfway, is then within half of it of
    // every vertex on the wrong side, which counts as lying on it.
    let (plane, _) = balanced_gap(items, extent, -tolerance.get())?;
    let mut division = Division {
        plane,
        front: Vec::new(),
        back: Vec::new(),
        same: Vec::new(),
        opposite: Vec::new(),
    };
    for &i in items.iter() {
        let polygon = slots[i as usize].as_ref()?;
        match polygon.classify(&plane, tolerance) {
            Classification::Front => division.front.push(i),
            Classification::Back => division.back.push(i),
            Classification::Coplanar(Facing::Same) => division.same.push(i),
            Classification::Coplanar(Facing::Opposite) => division.opposite.push(i),
            Classification::Spanning => return None,
        }
    }
    // The sides need no order (each cluster is put back in input order when it is made),
    // but polygons kept in a node are.
    division.same.sort_unstable();
    division.opposite.sort_unstable();
    Some(division)
}

/// The clusters' trees as they are built, and the fragments made and placed so far.
struct ClusterBuilds<'o> {
    options: &'o BuildOptions,
    /// Fragments made so far: the polygons of clusters not yet built and the fragments of
    /// those built.
    made: usize,
    placed: usize,
    trees: Vec<Draft>,
}

impl ClusterBuilds<'_> {
    /// Builds one chunk of clusters: a single large one on this thread, reporting to
    /// `control` as it goes; several small ones in parallel.
    fn chunk(
        &mut self,
        chunk: Vec<(usize, Vec<Polygon>)>,
        control: &mut dyn FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Result<(), BuildError> {
        let size: usize = chunk.iter().map(|(_, c)| c.len()).sum();
        let (placed, others) = (self.placed, self.made - size);
        let trees = if let [(index, _)] = chunk[..] {
            let options = self.options_for(index, others);
            let cluster = chunk.into_iter().flat_map(|(_, c)| c).collect();
            let mut forward = |p: BuildProgress| {
                control(BuildProgress {
                    placed: placed + p.placed,
                    total: others + p.total,
                })
            };
            vec![Draft::build_unseparated(cluster, &options, &mut forward)?]
        } else {
            chunk
                .into_par_iter()
                .map(|(index, cluster)| {
                    let options = self.options_for(index, others);
                    Draft::build_unseparated(cluster, &options, &mut |_| ControlFlow::Continue(()))
                })
                .collect::<Result<Vec<_>, _>>()?
        };
        for tree in trees {
            self.placed += tree.fragments.len();
            self.made += tree.splits();
            self.trees.push(tree);
        }
        if self.made > self.options.max_fragments {
            return Err(BuildError::TooManyFragments {
                limit: self.options.max_fragments,
            });
        }
        let progress = BuildProgress {
            placed: self.placed,
            total: self.made,
        };
        match control(progress) {
            ControlFlow::Break(()) => Err(BuildError::Cancelled),
            ControlFlow::Continue(()) => Ok(()),
        }
    }

    /// The options for one cluster: its own seed, so that the random heuristics do not
    /// repeat one pattern in every cluster, and what is left of the fragment limit when
    /// the rest of the scene (`others` fragments) is not split further.
    fn options_for(&self, index: usize, others: usize) -> BuildOptions {
        BuildOptions {
            seed: self
                .options
                .seed
                .wrapping_add((index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)),
            max_fragments: self.options.max_fragments.saturating_sub(others),
            ..*self.options
        }
    }
}

/// The tree of free planes with the clusters' trees under them: the planes are the first
/// nodes (the root first), then each cluster's nodes, in cluster order.
fn join(
    separators: Vec<Separator>,
    trees: Vec<Draft>,
    cluster_depths: &[u32],
    options: &BuildOptions,
    input_polygons: usize,
) -> Draft {
    let node_count = separators.len() + trees.iter().map(|t| t.nodes.len()).sum::<usize>();
    let fragment_count = input_polygons + trees.iter().map(Draft::splits).sum::<usize>();
    let mut nodes = Vec::with_capacity(node_count);
    let mut fragments = Vec::with_capacity(fragment_count);
    let mut roots = Vec::with_capacity(trees.len());
    let mut next_node = separators.len();
    for tree in &trees {
        roots.push(NodeId(next_node as u32));
        next_node += tree.nodes.len();
    }
    let link = |part: Option<Part>| {
        part.map(|part| match part {
            Part::Separator(index) => NodeId(index as u32),
            Part::Cluster(index) => roots[index],
        })
    };
    for separator in separators {
        let start = fragments.len() as u32;
        fragments.extend(separator.same);
        let same_end = fragments.len() as u32;
        fragments.extend(separator.opposite);
        nodes.push(DraftNode {
            plane: separator.plane,
            start,
            same_end,
            end: fragments.len() as u32,
            front: link(separator.front),
            back: link(separator.back),
            depth: separator.depth,
        });
    }
    for ((tree, root), &depth) in trees.into_iter().zip(&roots).zip(cluster_depths) {
        let (node_base, fragment_base) = (root.0, fragments.len() as u32);
        nodes.extend(
            tree.nodes
                .into_iter()
                .map(|node| node.moved(node_base, fragment_base, depth)),
        );
        fragments.extend(tree.fragments);
    }
    Draft {
        nodes,
        fragments,
        tolerance: options.tolerance,
        heuristic: options.heuristic,
        input_polygons,
    }
}
