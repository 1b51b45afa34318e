//! Rollouts counted on a side table, for `fast-pilot:W`.
//!
//! A `pilot:W` rollout builds a node's subtree with the weighted rule only to count its
//! splits. Built as a tree, each node of a rollout scores every distinct plane against its
//! polygons by geometry, afresh in every rollout: on the bunny that made `pilot:11` cost
//! about a hundred `weighted:11` builds, and the rollouts were nine tenths of it.
//!
//! Here the geometry is asked once per pilot node. Which side of each distinct plane each
//! of the node's polygons lies on is classified into bitsets, one bit per polygon for
//! *in front*, *behind* and *spanning* (neither bit: in the plane). A rollout node's score
//! for a plane is then three population counts over the node's membership bits. Pieces
//! that the rollout's splits make get a row of their own (one byte per plane), copied
//! from the polygon they were cut from except where that one spanned the plane: only
//! there can a piece lie differently, and only there is it classified again.
//!
//! Three more things keep a rollout cheap. A child that is its parent but for a few
//! polygons (the usual step down a list-like tree) derives its counts from the parent's,
//! corrected for those few, as the builder's own scores are carried down. A node where no
//! candidate splits anything is not built at all: nothing below it can split either. And
//! a rollout keeps the split count of every subtree it built (a [`RolloutTree`]), so the
//! node that the winning rollout's plane makes next need not roll its own first
//! candidate out again: the count is known, and it bounds the other rollouts from the
//! start.
//!
//! A rollout follows the weighted rule as the builder does: each node takes the distinct
//! plane of least `W * splits + |front - back|`, ties to the plane whose first polygon
//! comes earlier in input order, and puts the polygons in that plane in the node. Where
//! no two polygons share a plane, that is the builder's tie rule too, and a rollout
//! counts exactly the splits of the builder's `weighted:W` tree under the same root
//! (tested). Where planes are shared, ties may go another way: the rollouts then judge
//! by a tree much like the builder's.
//!
//! On the bunny, `fast-pilot:11` makes 5,490 fragments (pilot:11 5,492) in about a twentieth of
//! its time: 390 of its 5,483 nodes judge rollouts, and 389 of those know their first
//! candidate's count from their parent.

use glam::DVec3;
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::OnceLock;

use crate::geom::{Plane, PointSides, Polygon, Split, Tolerance, sides_of};

/// Where a polygon lies against a plane, as a row byte.
const FRONT: u8 = 0;
const BACK: u8 = 1;
const ON: u8 = 2;
const BOTH: u8 = 3;

/// The side code of `polygon` (with its bounding sphere) against `plane`. The one test
/// every table entry comes from, so that a column agrees with the bitsets bit for bit.
fn classify(
    polygon: &Polygon,
    (center, radius): (DVec3, f64),
    plane: &Plane,
    tolerance: Tolerance,
) -> u8 {
    // A bounding sphere clear of the plane decides without the vertices.
    let distance = plane.signed_distance(center);
    let reach = radius + tolerance.get();
    if distance > reach {
        FRONT
    } else if distance < -reach {
        BACK
    } else {
        code(sides_of(polygon.vertices(), plane, tolerance))
    }
}

/// The side code of a classification.
fn code(sides: PointSides) -> u8 {
    match sides {
        PointSides::Front => FRONT,
        PointSides::Back => BACK,
        PointSides::On => ON,
        PointSides::Both => BOTH,
    }
}

/// Which side of each distinct plane of a node's polygons each polygon lies on.
pub(crate) struct SideTable<'p> {
    /// The node's polygons, in input order: a polygon's position is its tie order.
    polygons: &'p [&'p Polygon],
    /// The distinct planes (exactly equal planes are one), in order of first polygon.
    planes: Vec<Plane>,
    /// Per polygon, the index of its plane.
    plane_of: Vec<u32>,
    /// Per plane, the position of its first polygon.
    first: Vec<u32>,
    /// 64-bit words per bitset.
    words: usize,
    /// Per plane, three bitsets over the polygons: in front, behind, spanning (see
    /// [`SideTable::row`]).
    bits: Vec<u64>,
    /// Per polygon, its bounding sphere, and once a rollout cuts it, its column.
    spheres: Vec<(DVec3, f64)>,
    columns: Vec<OnceLock<Column>>,
    weight: f64,
    tolerance: Tolerance,
}

