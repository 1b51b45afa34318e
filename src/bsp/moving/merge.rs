//! The frame's tree: links into the static tree, the posed object trees and nodes made
//! for the frame; inserting an object, partitioning it by a plane, and the walk.

use std::ops::Range;

use super::{MovingFrame, Placement};
use crate::bsp::{BspTree, BuildError, Node, NodeId, Order};
use crate::geom::{
    Classification, Facing, Plane, Polygon, PolygonRef, Sphere, SphereSide, Split, Viewpoint,
    balanced_gap,
};

/// A subtree of the frame's tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Link {
    /// No subtree.
    Empty,
    /// A subtree of the static tree, untouched this frame.
    Static(NodeId),
    /// A subtree of a posed object's tree (object index, node), untouched this frame.
    Object(u32, NodeId),
    /// A node made for this frame.
    Frame(u32),
    /// While objects are distributed: a leaf of the static tree that object pieces reached
    /// (an index into the frame's groups), resolved into a subtree once all are in.
    Group(u32),
}

/// Which polygons a [`Run`] indexes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Store {
    /// The static tree's fragments.
    Static,
    /// A posed object's fragments.
    Object(u32),
    /// The fragments this frame's splits made.
    Pool,
}

/// A node's fragments: `start..same_end` face the node's plane's way, `same_end..end`
/// the other way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Run {
    store: Store,
    start: u32,
    same_end: u32,
    end: u32,
}

/// The polygons of one [`Store`], read in place.
#[derive(Clone, Copy)]
enum StoreView<'a> {
    Tree(&'a BspTree),
    Pool(&'a [Polygon]),
}

impl<'a> StoreView<'a> {
    /// The polygons at `range`, in order.
    fn range(self, range: Range<usize>) -> impl Iterator<Item = PolygonRef<'a>> {
        range.map(move |i| match self {
            StoreView::Tree(tree) => tree.store.get(i),
            StoreView::Pool(pool) => PolygonRef::from(&pool[i]),
        })
    }
}

impl Run {
    const EMPTY: Run = Run {
        store: Store::Pool,
        start: 0,
        same_end: 0,
        end: 0,
    };

    fn of(store: Store, node: &Node) -> Run {
        Run {
            store,
            start: node.start,
            same_end: node.same_end,
            end: node.end,
        }
    }

    fn is_empty(&self) -> bool {
        self.start == self.end
    }

    fn same_facing(&self) -> Range<usize> {
        self.start as usize..self.same_end as usize
    }

    fn opposite_facing(&self) -> Range<usize> {
        self.same_end as usize..self.end as usize
    }
}

/// A node of the frame's tree: a copy of a static or object node on an object's path, a
/// piece of a partitioned object node, or a free plane between two objects.
#[derive(Clone, Copy, Debug)]
pub(super) struct FrameNode {
    plane: Plane,
    run: Run,
    /// A sphere around everything in the subtree, where one is known (object nodes and the
    /// planes between objects; not static nodes).
    sphere: Option<Sphere>,
    front: Link,
    back: Link,
}

/// How a piece sent down a subtree ends where it is not divided further.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Landing {
    /// At the static tree's leaves, into groups (resolved when every object is in).
    Group,
    /// Among other objects' pieces: merged with them.
    Merge,
}

/// A step of [`MovingFrame::send`].
enum Send {
    /// Send `piece`, bounded by `bound`, into the subtree at `at`.
    Visit {
        at: Link,
        piece: Link,
        bound: Sphere,
    },
    /// Put the node back together from its two sides, just done.
    Join {
        at: Link,
        node: FrameNode,
        bound: Sphere,
    },
}

/// A step of [`MovingFrame::partition`].
#[derive(Debug, Clone, Copy)]
pub(super) enum Cut {
    /// Cut the subtree at the link.
    Visit(Link),
    /// Put the node's two cuts together from its children's, just done.
    Join(Link, FrameNode),
}

/// A step of [`MovingFrame::emit`].
enum Walk {
    /// Walk the subtree at the link.
    Visit(Link),
    /// Append a frame node's fragments (the eye in front of its plane or not).
    Run(u32, bool),
}

impl MovingFrame {
    /// Sends `piece` (a subtree of one object, bounded by `bound`) down the static tree from
    /// `at`, partitioned by each static plane it straddles, into the groups at the static
    /// tree's leaves; returns the subtree at `at` with the pieces' groups in it.
    pub(super) fn distribute(
        &mut self,
        at: Link,
        piece: Link,
        bound: Sphere,
    ) -> Result<Link, BuildError> {
        self.send(at, piece, bound, Landing::Group)
    }

