//! The BSP tree: storage here, one file per operation (`build`, `traverse`, `validate`,
//! `stats`, `dot`), each an `impl` block on [`BspTree`].
//!
//! Nodes live in one arena (`Vec<Node>`) and refer to their children by index, so neither
//! building, walking nor dropping a tree thousands of levels deep touches the call stack
//! more than once per operation. Each node's fragments are a contiguous run of one shared
//! fragment array: first those facing the same way as the node's plane, then those facing
//! the other way. A build works on a draft (`draft`), whose fragments own their vertices;
//! the finished tree packs them (`store`): each distinct vertex and plane once, a fragment
//! a few indices into them.

mod build;
mod dot;
mod draft;
mod fork;
mod heuristic;
mod moving;
pub mod optimal;
mod pilot;
mod select;
mod separate;
mod side_table;
mod stats;
mod store;
mod traverse;
mod validate;

pub use build::{BuildError, BuildOptions, BuildProgress, builds_started};
pub use fork::forks_started;
pub use heuristic::{Heuristic, HeuristicFamily, Parameter, ParseHeuristicError};
pub use moving::{MovingFrame, MovingScene, MovingSceneError, Placement, UpdateStats};
pub use stats::TreeStats;
pub use store::Fragments;
pub use traverse::{Entry, Order, Traversal};
pub use validate::ValidationError;

use std::ops::Range;

use glam::DVec3;

use crate::geom::{Aabb, CoarseBox, PackedPolygons, Plane, Tolerance};

/// The index of a node in its tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct NodeId(pub u32);

impl NodeId {
    fn index(self) -> usize {
        self.0 as usize
    }
}

/// One node: a splitting plane, the fragments lying in it, and the subtrees on each side.
/// 28 bytes: the plane is an index into the tree's plane table
/// ([`BspTree::node_plane`] reads it).
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    plane: u32,
    /// `start..same_end` face the plane's way, `same_end..end` face the other way.
    start: u32,
    same_end: u32,
    end: u32,
    /// The children's ids, 0 for none: the root is no node's child.
    front: u32,
    back: u32,
    depth: u32,
}

impl Node {
    /// The subtree in front of the plane, if any.
    #[must_use]
    pub fn front(&self) -> Option<NodeId> {
        (self.front != 0).then_some(NodeId(self.front))
    }

    /// The subtree behind the plane, if any.
    #[must_use]
    pub fn back(&self) -> Option<NodeId> {
        (self.back != 0).then_some(NodeId(self.back))
    }

    /// The node's depth: 0 for the root.
    #[must_use]
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// How many fragments lie in the node's plane.
    #[must_use]
    pub fn fragment_count(&self) -> usize {
        (self.end - self.start) as usize
    }

    fn same_facing(&self) -> Range<usize> {
        self.start as usize..self.same_end as usize
    }

    fn opposite_facing(&self) -> Range<usize> {
        self.same_end as usize..self.end as usize
    }

    fn fragment_range(&self) -> Range<usize> {
        self.start as usize..self.end as usize
    }
}

/// What a front-to-back walk knows of a subtree before it goes in (see
/// [`BspTree::subtrees`]).
///
/// One cache line: the walk reads it for nearly every node it meets, scattered over a
/// large tree, so its boxes are kept in single precision, rounded outward (a box a little
/// too large is only a conservative answer), and the count of the node's own fragments is
/// kept here too, rather than read from the node.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(align(64))]
pub struct Subtree {
    /// The bounding box of its fragments (infinite for none).
    pub bounds: CoarseBox,
    /// The bounding box of the fragments in its root's own plane (infinite for none):
    /// what a walk that has drawn the near side asks about before it hands them over.
    pub own_bounds: CoarseBox,
    /// How many fragments it holds.
    pub fragments: u32,
    /// How many of them lie in its root's own plane.
    pub own_fragments: u32,
}

/// A binary space partitioning tree over convex polygons.
///
/// Build it with [`BspTree::build`], walk it with [`BspTree::traverse`], check it with
/// [`BspTree::validate`].
#[derive(Clone, Debug)]
pub struct BspTree {
    nodes: Vec<Node>,
    /// The fragments, node by node in node order, with the planes of nodes and fragments.
    store: PackedPolygons,
    tolerance: Tolerance,
    heuristic: Heuristic,
    input_polygons: usize,
    /// Per node, the bounding box and the count of its subtree's fragments: worked out on
    /// first use (by a front-to-back walk that skips hidden subtrees), not by every build.
    subtrees: std::sync::OnceLock<Vec<Subtree>>,
}

