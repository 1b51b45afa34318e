//! Order sources: what puts a scene's polygons in drawing order for one camera.
//!
//! Every drawing method starts with one. The BSP tree is the order source this crate is
//! about; [`SceneOrder`] is the one for sinks that need no order (the z-buffer tests
//! depth itself); the lab's depth sorts and Newell's method are others. [`FirstOf`] cuts
//! any of them short, for the viewer's step-through.

use crate::bsp::{BspTree, MovingFrame, NodeId, Order};
use crate::camera::Camera;
use crate::geom::{Aabb, PolygonRef};
use crate::scene::Scene;

/// What an order is asked for: a scene seen from a camera.
#[derive(Clone, Copy, Debug)]
pub struct SceneView<'a> {
    /// The scene drawn.
    pub scene: &'a Scene,
    /// The camera it is seen from.
    pub camera: Camera,
    /// Whether polygons whose front faces away from the eye are left out.
    pub cull_back_faces: bool,
}

/// Puts polygons in painter's order (back to front) for a camera.
pub trait OrderSource: Sync {
    /// Appends the polygons to draw for `view` to `out`, back to front: a polygon comes
    /// after every polygon it may hide.
    fn order<'a>(&'a self, view: &SceneView<'a>, out: &mut Vec<PolygonRef<'a>>);

    /// Hands the same polygons to `occlusion` front to back (the exact reverse of
    /// [`order`](Self::order)), leaving out any group of them `occlusion` says is hidden.
    /// By default nothing is left out: the order, reversed. The BSP tree asks about each
    /// subtree's bounding box before walking into it.
    fn front_to_back<'a>(&'a self, view: &SceneView<'a>, occlusion: &mut dyn Occlusion<'a>) {
        let mut order = Vec::new();
        self.order(view, &mut order);
        for polygon in order.into_iter().rev() {
            occlusion.polygon(polygon);
        }
    }

    /// Whether [`front_to_back`](Self::front_to_back) is a walk of its own that asks what
    /// is hidden (the BSP tree's), rather than the order reversed. Only such a source is
    /// walked band by band: walking the reversed order once per band would put the
    /// polygons in order and project each of them once per band, for nothing to skip.
    fn walks_nearest_first(&self) -> bool {
        false
    }
}

/// What a front-to-back walk asks as it goes, and hands what it does not skip to.
pub trait Occlusion<'a> {
    /// Whether everything inside `bounds` (a box in world space) would be hidden by what
    /// is drawn so far, or fall outside the picture: then the walk skips it. Must never
    /// say so wrongly; may always answer `false`.
    fn hidden(&mut self, bounds: &Aabb) -> bool;
    /// Takes the next polygon, nearest first.
    fn polygon(&mut self, polygon: PolygonRef<'a>);
}

/// The BSP painter's order: the tree's view-dependent in-order walk.
impl OrderSource for BspTree {
    fn order<'a>(&'a self, view: &SceneView<'a>, out: &mut Vec<PolygonRef<'a>>) {
        out.extend(
            self.traverse(view.camera.viewpoint(), Order::BackToFront)
                .cull_back_faces(view.cull_back_faces)
                .map(|(_, polygon)| polygon),
        );
    }

    fn walks_nearest_first(&self) -> bool {
        true
    }

    /// The walk near to far, skipping every subtree whose bounding box is hidden.
    fn front_to_back<'a>(&'a self, view: &SceneView<'a>, occlusion: &mut dyn Occlusion<'a>) {
        let bounds = self.subtree_bounds();
        let mut walk = self
            .traverse(view.camera.viewpoint(), Order::FrontToBack)
            .cull_back_faces(view.cull_back_faces);
        loop {
            let mut enter = |node: NodeId| !occlusion.hidden(&bounds[node.0 as usize]);
            let Some((_, polygon)) = walk.next_entering(&mut enter) else {
                break;
            };
            occlusion.polygon(polygon);
        }
    }
}

/// A moving scene's frame: the static tree with the posed objects merged in.
impl OrderSource for MovingFrame {
    fn order<'a>(&'a self, view: &SceneView<'a>, out: &mut Vec<PolygonRef<'a>>) {
        self.back_to_front(view.camera.viewpoint(), view.cull_back_faces, out);
    }
}

/// The scene's polygons as they are, in face order: for sinks that resolve visibility
/// themselves (the z-buffer). Back faces are never culled: a depth test has no use for it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneOrder;

impl OrderSource for SceneOrder {
    fn order<'a>(&'a self, view: &SceneView<'a>, out: &mut Vec<PolygonRef<'a>>) {
        out.extend(view.scene.polygons().iter().map(PolygonRef::from));
    }
}

/// Polygons in an order fixed beforehand, whatever the camera: for tests and examples
/// that paint a given order. Back faces are culled by their side of the eye.
#[derive(Clone, Debug, Default)]
pub struct GivenOrder<'p>(pub Vec<PolygonRef<'p>>);

impl<'p, P: Into<PolygonRef<'p>>> FromIterator<P> for GivenOrder<'p> {
    fn from_iter<I: IntoIterator<Item = P>>(polygons: I) -> Self {
        GivenOrder(polygons.into_iter().map(Into::into).collect())
    }
}

impl OrderSource for GivenOrder<'_> {
    fn order<'a>(&'a self, view: &SceneView<'a>, out: &mut Vec<PolygonRef<'a>>) {
        let viewpoint = view.camera.viewpoint();
        let shown = |p: &PolygonRef<'a>| !view.cull_back_faces || viewpoint.in_front_of(p.plane());
        out.extend(self.0.iter().copied().filter(shown));
    }
}

/// The first `count` polygons of another source's order: what the viewer's step-through
/// draws.
#[derive(Clone, Copy)]
pub struct FirstOf<'s> {
    /// The order cut short.
    pub source: &'s dyn OrderSource,
    /// How many of its polygons to keep.
    pub count: usize,
}

impl OrderSource for FirstOf<'_> {
    fn order<'a>(&'a self, view: &SceneView<'a>, out: &mut Vec<PolygonRef<'a>>) {
        let start = out.len();
        self.source.order(view, out);
        out.truncate(start + self.count);
    }
}
