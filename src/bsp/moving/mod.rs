//! Moving objects through a static tree, exactly ordered every frame.
//!
//! The textbook BSP painter builds its tree once for a static scene and so "will not work
//! for changing scenes". Here the static parts' tree is built once, and each moving
//! object's tree once in the object's own space (centred and scaled, before its motion).
//! Per frame, [`MovingFrame::update`]:
//!
//! 1. poses each object's tree: its planes, fragments and the bounding sphere of each of
//!    its subtrees are moved rigidly (no classification and no allocation);
//! 2. inserts each object, as a whole tree, into the frame's tree from the root. Where a
//!    node's plane misses the object's bounding sphere, the object passes whole to one
//!    side. Where the plane cuts the sphere, the object's tree is partitioned by the plane
//!    (the partition step of Naylor, Amanatides and Thibault's tree merging, 1990): only
//!    subtrees whose spheres the plane cuts are visited, and only fragments the plane
//!    crosses are split;
//! 3. where several objects' pieces reach one leaf of the static tree, they are split into
//!    groups by free planes through gaps between their bounding spheres (cutting none of
//!    them) while such gaps remain; pieces whose spheres overlap are merged, each newcomer
//!    partitioned by the planes of those placed before it as by static ones (or kept apart
//!    by a plane between the two if their spheres are apart after all).
//!
//! The result is a BSP tree of the posed scene, so its in-order walk is an exact painter's
//! order, as a full rebuild's would be. Only the nodes on the paths the objects took are
//! copied per frame; the static tree and the object trees are never rebuilt, nor copied
//! after the first frame.
//!
//! [`Placement::ByCentre`] is the shortcut open code takes (BZFlag inserts each moving
//! object unsplit, placed by its centre): kept as a baseline, to show it misorders
//! objects that straddle a plane.

mod merge;

use std::ops::ControlFlow;
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::{BspTree, BuildError, BuildOptions, BuildProgress, Heuristic, NodeId};
use crate::geom::{Aabb, Polygon, PolygonRef, Sphere, Tolerance, Viewpoint};
use crate::scene::{AnimatedScene, LoadError, Motion, Scene, SceneOptions};

use merge::{Cut, FrameNode, Link};

/// Why a moving scene could not be prepared.
#[derive(Debug, thiserror::Error)]
pub enum MovingSceneError {
    /// A part's scene could not be made.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A tree could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
}

/// An animated scene's trees, built once: the static parts' tree and each moving
/// object's own tree. [`MovingFrame`] poses and merges them per frame.
#[derive(Debug)]
pub struct MovingScene {
    /// The scene posed at time 0: its materials and bounds (every pose has the same
    /// materials, in the same order).
    scene: Scene,
    static_tree: Option<Arc<BspTree>>,
    objects: Vec<ObjectTree>,
    tolerance: Tolerance,
    heuristic: Heuristic,
    max_fragments: usize,
}

/// A moving object: its tree in its own space, and where it goes.
#[derive(Debug)]
struct ObjectTree {
    tree: BspTree,
    /// Per node, a sphere around every fragment of the node's subtree.
    spheres: Vec<Sphere>,
    motion: Motion,
}

impl MovingScene {
    /// Builds the static tree and every moving object's tree with `options` (its
    /// tolerance is used for every part).
    pub fn build(
        animated: &AnimatedScene,
        options: &BuildOptions,
    ) -> Result<Self, MovingSceneError> {
        Self::build_with_control(animated, options, |_| ControlFlow::Continue(()))
    }