    /// The subtree for the pieces that reached one leaf of the static tree: split into
    /// groups by free planes through gaps between their bounding spheres (no piece cut)
    /// while there are such gaps, and where none is left, merged one into another.
    pub(super) fn resolve(&mut self, mut pieces: Vec<(Link, Sphere)>) -> Result<Link, BuildError> {
        if pieces.len() == 1 {
            return Ok(pieces[0].0);
        }
        if let Some((plane, front)) = self.gap(&mut pieces) {
            let back: Vec<_> = pieces.drain(..front).collect();
            let sphere = pieces
                .iter()
                .chain(&back)
                .map(|(_, s)| *s)
                .reduce(|a, b| a.union(&b));
            self.stats.separators += 1;
            let front = self.resolve(pieces)?;
            let back = self.resolve(back)?;
            return Ok(self.push(FrameNode {
                plane,
                run: Run::EMPTY,
                sphere,
                front,
                back,
            }));
        }
        let mut merged = Link::Empty;
        for (piece, bound) in pieces {
            merged = self.insert(merged, piece, bound)?;
        }
        Ok(merged)
    }

    /// A plane normal to an axis through a gap between the pieces' spheres, with as even a
    /// share of pieces on each side as the gaps allow: the plane, and the index from which
    /// the pieces (sorted along that axis in place) lie in front of it.
    fn gap(&self, pieces: &mut [(Link, Sphere)]) -> Option<(Plane, usize)> {
        let margin = 4.0 * self.moving.tolerance.get();
        let extent = |(_, s): &(Link, Sphere), axis: usize| {
            (s.centre[axis] - s.radius, s.centre[axis] + s.radius)
        };
        balanced_gap(pieces, extent, margin)
    }

    /// `piece` cut by `plane` (exactly, or whole by its centre for [`Placement::ByCentre`]).
    fn divide(
        &mut self,
        piece: Link,
        plane: &Plane,
        bound: Sphere,
    ) -> Result<(Link, Link), BuildError> {
        Ok(match self.placement {
            Placement::Exact => self.partition(piece, plane)?,
            Placement::ByCentre if plane.signed_distance(bound.centre) >= 0.0 => {
                (piece, Link::Empty)
            }
            Placement::ByCentre => (Link::Empty, piece),
        })
    }

    /// `node` in place of the subtree at `at`: written over it if it is a frame node,
    /// else (a static or object node copied) added.
    fn place(&mut self, at: Link, node: FrameNode) -> Link {
        match at {
            Link::Frame(index) => {
                self.nodes[index as usize] = node;
                at
            }
            _ => self.push(node),
        }
    }

    /// Inserts `piece` (a subtree of one object, bounded by `bound`) into the subtree at
    /// `at` (pieces of other objects), and returns the subtree that holds both.
    fn insert(&mut self, at: Link, piece: Link, bound: Sphere) -> Result<Link, BuildError> {
        self.send(at, piece, bound, Landing::Merge)
    }

    /// Sends `piece` down the subtree at `at`, divided by each plane on its way, until
    /// each part lands ([`land`](Self::land)); returns the subtree with the parts in it.
    /// The walk keeps its own stack: its depth is the trees', not the call stack's.
    fn send(
        &mut self,
        at: Link,
        piece: Link,
        bound: Sphere,
        landing: Landing,
    ) -> Result<Link, BuildError> {
        let mut steps = vec![Send::Visit { at, piece, bound }];
        let mut done: Vec<Link> = Vec::new();
        while let Some(step) = steps.pop() {
            match step {
                Send::Visit { at, piece, bound } => {
                    let bound = self.sphere(piece).unwrap_or(bound);
                    if let Some(landed) = self.land(at, piece, bound, landing) {
                        done.push(landed);
                        continue;
                    }
                    let Some(node) = self.view(at) else {
                        done.push(at);
                        continue;
                    };
                    let (to_front, to_back) = self.divide(piece, &node.plane, bound)?;
                    steps.push(Send::Join { at, node, bound });
                    steps.push(Send::Visit {
                        at: node.back,
                        piece: to_back,
                        bound,
                    });
                    steps.push(Send::Visit {
                        at: node.front,
                        piece: to_front,
                        bound,
                    });
                }
                Send::Join { at, node, bound } => {
                    let back = done.pop().unwrap_or(Link::Empty);
                    let front = done.pop().unwrap_or(Link::Empty);
                    // Below an object's node now lies another's piece: its sphere grows.
                    let sphere = match landing {
                        Landing::Merge => node.sphere.map(|s| s.union(&bound)),
                        Landing::Group => node.sphere,
                    };
                    let joined = FrameNode {
                        sphere,
                        front,
                        back,
                        ..node
                    };
                    done.push(self.place(at, joined));
                }
            }
        }
        Ok(done.pop().unwrap_or(at))
    }