/// One polygon's side codes against every plane of the table, and the planes that span
/// it: what a piece cut from it starts from (only those planes can lie otherwise).
struct Column {
    codes: Box<[u8]>,
    spanned_by: Vec<u32>,
}

/// What a plane does to a set of polygons.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Counts {
    splits: usize,
    /// Counting both pieces of spanning polygons, as the builder's scores do.
    front: usize,
    back: usize,
}

impl Counts {
    /// Counts one more polygon with this side code.
    fn add(&mut self, code: u8) {
        match code {
            FRONT => self.front += 1,
            BACK => self.back += 1,
            BOTH => {
                self.splits += 1;
                self.front += 1;
                self.back += 1;
            }
            _ => {}
        }
    }

    /// Counts one polygon with this side code less.
    fn remove(&mut self, code: u8) {
        match code {
            FRONT => self.front -= 1,
            BACK => self.back -= 1,
            BOTH => {
                self.splits -= 1;
                self.front -= 1;
                self.back -= 1;
            }
            _ => {}
        }
    }
}

/// A rollout node's polygons: whole ones of the table, and pieces of this rollout.
#[derive(Clone, Debug, Default)]
struct Members {
    whole: Vec<u32>,
    pieces: Vec<u32>,
}

impl Members {
    fn len(&self) -> usize {
        self.whole.len() + self.pieces.len()
    }
}

/// A piece a rollout's split made: its shape, plane, tie order and row of side codes.
struct Piece {
    polygon: Polygon,
    plane: u32,
    order: u32,
    /// The planes that span it: where a piece cut from it may lie otherwise than it.
    spanned_by: Vec<u32>,
}

