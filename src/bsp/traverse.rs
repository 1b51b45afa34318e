//! View-dependent in-order traversal: the painter's order for a viewpoint (an eye point,
//! or the direction of an orthographic camera's parallel rays).

use std::ops::Range;

use super::{BspTree, NodeId};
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

impl Traversal<'_> {
    /// Skips fragments whose front faces away from the eye (back-face culling).
    #[must_use]
    pub fn cull_back_faces(mut self, cull: bool) -> Self {
        self.cull_back_faces = cull;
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
        // Pushed in reverse: `first` is popped first.
        self.stack.extend(last.map(Step::Visit));
        self.stack.push(Step::Emit(id, in_front));
        self.stack.extend(first.map(Step::Visit));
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