    /// Where `piece` stops on its way down without being divided, and the subtree it
    /// makes there: nothing to send; an empty place (a new group of the static tree's
    /// leaf, or the piece itself among objects); a group (joined); or, among objects, a
    /// subtree whose sphere is apart from the piece's (a free plane between the two).
    fn land(&mut self, at: Link, piece: Link, bound: Sphere, landing: Landing) -> Option<Link> {
        if piece == Link::Empty {
            return Some(at);
        }
        match (at, landing) {
            (Link::Empty, Landing::Group) => {
                self.groups.push(vec![(piece, bound)]);
                Some(Link::Group((self.groups.len() - 1) as u32))
            }
            (Link::Group(group), _) => {
                self.groups[group as usize].push((piece, bound));
                Some(at)
            }
            (Link::Empty, Landing::Merge) => Some(piece),
            (_, Landing::Merge) => {
                let there = self.sphere(at)?;
                let plane = bound.separating_plane(&there, self.moving.tolerance)?;
                self.stats.separators += 1;
                Some(self.push(FrameNode {
                    plane,
                    run: Run::EMPTY,
                    sphere: Some(there.union(&bound)),
                    front: piece,
                    back: at,
                }))
            }
            _ => None,
        }
    }

    /// Cuts the subtree at `link` by `plane` into what lies in front and what lies behind
    /// (coplanar fragments go to the side they face). A subtree whose sphere the plane
    /// misses, or that turns out wholly on one side, comes back as it was. Children are
    /// cut before their node, on an explicit stack.
    fn partition(&mut self, link: Link, plane: &Plane) -> Result<(Link, Link), BuildError> {
        // Most calls are of a whole object the plane misses: no stack needed for those.
        if let Some(sides) = self.uncut(link, plane) {
            return Ok(sides);
        }
        let (mut steps, mut done) = std::mem::take(&mut self.cut_stacks);
        steps.clear();
        done.clear();
        steps.push(Cut::Visit(link));
        let cut = self.cut_with(plane, &mut steps, &mut done);
        self.cut_stacks = (steps, done);
        cut
    }

    /// [`partition`](Self::partition)'s walk, on the stacks given (kept from call to call).
    fn cut_with(
        &mut self,
        plane: &Plane,
        steps: &mut Vec<Cut>,
        done: &mut Vec<(Link, Link)>,
    ) -> Result<(Link, Link), BuildError> {
        while let Some(step) = steps.pop() {
            match step {
                Cut::Visit(link) => {
                    if let Some(sides) = self.uncut(link, plane) {
                        done.push(sides);
                        continue;
                    }
                    let Some(node) = self.view(link) else {
                        done.push((Link::Empty, Link::Empty));
                        continue;
                    };
                    steps.push(Cut::Join(link, node));
                    steps.push(Cut::Visit(node.back));
                    steps.push(Cut::Visit(node.front));
                }
                Cut::Join(link, node) => {
                    let back = done.pop().unwrap_or((Link::Empty, Link::Empty));
                    let front = done.pop().unwrap_or((Link::Empty, Link::Empty));
                    let sides = self.join_cut(link, node, front, back, plane)?;
                    done.push(sides);
                }
            }
        }
        Ok(done.pop().unwrap_or((Link::Empty, Link::Empty)))
    }

    /// The subtree at `link` whole on one side, if its sphere shows it is.
    fn uncut(&self, link: Link, plane: &Plane) -> Option<(Link, Link)> {
        match self.sphere(link)?.side(plane, self.moving.tolerance) {
            SphereSide::Front => Some((link, Link::Empty)),
            SphereSide::Back => Some((Link::Empty, link)),
            SphereSide::Straddling => None,
        }
    }

