//! How a finished tree keeps its fragments: packed (see [`PackedPolygons`]), each distinct
//! vertex and plane once, and read as [`PolygonRef`]s.

use std::ops::Range;

use super::draft::Draft;
use super::{BspTree, Node, NodeId};
use crate::geom::{PackedPolygons, Packer, PolygonRef};

impl BspTree {
    /// The finished tree of a draft: its fragments packed, its nodes pointing into the
    /// shared plane table.
    pub(super) fn from_draft(draft: Draft) -> BspTree {
        let fragment_count = draft.fragments.len();
        let mut packer = Packer::with_capacity(fragment_count);
        let link = |id: Option<NodeId>| id.map_or(0, |NodeId(i)| i);
        let mut nodes = Vec::with_capacity(draft.nodes.len());
        // Each draft fragment is dropped once packed, so that a large tree's vertices are
        // not held twice.
        let mut fragments = draft.fragments.into_iter();
        for node in &draft.nodes {
            debug_assert_eq!(node.start as usize, packer.len());
            let plane = packer.plane(node.plane);
            for fragment in fragments.by_ref().take(node.fragments().len()) {
                packer.push(&fragment);
            }
            nodes.push(Node {
                plane,
                start: node.start,
                same_end: node.same_end,
                end: node.end,
                front: link(node.front),
                back: link(node.back),
                depth: node.depth,
            });
        }
        debug_assert_eq!(packer.len(), fragment_count);
        BspTree {
            nodes,
            store: packer.finish(),
            tolerance: draft.tolerance,
            heuristic: draft.heuristic,
            input_polygons: draft.input_polygons,
            subtrees: std::sync::OnceLock::new(),
        }
    }
}

/// A run of a tree's fragments, in order: each a [`PolygonRef`] into the tree.
#[derive(Clone)]
pub struct Fragments<'a> {
    store: &'a PackedPolygons,
    range: Range<usize>,
}

impl<'a> Fragments<'a> {
    pub(super) fn new(store: &'a PackedPolygons, range: Range<usize>) -> Self {
        Self { store, range }
    }

    /// The fragment at `index` of the run, if there is one.
    #[must_use]
    pub fn get(&self, index: usize) -> Option<PolygonRef<'a>> {
        (index < self.range.len()).then(|| self.store.get(self.range.start + index))
    }
}

impl<'a> Iterator for Fragments<'a> {
    type Item = PolygonRef<'a>;

    fn next(&mut self) -> Option<PolygonRef<'a>> {
        self.range.next().map(|i| self.store.get(i))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        self.range.size_hint()
    }
}

impl ExactSizeIterator for Fragments<'_> {}

impl<'a> DoubleEndedIterator for Fragments<'a> {
    fn next_back(&mut self) -> Option<PolygonRef<'a>> {
        self.range.next_back().map(|i| self.store.get(i))
    }
}

/// Equal when they hold equal fragments in the same order.
impl PartialEq for Fragments<'_> {
    fn eq(&self, other: &Self) -> bool {
        Iterator::eq(self.clone(), other.clone())
    }
}

impl std::fmt::Debug for Fragments<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.clone()).finish()
    }
}

#[cfg(test)]
mod tests {
    use std::ops::ControlFlow;

    use glam::{DQuat, DVec3};

    use super::*;
    use crate::bsp::{BuildOptions, Heuristic};
    use crate::scene::{SceneOptions, builtin};

    fn teapot_draft() -> Draft {
        let Some(Ok(teapot)) = builtin("teapot", &SceneOptions::default()) else {
            panic!("no teapot");
        };
        let options =
            BuildOptions::for_scene(&teapot).with_heuristic(Heuristic::Weighted { weight: 8.0 });
        Draft::build(teapot.polygons().to_vec(), &options, &mut |_| {
            ControlFlow::Continue(())
        })
        .expect("build")
    }

    #[test]
    fn packing_keeps_every_fragment_and_plane_bit_for_bit() {
        let draft = teapot_draft();
        let tree = BspTree::from_draft(draft.clone());
        assert_eq!(tree.fragment_count(), draft.fragments.len());
        for (packed, polygon) in tree.fragments().zip(&draft.fragments) {
            assert_eq!(packed, *polygon);
        }
        for (id, node) in draft.nodes.iter().enumerate() {
            let packed = tree.node(NodeId(id as u32));
            assert_eq!(*tree.node_plane(NodeId(id as u32)), node.plane);
            assert_eq!(
                (packed.front(), packed.back(), packed.depth()),
                (node.front, node.back, node.depth)
            );
            assert_eq!(packed.fragment_count(), node.fragments().len());
        }
    }

    #[test]
    fn packing_shares_vertices_and_planes() {
        let draft = teapot_draft();
        let corners: usize = draft.fragments.iter().map(|f| f.vertices().len()).sum();
        let tree = BspTree::from_draft(draft.clone());
        let distinct = |keys: Vec<Vec<u64>>| {
            keys.into_iter()
                .collect::<std::collections::HashSet<_>>()
                .len()
        };
        let vertices = distinct(
            draft
                .fragments
                .iter()
                .flat_map(|f| {
                    f.vertices()
                        .iter()
                        .map(|v| v.to_array().map(f64::to_bits).to_vec())
                })
                .collect(),
        );
        let planes = distinct(
            draft
                .fragments
                .iter()
                .map(|f| *f.plane())
                .chain(draft.nodes.iter().map(|n| n.plane))
                .map(|p| [p.normal().to_array(), [p.d(); 3]].concat())
                .map(|bits| bits.into_iter().map(f64::to_bits).collect())
                .collect(),
        );
        // Each distinct vertex and plane once: a closed mesh's vertex is a corner of
        // several triangles.
        assert_eq!(tree.vertex_pool().len(), vertices);
        assert_eq!(tree.store.plane_count(), planes);
        assert!(
            vertices * 3 < corners,
            "{vertices} vertices for {corners} corners"
        );
    }

    #[test]
    fn a_posed_copy_moves_every_shared_vertex_and_plane() {
        let tree = BspTree::from_draft(teapot_draft());
        let mut posed = tree.clone();
        let rotation = DQuat::from_rotation_y(0.5);
        let translation = DVec3::new(1.0, -2.0, 3.0);
        posed
            .store
            .move_rigidly_from(&tree.store, rotation, translation);
        for (moved, still) in posed.fragments().zip(tree.fragments()) {
            let mut expected = still.to_polygon();
            expected.move_rigidly_from(&still.to_polygon(), rotation, translation);
            assert_eq!(moved, expected);
        }
    }
}
