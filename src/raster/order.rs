//! Order sources: what puts a scene's polygons in drawing order for one camera.
//!
//! Every drawing method starts with one. The BSP tree is the order source this crate is
//! about; [`SceneOrder`] is the one for sinks that need no order (the z-buffer tests
//! depth itself); the lab's depth sorts and Newell's method are others. [`FirstOf`] cuts
//! any of them short, for the viewer's step-through.

use crate::bsp::{BspTree, Entry, MovingFrame, Order};
use crate::camera::Camera;
use crate::geom::{Aabb, CoarseBox, PolygonRef};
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
    /// By default nothing is left out: the order, reversed. The BSP tree asks about the
    /// bounding box of each subtree of at least [`BOX_TEST_FROM`] fragments before
    /// walking into it, and about the box of each node's own fragments, when it holds at
    /// least [`OWN_BOX_TEST_FROM`], before handing them over.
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

    /// The walk near to far, skipping every subtree of at least [`BOX_TEST_FROM`]
    /// fragments whose bounding box is hidden, and the own fragments of every node of at
    /// least [`OWN_BOX_TEST_FROM`] whose box is hidden once its near side is drawn.
    fn front_to_back<'a>(&'a self, view: &SceneView<'a>, occlusion: &mut dyn Occlusion<'a>) {
        let subtrees = self.subtrees();
        let mut walk = self
            .traverse(view.camera.viewpoint(), Order::FrontToBack)
            .cull_back_faces(view.cull_back_faces)
            .reading_ahead(subtrees);
        loop {
            // A box beyond single precision's range is not asked about: it rules nothing
            // out.
            let mut hidden =
                |bounds: &CoarseBox| bounds.to_aabb().is_some_and(|b| occlusion.hidden(&b));
            let mut enter = |entry: Entry| match entry {
                Entry::Subtree(node) => {
                    let subtree = &subtrees[node.0 as usize];
                    subtree.fragments < BOX_TEST_FROM || !hidden(&subtree.bounds)
                }
                Entry::OwnFragments(node) => {
                    let subtree = &subtrees[node.0 as usize];
                    (subtree.own_fragments as usize) < OWN_BOX_TEST_FROM
                        || !hidden(&subtree.own_bounds)
                }
            };
            let Some((_, polygon)) = walk.next_entering(&mut enter) else {
                break;
            };
            occlusion.polygon(polygon);
        }
    }
}

/// The fewest fragments a subtree must hold for the front-to-back walk to ask whether its
/// box is hidden. A box test costs about what projecting a fragment and testing its own
/// screen box does, and the fragments of a smaller subtree are tested one by one anyway.
/// Measured against asking of every subtree (instructions a frame, same pictures):
/// `city:24` from the air 3 % fewer, in the street and the bunny 1 to 2 % fewer, over a
/// corner of the city 1 % more; from 9 fragments on, the aerial view costs 5 % more.
pub const BOX_TEST_FROM: u32 = 3;

/// The fewest fragments a node must hold in its own plane for the front-to-back walk to
/// ask whether their box is hidden before handing them over (each is asked about anyway,
/// once projected). Coplanar fragments come many to a node in a city, walls in a row
/// along a street, and most of them are hidden when the walk gets there: from the air,
/// the walks (summed over the four bands) met 2,931 nodes of two or more, and at 2,197 of
/// them handed over hidden fragments only, 10,338 fragments.
/// Instructions a frame from the air, asking from 2, 3 or 5 fragments on: 146.9 M,
/// 147.8 M, 149.6 M, against 153.6 M not asking. (A leaf of three or more is asked about
/// twice, as a subtree and for its own fragments, with nothing drawn between: leaving out
/// the second question cost more than it saved, 142.0 M against 141.7 M.)
pub const OWN_BOX_TEST_FROM: usize = 2;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsp::{NodeId, Subtree};
    use glam::DVec3;

    /// Answers "not hidden" to every box, and remembers what it was asked and handed.
    #[derive(Default)]
    struct Recorder {
        asked: Vec<Aabb>,
        polygons: usize,
    }

    impl<'a> Occlusion<'a> for Recorder {
        fn hidden(&mut self, bounds: &Aabb) -> bool {
            self.asked.push(*bounds);
            false
        }
        fn polygon(&mut self, _: PolygonRef<'a>) {
            self.polygons += 1;
        }
    }

    #[test]
    fn the_walk_asks_about_every_subtree_and_node_of_enough_fragments_and_no_other() {
        let scene = crate::scene::builtin("teapot", &crate::SceneOptions::default())
            .expect("a built-in scene")
            .expect("it loads");
        let tree = BspTree::build_scene(&scene, &crate::BuildOptions::for_scene(&scene))
            .expect("it builds");
        let camera = Camera::new(
            DVec3::new(0.5, 2.0, 6.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::Y,
            60.0,
            (160, 120),
            0.05,
            50.0,
        )
        .expect("a camera");
        let view = SceneView {
            scene: &scene,
            camera,
            cull_back_faces: false,
        };
        let mut recorder = Recorder::default();
        OrderSource::front_to_back(&tree, &view, &mut recorder);
        // Nothing was hidden: every node was entered, and every fragment handed over.
        assert_eq!(recorder.polygons, tree.fragments().len());
        let subtrees = tree.subtrees();
        let tested: Vec<&Subtree> = subtrees
            .iter()
            .filter(|s| s.fragments >= BOX_TEST_FROM)
            .collect();
        // And the boxes of the nodes with enough fragments of their own.
        let own_tested: Vec<Aabb> = (0..subtrees.len())
            .filter(|&i| tree.node(NodeId(i as u32)).fragment_count() >= OWN_BOX_TEST_FROM)
            .map(|i| subtrees[i].own_bounds.to_aabb().expect("a finite box"))
            .collect();
        // Some subtrees are asked about, and a good many are too small to be; some nodes
        // hold more than one fragment of their own.
        assert!(tested.len() > 100 && tested.len() + 100 < subtrees.len());
        assert!(!own_tested.is_empty());
        assert_eq!(recorder.asked.len(), tested.len() + own_tested.len());
        for bounds in &recorder.asked {
            assert!(
                tested.iter().any(|s| s.bounds.to_aabb() == Some(*bounds))
                    || own_tested.contains(bounds),
                "{bounds:?}"
            );
        }
        // A node's own box holds its fragments and says how many, and lies within its
        // subtree's box.
        for (i, subtree) in subtrees.iter().enumerate() {
            let node = NodeId(i as u32);
            let count = tree.node(node).fragment_count();
            assert_eq!(subtree.own_fragments as usize, count);
            if count == 0 {
                continue;
            }
            let own = subtree.own_bounds.to_aabb().expect("a finite box");
            let bounds = subtree.bounds.to_aabb().expect("a finite box");
            for fragment in tree.node_fragments(node) {
                assert!(fragment.vertices().all(|v| own.contains(v)));
            }
            assert!(bounds.contains(own.min()) && bounds.contains(own.max()));
        }
        // The root holds every fragment.
        assert_eq!(subtrees[0].fragments as usize, tree.fragments().len());
    }
}