impl<'p> SideTable<'p> {
    /// Classifies every polygon against every distinct plane among them (in parallel).
    /// `polygons` must be in input order; `weight` is the weighted rule's split cost.
    pub(crate) fn new(polygons: &'p [&'p Polygon], weight: f64, tolerance: Tolerance) -> Self {
        let mut index: HashMap<[u64; 4], u32> = HashMap::new();
        let (mut planes, mut plane_of, mut first) = (Vec::new(), Vec::new(), Vec::new());
        for (position, polygon) in polygons.iter().enumerate() {
            let plane = polygon.plane();
            let n = plane.normal();
            let key = [n.x, n.y, n.z, plane.d()].map(f64::to_bits);
            let id = *index.entry(key).or_insert_with(|| {
                planes.push(*plane);
                first.push(position as u32);
                (planes.len() - 1) as u32
            });
            plane_of.push(id);
        }
        let words = polygons.len().div_ceil(64).max(1);
        let spheres: Vec<(DVec3, f64)> = polygons.iter().map(|p| p.bounding_sphere()).collect();
        let mut bits = vec![0u64; planes.len() * 3 * words];
        bits.par_chunks_mut(3 * words)
            .zip(planes.par_iter())
            .for_each(|(row, plane)| {
                for (i, polygon) in polygons.iter().enumerate() {
                    let kind = match classify(polygon, spheres[i], plane, tolerance) {
                        FRONT => 0,
                        BACK => 1,
                        BOTH => 2,
                        _ => continue,
                    };
                    row[i / 64 * 3 + kind] |= 1 << (i % 64);
                }
            });
        let columns = (0..polygons.len()).map(|_| OnceLock::new()).collect();
        Self {
            polygons,
            planes,
            plane_of,
            first,
            words,
            bits,
            spheres,
            columns,
            weight,
            tolerance,
        }
    }

    /// A plane of the table.
    pub(crate) fn plane(&self, plane: u32) -> &Plane {
        &self.planes[plane as usize]
    }

    /// The position (in the table's polygons) of the first polygon in plane `plane`.
    pub(crate) fn first_polygon(&self, plane: u32) -> usize {
        self.first[plane as usize] as usize
    }

    /// The `count` planes of least weighted cost over all the table's polygons, best
    /// first, ties to the earlier first polygon.
    pub(crate) fn ranked(&self, count: usize) -> Vec<u32> {
        let mut rollout = Rollout::new(self);
        let all = Members {
            whole: (0..self.polygons.len() as u32).collect(),
            pieces: Vec::new(),
        };
        // No need to clear the mask: the rollout is dropped.
        let range = rollout.set_mask(&all);
        let mut scored: Vec<(f64, u32, u32)> = (0..self.planes.len() as u32)
            .map(|plane| {
                let counts = rollout.whole_counts(&all, plane, range.clone());
                (self.cost(counts), self.first[plane as usize], plane)
            })
            .collect();
        scored.sort_by(|a, b| {
            (a.0, a.1)
                .partial_cmp(&(b.0, b.1))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        scored
            .into_iter()
            .take(count)
            .map(|(_, _, plane)| plane)
            .collect()
    }

    /// Splits every polygon by `plane` and builds both sides with the weighted rule,
    /// counting the splits of every node: the rollout's tree, or `None` as soon as its
    /// splits must exceed `allowance()`.
    pub(crate) fn rollout(
        &self,
        plane: u32,
        allowance: &dyn Fn() -> Option<usize>,
    ) -> Option<RolloutTree> {
        let mut rollout = Rollout::new(self);
        let mut tree = RolloutTree::default();
        tree.nodes.push(TreeNode::new(self.planes[plane as usize]));
        let root = Pending {
            members: Members {
                whole: (0..self.polygons.len() as u32).collect(),
                pieces: Vec::new(),
            },
            plane,
            counts: Vec::new(),
            node: 0,
        };
        // A node's plane is chosen when it is pushed, while its parent's counts are at
        // hand to derive its own from.
        let mut splits = 0;
        let mut stack = vec![root];
        while let Some(node) = stack.pop() {
            let part = rollout.partition(node.members, node.plane);
            splits += part.cut.len();
            tree.nodes[node.node as usize].total = part.cut.len();
            // A side that is the node but for a few polygons gets its counts from the
            // node's, corrected for those few.
            let changes = [false, true].map(|in_front| {
                (!node.counts.is_empty() && part.changed(in_front) <= MAX_CHANGED)
                    .then(|| part.change(in_front))
            });
            let sides = part.into_sides();
            for ((members, change), slot) in sides.into_iter().zip(changes).zip([1, 0]) {
                if members.len() <= 1 {
                    continue;
                }
                let inherited = change
                    .as_ref()
                    .map(|(removed, added)| (&node.counts[..], removed, &added[..]));
                let Some(plane) = rollout.choose(&members, inherited) else {
                    continue;
                };
                // Where no candidate splits anything, no plane below will either: the
                // subtree makes no splits, whatever its order.
                if rollout
                    .node_counts
                    .iter()
                    .all(|(_, counts)| counts.splits == 0)
                {
                    continue;
                }
                let index = tree.nodes.len() as u32;
                tree.nodes.push(TreeNode::new(self.planes[plane as usize]));
                tree.nodes[node.node as usize].sides[slot] = Some(index);
                let counts = rollout.spare.pop().unwrap_or_default();
                let child = Pending {
                    members,
                    plane,
                    counts: std::mem::replace(&mut rollout.node_counts, counts),
                    node: index,
                };
                stack.push(child);
            }
            rollout.spare.push(node.counts);
            // Only splits made count against the allowance: what a plane will make can
            // fall short of its count (see `Rollout::cut`), and a rollout is given up only
            // when it must lose, whichever rollout finished first.
            if splits > allowance()? {
                return None;
            }
        }
        tree.sum_up();
        Some(tree)
    }

    fn cost(&self, counts: Counts) -> f64 {
        self.weight * counts.splits as f64 + counts.front.abs_diff(counts.back) as f64
    }

    /// A plane's bits: per word of 64 polygons, the front, back and spanning words
    /// side by side, so that one polygon's three bits share a cache line.
    fn row(&self, plane: u32) -> &[u64] {
        &self.bits[plane as usize * 3 * self.words..][..3 * self.words]
    }

    /// How many of the whole polygons `items` lie in front of, behind and across `plane`.
    fn tally(&self, plane: u32, items: &[u32]) -> [usize; 3] {
        let row = self.row(plane);
        let mut counts = [0u64; 3];
        for &i in items {
            let (word, bit) = (i as usize / 64 * 3, i % 64);
            counts[0] += row[word] >> bit & 1;
            counts[1] += row[word + 1] >> bit & 1;
            counts[2] += row[word + 2] >> bit & 1;
        }
        counts.map(|c| c as usize)
    }

    /// Whole polygon `i`'s column, classified on first use (the rollouts of a node share
    /// it).
    fn column(&self, i: u32) -> &Column {
        self.columns[i as usize].get_or_init(|| {
            let (polygon, sphere) = (self.polygons[i as usize], self.spheres[i as usize]);
            let codes: Box<[u8]> = self
                .planes
                .iter()
                .map(|plane| classify(polygon, sphere, plane, self.tolerance))
                .collect();
            let spanned_by = (0..codes.len() as u32)
                .filter(|&p| codes[p as usize] == BOTH)
                .collect();
            Column { codes, spanned_by }
        })
    }

    /// The side code of whole polygon `i` against plane `plane`.
    fn whole_code(&self, i: u32, plane: u32) -> u8 {
        let (word, bit) = (i as usize / 64 * 3, i % 64);
        let row = self.row(plane);
        let has = |kind: usize| (row[word + kind] >> bit & 1) as u8;
        // At most one bit is set: none is ON (2), front 0, back 1, both 3.
        ON + has(2) - 2 * has(0) - has(1)
    }
}

/// One rollout's working state: its pieces and scratch space.
struct Rollout<'t, 'p> {
    table: &'t SideTable<'p>,
    pieces: Vec<Piece>,
    /// The current node's whole polygons as bits.
    mask: Vec<u64>,
    /// Per plane, the node it was last seen in as a candidate, and its tie order there.
    seen: Vec<u32>,
    tie: Vec<u32>,
    node: u32,
    candidates: Vec<u32>,
    /// Per piece, its side code against every plane of the table (a row of
    /// `plane_count` bytes), so that a piece's codes are read in one sweep.
    rows: Vec<u8>,
    /// Emptied count lists, for reuse.
    spare: Vec<Vec<(u32, Counts)>>,
    /// The current node's candidates with their counts.
    node_counts: Vec<(u32, Counts)>,
    /// Per plane, scratch for derived counts.
    derived: Vec<Counts>,
}

/// A rollout node waiting to be built: its polygons, its plane, and its candidates'
/// counts (empty for the root, whose plane is given).
struct Pending {
    members: Members,
    plane: u32,
    counts: Vec<(u32, Counts)>,
    /// Its node in the rollout's tree.
    node: u32,
}

/// What a rollout built: per node, its plane and the splits of its subtree. Subtrees
/// that make no splits are left out.
#[derive(Debug, Default)]
pub(crate) struct RolloutTree {
    nodes: Vec<TreeNode>,
}

#[derive(Debug)]
struct TreeNode {
    plane: Plane,
    /// The node's own splits while building; its subtree's once summed up.
    total: usize,
    /// The subtrees in front and behind.
    sides: [Option<u32>; 2],
}

impl TreeNode {
    fn new(plane: Plane) -> Self {
        Self {
            plane,
            total: 0,
            sides: [None, None],
        }
    }
}

impl RolloutTree {
    /// The root's node.
    pub(crate) const ROOT: u32 = 0;

    /// Turns each node's own splits into its subtree's. Children come after their
    /// parents, so one backward pass does it.
    fn sum_up(&mut self) {
        for i in (0..self.nodes.len()).rev() {
            let below: usize = self.nodes[i]
                .sides
                .iter()
                .flatten()
                .map(|&child| self.nodes[child as usize].total)
                .sum();
            self.nodes[i].total += below;
        }
    }

    /// The splits of `node`'s subtree.
    pub(crate) fn total(&self, node: u32) -> usize {
        self.nodes[node as usize].total
    }

    /// The plane `node` was split by.
    pub(crate) fn plane(&self, node: u32) -> &Plane {
        &self.nodes[node as usize].plane
    }

    /// The subtree in front of `node` (`true`) or behind it, if it makes any splits.
    pub(crate) fn side(&self, node: u32, in_front: bool) -> Option<u32> {
        self.nodes[node as usize].sides[usize::from(!in_front)]
    }
}

/// A node's candidates' counts, the node's polygons its child lacks, and the pieces the
/// child has instead: what the child's counts are derived from.
type Inherited<'a> = (&'a [(u32, Counts)], &'a Members, &'a [u32]);