    /// [`build`](Self::build), calling `control` after each node of each tree (the
    /// progress counts start again with each tree); when it breaks, the build stops with
    /// [`BuildError::Cancelled`].
    pub fn build_with_control(
        animated: &AnimatedScene,
        options: &BuildOptions,
        mut control: impl FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Result<Self, MovingSceneError> {
        let mut build = |scene: &Scene| {
            BspTree::build_with_control(scene.polygons().to_vec(), options, &mut control)
        };
        let scene_options = SceneOptions {
            tolerance: Some(options.tolerance),
            time: 0.0,
        };
        let scene = animated.pose(0.0, &scene_options)?;
        let static_tree = match animated.statics(&scene_options) {
            Some(statics) => Some(Arc::new(build(&statics?)?)),
            None => None,
        };
        let mut objects = Vec::new();
        for (index, part) in animated.parts().iter().enumerate() {
            if !part.moving {
                continue;
            }
            let at_rest = animated.part_at_rest(index, &scene_options)?;
            let tree = build(&at_rest)?;
            objects.push(ObjectTree {
                spheres: subtree_spheres(&tree),
                tree,
                motion: part.motion.clone(),
            });
        }
        Ok(Self {
            scene,
            static_tree,
            objects,
            tolerance: options.tolerance,
            heuristic: options.heuristic,
            max_fragments: options.max_fragments,
        })
    }

    /// The scene posed at time 0: its materials (the same at every time) and bounds.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The heuristic every tree was built with.
    #[must_use]
    pub fn heuristic(&self) -> Heuristic {
        self.heuristic
    }

    /// The tolerance every tree was built with.
    #[must_use]
    pub fn tolerance(&self) -> Tolerance {
        self.tolerance
    }

    /// The static parts' tree, if there are static parts.
    #[must_use]
    pub fn static_tree(&self) -> Option<&Arc<BspTree>> {
        self.static_tree.as_ref()
    }

    /// A box holding the whole scene at every time of `0..duration` (the static tree's
    /// fragments, and each object's bounding sphere at 64 times over it): what a camera's
    /// depth range is fitted to.
    #[must_use]
    pub fn reach(&self, duration: f64) -> Aabb {
        let statics = self
            .static_tree
            .iter()
            .flat_map(|t| t.fragments())
            .flat_map(|p| p.vertices());
        let objects = self.objects.iter().flat_map(|object| {
            (0..64).flat_map(move |i| {
                let pose = object.motion.at(duration * f64::from(i) / 63.0);
                let sphere = object.spheres[0].moved_rigidly(pose.rotation, pose.translation);
                let r = glam::DVec3::splat(sphere.radius);
                [sphere.centre - r, sphere.centre + r]
            })
        });
        Aabb::from_points(statics.chain(objects)).unwrap_or(*self.scene.bounds())
    }

    /// Each moving object's own tree, in part order.
    pub fn object_trees(&self) -> impl Iterator<Item = &BspTree> {
        self.objects.iter().map(|o| &o.tree)
    }

    /// The static tree's root as a frame's starting point (empty without static parts).
    fn static_root(&self) -> Link {
        self.static_tree
            .as_deref()
            .and_then(BspTree::root)
            .map_or(Link::Empty, Link::Static)
    }

    /// Fragments before any frame splits them: the static tree's and the objects' trees'.
    #[must_use]
    pub fn base_fragments(&self) -> usize {
        let statics = self.static_tree.as_ref().map_or(0, |t| t.fragment_count());
        statics
            + self
                .objects
                .iter()
                .map(|o| o.tree.fragment_count())
                .sum::<usize>()
    }
}

/// A sphere around each node's subtree, found bottom-up in one pass: centred on the
/// subtree's bounding box, its radius the farthest of the node's own vertices and the
/// children's spheres (or half the box's diagonal, if that is less).
fn subtree_spheres(tree: &BspTree) -> Vec<Sphere> {
    let mut boxes: Vec<Option<Aabb>> = vec![None; tree.nodes().len()];
    let mut spheres = vec![
        Sphere {
            centre: glam::DVec3::ZERO,
            radius: 0.0,
        };
        tree.nodes().len()
    ];
    // Children are made after their parents, so walking the nodes backwards meets every
    // child before its parent.
    for (index, node) in tree.nodes().iter().enumerate().rev() {
        let own = || {
            tree.node_fragments(NodeId(index as u32))
                .flat_map(|p| p.vertices())
        };
        let children = || {
            [node.front(), node.back()]
                .into_iter()
                .flatten()
                .inspect(|child| debug_assert!(child.index() > index))
                .map(NodeId::index)
        };
        let corners = children()
            .filter_map(|child| boxes[child])
            .flat_map(|b| [b.min(), b.max()]);
        let Some(bounds) = Aabb::from_points(own().chain(corners)) else {
            continue;
        };
        let centre = bounds.center();
        let reach = own()
            .map(|v| v.distance(centre))
            .chain(children().map(|c| spheres[c].centre.distance(centre) + spheres[c].radius))
            .fold(0.0, f64::max);
        boxes[index] = Some(bounds);
        spheres[index] = Sphere {
            centre,
            radius: reach.min(bounds.diagonal() / 2.0),
        };
    }
    spheres
}

/// How moving objects are put into the static tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Placement {
    /// Partitioned by every plane they straddle: an exact order.
    #[default]
    Exact,
    /// Placed whole on the side of each plane their centre is on: the shortcut that
    /// misorders objects straddling a plane (a baseline, to show it).
    ByCentre,
}

/// What one update did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UpdateStats {
    /// The time posed, seconds.
    pub time: f64,
    /// Fragments the moving objects' insertion split (each adds one fragment).
    pub splits: usize,
    /// Fragments in the frame's tree.
    pub fragments: usize,
    /// Nodes copied or made for the frame (the static and object trees' own are shared).
    pub nodes: usize,
    /// Free planes put between objects whose bounding spheres are apart.
    pub separators: usize,
    /// How long the update took.
    pub duration: Duration,
}

