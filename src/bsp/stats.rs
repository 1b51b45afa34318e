//! Figures about a tree's size and shape, for reports.

use serde::Serialize;

use super::{BspTree, Node};

/// Size and shape of a tree. How many polygons went in and how much memory the tree holds
/// are [`BspTree::input_polygons`] and [`BspTree::memory_bytes`].
///
/// Field names are the report's JSON keys and CSV columns (the report flattens these
/// figures into its rows), and do not change.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TreeStats {
    /// Fragments in the tree.
    pub fragments: usize,
    /// Fragments made by splitting (`fragments - input_polygons`).
    pub splits: usize,
    /// Nodes.
    pub nodes: usize,
    /// Nodes without children.
    pub leaves: usize,
    /// The deepest node's depth (the root is at depth 0).
    pub max_depth: u32,
    /// The mean depth of the fragments' nodes.
    pub mean_depth: f64,
    /// Mean over internal nodes of `min(front, back) / max(front, back)`, counting the
    /// fragments in each subtree: 1 is perfectly balanced, 0 a list.
    pub balance: f64,
    /// `mean_depth / log2(nodes)`: about 1 for a balanced tree, large for a list.
    pub depth_ratio: f64,
    /// The most fragments lying in one node's plane.
    pub max_coplanar: usize,
    /// The mean number of fragments per node.
    pub mean_coplanar: f64,
    /// Nodes on free planes, which hold no fragment (see
    /// [`BuildOptions::separate`](super::BuildOptions::separate)).
    pub free_planes: usize,
}

impl TreeStats {
    /// The figures with every fraction rounded to `digits` decimal places, so that a
    /// report reads the same on every machine.
    #[must_use]
    pub fn rounded(mut self, digits: i32) -> Self {
        let round = |v: f64| {
            let scale = 10f64.powi(digits);
            (v * scale).round() / scale
        };
        self.mean_depth = round(self.mean_depth);
        self.balance = round(self.balance);
        self.depth_ratio = round(self.depth_ratio);
        self.mean_coplanar = round(self.mean_coplanar);
        self
    }
}

impl BspTree {
    /// Computes the tree's figures in one pass over the nodes (no recursion).
    #[must_use]
    pub fn stats(&self) -> TreeStats {
        let nodes = self.nodes.len();
        let fragments = self.fragment_count();
        let subtree = self.subtree_fragment_counts();
        let fragments_at = |n: &Node| n.fragment_count();
        let count = |child: Option<super::NodeId>| child.map_or(0, |c| subtree[c.index()]);
        let internal: Vec<f64> = self
            .nodes
            .iter()
            .filter(|n| n.front().is_some() || n.back().is_some())
            .map(|n| {
                let (f, b) = (count(n.front()), count(n.back()));
                f.min(b) as f64 / f.max(b) as f64
            })
            .collect();
        let depth_sum: f64 = self
            .nodes
            .iter()
            .map(|n| f64::from(n.depth) * fragments_at(n) as f64)
            .sum();
        let mean_depth = if fragments > 0 {
            depth_sum / fragments as f64
        } else {
            0.0
        };
        let log_nodes = (nodes as f64).log2();
        TreeStats {
            fragments,
            splits: self.splits(),
            nodes,
            leaves: self
                .nodes
                .iter()
                .filter(|n| n.front().is_none() && n.back().is_none())
                .count(),
            max_depth: self.nodes.iter().map(|n| n.depth).max().unwrap_or(0),
            mean_depth,
            balance: mean(&internal).unwrap_or(1.0),
            depth_ratio: if log_nodes > 0.0 {
                mean_depth / log_nodes
            } else {
                0.0
            },
            max_coplanar: self.nodes.iter().map(fragments_at).max().unwrap_or(0),
            mean_coplanar: if nodes > 0 {
                fragments as f64 / nodes as f64
            } else {
                0.0
            },
            free_planes: self
                .nodes
                .iter()
                .filter(|n| n.fragment_count() == 0)
                .count(),
        }
    }

    /// Fragments in each node's subtree. Children are always made after their parent, so
    /// one pass from the last node back to the root sums them.
    fn subtree_fragment_counts(&self) -> Vec<usize> {
        let mut counts: Vec<usize> = self.nodes.iter().map(Node::fragment_count).collect();
        for i in (0..self.nodes.len()).rev() {
            let node = &self.nodes[i];
            let below: usize = [node.front(), node.back()]
                .into_iter()
                .flatten()
                .map(|c| counts[c.index()])
                .sum();
            counts[i] += below;
        }
        counts
    }

    /// Bytes held by the tree: nodes, fragments, their corners, the shared vertices and
    /// planes.
    #[must_use]
    pub fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>() + self.store.memory_bytes()
    }
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}