/// The most polygons a child may lack or add against its parent for its counts to be
/// derived from the parent's rather than counted.
const MAX_CHANGED: usize = 64;

impl<'t, 'p> Rollout<'t, 'p> {
    fn new(table: &'t SideTable<'p>) -> Self {
        Self {
            table,
            pieces: Vec::new(),
            mask: vec![0; table.words],
            seen: vec![u32::MAX; table.planes.len()],
            tie: vec![0; table.planes.len()],
            node: 0,
            candidates: Vec::new(),
            rows: Vec::new(),
            spare: Vec::new(),
            node_counts: Vec::new(),
            derived: vec![
                Counts {
                    splits: 0,
                    front: 0,
                    back: 0
                };
                table.planes.len()
            ],
        }
    }

    /// What `plane` does to `members`' whole polygons.
    #[cfg(test)]
    fn counts(&mut self, members: &Members, plane: u32) -> Counts {
        let range = self.set_mask(members);
        let counts = self.whole_counts(members, plane, range.clone());
        self.clear_mask(range);
        counts
    }

    /// Sets the whole members' bits; the range of words touched.
    fn set_mask(&mut self, members: &Members) -> std::ops::Range<usize> {
        let (mut lo, mut hi) = (usize::MAX, 0);
        for &i in &members.whole {
            let word = i as usize / 64;
            self.mask[word] |= 1 << (i % 64);
            lo = lo.min(word);
            hi = hi.max(word + 1);
        }
        lo.min(hi)..hi
    }

