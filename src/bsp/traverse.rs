//! View-dependent in-order traversal: the painter's order for a viewpoint (an eye point,
//! or the direction of an orthographic camera's parallel rays).

use std::ops::Range;

use super::{BspTree, NodeId, Subtree};
use crate::geom::{Plane, PolygonRef, Viewpoint};

/// Which way to walk the tree for an eye point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Order {
    /// Farthest first: the painter's order. A fragment comes after every fragment it may
    /// hide.
    #[default]
    BackToFront,
    /// Nearest first: the exact reverse of [`BackToFront`](Order::BackToFront).
    FrontToBack,
}

/// An iterator over a tree's fragments in view order, with the node each lies in.
///
/// At each node it visits the subtree on the far side of the plane from the eye, then the
/// node's own fragments, then the near subtree (reversed for front-to-back). The eye's
/// side is the exact sign of its signed distance, without the tolerance, and an eye
/// exactly on a plane counts as in front. (Exactly on it, the two subtrees project to
/// opposite sides of the plane's edge-on line and either order is right. Within the
/// tolerance but off the plane, the exact side is still the right one: taking "in front"
/// there would draw back faces over front faces of anything that sits closer to the eye
/// than the tolerance is wide, as a scene many orders of magnitude larger than its small
/// parts makes happen.)
///
/// Within a node, fragments facing away from the eye come before those facing it, each
/// group in build order. Where coplanar polygons overlap (which no depth test can order
/// either), the one facing the eye and then the later one in input order is drawn on top.
///
/// The walk keeps an explicit stack: its depth is the tree's, not the call stack's.
#[derive(Clone, Debug)]
pub struct Traversal<'a> {
    tree: &'a BspTree,
    viewpoint: Viewpoint,
    order: Order,
    cull_back_faces: bool,
    /// The subtree boxes of a walk that asks about them, whose memory it reads ahead.
    read_ahead: Option<&'a [Subtree]>,
    /// The fragments whose records were read ahead at the last node, whose corner lists
    /// are to be read ahead at the next.
    corners_ahead: Option<Range<usize>>,
    stack: Vec<Step>,
    current: Option<(NodeId, Range<usize>, Option<Range<usize>>)>,
}

/// What a walk that skips hidden parts asks before it goes on (see
/// [`Traversal::next_entering`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Entry {
    /// Whether to go into the subtree under this node: asked before anything of it is
    /// handed over.
    Subtree(NodeId),
    /// Whether to hand over this node's own fragments: asked once the subtree on the
    /// eye's side of its plane has been walked.
    OwnFragments(NodeId),
}

#[derive(Clone, Copy, Debug)]
enum Step {
    Visit(NodeId),
    /// A node's own fragments, with the side of its plane the eye is on (worked out when
    /// the node was visited).
    Emit(NodeId, bool),
}

impl BspTree {
    /// The fragments in `order` for a viewpoint (an eye point converts into one), with
    /// the node each lies in.
    #[must_use]
    pub fn traverse(&self, viewpoint: impl Into<Viewpoint>, order: Order) -> Traversal<'_> {
        self.traverse_from(self.root(), viewpoint, order)
    }

    /// The fragments of the subtree under `node` (none for `None`) in `order`.
    #[must_use]
    pub fn traverse_from(
        &self,
        node: Option<NodeId>,
        viewpoint: impl Into<Viewpoint>,
        order: Order,
    ) -> Traversal<'_> {
        Traversal {
            tree: self,
            viewpoint: viewpoint.into(),
            order,
            cull_back_faces: false,
            read_ahead: None,
            corners_ahead: None,
            stack: node.map(Step::Visit).into_iter().collect(),
            current: None,
        }
    }

    /// The fragments back to front for a viewpoint: the painter's order.
    pub fn back_to_front(
        &self,
        viewpoint: impl Into<Viewpoint>,
    ) -> impl Iterator<Item = PolygonRef<'_>> {
        self.traverse(viewpoint, Order::BackToFront).map(|(_, p)| p)
    }

    /// The fragments front to back for a viewpoint.
    pub fn front_to_back(
        &self,
        viewpoint: impl Into<Viewpoint>,
    ) -> impl Iterator<Item = PolygonRef<'_>> {
        self.traverse(viewpoint, Order::FrontToBack).map(|(_, p)| p)
    }
}

impl<'a> Traversal<'a> {
    /// Skips fragments whose front faces away from the eye (back-face culling).
    #[must_use]
    pub fn cull_back_faces(mut self, cull: bool) -> Self {
        self.cull_back_faces = cull;
        self
    }

    /// Hints to the processor which nodes, boxes and fragments the walk reads next, for
    /// a walk that asks about `subtrees`' boxes. A walk that skips hidden parts jumps
    /// about the tree's memory and waits on it more than it computes. From the air over
    /// `city:24` (median of 11 to 15 paired runs), hints for the children's nodes and
    /// boxes made the frame 14 % shorter, and with the fragments' records and corner
    /// lists 18 %. The hints read nothing, so the walk's order is unchanged.
    #[must_use]
    pub fn reading_ahead(mut self, subtrees: &'a [Subtree]) -> Self {
        self.read_ahead = Some(subtrees);
        self
    }

    fn eye_in_front(&self, plane: &Plane) -> bool {
        self.viewpoint.in_front_of(plane)
    }

