//! How a finished tree keeps its fragments: compact, sharing what fragments share.
//!
//! - Every distinct vertex is stored once, in a pool; a fragment lists its corners as
//!   indices into it. A mesh vertex is shared by the triangles around it, and a split
//!   makes both pieces meet at the same new points, so the pool holds fewer vertices than
//!   the fragments have corners (the bunny's 5,490 fragments: about a vertex each).
//! - Every distinct plane is stored once: the pieces of a face keep its plane exactly, and
//!   a node's plane is the plane of the polygon it was chosen from.
//! - A fragment is then 16 bytes (where its corners start, its plane, face and material),
//!   its corners 4 bytes each.
//!
//! Sharing is by exact equality of the `f64` bits, so packing changes no coordinate: a
//! packed tree draws, classifies and validates exactly as its draft would.

use std::hash::{BuildHasher, Hash};
use std::ops::Range;

use glam::{DQuat, DVec3};
use hashbrown::HashTable;
use hashbrown::hash_table::Entry;
use rustc_hash::FxBuildHasher;

use super::draft::Draft;
use super::{BspTree, Node, NodeId};
use crate::geom::{FaceId, MaterialId, Plane, Polygon, PolygonRef};

/// One fragment: where its corners start, and indices of its plane, face and material.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Record {
    first_corner: u32,
    plane: u32,
    face: FaceId,
    material: MaterialId,
}

/// The fragments of a tree, their vertices in one pool and their planes in one table.
#[derive(Clone, Debug, Default)]
pub(super) struct FragmentStore {
    pool: Vec<DVec3>,
    corners: Vec<u32>,
    records: Vec<Record>,
    planes: Vec<Plane>,
}

impl FragmentStore {
    /// How many fragments there are.
    pub(super) fn len(&self) -> usize {
        self.records.len()
    }

    /// Fragment `index`.
    pub(super) fn get(&self, index: usize) -> PolygonRef<'_> {
        let record = &self.records[index];
        PolygonRef::pooled(
            &self.pool,
            &self.corners[self.corner_range(index)],
            &self.planes[record.plane as usize],
            record.face,
            record.material,
        )
    }

    fn corner_range(&self, index: usize) -> Range<usize> {
        let start = self.records[index].first_corner as usize;
        let end = self
            .records
            .get(index + 1)
            .map_or(self.corners.len(), |next| next.first_corner as usize);
        start..end
    }

    /// Plane `index` of the table.
    pub(super) fn plane(&self, index: u32) -> &Plane {
        &self.planes[index as usize]
    }

    /// The shared vertices.
    pub(super) fn pool(&self) -> &[DVec3] {
        &self.pool
    }

    /// Bytes held: the pool, the corner lists, the fragments and the planes.
    pub(super) fn memory_bytes(&self) -> usize {
        self.pool.capacity() * size_of::<DVec3>()
            + self.corners.capacity() * size_of::<u32>()
            + self.records.capacity() * size_of::<Record>()
            + self.planes.capacity() * size_of::<Plane>()
    }

    /// Makes `self` the rigid move of `source` (rotated about the origin, then
    /// translated): every shared vertex and plane moves once. `self` must be a copy of
    /// `source` (as a moving object's posed tree is of its own).
    pub(super) fn move_rigidly_from(
        &mut self,
        source: &FragmentStore,
        rotation: DQuat,
        translation: DVec3,
    ) {
        debug_assert_eq!(self.records, source.records);
        for (to, &from) in self.pool.iter_mut().zip(&source.pool) {
            *to = rotation * from + translation;
        }
        for (to, from) in self.planes.iter_mut().zip(&source.planes) {
            *to = from.moved_rigidly(rotation, translation);
        }
    }
}

/// Packs polygons into a store, sharing vertices and planes with equal bits.
///
/// The look-ups hold only indices into the store's own lists (4 bytes a slot), so that
/// packing a million fragments costs little memory beyond the packed tree.
struct Packer {
    store: FragmentStore,
    vertex_index: HashTable<u32>,
    plane_index: HashTable<u32>,
}