    /// A node cut by `plane`, given its children's cuts: its fragments split, and the node
    /// as it was if everything turned out on one side.
    fn join_cut(
        &mut self,
        link: Link,
        node: FrameNode,
        (front_front, front_back): (Link, Link),
        (back_front, back_back): (Link, Link),
        plane: &Plane,
    ) -> Result<(Link, Link), BuildError> {
        let (run_front, run_back) = self.split_run(node.run, plane)?;
        let untouched = front_front == node.front && back_front == node.back;
        if run_back.is_empty() && front_back == Link::Empty && back_back == Link::Empty && untouched
        {
            return Ok((link, Link::Empty));
        }
        let untouched = front_back == node.front && back_back == node.back;
        if run_front.is_empty()
            && front_front == Link::Empty
            && back_front == Link::Empty
            && untouched
        {
            return Ok((Link::Empty, link));
        }
        let front = self.join(FrameNode {
            run: run_front,
            front: front_front,
            back: back_front,
            ..node
        });
        let back = self.join(FrameNode {
            run: run_back,
            front: front_back,
            back: back_back,
            ..node
        });
        Ok((front, back))
    }

    /// Cuts a node's fragments by `plane`: the runs in front and behind. A run wholly on
    /// one side is kept as it is; otherwise both sides are new runs in the pool.
    fn split_run(&mut self, run: Run, plane: &Plane) -> Result<(Run, Run), BuildError> {
        let tolerance = self.moving.tolerance;
        let fragments = self.fragments(run.store);
        let mut sides = fragments
            .range(run.start as usize..run.end as usize)
            .map(|p| goes_front(p.classify(plane, tolerance)));
        match sides.next() {
            None => return Ok((run, Run::EMPTY)),
            Some(Some(first)) if sides.all(|side| side == Some(first)) => {
                return Ok(if first {
                    (run, Run::EMPTY)
                } else {
                    (Run::EMPTY, run)
                });
            }
            Some(_) => {}
        }
        drop(sides);
        // Per side, the pieces facing the node's way and those facing the other way.
        let mut front = [Vec::new(), Vec::new()];
        let mut back = [Vec::new(), Vec::new()];
        let mut splits = 0;
        for (group, range) in [run.same_facing(), run.opposite_facing()]
            .into_iter()
            .enumerate()
        {
            for polygon in fragments.range(range) {
                match polygon.split(plane, tolerance) {
                    Split::Spanning { front: f, back: b } => {
                        front[group].push(f);
                        back[group].push(b);
                        splits += 1;
                    }
                    Split::Front | Split::Coplanar(Facing::Same) => {
                        front[group].push(polygon.to_polygon());
                    }
                    Split::Back | Split::Coplanar(Facing::Opposite) => {
                        back[group].push(polygon.to_polygon());
                    }
                }
            }
        }
        self.stats.splits += splits;
        self.stats.fragments += splits;
        if self.stats.fragments > self.moving.max_fragments {
            return Err(BuildError::TooManyFragments {
                limit: self.moving.max_fragments,
            });
        }
        let [front_same, front_opposite] = front;
        let [back_same, back_opposite] = back;
        Ok((
            self.pool_run(front_same, front_opposite),
            self.pool_run(back_same, back_opposite),
        ))
    }

    fn pool_run(&mut self, same: Vec<Polygon>, opposite: Vec<Polygon>) -> Run {
        let start = self.pool.len() as u32;
        self.pool.extend(same);
        let same_end = self.pool.len() as u32;
        self.pool.extend(opposite);
        Run {
            store: Store::Pool,
            start,
            same_end,
            end: self.pool.len() as u32,
        }
    }

    /// A node, or, if it has no fragments and one side is empty, its other side.
    fn join(&mut self, node: FrameNode) -> Link {
        match (node.run.is_empty(), node.front, node.back) {
            (true, Link::Empty, other) | (true, other, Link::Empty) => other,
            _ => self.push(node),
        }
    }

    fn push(&mut self, node: FrameNode) -> Link {
        self.nodes.push(node);
        Link::Frame((self.nodes.len() - 1) as u32)
    }