    fn clear_mask(&mut self, range: std::ops::Range<usize>) {
        self.mask[range].fill(0);
    }

    /// The counts of `plane` over the members' whole polygons, which are in the mask
    /// (over the words `range`). Few members over many words are looked up one by one.
    fn whole_counts(&self, members: &Members, plane: u32, range: std::ops::Range<usize>) -> Counts {
        let [front, back, splits] = if members.whole.len() < range.len() {
            self.table.tally(plane, &members.whole)
        } else {
            let row = self.table.row(plane);
            let mut counts = [0u32; 3];
            for w in range {
                let m = self.mask[w];
                for (kind, count) in counts.iter_mut().enumerate() {
                    *count += (row[3 * w + kind] & m).count_ones();
                }
            }
            counts.map(|c| c as usize)
        };
        Counts {
            splits,
            front: front + splits,
            back: back + splits,
        }
    }

    /// The weighted rule's plane for a node: least cost, ties to the plane whose first
    /// polygon in the node comes earlier in input order. Each candidate's counts are left
    /// in `node_counts`.
    fn choose(&mut self, members: &Members, inherited: Option<Inherited<'_>>) -> Option<u32> {
        self.node += 1;
        let node = self.node;
        self.candidates.clear();
        let wholes = members
            .whole
            .iter()
            .map(|&i| (self.table.plane_of[i as usize], i));
        let pieces = members.pieces.iter().map(|&r| {
            let piece = &self.pieces[r as usize];
            (piece.plane, piece.order)
        });
        for (plane, order) in wholes.chain(pieces) {
            let p = plane as usize;
            if self.seen[p] != node {
                self.seen[p] = node;
                self.tie[p] = order;
                self.candidates.push(plane);
            } else {
                self.tie[p] = self.tie[p].min(order);
            }
        }
        // In plane order, so that each piece's row is read front to back.
        if members.pieces.len() > 8 {
            self.candidates.sort_unstable();
        }
        self.node_counts.clear();
        // Deriving costs a look per changed polygon, counting a word or a look per member.
        let counting = members.whole.len().min(self.table.words) + members.pieces.len();
        match inherited {
            Some(inherited) if inherited.1.len() + inherited.2.len() < counting => {
                self.derive_counts(inherited);
            }
            _ => {
                let range = self.set_mask(members);
                for &plane in &self.candidates {
                    let counts = self.whole_counts(members, plane, range.clone());
                    self.node_counts.push((plane, counts));
                }
                self.clear_mask(range);
                let planes = self.table.planes.len();
                for &r in &members.pieces {
                    let row = &self.rows[r as usize * planes..][..planes];
                    tally_row(&mut self.node_counts, row, Counts::add);
                }
            }
        }
        let mut best: Option<(f64, u32, u32)> = None;
        for &(plane, counts) in &self.node_counts {
            let key = (self.table.cost(counts), self.tie[plane as usize], plane);
            if best.is_none_or(|b| (key.0, key.1) < (b.0, b.1)) {
                best = Some(key);
            }
        }
        best.map(|(_, _, plane)| plane)
    }