impl BspTree {
    /// The root node, or `None` for a tree over no polygons.
    #[must_use]
    pub fn root(&self) -> Option<NodeId> {
        (!self.nodes.is_empty()).then_some(NodeId(0))
    }

    /// The node with this id.
    ///
    /// # Panics
    /// If the id is not from this tree.
    #[must_use]
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.index()]
    }

    /// All nodes, in the order they were made (the root first).
    #[must_use]
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node's splitting plane: the plane of the polygon chosen as splitter, or a free
    /// plane between parts of the scene (see [`BuildOptions::separate`]), which holds no
    /// fragment.
    ///
    /// # Panics
    /// If the id is not from this tree.
    #[must_use]
    pub fn node_plane(&self, id: NodeId) -> &Plane {
        self.store.plane(self.node(id).plane)
    }

    /// Every node's plane, in node order.
    pub fn node_planes(&self) -> impl ExactSizeIterator<Item = &Plane> + '_ {
        self.nodes.iter().map(|node| self.store.plane(node.plane))
    }

    /// The fragments lying in a node's plane: same-facing ones first.
    #[must_use]
    pub fn node_fragments(&self, id: NodeId) -> Fragments<'_> {
        Fragments::new(&self.store, self.node(id).fragment_range())
    }

    /// Every fragment of the tree, node by node in node order.
    #[must_use]
    pub fn fragments(&self) -> Fragments<'_> {
        Fragments::new(&self.store, 0..self.store.len())
    }

    /// How many fragments the tree holds.
    #[must_use]
    pub fn fragment_count(&self) -> usize {
        self.store.len()
    }

    /// The vertices the fragments share: a fragment's
    /// [`pooled_corners`](crate::geom::PolygonRef::pooled_corners) index this.
    #[must_use]
    pub fn vertex_pool(&self) -> &[DVec3] {
        self.store.pool()
    }

    /// Per node (indexed by [`NodeId`]), the bounding box of every fragment in its subtree,
    /// how many fragments it holds, and the bounding box of the node's own fragments.
    /// Worked out once, on first use, bottom-up in one pass over the nodes.
    #[must_use]
    pub fn subtrees(&self) -> &[Subtree] {
        self.subtrees.get_or_init(|| {
            let own: Vec<Option<Aabb>> = (0..self.nodes.len())
                .map(|i| {
                    let fragments = self.node_fragments(NodeId(i as u32));
                    Aabb::from_points(fragments.flat_map(|f| f.vertices()))
                })
                .collect();
            let mut subtrees: Vec<(Option<Aabb>, u32)> = own
                .iter()
                .zip(&self.nodes)
                .map(|(&bounds, node)| (bounds, node.fragment_range().len() as u32))
                .collect();
            // Children come after their parents in the node list: a reverse pass sees
            // every child's subtree before its parent's.
            for index in (0..self.nodes.len()).rev() {
                let node = &self.nodes[index];
                for child in [node.front(), node.back()].into_iter().flatten() {
                    let (bounds, count) = subtrees[child.index()];
                    subtrees[index].0 = Aabb::union(subtrees[index].0, bounds);
                    subtrees[index].1 += count;
                }
            }
            let coarse =
                |bounds: Option<Aabb>| CoarseBox::around(&bounds.unwrap_or_else(Aabb::everywhere));
            subtrees
                .into_iter()
                .zip(own)
                .zip(&self.nodes)
                .map(|(((bounds, fragments), own), node)| Subtree {
                    bounds: coarse(bounds),
                    own_bounds: coarse(own),
                    fragments,
                    own_fragments: node.fragment_range().len() as u32,
                })
                .collect()
        })
    }

    /// The tolerance the tree was built with.
    #[must_use]
    pub fn tolerance(&self) -> Tolerance {
        self.tolerance
    }

    /// The heuristic the tree was built with.
    #[must_use]
    pub fn heuristic(&self) -> Heuristic {
        self.heuristic
    }

    /// How many polygons went into the build.
    #[must_use]
    pub fn input_polygons(&self) -> usize {
        self.input_polygons
    }

    /// Fragments made by splitting: fragments minus input polygons.
    #[must_use]
    pub fn splits(&self) -> usize {
        self.store.len().saturating_sub(self.input_polygons)
    }
}