    /// The node's fragment ranges in drawing order: facing away first, then facing the eye
    /// (reversed as a whole for front-to-back).
    fn node_ranges(&self, id: NodeId, eye_in_front: bool) -> (Range<usize>, Option<Range<usize>>) {
        let node = self.tree.node(id);
        let (facing_eye, facing_away) = if eye_in_front {
            (node.same_facing(), node.opposite_facing())
        } else {
            (node.opposite_facing(), node.same_facing())
        };
        let away = (!self.cull_back_faces).then_some(facing_away);
        match self.order {
            Order::BackToFront => match away {
                Some(away) => (away, Some(facing_eye)),
                None => (facing_eye, None),
            },
            Order::FrontToBack => (facing_eye, away),
        }
    }

    fn expand(&mut self, id: NodeId) {
        let node = self.tree.node(id);
        let in_front = self.eye_in_front(self.tree.store.plane(node.plane));
        let (near, far) = if in_front {
            (node.front(), node.back())
        } else {
            (node.back(), node.front())
        };
        let (first, last) = match self.order {
            Order::BackToFront => (far, near),
            Order::FrontToBack => (near, far),
        };
        if let Some(subtrees) = self.read_ahead {
            self.read_ahead_of(id, [first, last], subtrees);
        }
        // Pushed in reverse: `first` is popped first.
        self.stack.extend(last.map(Step::Visit));
        self.stack.push(Step::Emit(id, in_front));
        self.stack.extend(first.map(Step::Visit));
    }

    /// Hints that the walk will read the nodes and boxes of `children` next, and the
    /// records of node `id`'s own fragments once the near one is walked. The corner lists
    /// of the fragments whose records the node expanded before this one asked for are
    /// asked for now, a step later, when those records have arrived: finding a corner
    /// list means reading its fragment's record, and reading it at once would wait.
    fn read_ahead_of(&mut self, id: NodeId, children: [Option<NodeId>; 2], subtrees: &[Subtree]) {
        let tree = self.tree;
        for child in children.into_iter().flatten() {
            crate::prefetch::prefetch(&subtrees[child.index()]);
            crate::prefetch::prefetch(tree.node(child));
        }
        if let Some(own) = self.corners_ahead.take() {
            tree.store.prefetch_corners(own.start);
            tree.store.prefetch_corners(own.end - 1);
        }
        let own = tree.node(id).fragment_range();
        if !own.is_empty() {
            tree.store.prefetch_record(own.start);
            tree.store.prefetch_record(own.end - 1);
            self.corners_ahead = Some(own);
        }
    }
}

impl<'a> Traversal<'a> {
    /// The next fragment, skipping every subtree and every node's own fragments that
    /// `enter` turns down (it is asked once for each node before the walk goes into it,
    /// and once more before its own fragments): a front-to-back walk that leaves out what
    /// is already hidden.
    #[inline]
    pub fn next_entering(
        &mut self,
        enter: &mut impl FnMut(Entry) -> bool,
    ) -> Option<(NodeId, PolygonRef<'a>)> {
        loop {
            if let Some((id, range, then)) = &mut self.current {
                let id = *id;
                let index = match self.order {
                    Order::BackToFront => range.next(),
                    Order::FrontToBack => range.next_back(),
                };
                if let Some(index) = index {
                    return Some((id, self.tree.store.get(index)));
                }
                match then.take() {
                    Some(next_range) => *range = next_range,
                    None => self.current = None,
                }
                continue;
            }
            match self.stack.pop()? {
                Step::Visit(id) => {
                    if enter(Entry::Subtree(id)) {
                        self.expand(id);
                    }
                }
                Step::Emit(id, in_front) => {
                    if enter(Entry::OwnFragments(id)) {
                        let (first, then) = self.node_ranges(id, in_front);
                        self.current = Some((id, first, then));
                    }
                }
            }
        }
    }
}

impl<'a> Iterator for Traversal<'a> {
    type Item = (NodeId, PolygonRef<'a>);

    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        self.next_entering(&mut |_| true)
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::bsp::BuildOptions;
    use crate::scene::{SceneOptions, builtin};

    /// The walk's nodes and fragments (by their corners' pool indices), turning down the
    /// entries `refuse` picks.
    fn walked(mut walk: Traversal<'_>, refuse: impl Fn(Entry) -> bool) -> Vec<(NodeId, Vec<u32>)> {
        let mut enter = |entry| !refuse(entry);
        std::iter::from_fn(|| walk.next_entering(&mut enter))
            .map(|(node, fragment)| {
                let (_, corners) = fragment.pooled_corners().expect("a packed fragment");
                (node, corners.to_vec())
            })
            .collect()
    }

    #[test]
    fn reading_ahead_leaves_the_walk_as_it_is() {
        let Some(Ok(teapot)) = builtin("teapot", &SceneOptions::default()) else {
            panic!("no teapot");
        };
        let tree = BspTree::build_scene(&teapot, &BuildOptions::for_scene(&teapot)).expect("build");
        let subtrees = tree.subtrees();
        // Some subtrees and some nodes' own fragments turned down, as a hidden part is.
        let refuse = |entry| match entry {
            Entry::Subtree(NodeId(i)) => i % 31 == 7,
            Entry::OwnFragments(NodeId(i)) => i % 11 == 1,
        };
        for eye in [DVec3::new(0.5, 2.0, 6.0), DVec3::new(-3.0, -1.0, 0.2)] {
            for order in [Order::FrontToBack, Order::BackToFront] {
                let plain = walked(tree.traverse(eye, order), refuse);
                let ahead = walked(tree.traverse(eye, order).reading_ahead(subtrees), refuse);
                assert!(
                    plain.len() > 200 && plain.len() < tree.fragment_count(),
                    "{} of {}",
                    plain.len(),
                    tree.fragment_count()
                );
                assert_eq!(ahead, plain, "{order:?} from {eye}");
            }
        }
    }
}