    /// The candidates' counts from the parent's, less what the removed polygons gave.
    fn derive_counts(&mut self, (parent, removed, added): Inherited<'_>) {
        let node = self.node;
        for &(plane, counts) in parent {
            if self.seen[plane as usize] == node {
                self.derived[plane as usize] = counts;
            }
        }
        for &plane in &self.candidates {
            let mut counts = self.derived[plane as usize];
            let [front, back, both] = self.table.tally(plane, &removed.whole);
            counts.splits -= both;
            counts.front -= front + both;
            counts.back -= back + both;
            self.node_counts.push((plane, counts));
        }
        let planes = self.table.planes.len();
        for &r in &removed.pieces {
            let row = &self.rows[r as usize * planes..][..planes];
            tally_row(&mut self.node_counts, row, Counts::remove);
        }
        for &r in added {
            let row = &self.rows[r as usize * planes..][..planes];
            tally_row(&mut self.node_counts, row, Counts::add);
        }
    }

    /// Sorts the members by `plane` (see [`Partition`]).
    fn partition(&mut self, members: Members, plane: u32) -> Partition {
        let mut part = Partition::default();
        let split_plane = self.table.planes[plane as usize];
        let origins = members
            .whole
            .into_iter()
            .map(Origin::Whole)
            .chain(members.pieces.into_iter().map(Origin::Piece));
        for origin in origins {
            let code = match origin {
                Origin::Whole(i) => self.table.whole_code(i, plane),
                Origin::Piece(r) => self.piece_row(r)[plane as usize],
            };
            match code {
                FRONT => origin.file(&mut part.front),
                BACK => origin.file(&mut part.back),
                ON => origin.file(&mut part.on),
                _ => self.cut(origin, &split_plane, &mut part),
            }
        }
        part
    }

