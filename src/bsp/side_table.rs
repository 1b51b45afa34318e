//! Rollouts counted on a side table, for `fast-pilot:W`.
//!
//! A `pilot:W` rollout builds a node's subtree with the weighted rule only to count its
//! splits. Built as a tree, each node of a rollout scores every distinct plane against its
//! polygons by geometry, afresh in every rollout: on the bunny that made `pilot:11` cost
//! about a hundred `weighted:11` builds, and the rollouts were nine tenths of it.
//!
//! Here the geometry is asked once per pilot node. Which side of each distinct plane each
//! of the node's polygons lies on is classified once, into two forms: per plane, bitsets
//! with one bit per polygon for *in front*, *behind* and *spanning* (neither bit: in the
//! plane); and per polygon, its *column*, one code byte per plane. The classification
//! runs 64 polygons at a time, their bounding spheres held coordinate by coordinate so
//! that one plane's distances to all 64 are computed in vector registers; only where a
//! sphere meets the plane are the polygon's vertices asked (on the bunny's root, about
//! one pair in eight). A rollout node's score for a plane is then three population
//! counts over the node's membership bits. Pieces that the rollout's splits make get a
//! row of their own, copied from the column of the polygon they were cut from except
//! where that one spanned the plane: only there can a piece lie differently, and only
//! there is it classified again.
//!
//! Four more things keep a rollout cheap. A child that is its parent but for a few
//! polygons (the usual step down a list-like tree) derives its counts from the parent's,
//! corrected for those few through their columns, as the builder's own scores are
//! carried down. Near a rollout's root, where a node holds most of the table's planes,
//! the counts are kept densely for every plane ([`dense`]) and corrected by a whole
//! column at a time; lower down, in a list per candidate, whichever costs less. A node
//! where no candidate splits anything is not built at all: nothing below it can split
//! either. And a rollout keeps the split count of every subtree it built (a
//! [`RolloutTree`]), so the node that the winning rollout's plane makes next need not
//! roll its own first candidate out again: the count is known, and it bounds the other
//! rollouts from the start. That node also need not be scored by the builder: the
//! rollout saw whether its weighted choice splits.
//!
//! A rollout follows the weighted rule as the builder does: each node takes the distinct
//! plane of least `W * splits + |front - back|`, ties to the plane whose first polygon
//! comes earlier in input order, and puts the polygons in that plane in the node. Where
//! no two polygons share a plane, that is the builder's tie rule too, and a rollout
//! counts exactly the splits of the builder's `weighted:W` tree under the same root
//! (tested). Where planes are shared, ties may go another way: the rollouts then judge
//! by a tree much like the builder's.
//!
//! Two things are about the machine rather than the method. The rollouts and the
//! classification are compiled a second time for processors with POPCNT and AVX2, and
//! chosen at run time (population counts are a dozen instructions each on the baseline
//! x86-64 target); the codes and trees are the same. And a rollout's pieces allocate
//! nothing: their vertices and spanning planes are kept in two lists per rollout, and
//! polygons are cut into reused buffers ([`split_ring`]).
//!
//! On the bunny, `fast-pilot:11` makes 5,501 fragments (`pilot:11` 5,492) in about a
//! sixtieth of its time: 398 of its 5,492 nodes judge rollouts, and 397 of those know
//! their first candidate's count from their parent.

mod classify;
mod dense;

use std::collections::HashMap;
use std::sync::OnceLock;

use glam::DVec3;

use self::classify::{PieceShape, classify_all, positions_of};
use self::dense::DenseTally;
use crate::geom::{Plane, Polygon, RingPieces, RingSplit, Tolerance, split_ring};

/// Where a polygon lies against a plane, as a row byte.
const FRONT: u8 = 0;
const BACK: u8 = 1;
const ON: u8 = 2;
const BOTH: u8 = 3;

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
    /// Per plane, whether more than one polygon lies in it (its tie order in a node is
    /// then not always its first polygon's).
    shared: Vec<bool>,
    /// 64-bit words per bitset.
    words: usize,
    /// Per plane, three bitsets over the polygons: in front, behind, spanning (see
    /// [`SideTable::row`]).
    bits: Vec<u64>,
    /// Per polygon, its side code against every plane (its column, one byte a plane):
    /// what a dense tally is corrected by, and what a piece cut from it starts from.
    codes: Vec<u8>,
    /// Per polygon, once a rollout cuts it, the planes that span it: only against those
    /// can a piece of it lie otherwise than it.
    spanned: Vec<OnceLock<Box<[u32]>>>,
    /// Every polygon's counts: where each rollout's root starts.
    full: DenseTally,
    weight: f64,
    tolerance: Tolerance,
}