/// The bits of a vertex, for finding an equal one.
fn vertex_bits(v: &DVec3) -> [u64; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

/// The bits of a plane, for finding an equal one.
fn plane_bits(plane: &Plane) -> [u64; 4] {
    let n = plane.normal();
    [
        n.x.to_bits(),
        n.y.to_bits(),
        n.z.to_bits(),
        plane.d().to_bits(),
    ]
}

/// The index of an item with `item`'s key in `items`, pushing `item` if there is none.
fn intern<T, K: Eq + Hash>(
    table: &mut HashTable<u32>,
    items: &mut Vec<T>,
    item: T,
    key: impl Fn(&T) -> K,
) -> u32 {
    let hash_of = |k: &K| FxBuildHasher.hash_one(k);
    let wanted = key(&item);
    let entry = table.entry(
        hash_of(&wanted),
        |&i| key(&items[i as usize]) == wanted,
        |&i| hash_of(&key(&items[i as usize])),
    );
    match entry {
        Entry::Occupied(found) => *found.get(),
        Entry::Vacant(slot) => {
            let index = items.len() as u32;
            slot.insert(index);
            items.push(item);
            index
        }
    }
}

impl Packer {
    fn with_capacity(fragments: usize) -> Self {
        let mut store = FragmentStore::default();
        store.records.reserve_exact(fragments);
        store.corners.reserve(fragments * 3);
        Self {
            store,
            vertex_index: HashTable::new(),
            plane_index: HashTable::new(),
        }
    }

    fn plane(&mut self, plane: Plane) -> u32 {
        intern(
            &mut self.plane_index,
            &mut self.store.planes,
            plane,
            plane_bits,
        )
    }

    fn vertex(&mut self, v: DVec3) -> u32 {
        intern(&mut self.vertex_index, &mut self.store.pool, v, vertex_bits)
    }

    fn fragment(&mut self, polygon: &Polygon) {
        let record = Record {
            first_corner: self.store.corners.len() as u32,
            plane: self.plane(*polygon.plane()),
            face: polygon.face(),
            material: polygon.material(),
        };
        for &v in polygon.vertices() {
            let index = self.vertex(v);
            self.store.corners.push(index);
        }
        self.store.records.push(record);
    }

    fn finish(self) -> FragmentStore {
        let Packer {
            mut store,
            vertex_index,
            plane_index,
        } = self;
        // The look-ups go first: shrinking copies the tables.
        drop((vertex_index, plane_index));
        store.pool.shrink_to_fit();
        store.corners.shrink_to_fit();
        store.planes.shrink_to_fit();
        store
    }
}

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
            debug_assert_eq!(node.start as usize, packer.store.len());
            let plane = packer.plane(node.plane);
            for fragment in fragments.by_ref().take(node.fragments().len()) {
                packer.fragment(&fragment);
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
        debug_assert_eq!(packer.store.len(), fragment_count);
        BspTree {
            nodes,
            store: packer.finish(),
            tolerance: draft.tolerance,
            heuristic: draft.heuristic,
            input_polygons: draft.input_polygons,
            subtree_bounds: std::sync::OnceLock::new(),
        }
    }
}

/// A run of a tree's fragments, in order: each a [`PolygonRef`] into the tree.
#[derive(Clone)]
pub struct Fragments<'a> {
    store: &'a FragmentStore,
    range: Range<usize>,
}

impl<'a> Fragments<'a> {
    pub(super) fn new(store: &'a FragmentStore, range: Range<usize>) -> Self {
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
                .flat_map(|f| f.vertices().iter().map(|v| vertex_bits(v).to_vec()))
                .collect(),
        );
        let planes = distinct(
            draft
                .fragments
                .iter()
                .map(|f| *f.plane())
                .chain(draft.nodes.iter().map(|n| n.plane))
                .map(|p| plane_bits(&p).to_vec())
                .collect(),
        );
        // Each distinct vertex and plane once: a closed mesh's vertex is a corner of
        // several triangles.
        assert_eq!(tree.vertex_pool().len(), vertices);
        assert_eq!(tree.store.planes.len(), planes);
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