    /// Cuts a spanning polygon in two and files the pieces (the defensive cases of
    /// [`Polygon::split`] keep it whole on one side).
    fn cut(&mut self, origin: Origin, plane: &Plane, part: &mut Partition) {
        let (polygon, order) = match origin {
            Origin::Whole(i) => (self.table.polygons[i as usize], i),
            Origin::Piece(r) => {
                let piece = &self.pieces[r as usize];
                (&piece.polygon, piece.order)
            }
        };
        match polygon.split(plane, self.table.tolerance) {
            Split::Spanning { front, back } => {
                let front = self.add_piece(front, origin, order);
                let back = self.add_piece(back, origin, order);
                origin.file(&mut part.cut);
                part.front_pieces.push(front);
                part.back_pieces.push(back);
            }
            Split::Front => origin.file(&mut part.front),
            Split::Back => origin.file(&mut part.back),
            Split::Coplanar(_) => origin.file(&mut part.on),
        }
    }

    /// Piece `r`'s side codes against every plane.
    fn piece_row(&self, r: u32) -> &[u8] {
        let planes = self.table.planes.len();
        &self.rows[r as usize * planes..][..planes]
    }

    /// Stores a piece cut from `origin`. Its codes are the origin's, except against the
    /// planes that spanned the origin: only there can it lie otherwise.
    fn add_piece(&mut self, polygon: Polygon, origin: Origin, order: u32) -> u32 {
        let planes = self.table.planes.len();
        let start = self.rows.len();
        let (plane, spanned_by) = match origin {
            Origin::Whole(i) => {
                let column = self.table.column(i);
                self.rows.extend_from_slice(&column.codes);
                (self.table.plane_of[i as usize], &column.spanned_by)
            }
            Origin::Piece(r) => {
                let r = r as usize;
                self.rows.extend_from_within(r * planes..(r + 1) * planes);
                (self.pieces[r].plane, &self.pieces[r].spanned_by)
            }
        };
        let mut spans = Vec::new();
        for &p in spanned_by {
            let side = code(sides_of(
                polygon.vertices(),
                &self.table.planes[p as usize],
                self.table.tolerance,
            ));
            self.rows[start + p as usize] = side;
            if side == BOTH {
                spans.push(p);
            }
        }
        self.pieces.push(Piece {
            polygon,
            plane,
            order,
            spanned_by: spans,
        });
        (self.pieces.len() - 1) as u32
    }
}

/// Applies one piece's codes (its row) to every candidate's counts.
fn tally_row(counts: &mut [(u32, Counts)], row: &[u8], apply: fn(&mut Counts, u8)) {
    for (plane, counts) in counts {
        apply(counts, row[*plane as usize]);
    }
}

/// A node's polygon: a whole polygon of the table or a piece of the rollout.
#[derive(Clone, Copy, Debug)]
enum Origin {
    Whole(u32),
    Piece(u32),
}

impl Origin {
    fn file(self, members: &mut Members) {
        match self {
            Origin::Whole(i) => members.whole.push(i),
            Origin::Piece(r) => members.pieces.push(r),
        }
    }
}

/// A node's polygons sorted by its plane.
#[derive(Default)]
struct Partition {
    /// Those wholly in front, and wholly behind.
    front: Members,
    back: Members,
    /// Those in the plane: they stay in the node.
    on: Members,
    /// Those cut in two, and the pieces made in front and behind.
    cut: Members,
    front_pieces: Vec<u32>,
    back_pieces: Vec<u32>,
}

impl Partition {
    /// The polygons behind, and those in front.
    fn into_sides(self) -> [Members; 2] {
        let (mut back, mut front) = (self.back, self.front);
        back.pieces.extend_from_slice(&self.back_pieces);
        front.pieces.extend_from_slice(&self.front_pieces);
        [back, front]
    }

    /// How many polygons a side lacks or adds against the node.
    fn changed(&self, in_front: bool) -> usize {
        let (other, pieces) = (self.parts(!in_front).0, self.parts(in_front).1);
        self.on.len() + other.len() + self.cut.len() + pieces.len()
    }