/// One frame of a moving scene: the objects posed and merged into the static tree. Its
/// walk ([`back_to_front`](Self::back_to_front), or as an order source) is the painter's
/// order of the posed scene.
#[derive(Clone, Debug)]
pub struct MovingFrame {
    moving: Arc<MovingScene>,
    placement: Placement,
    /// Each object's tree with its geometry posed (same nodes as the object's own tree).
    posed: Vec<BspTree>,
    /// Each object's subtree spheres, posed.
    spheres: Vec<Vec<Sphere>>,
    /// Nodes made for this frame.
    nodes: Vec<FrameNode>,
    /// Fragments made by this frame's splits.
    pool: Vec<Polygon>,
    /// While objects are distributed: the pieces (and their bounds) at each static leaf.
    groups: Vec<Vec<(Link, Sphere)>>,
    /// The stacks of [`partition`](Self::partition), kept from call to call.
    cut_stacks: (Vec<Cut>, Vec<(Link, Link)>),
    root: Link,
    stats: UpdateStats,
}

impl MovingFrame {
    /// A frame of the scene, not yet posed: call [`update`](Self::update).
    #[must_use]
    pub fn new(moving: Arc<MovingScene>, placement: Placement) -> Self {
        let posed = moving.objects.iter().map(|o| o.tree.clone()).collect();
        let spheres = moving.objects.iter().map(|o| o.spheres.clone()).collect();
        let root = moving.static_root();
        Self {
            moving,
            placement,
            posed,
            spheres,
            nodes: Vec::new(),
            pool: Vec::new(),
            groups: Vec::new(),
            cut_stacks: (Vec::new(), Vec::new()),
            root,
            stats: UpdateStats::default(),
        }
    }

    /// Poses every object at `time` (seconds) and merges it into the static tree.
    ///
    /// Fails with [`BuildError::TooManyFragments`] as soon as the splits would make more
    /// fragments than the build's `max_fragments`.
    pub fn update(&mut self, time: f64) -> Result<UpdateStats, BuildError> {
        let start = Instant::now();
        self.pose_objects(time);
        self.nodes.clear();
        self.pool.clear();
        self.stats = UpdateStats {
            time,
            fragments: self.moving.base_fragments(),
            ..UpdateStats::default()
        };
        let mut root = self.moving.static_root();
        self.groups.clear();
        for object in 0..self.posed.len() {
            if let Some(object_root) = self.posed[object].root() {
                let bound = self.spheres[object][0];
                let piece = Link::Object(object as u32, object_root);
                root = self.distribute(root, piece, bound)?;
            }
        }
        let groups = std::mem::take(&mut self.groups);
        let resolved = groups
            .into_iter()
            .map(|pieces| self.resolve(pieces))
            .collect::<Result<Vec<Link>, BuildError>>()?;
        let fill = |link: &mut Link| {
            if let Link::Group(group) = *link {
                *link = resolved[group as usize];
            }
        };
        for node in &mut self.nodes {
            node.fill_groups(fill);
        }
        fill(&mut root);
        self.root = root;
        self.stats.nodes = self.nodes.len();
        self.stats.duration = start.elapsed();
        Ok(self.stats)
    }

    /// What the last update did.
    #[must_use]
    pub fn stats(&self) -> UpdateStats {
        self.stats
    }

    /// The scene's trees.
    #[must_use]
    pub fn moving_scene(&self) -> &Arc<MovingScene> {
        &self.moving
    }

    /// Moves each object's tree to its pose at `time`.
    fn pose_objects(&mut self, time: f64) {
        for ((object, posed), spheres) in self
            .moving
            .objects
            .iter()
            .zip(&mut self.posed)
            .zip(&mut self.spheres)
        {
            let pose = object.motion.at(time);
            let (rotation, translation) = (pose.rotation, pose.translation);
            posed
                .store
                .move_rigidly_from(&object.tree.store, rotation, translation);
            for (to, from) in spheres.iter_mut().zip(&object.spheres) {
                *to = from.moved_rigidly(rotation, translation);
            }
        }
    }

    /// Appends the frame's fragments back to front for `viewpoint` (leaving out those
    /// facing away from it if `cull_back_faces`).
    pub fn back_to_front<'a>(
        &'a self,
        viewpoint: Viewpoint,
        cull_back_faces: bool,
        out: &mut Vec<PolygonRef<'a>>,
    ) {
        self.emit(self.root, viewpoint, cull_back_faces, out);
    }
}