    /// The node at `link`, as a frame node (static and object nodes are read in place).
    fn view(&self, link: Link) -> Option<FrameNode> {
        let from_tree = |tree: &BspTree, id: NodeId, store, wrap: &dyn Fn(NodeId) -> Link| {
            let node = tree.node(id);
            FrameNode {
                plane: *tree.node_plane(id),
                run: Run::of(store, node),
                sphere: None,
                front: node.front().map_or(Link::Empty, wrap),
                back: node.back().map_or(Link::Empty, wrap),
            }
        };
        match link {
            Link::Empty => None,
            Link::Static(id) => {
                let tree = self.moving.static_tree.as_ref()?;
                Some(from_tree(tree, id, Store::Static, &Link::Static))
            }
            Link::Object(object, id) => {
                let tree = &self.posed[object as usize];
                let wrap = |child| Link::Object(object, child);
                Some(FrameNode {
                    sphere: self.sphere(link),
                    ..from_tree(tree, id, Store::Object(object), &wrap)
                })
            }
            Link::Frame(index) => Some(self.nodes[index as usize]),
            Link::Group(_) => None,
        }
    }

    /// A sphere around the subtree at `link`, where one is known.
    fn sphere(&self, link: Link) -> Option<Sphere> {
        match link {
            Link::Object(object, id) => Some(self.spheres[object as usize][id.index()]),
            Link::Frame(index) => self.nodes[index as usize].sphere,
            Link::Empty | Link::Static(_) | Link::Group(_) => None,
        }
    }

    fn fragments(&self, store: Store) -> StoreView<'_> {
        match store {
            Store::Static => self
                .moving
                .static_tree
                .as_deref()
                .map_or(StoreView::Pool(&[]), StoreView::Tree),
            Store::Object(object) => StoreView::Tree(&self.posed[object as usize]),
            Store::Pool => StoreView::Pool(&self.pool),
        }
    }

    /// Appends the subtree at `link` back to front: far side, the node's fragments (facing
    /// away first), near side; on an explicit stack.
    pub(super) fn emit<'a>(
        &'a self,
        link: Link,
        viewpoint: Viewpoint,
        cull_back_faces: bool,
        out: &mut Vec<PolygonRef<'a>>,
    ) {
        let whole = |tree: &'a BspTree, id| {
            tree.traverse_from(Some(id), viewpoint, Order::BackToFront)
                .cull_back_faces(cull_back_faces)
                .map(|(_, polygon)| polygon)
        };
        let mut steps = vec![Walk::Visit(link)];
        while let Some(step) = steps.pop() {
            match step {
                // Groups are resolved before the walk.
                Walk::Visit(Link::Empty | Link::Group(_)) => {}
                Walk::Visit(Link::Static(id)) => {
                    if let Some(tree) = &self.moving.static_tree {
                        out.extend(whole(tree, id));
                    }
                }
                Walk::Visit(Link::Object(object, id)) => {
                    out.extend(whole(&self.posed[object as usize], id));
                }
                Walk::Visit(Link::Frame(index)) => {
                    let node = &self.nodes[index as usize];
                    let in_front = viewpoint.in_front_of(&node.plane);
                    let (near, far) = if in_front {
                        (node.front, node.back)
                    } else {
                        (node.back, node.front)
                    };
                    // Pushed in reverse: the far side is popped first.
                    steps.push(Walk::Visit(near));
                    steps.push(Walk::Run(index, in_front));
                    steps.push(Walk::Visit(far));
                }
                Walk::Run(index, in_front) => {
                    let run = self.nodes[index as usize].run;
                    let fragments = self.fragments(run.store);
                    let (facing_eye, facing_away) = if in_front {
                        (run.same_facing(), run.opposite_facing())
                    } else {
                        (run.opposite_facing(), run.same_facing())
                    };
                    if !cull_back_faces {
                        out.extend(fragments.range(facing_away));
                    }
                    out.extend(fragments.range(facing_eye));
                }
            }
        }
    }
}

/// Which side a fragment goes to: `Some(true)` in front (or in the plane facing its
/// way), `Some(false)` behind (or in it facing the other way), `None` if it must be cut.
fn goes_front(classification: Classification) -> Option<bool> {
    match classification {
        Classification::Front | Classification::Coplanar(Facing::Same) => Some(true),
        Classification::Back | Classification::Coplanar(Facing::Opposite) => Some(false),
        Classification::Spanning => None,
    }
}

impl FrameNode {
    /// Applies `fill` to both child links (to put resolved groups in their place).
    pub(super) fn fill_groups(&mut self, fill: impl Fn(&mut Link)) {
        fill(&mut self.front);
        fill(&mut self.back);
    }
}