    /// What a side lacks against the node, and the pieces it has that the node did not.
    fn change(&self, in_front: bool) -> (Members, Vec<u32>) {
        let other = self.parts(!in_front).0;
        let lacks = [&self.on, other, &self.cut];
        let removed = Members {
            whole: lacks.iter().flat_map(|m| m.whole.iter().copied()).collect(),
            pieces: lacks
                .iter()
                .flat_map(|m| m.pieces.iter().copied())
                .collect(),
        };
        (removed, self.parts(in_front).1.to_vec())
    }

    fn parts(&self, in_front: bool) -> (&Members, &[u32]) {
        if in_front {
            (&self.front, &self.front_pieces)
        } else {
            (&self.back, &self.back_pieces)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsp::{BspTree, BuildOptions, Heuristic};
    use crate::scene::{SceneOptions, builtin};

    /// The scene's polygons, in input order as a table takes them, and its tolerance.
    fn polygons(name: &str) -> (Vec<Polygon>, Tolerance) {
        match builtin(name, &SceneOptions::default()) {
            Some(Ok(scene)) => (scene.polygons().to_vec(), scene.tolerance()),
            _ => panic!("no scene {name}"),
        }
    }

    #[test]
    fn a_rollout_counts_the_splits_of_the_weighted_tree_under_its_plane() {
        // Random triangles that pierce each other: no two share a plane, so the table's
        // ties (to input order) are the builder's.
        for (name, weight) in [("soup:40", 11.0), ("soup:60", 3.0), ("soup:30", 0.0)] {
            let (polygons, tolerance) = polygons(name);
            let refs: Vec<&Polygon> = polygons.iter().collect();
            let table = SideTable::new(&refs, weight, tolerance);
            let mut split_somewhere = false;
            for root in (0..polygons.len()).step_by(7) {
                let options = BuildOptions {
                    heuristic: Heuristic::Weighted { weight },
                    root_splitter: Some(root),
                    separate: false,
                    ..BuildOptions::new(tolerance)
                };
                let built = BspTree::build(polygons.clone(), &options).expect("build");
                let plane = table.plane_of[root];
                let rolled = table
                    .rollout(plane, &|| Some(usize::MAX))
                    .expect("no limit");
                assert_eq!(
                    rolled.total(RolloutTree::ROOT),
                    built.splits(),
                    "{name}, root {root}"
                );
                split_somewhere |= built.splits() > 0;
            }
            assert!(split_somewhere, "{name}: nothing was split");
        }
    }

    #[test]
    fn a_rollout_gives_up_beyond_its_allowance() {
        let (polygons, tolerance) = polygons("soup:40");
        let refs: Vec<&Polygon> = polygons.iter().collect();
        let table = SideTable::new(&refs, 11.0, tolerance);
        let full = table.rollout(0, &|| Some(usize::MAX)).expect("no limit");
        let total = full.total(RolloutTree::ROOT);
        assert!(total > 0);
        assert!(table.rollout(0, &|| Some(total - 1)).is_none());
        let exact = table
            .rollout(0, &|| Some(total))
            .expect("within the allowance");
        assert_eq!(exact.total(RolloutTree::ROOT), total);
    }

    #[test]
    fn a_rollout_tree_sums_its_subtrees() {
        let (polygons, tolerance) = polygons("soup:40");
        let refs: Vec<&Polygon> = polygons.iter().collect();
        let table = SideTable::new(&refs, 11.0, tolerance);
        let tree = table.rollout(0, &|| Some(usize::MAX)).expect("no limit");
        let root = RolloutTree::ROOT;
        let below: usize = [true, false]
            .into_iter()
            .filter_map(|in_front| tree.side(root, in_front))
            .map(|child| tree.total(child))
            .sum();
        // The root's own splits are the splits its plane makes of all polygons.
        let all = Members {
            whole: (0..polygons.len() as u32).collect(),
            pieces: Vec::new(),
        };
        let own = Rollout::new(&table).counts(&all, 0).splits;
        assert_eq!(tree.total(root), own + below);
        assert_eq!(tree.plane(root), table.plane(0));
    }
}
