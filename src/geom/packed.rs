//! Polygons packed for a finished BSP tree: compact, sharing what fragments share.
//!
//! - Every distinct vertex is stored once, in a pool; a polygon lists its corners as
//!   indices into it. A mesh vertex is shared by the triangles around it, and a split
//!   makes both pieces meet at the same new points, so the pool holds far fewer vertices
//!   than the polygons have corners.
//! - Every distinct plane is stored once: the pieces of a face keep its plane exactly, and
//!   a BSP node's plane is the plane of the polygon it was chosen from.
//! - A polygon is then 16 bytes (where its corners start, its plane, face and material),
//!   its corners 4 bytes each.
//!
//! Sharing is by exact equality of the `f64` bits, so packing changes no coordinate: a
//! packed polygon draws, classifies and validates exactly as the polygon it was made from.

use std::hash::{BuildHasher, Hash};
use std::ops::Range;

use glam::{DQuat, DVec3};
use hashbrown::HashTable;
use hashbrown::hash_table::Entry;
use rustc_hash::FxBuildHasher;

use super::{FaceId, MaterialId, Plane, Polygon, PolygonRef};

/// One polygon: where its corners start, and indices of its plane, face and material.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Record {
    first_corner: u32,
    plane: u32,
    face: FaceId,
    material: MaterialId,
}

/// Polygons with their vertices in one pool and their planes in one table, in the order
/// they were packed.
#[derive(Clone, Debug, Default)]
pub struct PackedPolygons {
    pool: Vec<DVec3>,
    corners: Vec<u32>,
    records: Vec<Record>,
    planes: Vec<Plane>,
}

impl PackedPolygons {
    /// How many fragments there are.
    pub(crate) fn len(&self) -> usize {
        self.records.len()
    }

    /// Polygon `index`.
    pub(crate) fn get(&self, index: usize) -> PolygonRef<'_> {
        debug_assert!(index < self.records.len());
        PolygonRef::packed(self, index as u32)
    }

    /// Polygon `index`'s corners: indices into the pool.
    pub(crate) fn corners(&self, index: u32) -> &[u32] {
        &self.corners[self.corner_range(index as usize)]
    }

    /// Polygon `index`'s plane, face and material.
    pub(crate) fn parts(&self, index: u32) -> (&Plane, FaceId, MaterialId) {
        let record = &self.records[index as usize];
        (
            &self.planes[record.plane as usize],
            record.face,
            record.material,
        )
    }

    /// Hints that polygon `index`'s record will be read soon (see [`crate::prefetch`]).
    #[inline]
    pub(crate) fn prefetch_record(&self, index: usize) {
        if let Some(record) = self.records.get(index) {
            crate::prefetch::prefetch(record);
        }
    }

    /// Hints that polygon `index`'s corner list will be read soon. This reads the
    /// polygon's record, so it should be called once that has been read ahead.
    #[inline]
    pub(crate) fn prefetch_corners(&self, index: usize) {
        if let Some(record) = self.records.get(index)
            && let Some(corner) = self.corners.get(record.first_corner as usize)
        {
            crate::prefetch::prefetch(corner);
        }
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
    pub(crate) fn plane(&self, index: u32) -> &Plane {
        &self.planes[index as usize]
    }

    /// How many distinct planes the polygons have.
    #[cfg(test)]
    pub(crate) fn plane_count(&self) -> usize {
        self.planes.len()
    }

    /// The shared vertices.
    pub(crate) fn pool(&self) -> &[DVec3] {
        &self.pool
    }

    /// Bytes held: the pool, the corner lists, the fragments and the planes.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.pool.capacity() * size_of::<DVec3>()
            + self.corners.capacity() * size_of::<u32>()
            + self.records.capacity() * size_of::<Record>()
            + self.planes.capacity() * size_of::<Plane>()
    }

    /// Makes `self` the rigid move of `source` (rotated about the origin, then
    /// translated): every shared vertex and plane moves once. `self` must be a copy of
    /// `source` (as a moving object's posed tree is of its own).
    pub(crate) fn move_rigidly_from(
        &mut self,
        source: &PackedPolygons,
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
pub(crate) struct Packer {
    store: PackedPolygons,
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
    /// A packer with room for `fragments` polygons.
    pub(crate) fn with_capacity(fragments: usize) -> Self {
        let mut store = PackedPolygons::default();
        store.records.reserve_exact(fragments);
        store.corners.reserve(fragments * 3);
        Self {
            store,
            vertex_index: HashTable::new(),
            plane_index: HashTable::new(),
        }
    }

    /// The index of `plane` in the table, added if it is new.
    pub(crate) fn plane(&mut self, plane: Plane) -> u32 {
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

    /// Packs one more polygon.
    pub(crate) fn push(&mut self, polygon: &Polygon) {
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

    /// How many polygons are packed so far.
    pub(crate) fn len(&self) -> usize {
        self.store.records.len()
    }

    /// The packed polygons.
    pub(crate) fn finish(self) -> PackedPolygons {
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
