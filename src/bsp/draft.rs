//! The tree as the builder makes it: nodes with their planes, fragments as polygons with
//! their own vertices. Builds, forks and the free planes' join work on drafts, which are
//! cheap to extend and to graft together; a finished build packs its draft into a
//! [`BspTree`](super::BspTree), whose fragments share one vertex pool (see `store`).

use std::ops::Range;

use super::{Heuristic, NodeId};
use crate::geom::{Plane, Polygon, Tolerance};

/// A node of a tree being built.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct DraftNode {
    pub(super) plane: Plane,
    /// `start..same_end` face the plane's way, `same_end..end` face the other way.
    pub(super) start: u32,
    pub(super) same_end: u32,
    pub(super) end: u32,
    pub(super) front: Option<NodeId>,
    pub(super) back: Option<NodeId>,
    pub(super) depth: u32,
}

impl DraftNode {
    /// The node as it sits in a larger tree: its node ids after `node_base` others, its
    /// fragments after `fragment_base` others, its depth below a root at `depth`.
    pub(super) fn moved(self, node_base: u32, fragment_base: u32, depth: u32) -> DraftNode {
        let shift = |id: Option<NodeId>| id.map(|NodeId(i)| NodeId(i + node_base));
        DraftNode {
            start: self.start + fragment_base,
            same_end: self.same_end + fragment_base,
            end: self.end + fragment_base,
            front: shift(self.front),
            back: shift(self.back),
            depth: self.depth + depth,
            plane: self.plane,
        }
    }

    /// The node's fragments, in the draft's fragment list.
    pub(super) fn fragments(&self) -> Range<usize> {
        self.start as usize..self.end as usize
    }
}

/// A tree being built: nodes in the order they were made (the root first), each node's
/// fragments a contiguous run of one list.
#[derive(Clone, Debug)]
pub(super) struct Draft {
    pub(super) nodes: Vec<DraftNode>,
    pub(super) fragments: Vec<Polygon>,
    pub(super) tolerance: Tolerance,
    pub(super) heuristic: Heuristic,
    pub(super) input_polygons: usize,
}

impl Draft {
    /// An empty draft for `input_polygons` polygons.
    pub(super) fn new(tolerance: Tolerance, heuristic: Heuristic, input_polygons: usize) -> Self {
        Self {
            nodes: Vec::new(),
            fragments: Vec::with_capacity(input_polygons),
            tolerance,
            heuristic,
            input_polygons,
        }
    }

    /// The root node, or `None` for a draft over no polygons.
    pub(super) fn root(&self) -> Option<NodeId> {
        (!self.nodes.is_empty()).then_some(NodeId(0))
    }

    /// Fragments made by splitting: fragments minus input polygons.
    pub(super) fn splits(&self) -> usize {
        self.fragments.len().saturating_sub(self.input_polygons)
    }
}