/// What a plane does to a set of polygons. Four bytes a count keep a candidate's
/// entry in a node's list to 16 bytes: a table that large would not fit in memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
struct Counts {
    splits: u32,
    /// Counting both pieces of spanning polygons, as the builder's scores do.
    front: u32,
    back: u32,
}

/// What one polygon with a side code adds to [`Counts`] (splits, front, back): a table,
/// so that counting makes no branch on a code.
const STEPS: [[u32; 3]; 4] = {
    let mut steps = [[0; 3]; 4];
    steps[FRONT as usize] = [0, 1, 0];
    steps[BACK as usize] = [0, 0, 1];
    steps[BOTH as usize] = [1, 1, 1];
    steps
};

impl Counts {
    /// Counts one more polygon with this side code.
    fn add(&mut self, code: u8) {
        let [splits, front, back] = STEPS[usize::from(code & 3)];
        self.splits += splits;
        self.front += front;
        self.back += back;
    }

    /// Counts one polygon with this side code less.
    fn remove(&mut self, code: u8) {
        let [splits, front, back] = STEPS[usize::from(code & 3)];
        self.splits -= splits;
        self.front -= front;
        self.back -= back;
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

/// A piece a rollout's split made: where its vertices are, its plane and tie order. Its
/// row of side codes is the rollout's row of the same index.
struct Piece {
    /// Its vertices in [`Rollout::vertices`].
    vertices: std::ops::Range<u32>,
    plane: u32,
    order: u32,
    /// The planes that span it, in [`Rollout::spans`]: where a piece cut from it may lie
    /// otherwise than it.
    spanned_by: std::ops::Range<u32>,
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
        let (codes, bits) = classify_all(polygons, &planes, tolerance);
        let mut in_plane = vec![0usize; planes.len()];
        for &plane in &plane_of {
            in_plane[plane as usize] += 1;
        }
        let full = DenseTally::from_counts((0..planes.len()).map(|plane| {
            let row = &bits[plane * 3 * words..][..3 * words];
            let count = |kind: usize| {
                row.iter()
                    .skip(kind)
                    .step_by(3)
                    .map(|w| w.count_ones() as usize)
                    .sum::<usize>()
            };
            ([count(0), count(1), count(2)], in_plane[plane])
        }));
        Self {
            polygons,
            planes,
            plane_of,
            first,
            shared: in_plane.iter().map(|&n| n > 1).collect(),
            words,
            bits,
            codes,
            spanned: (0..polygons.len()).map(|_| OnceLock::new()).collect(),
            full,
            weight,
            tolerance,
        }
    }

    /// A plane of the table.
    pub(crate) fn plane(&self, plane: u32) -> &Plane {
        &self.planes[plane as usize]
    }

    /// How many of the table's polygons `plane` splits.
    pub(crate) fn splits(&self, plane: u32) -> usize {
        self.full.splits(plane)
    }

    /// The position (in the table's polygons) of the first polygon in plane `plane`.
    pub(crate) fn first_polygon(&self, plane: u32) -> usize {
        self.first[plane as usize] as usize
    }

    /// The `count` planes of least weighted cost over all the table's polygons, best
    /// first, ties to the earlier first polygon.
    pub(crate) fn ranked(&self, count: usize) -> Vec<u32> {
        // Every plane of the table is a candidate of all its polygons, and the full
        // tally already holds their counts.
        let mut scored: Vec<(f64, u32, u32)> = (0..self.planes.len() as u32)
            .map(|plane| {
                let cost = self.full.cost(plane, self.weight);
                (cost, self.first[plane as usize], plane)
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
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("popcnt") {
            // SAFETY: the processor has POPCNT, checked just above.
            return unsafe { self.rollout_popcnt(plane, allowance) };
        }
        self.rollout_tallied(plane, allowance, Tallying::Cheaper)
    }

    /// [`SideTable::rollout`] compiled for processors with a population count instruction:
    /// a node's scores are population counts, which the baseline x86-64 target computes
    /// with a dozen instructions each. To be called only where the processor has POPCNT
    /// (which is why calling it takes `unsafe`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "popcnt")]
    fn rollout_popcnt(
        &self,
        plane: u32,
        allowance: &dyn Fn() -> Option<usize>,
    ) -> Option<RolloutTree> {
        self.rollout_tallied(plane, allowance, Tallying::Cheaper)
    }

    /// [`SideTable::rollout`], with the nodes' counts kept as `tallying` says. Always
    /// inlined, so that [`SideTable::rollout_popcnt`]'s copy is compiled for POPCNT.
    #[inline(always)]
    fn rollout_tallied(
        &self,
        plane: u32,
        allowance: &dyn Fn() -> Option<usize>,
        tallying: Tallying,
    ) -> Option<RolloutTree> {
        let mut rollout = Rollout::new(self);
        rollout.tallying = tallying;
        let mut tree = RolloutTree::default();
        tree.nodes.push(TreeNode::new(self.planes[plane as usize]));
        let root = Pending {
            members: Members {
                whole: (0..self.polygons.len() as u32).collect(),
                pieces: Vec::new(),
            },
            plane,
            counts: NodeCounts::Dense(self.full.clone()),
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
            // A side that is the node but for some polygons gets its counts from the
            // node's, corrected for those.
            let changes = [false, true].map(|in_front| {
                let changed = part.changed(in_front);
                let derive = match node.counts {
                    NodeCounts::Dense(_) => changed < part.side_len(in_front),
                    NodeCounts::Sparse(_) => changed <= MAX_CHANGED,
                    NodeCounts::Unknown => false,
                };
                derive.then(|| rollout.change(&part, in_front))
            });
            let mut parent = node.counts;
            let sides = rollout.sides_of_partition(part);
            for (side, (members, change)) in sides.into_iter().zip(changes).enumerate() {
                if members.len() <= 1 {
                    rollout.give_members(members);
                    if let Some((removed, added)) = change {
                        rollout.give_members(removed);
                        rollout.give(added);
                    }
                    continue;
                }
                // The back side first: the front one, last, may take the node's counts.
                let last = side == 1;
                let Some((plane, counts)) =
                    rollout.choose_child(&members, &mut parent, change, last)
                else {
                    rollout.give_members(members);
                    continue;
                };
                let index = tree.nodes.len() as u32;
                tree.nodes.push(TreeNode::new(self.planes[plane as usize]));
                tree.nodes[node.node as usize].sides[1 - side] = Some(index);
                stack.push(Pending {
                    members,
                    plane,
                    counts,
                    node: index,
                });
            }
            rollout.recycle(parent);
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

    /// Whole polygon `i`'s side codes against every plane.
    fn column(&self, i: u32) -> &[u8] {
        let planes = self.planes.len();
        &self.codes[i as usize * planes..][..planes]
    }

    /// The planes that span whole polygon `i`, found on first use (the rollouts of a node
    /// share them).
    fn spanned_by(&self, i: u32) -> &[u32] {
        self.spanned[i as usize].get_or_init(|| positions_of(self.column(i), BOTH).into())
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
    /// How nodes keep their counts.
    tallying: Tallying,
    pieces: Vec<Piece>,
    /// The pieces' vertices and the planes that span them, one after another: pieces are
    /// made by the thousand, and a list each would be an allocation each.
    vertices: Vec<DVec3>,
    spans: Vec<u32>,
    /// Scratch for cutting polygons, and for the planes that span a new piece.
    cut_pieces: RingPieces,
    span_scratch: Vec<u32>,
    shape: PieceShape,
    /// The current node's whole polygons as bits.
    mask: Vec<u64>,
    /// Per plane, the node it was last seen in as a candidate, and its tie order there.
    seen: Vec<u32>,
    tie: Vec<u32>,
    node: u32,
    candidates: Vec<u32>,
    /// Scratch for putting the candidates in order, a bit per plane: all clear between
    /// uses.
    candidate_bits: Vec<u64>,
    /// Per piece, its side code against every plane of the table (a row of
    /// `plane_count` bytes), so that a piece's codes are read in one sweep.
    rows: Vec<u8>,
    /// Emptied lists of polygons, count lists and tallies, for reuse.
    lists: Vec<Vec<u32>>,
    spare: Vec<Vec<(u32, Counts)>>,
    spare_dense: Vec<DenseTally>,
    /// The current node's candidates with their counts.
    node_counts: Vec<(u32, Counts)>,
    /// Per plane, scratch for derived counts.
    derived: Vec<Counts>,
}

/// A rollout node waiting to be built: its polygons, its plane, and its candidates'
/// counts.
struct Pending {
    members: Members,
    plane: u32,
    counts: NodeCounts,
    /// Its node in the rollout's tree.
    node: u32,
}

/// How a rollout's nodes keep their candidates' counts. Both ways give the same counts
/// and choices; tests compare them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Tallying {
    /// Whichever costs less at each node.
    Cheaper,
    /// Always densely (see [`dense`]).
    #[cfg_attr(not(test), allow(dead_code))]
    Dense,
    /// Always in candidate lists.
    #[cfg_attr(not(test), allow(dead_code))]
    Listed,
}

/// A rollout node's candidates' counts, kept for its children to derive theirs from.
#[derive(Debug, Default)]
enum NodeCounts {
    /// Taken by a child, or none.
    #[default]
    Unknown,
    /// Listed per candidate (see [`Rollout::choose`]).
    Sparse(Vec<(u32, Counts)>),
    /// For every plane of the table (see [`dense`]).
    Dense(DenseTally),
}

/// What a rollout built: per node, its plane and the splits of its subtree. Subtrees
/// that make no splits are left out.
#[derive(Debug, Default, PartialEq)]
pub(crate) struct RolloutTree {
    nodes: Vec<TreeNode>,
}

#[derive(Debug, PartialEq)]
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

    /// The splits `node` itself made (its subtree's, less its children's).
    pub(crate) fn own_splits(&self, node: u32) -> usize {
        let below: usize = self.nodes[node as usize]
            .sides
            .iter()
            .flatten()
            .map(|&child| self.total(child))
            .sum();
        self.total(node) - below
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

/// The most polygons a child may lack or add against its parent for its sparse counts to
/// be derived from the parent's rather than counted.
const MAX_CHANGED: usize = 64;

/// The planes a dense tally's correction by one polygon handles in the time a list takes
/// for one candidate word (see [`Rollout::dense_is_cheaper`]), and the sweeps over every
/// plane it makes besides (a copy and a search for the cheapest).
const DENSE_LANES: usize = 4;
const DENSE_SWEEPS: usize = 4;

thread_local! {
    /// The piece rows of the last rollout on this thread, emptied, for the next. A
    /// rollout at the top of a large node fills megabytes of rows (the bunny's about 15),
    /// and growing fresh ones cost a page fault every 4 kB.
    static SPARE_ROWS: std::cell::Cell<Vec<u8>> = const { std::cell::Cell::new(Vec::new()) };
}

impl Drop for Rollout<'_, '_> {
    fn drop(&mut self) {
        keep_larger(&SPARE_ROWS, std::mem::take(&mut self.rows));
    }
}

/// Keeps the larger of `buffer` (emptied) and the spare buffer in `spare`.
fn keep_larger(
    spare: &'static std::thread::LocalKey<std::cell::Cell<Vec<u8>>>,
    mut buffer: Vec<u8>,
) {
    buffer.clear();
    let kept = spare.take();
    spare.set(if kept.capacity() > buffer.capacity() {
        kept
    } else {
        buffer
    });
}

impl<'t, 'p> Rollout<'t, 'p> {
    fn new(table: &'t SideTable<'p>) -> Self {
        Self {
            table,
            tallying: Tallying::Cheaper,
            pieces: Vec::new(),
            vertices: Vec::new(),
            spans: Vec::new(),
            cut_pieces: RingPieces::default(),
            span_scratch: Vec::new(),
            shape: PieceShape::default(),
            mask: vec![0; table.words],
            seen: vec![u32::MAX; table.planes.len()],
            tie: vec![0; table.planes.len()],
            node: 0,
            candidates: Vec::new(),
            candidate_bits: vec![0; table.planes.len().div_ceil(64)],
            rows: SPARE_ROWS.take(),
            lists: Vec::new(),
            spare: Vec::new(),
            spare_dense: Vec::new(),
            node_counts: Vec::new(),
            derived: vec![Counts::default(); table.planes.len()],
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
        set_bits(&mut self.mask, &members.whole)
    }

    fn clear_mask(&mut self, range: std::ops::Range<usize>) {
        self.mask[range].fill(0);
    }

    /// The counts of `plane` over the members' whole polygons, which are in the mask
    /// (over the words `range`). Few members over many words are looked up one by one.
    #[inline(always)]
    fn whole_counts(&self, members: &Members, plane: u32, range: std::ops::Range<usize>) -> Counts {
        let [front, back, splits] = if members.whole.len() < range.len() {
            self.table.tally(plane, &members.whole).map(|c| c as u32)
        } else {
            let row = self.table.row(plane);
            let mut counts = [0u32; 3];
            for w in range {
                let m = self.mask[w];
                for (kind, count) in counts.iter_mut().enumerate() {
                    *count += (row[3 * w + kind] & m).count_ones();
                }
            }
            counts
        };
        Counts {
            splits,
            front: front + splits,
            back: back + splits,
        }
    }

    /// The weighted rule's plane for a child `members` of a node with counts `parent`, and
    /// the child's counts; `None` if it has no candidate or no candidate splits anything
    /// (then no plane below will either: the subtree makes no splits, whatever its
    /// order). `change` is what the child lacks against the node and the pieces it adds,
    /// if its counts are to be derived from the node's; `last` whether the node's counts
    /// may be taken.
    ///
    /// A child holding a large share of the table's planes is tallied densely, a small
    /// one in a list of its candidates.
    #[inline(always)] // into `SideTable::rollout_popcnt` (its population counts)
    fn choose_child(
        &mut self,
        members: &Members,
        parent: &mut NodeCounts,
        change: Option<(Members, Vec<u32>)>,
        last: bool,
    ) -> Option<(u32, NodeCounts)> {
        let chosen = self.choose_child_counts(members, parent, &change, last);
        if let Some((removed, added)) = change {
            self.give_members(removed);
            self.give(added);
        }
        chosen
    }

    /// [`Rollout::choose_child`], with the change borrowed.
    #[inline(always)] // into `SideTable::rollout_popcnt` (its population counts)
    fn choose_child_counts(
        &mut self,
        members: &Members,
        parent: &mut NodeCounts,
        change: &Option<(Members, Vec<u32>)>,
        last: bool,
    ) -> Option<(u32, NodeCounts)> {
        if self.dense_is_cheaper(members, parent, change) {
            let tally = self.dense_counts(members, parent, change, last);
            let chosen = self.choose_dense(members, &tally);
            return match chosen {
                Some(plane) => Some((plane, NodeCounts::Dense(tally))),
                None => {
                    self.spare_dense.push(tally);
                    None
                }
            };
        }
        let inherited = match (&*parent, change) {
            (NodeCounts::Sparse(counts), Some((removed, added))) => {
                Some((&counts[..], removed, &added[..]))
            }
            _ => None,
        };
        let plane = self.choose(members, inherited)?;
        if self
            .node_counts
            .iter()
            .all(|(_, counts)| counts.splits == 0)
        {
            return None;
        }
        let spare = self.spare.pop().unwrap_or_default();
        let counts = std::mem::replace(&mut self.node_counts, spare);
        Some((plane, NodeCounts::Sparse(counts)))
    }

    /// Whether a child's dense tally costs less than its candidate list. A dense tally
    /// costs a few instructions per plane of the table for each polygon it is corrected
    /// by (or counted from), a list a word of bits per candidate and 64 whole polygons
    /// and a byte per candidate and piece. A list derived from the node's list (when both
    /// are lists) costs less again, and is not weighed here.
    fn dense_is_cheaper(
        &self,
        members: &Members,
        parent: &NodeCounts,
        change: &Option<(Members, Vec<u32>)>,
    ) -> bool {
        match self.tallying {
            Tallying::Cheaper => {}
            Tallying::Dense => return true,
            Tallying::Listed => return false,
        }
        let rows = match (parent, change) {
            (NodeCounts::Dense(_), Some((removed, added))) => removed.len() + added.len(),
            _ => members.len(),
        };
        let dense = self.table.planes.len() * (rows + DENSE_SWEEPS) / DENSE_LANES;
        // The node's polygons stand in for its candidates (one plane each, at most).
        let words = members.whole.len().min(self.table.words);
        let listed = members.len() * (words + members.pieces.len());
        dense < listed
    }

    /// A child's dense tally: the node's, corrected by `change`, where the node's is
    /// dense and `change` given; else counted afresh.
    fn dense_counts(
        &mut self,
        members: &Members,
        parent: &mut NodeCounts,
        change: &Option<(Members, Vec<u32>)>,
        last: bool,
    ) -> DenseTally {
        let planes = self.table.planes.len();
        let mut tally = match (&mut *parent, change) {
            (NodeCounts::Dense(counts), Some(_)) if last => std::mem::take(counts),
            (NodeCounts::Dense(counts), Some(_)) => {
                let mut tally = self.spare_dense.pop().unwrap_or_default();
                tally.copy_from(counts);
                tally
            }
            _ => {
                let mut tally = self.spare_dense.pop().unwrap_or_default();
                tally.reset(planes);
                for &i in &members.whole {
                    tally.add(self.table.column(i), self.table.plane_of[i as usize]);
                }
                for &r in &members.pieces {
                    tally.add(self.piece_row(r), self.pieces[r as usize].plane);
                }
                return tally;
            }
        };
        if let Some((removed, added)) = change {
            for &i in &removed.whole {
                tally.remove(self.table.column(i), self.table.plane_of[i as usize]);
            }
            for &r in &removed.pieces {
                tally.remove(self.piece_row(r), self.pieces[r as usize].plane);
            }
            for &r in added {
                tally.add(self.piece_row(r), self.pieces[r as usize].plane);
            }
        }
        tally
    }

    /// The weighted rule's plane from a dense tally (as [`Rollout::choose`] would pick
    /// it), or `None` if no candidate splits anything.
    fn choose_dense(&mut self, members: &Members, tally: &DenseTally) -> Option<u32> {
        let weight = self.table.weight;
        let cheapest = tally.cheapest(weight)?;
        if !cheapest.any_splits {
            return None;
        }
        // Planes come in order of first polygon: the first of least cost wins the tie
        // unless it holds more polygons, whose first in this node may come later.
        if !self.table.shared[cheapest.plane as usize] {
            return Some(cheapest.plane);
        }
        let tied = tally.costing(cheapest.cost, weight);
        self.node += 1;
        let node = self.node;
        for &plane in &tied {
            self.seen[plane as usize] = node;
            self.tie[plane as usize] = u32::MAX;
        }
        for (plane, order) in own_planes(self.table, &self.pieces, members) {
            let p = plane as usize;
            if self.seen[p] == node {
                self.tie[p] = self.tie[p].min(order);
            }
        }
        tied.into_iter().min_by_key(|&p| self.tie[p as usize])
    }

    /// Keeps a node's counts for reuse.
    fn recycle(&mut self, counts: NodeCounts) {
        match counts {
            NodeCounts::Sparse(counts) => self.spare.push(counts),
            NodeCounts::Dense(tally) => self.spare_dense.push(tally),
            NodeCounts::Unknown => {}
        }
    }

    /// The weighted rule's plane for a node: least cost, ties to the plane whose first
    /// polygon in the node comes earlier in input order. Each candidate's counts are left
    /// in `node_counts`.
    #[inline(always)] // into `SideTable::rollout_popcnt` (its population counts)
    fn choose(&mut self, members: &Members, inherited: Option<Inherited<'_>>) -> Option<u32> {
        self.node += 1;
        let node = self.node;
        self.candidates.clear();
        for (plane, order) in own_planes(self.table, &self.pieces, members) {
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
            self.sort_candidates();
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

    /// Puts the candidates in plane order through a bitset of the planes: a bit set and
    /// found again per candidate, where sorting compared each with many.
    fn sort_candidates(&mut self) {
        let words = set_bits(&mut self.candidate_bits, &self.candidates);
        self.candidates.clear();
        for word in words {
            let mut bits = std::mem::take(&mut self.candidate_bits[word]);
            while bits != 0 {
                self.candidates
                    .push((word * 64) as u32 + bits.trailing_zeros());
                bits &= bits - 1;
            }
        }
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
            self.node_counts.push((plane, self.derived[plane as usize]));
        }
        // Polygon by polygon, through its column: the candidates' codes then lie within
        // a few cache lines, where each candidate's row is a line of its own.
        for &i in &removed.whole {
            tally_row(&mut self.node_counts, self.table.column(i), Counts::remove);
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
        let mut part = Partition {
            front: self.members(),
            back: self.members(),
            on: self.members(),
            cut: self.members(),
            front_pieces: self.list(),
            back_pieces: self.list(),
        };
        let split_plane = self.table.planes[plane as usize];
        let origins = members
            .whole
            .iter()
            .map(|&i| Origin::Whole(i))
            .chain(members.pieces.iter().map(|&r| Origin::Piece(r)));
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
        self.give_members(members);
        part
    }

    /// An empty list, from those given back if there are any: a rollout files its
    /// polygons into a few new lists at every node.
    fn list(&mut self) -> Vec<u32> {
        self.lists.pop().unwrap_or_default()
    }

    fn members(&mut self) -> Members {
        Members {
            whole: self.list(),
            pieces: self.list(),
        }
    }

    /// Keeps a list for reuse.
    fn give(&mut self, mut list: Vec<u32>) {
        if list.capacity() > 0 {
            list.clear();
            self.lists.push(list);
        }
    }

    fn give_members(&mut self, members: Members) {
        self.give(members.whole);
        self.give(members.pieces);
    }

    /// The polygons behind, and those in front; the lists of the others are kept.
    fn sides_of_partition(&mut self, part: Partition) -> [Members; 2] {
        let (mut back, mut front) = (part.back, part.front);
        back.pieces.extend_from_slice(&part.back_pieces);
        front.pieces.extend_from_slice(&part.front_pieces);
        for list in [part.back_pieces, part.front_pieces] {
            self.give(list);
        }
        self.give_members(part.on);
        self.give_members(part.cut);
        [back, front]
    }

    /// What a side lacks against the node, and the pieces it has that the node did not.
    fn change(&mut self, part: &Partition, in_front: bool) -> (Members, Vec<u32>) {
        let other = part.parts(!in_front).0;
        let mut removed = self.members();
        for lacks in [&part.on, other, &part.cut] {
            removed.whole.extend_from_slice(&lacks.whole);
            removed.pieces.extend_from_slice(&lacks.pieces);
        }
        let mut added = self.list();
        added.extend_from_slice(part.parts(in_front).1);
        (removed, added)
    }

    /// Cuts a spanning polygon in two and files the pieces (the defensive cases of
    /// [`Polygon::split`] keep it whole on one side).
    fn cut(&mut self, origin: Origin, plane: &Plane, part: &mut Partition) {
        let (vertices, order) = match origin {
            Origin::Whole(i) => (self.table.polygons[i as usize].vertices(), i),
            Origin::Piece(r) => {
                let piece = &self.pieces[r as usize];
                (&self.vertices[range(&piece.vertices)], piece.order)
            }
        };
        let tolerance = self.table.tolerance;
        match split_ring(vertices, plane, tolerance, &mut self.cut_pieces) {
            RingSplit::Spanning => {
                let front = self.add_piece(true, origin, order);
                let back = self.add_piece(false, origin, order);
                origin.file(&mut part.cut);
                part.front_pieces.push(front);
                part.back_pieces.push(back);
            }
            RingSplit::Front => origin.file(&mut part.front),
            RingSplit::Back => origin.file(&mut part.back),
            RingSplit::On => origin.file(&mut part.on),
        }
    }

    /// Piece `r`'s side codes against every plane.
    fn piece_row(&self, r: u32) -> &[u8] {
        let planes = self.table.planes.len();
        &self.rows[r as usize * planes..][..planes]
    }

    /// Stores the piece in front of the last cut (or behind it), cut from `origin`. Its
    /// codes are the origin's, except against the planes that spanned the origin: only
    /// there can it lie otherwise.
    fn add_piece(&mut self, in_front: bool, origin: Origin, order: u32) -> u32 {
        let planes = self.table.planes.len();
        let start = self.rows.len();
        let cut = if in_front {
            &self.cut_pieces.front
        } else {
            &self.cut_pieces.back
        };
        let first_vertex = self.vertices.len() as u32;
        self.vertices.extend_from_slice(cut);
        let vertices = first_vertex..self.vertices.len() as u32;
        let (plane, spanned_by) = match origin {
            Origin::Whole(i) => {
                self.rows.extend_from_slice(self.table.column(i));
                (self.table.plane_of[i as usize], self.table.spanned_by(i))
            }
            Origin::Piece(r) => {
                let r = r as usize;
                self.rows.extend_from_within(r * planes..(r + 1) * planes);
                let piece = &self.pieces[r];
                (piece.plane, &self.spans[range(&piece.spanned_by)])
            }
        };
        self.shape.set(&self.vertices[range(&vertices)]);
        // The planes spanning the piece are gathered aside: those spanning its origin may
        // be read from the same list they will be appended to.
        let mut spanning = std::mem::take(&mut self.span_scratch);
        // Written at every step and kept where the piece spans: no branch on a side that
        // is two to one for spanning.
        spanning.resize(spanned_by.len() + 1, 0);
        let mut kept = 0;
        for &p in spanned_by {
            let side = self
                .shape
                .code(&self.table.planes[p as usize], self.table.tolerance);
            self.rows[start + p as usize] = side;
            spanning[kept] = p;
            kept += usize::from(side == BOTH);
        }
        spanning.truncate(kept);
        let first_span = self.spans.len() as u32;
        self.spans.extend_from_slice(&spanning);
        self.span_scratch = spanning;
        self.pieces.push(Piece {
            vertices,
            plane,
            order,
            spanned_by: first_span..self.spans.len() as u32,
        });
        (self.pieces.len() - 1) as u32
    }
}

/// Sets bit `i` of `bits` for each of `items`; the range of words touched.
fn set_bits(bits: &mut [u64], items: &[u32]) -> std::ops::Range<usize> {
    let (mut lo, mut hi) = (usize::MAX, 0);
    for &i in items {
        let word = i as usize / 64;
        bits[word] |= 1 << (i % 64);
        lo = lo.min(word);
        hi = hi.max(word + 1);
    }
    lo.min(hi)..hi
}

/// A stored range as an index range.
fn range(r: &std::ops::Range<u32>) -> std::ops::Range<usize> {
    r.start as usize..r.end as usize
}

/// Each of `members`' own plane and tie order: a whole polygon's position, a piece's
/// polygon's.
fn own_planes<'a>(
    table: &'a SideTable<'_>,
    pieces: &'a [Piece],
    members: &'a Members,
) -> impl Iterator<Item = (u32, u32)> + 'a {
    let wholes = members
        .whole
        .iter()
        .map(|&i| (table.plane_of[i as usize], i));
    let pieces = members.pieces.iter().map(|&r| {
        let piece = &pieces[r as usize];
        (piece.plane, piece.order)
    });
    wholes.chain(pieces)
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
    /// How many polygons a side has.
    fn side_len(&self, in_front: bool) -> usize {
        let (whole, pieces) = self.parts(in_front);
        whole.len() + pieces.len()
    }

    /// How many polygons a side lacks or adds against the node.
    fn changed(&self, in_front: bool) -> usize {
        let (other, pieces) = (self.parts(!in_front).0, self.parts(in_front).1);
        self.on.len() + other.len() + self.cut.len() + pieces.len()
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
    use super::classify::classify;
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
    fn a_block_is_classified_as_each_pair_would_be() {
        // 150 polygons: two full blocks of 64 and a part block.
        let (polygons, tolerance) = polygons("teapot");
        let refs: Vec<&Polygon> = polygons.iter().take(150).collect();
        let table = SideTable::new(&refs, 11.0, tolerance);
        let mut unsure = 0;
        for (i, polygon) in refs.iter().enumerate() {
            let sphere = polygon.bounding_sphere();
            for (p, plane) in table.planes.iter().enumerate() {
                let expected = classify(polygon, sphere, plane, tolerance);
                let (center, radius) = sphere;
                unsure +=
                    usize::from(plane.signed_distance(center).abs() <= radius + tolerance.get());
                assert_eq!(
                    table.column(i as u32)[p],
                    expected,
                    "polygon {i}, plane {p}"
                );
                assert_eq!(table.whole_code(i as u32, p as u32), expected);
            }
        }
        // Both tests were asked for: by the sphere and by the vertices.
        assert!(unsure > 0 && unsure < refs.len() * table.planes.len());
    }

    #[test]
    fn dense_tallies_and_candidate_lists_make_the_same_rollouts() {
        // Distinct planes (the soup), and planes shared by many polygons (the city's
        // facades), where ties go by a plane's first polygon in the node.
        for (name, weight, take) in [("soup:120", 11.0, 120), ("city:1", 11.0, 300)] {
            let (polygons, tolerance) = polygons(name);
            let refs: Vec<&Polygon> = polygons.iter().take(take).collect();
            let table = SideTable::new(&refs, weight, tolerance);
            assert_eq!(
                table.shared.iter().any(|&shared| shared),
                name.starts_with("city"),
                "{name}"
            );
            let mut dense_nodes = 0;
            for plane in (0..table.planes.len() as u32).step_by(17) {
                let unlimited = || Some(usize::MAX);
                let [cheaper, dense, listed] =
                    [Tallying::Cheaper, Tallying::Dense, Tallying::Listed].map(|tallying| {
                        table
                            .rollout_tallied(plane, &unlimited, tallying)
                            .expect("no limit")
                    });
                assert_eq!(dense, listed, "{name}, root plane {plane}");
                assert_eq!(cheaper, listed, "{name}, root plane {plane}");
                dense_nodes += dense.nodes.len();
            }
            assert!(dense_nodes > 10, "{name}: too few nodes to compare");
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
        assert_eq!(tree.total(root), own as usize + below);
        assert_eq!(tree.plane(root), table.plane(0));
    }
}
