//! Building a tree: an explicit work stack, never recursion, so a scene that makes a tree
//! thousands of levels deep builds in constant call-stack depth.

use std::ops::ControlFlow;

use glam::DVec3;

use super::draft::{Draft, DraftNode};
use super::fork::{self, Fork};
use super::pilot::Known;
use super::select::{
    Geometry, NodeView, ScoreMemory, choose_splitter, ranked_candidates, splits_at, unscored_choice,
};
use super::separate::Separation;
use super::{BspTree, Heuristic, NodeId};
use crate::geom::{Facing, Plane, Polygon, Split, Tolerance};
use crate::scene::Scene;

/// How to build a tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuildOptions {
    /// How each node's splitting plane is chosen.
    pub heuristic: Heuristic,
    /// The distance within which a vertex counts as on a plane.
    pub tolerance: Tolerance,
    /// The seed for the heuristics that draw random candidates.
    pub seed: u64,
    /// Use this input polygon's plane at the root instead of asking the heuristic: an
    /// index into the polygons given to the build (out of range means the last one).
    pub root_splitter: Option<usize>,
    /// Stop with [`BuildError::TooManyFragments`] once splitting would make more
    /// fragments than this, instead of exhausting memory.
    pub max_fragments: usize,
    /// Divide the scene first by free planes (normal to the axes) through gaps between
    /// its polygons' bounding boxes, and build each part on its own, in parallel. The
    /// planes cut nothing, so parts apart are never split by each other's planes. Off,
    /// every splitting plane is a polygon's own (an auto-partition).
    pub separate: bool,
}

impl BuildOptions {
    /// The default fragment limit: ten million fragments, a few gigabytes of tree.
    pub const DEFAULT_MAX_FRAGMENTS: usize = 10_000_000;

    /// Default options with the given tolerance: fewest splits, seed 0, free planes
    /// between separate parts.
    #[must_use]
    pub fn new(tolerance: Tolerance) -> Self {
        Self {
            heuristic: Heuristic::default(),
            tolerance,
            seed: 0,
            root_splitter: None,
            max_fragments: Self::DEFAULT_MAX_FRAGMENTS,
            separate: true,
        }
    }

    /// Default options for a scene: its tolerance, fewest splits, seed 0.
    #[must_use]
    pub fn for_scene(scene: &Scene) -> Self {
        Self::new(scene.tolerance())
    }

    /// These options with another heuristic.
    #[must_use]
    pub fn with_heuristic(mut self, heuristic: Heuristic) -> Self {
        self.heuristic = heuristic;
        self
    }
}

/// How many builds this process has started: moving scenes are tested by it to build
/// their static tree once, never per frame.
static BUILDS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// How many tree builds this process has started so far (every call of
/// [`BspTree::build`] and its variants counts, finished or not).
#[must_use]
pub fn builds_started() -> u64 {
    BUILDS.load(std::sync::atomic::Ordering::Relaxed)
}

/// Why a build stopped.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BuildError {
    /// Splitting would have made more fragments than [`BuildOptions::max_fragments`].
    #[error(
        "the tree would have more than {limit} fragments (the --max-fragments limit); \
         try another heuristic or raise the limit"
    )]
    TooManyFragments {
        /// The limit that was reached.
        limit: usize,
    },
    /// The caller stopped the build (see [`BspTree::build_with_control`]).
    #[error("the build was cancelled")]
    Cancelled,
}

/// How far a build has got, for progress bars.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuildProgress {
    /// Fragments placed in finished nodes.
    pub placed: usize,
    /// Fragments made so far, placed or waiting (grows as polygons are split).
    pub total: usize,
}

/// A subtree still to build: its polygons (a range of the builder's index stack) and
/// where to attach it.
#[derive(Clone, Debug)]
struct Task {
    start: usize,
    end: usize,
    parent: Option<(NodeId, Side)>,
    depth: u32,
    /// When the parent split nothing and few of its polygons are not here: those.
    removed: Option<Vec<u32>>,
    /// What the weighted rule makes of these polygons, when a rollout in the parent
    /// (`pilot:W`, `fast-pilot:W`) has counted it.
    known: Option<Known>,
}

/// The most polygons a child may lack against its parent for scores to be carried down
/// rather than scanned afresh.
const MAX_REMOVED: usize = 64;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    Front,
    Back,
}

impl BspTree {
    /// Builds a tree over the polygons.
    pub fn build(polygons: Vec<Polygon>, options: &BuildOptions) -> Result<BspTree, BuildError> {
        Self::build_with_progress(polygons, options, |_| {})
    }

    /// Builds a tree over a scene's polygons.
    pub fn build_scene(scene: &Scene, options: &BuildOptions) -> Result<BspTree, BuildError> {
        Self::build(scene.polygons().to_vec(), options)
    }

    /// Builds a tree, calling `progress` after each node.
    pub fn build_with_progress(
        polygons: Vec<Polygon>,
        options: &BuildOptions,
        mut progress: impl FnMut(BuildProgress),
    ) -> Result<BspTree, BuildError> {
        Self::build_with_control(polygons, options, |p| {
            progress(p);
            ControlFlow::Continue(())
        })
    }

    /// Builds a tree, calling `control` after each node; when it breaks, the build stops
    /// with [`BuildError::Cancelled`]. The viewer cancels a build that a newer one has
    /// replaced this way.
    ///
    /// With [`BuildOptions::separate`] (the default), the scene is first divided by free
    /// planes through gaps between its polygons' bounding boxes, and the parts are built
    /// in parallel, `control` then being called between batches of parts (see `separate`).
    /// Within a part, a node whose sides both hold over a thousand polygons has its back
    /// side built by another thread (for the heuristics that score every plane), into the
    /// tree one thread would make; `control` is called meanwhile (see
    /// [`forks_started`](super::forks_started)).
    pub fn build_with_control(
        polygons: Vec<Polygon>,
        options: &BuildOptions,
        mut control: impl FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Result<BspTree, BuildError> {
        BUILDS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        Draft::build(polygons, options, &mut control).map(BspTree::from_draft)
    }
}

impl Draft {
    /// Builds the draft of a tree (what [`BspTree::build_with_control`] packs).
    pub(super) fn build(
        polygons: Vec<Polygon>,
        options: &BuildOptions,
        control: &mut dyn FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Result<Draft, BuildError> {
        if !options.separate || options.root_splitter.is_some() {
            return Self::build_unseparated(polygons, options, control);
        }
        let separation = Separation::of(polygons, options.tolerance);
        if separation.planes() == 0 {
            return Self::build_unseparated(separation.into_polygons(), options, control);
        }
        separation.build(options, control)
    }

    /// Builds a tree by the heuristic alone, from the root down, one node at a time.
    pub(super) fn build_unseparated(
        polygons: Vec<Polygon>,
        options: &BuildOptions,
        control: &mut dyn FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Result<Draft, BuildError> {
        let input_polygons = polygons.len();
        if input_polygons > options.max_fragments {
            return Err(BuildError::TooManyFragments {
                limit: options.max_fragments,
            });
        }
        let mut builder = Builder::new(polygons, options);
        builder.forks = fork::allowed(options);
        Self::run(builder, input_polygons, control)
    }

    /// Builds the subtree a fork handed over, as the builder that forked it would have.
    pub(super) fn build_fork(
        fork: Fork,
        options: &BuildOptions,
        control: &mut dyn FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Result<Draft, BuildError> {
        let input_polygons = fork.polygons.len();
        let builder = Builder::in_order(fork.polygons, fork.order, options, fork.known);
        Self::run(builder, input_polygons, control)
    }

    /// The build loop: one node at a time from the builder's stack, while forked subtrees
    /// build on other threads; those are grafted on at the end.
    fn run(
        mut builder: Builder<'_>,
        input_polygons: usize,
        control: &mut dyn FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Result<Draft, BuildError> {
        let options = builder.options;
        let mut tree = Draft::new(options.tolerance, options.heuristic, input_polygons);
        let mut forks = fork::Forks::default();
        while let Some(task) = builder.tasks.pop() {
            let id = NodeId(tree.nodes.len() as u32);
            let (plane, known_sides) = builder.choose_plane(&task, id);
            let node = match builder.partition(&task, &plane, id, known_sides) {
                Ok(node) => node,
                Err(error) => return Err(forks.abandon(error)),
            };
            tree.add_node(id, plane, node.same, node.opposite, task.parent, task.depth);
            if let Some(fork) = node.fork {
                let others = builder.total - fork.polygons.len();
                forks.spawn(fork, options, others);
            }
            let progress = forks.progress(tree.fragments.len(), builder.total);
            if control(progress).is_break() {
                return Err(forks.abandon(BuildError::Cancelled));
            }
        }
        let placed = tree.fragments.len();
        let subtrees = forks.finish(|progress| {
            control(BuildProgress {
                placed: placed + progress.placed,
                total: builder.total + progress.total,
            })
        })?;
        if subtrees.is_empty() {
            return Ok(tree);
        }
        for (fork_parent, depth, subtree) in subtrees {
            tree.graft_back(fork_parent, depth, subtree);
        }
        if tree.fragments.len() > options.max_fragments {
            return Err(BuildError::TooManyFragments {
                limit: options.max_fragments,
            });
        }
        Ok(tree.in_preorder())
    }

    fn add_node(
        &mut self,
        id: NodeId,
        plane: Plane,
        same: Vec<Polygon>,
        opposite: Vec<Polygon>,
        parent: Option<(NodeId, Side)>,
        depth: u32,
    ) {
        let start = self.fragments.len() as u32;
        self.fragments.extend(same);
        let same_end = self.fragments.len() as u32;
        self.fragments.extend(opposite);
        self.nodes.push(DraftNode {
            plane,
            start,
            same_end,
            end: self.fragments.len() as u32,
            front: None,
            back: None,
            depth,
        });
        if let Some((parent, side)) = parent {
            let parent = &mut self.nodes[parent.index()];
            match side {
                Side::Front => parent.front = Some(id),
                Side::Back => parent.back = Some(id),
            }
        }
    }
}

/// The build's working state.
///
/// Polygons waiting to be placed live in `polygons` (taken out when placed or split),
/// with their bounding spheres and input order alongside. Each waiting subtree is a
/// range of `indices`, used as a stack: the task on top always owns the end of it, so a
/// node partitions its range in place and the pieces of its splits simply grow the end.
/// Depth-first order guarantees that when a task is popped, everything after its range
/// belongs to finished subtrees and can be dropped.
struct Builder<'o> {
    options: &'o BuildOptions,
    polygons: Vec<Option<Polygon>>,
    spheres: Vec<(DVec3, f64)>,
    order: Vec<u32>,
    memory: ScoreMemory,
    geometry: Geometry,
    view: NodeView,
    indices: Vec<u32>,
    tasks: Vec<Task>,
    /// Fragments made so far, placed or waiting.
    total: usize,
    scratch: Vec<u32>,
    front: Vec<u32>,
    back: Vec<u32>,
    /// Whether large back subtrees are handed to other threads (see `fork`).
    forks: bool,
}

impl<'o> Builder<'o> {
    fn new(polygons: Vec<Polygon>, options: &'o BuildOptions) -> Self {
        // Store the polygons in Morton order (remembering each one's input index), so that
        // every node's polygons, kept in that order, sit close together in memory too.
        let spheres: Vec<_> = polygons.iter().map(Polygon::bounding_sphere).collect();
        let permutation = morton_order(&spheres);
        let mut slots: Vec<Option<Polygon>> = polygons.into_iter().map(Some).collect();
        let polygons: Vec<Polygon> = permutation
            .iter()
            .filter_map(|&i| slots[i as usize].take())
            .collect();
        Self::in_order(polygons, permutation, options, None)
    }

    /// A builder over polygons already in the order the root's node keeps them, with
    /// their input indices (`order`, for ties) and what a rollout knew of them.
    fn in_order(
        polygons: Vec<Polygon>,
        order: Vec<u32>,
        options: &'o BuildOptions,
        known: Option<Known>,
    ) -> Self {
        let n = polygons.len();
        let faces = order.iter().max().map_or(0, |&i| i as usize + 1);
        let spheres = polygons.iter().map(Polygon::bounding_sphere).collect();
        let mut geometry = Geometry::default();
        for p in &polygons {
            geometry.push(p);
        }
        let tasks = if n == 0 {
            Vec::new()
        } else {
            vec![Task {
                start: 0,
                end: n,
                parent: None,
                depth: 0,
                removed: None,
                known,
            }]
        };
        Self {
            options,
            polygons: polygons.into_iter().map(Some).collect(),
            spheres,
            order,
            memory: ScoreMemory::with_faces(n, faces, options.seed),
            geometry,
            view: NodeView::default(),
            indices: (0..n as u32).collect(),
            tasks,
            total: n,
            scratch: Vec::new(),
            front: Vec::new(),
            back: Vec::new(),
            forks: false,
        }
    }

    /// The splitting plane for a task: the forced root, or the heuristic's choice; and
    /// what a look-ahead's rollout counted on each side (front, back), if it did.
    fn choose_plane(&mut self, task: &Task, id: NodeId) -> (Plane, [Option<Known>; 2]) {
        self.indices.truncate(task.end);
        let o = self.options;
        let items = &self.indices[task.start..task.end];
        let item = match (id.0, o.root_splitter) {
            (0, Some(forced)) => {
                let wanted = forced.min(self.polygons.len() - 1) as u32;
                let at = items.iter().position(|&i| self.order[i as usize] == wanted);
                (items[at.unwrap_or(0)], [None, None])
            }
            _ => match unscored_choice(items, &self.order, o.heuristic, o.seed, id.0) {
                Some(at) => (items[at], [None, None]),
                None => self.scored_choice(task, id),
            },
        };
        (*self.waiting_plane(item.0), item.1)
    }

    /// The choice of a heuristic that scores candidates (with what a rollout counted on
    /// each side, as [`Builder::choose_plane`] gives it).
    fn scored_choice(&mut self, task: &Task, id: NodeId) -> (u32, [Option<Known>; 2]) {
        let o = self.options;
        let items = &self.indices[task.start..task.end];
        let derive = match (&task.parent, &task.removed) {
            (Some((parent, _)), Some(removed)) => Some((parent.0, removed.clone())),
            _ => None,
        };
        let exhaustive = o.heuristic.is_exhaustive(items.len());
        let memory = &mut self.memory;
        memory.enter(
            id.0,
            items,
            (&self.order, &self.geometry),
            exhaustive,
            derive,
        );
        self.view.fill(items, &self.spheres, &self.order);
        let heuristic = match o.heuristic {
            Heuristic::Pilot { weight } if items.len() > Heuristic::PILOT_MIN_POLYGONS => {
                return self.pilot_choice(task, weight);
            }
            Heuristic::FastPilot { weight } if items.len() > Heuristic::PILOT_MIN_POLYGONS => {
                return self.fast_pilot_choice(task, weight);
            }
            // Small pilot nodes take the weighted rule's choice.
            Heuristic::Pilot { weight } | Heuristic::FastPilot { weight } => {
                Heuristic::Weighted { weight }
            }
            heuristic => heuristic,
        };
        let at = choose_splitter(
            &self.view,
            &self.geometry,
            &self.memory,
            heuristic,
            o.tolerance,
        );
        (items[at], [None, None])
    }

    /// The `pilot:W` choice for a node whose view is filled: the weighted cost's best few
    /// candidates, judged by rollouts (see `pilot`).
    fn pilot_choice(&self, task: &Task, weight: f64) -> (u32, [Option<Known>; 2]) {
        let o = self.options;
        let items = &self.indices[task.start..task.end];
        let weighted = Heuristic::Weighted { weight };
        let ranked = ranked_candidates(
            &self.view,
            &self.geometry,
            &self.memory,
            weighted,
            o.tolerance,
            Heuristic::PILOT_WIDTH,
        );
        let planes: Vec<Plane> = ranked
            .iter()
            .map(|&at| *self.waiting_plane(items[at]))
            .collect();
        let (_, polygons) = self.by_input_order(items);
        let known = task.known.as_ref().map(|k| k.splits);
        let pick = super::pilot::best_by_rollout(&polygons, &planes, weight, o, known);
        let known = |splits| Known {
            splits,
            below: None,
        };
        let sides = match pick.sides {
            Some([front, back]) => [Some(known(front)), Some(known(back))],
            None => [None, None],
        };
        (items[ranked.get(pick.index).copied().unwrap_or(0)], sides)
    }

    /// The `fast-pilot:W` choice for a node whose view is filled: the weighted rule's own
    /// choice when it splits nothing, else the best of rollouts on a side table (see
    /// `side_table`).
    fn fast_pilot_choice(&self, task: &Task, weight: f64) -> (u32, [Option<Known>; 2]) {
        let items = &self.indices[task.start..task.end];
        let tolerance = self.options.tolerance;
        // Where the node is large, or the parent's rollout saw the weighted choice split
        // here, rollouts are all but certain: the side table then finds the weighted
        // choice as well, and the builder's own scoring of the node is skipped.
        let rollouts_likely = items.len() >= Heuristic::FAST_PILOT_TABLE_FIRST
            || task.known.as_ref().is_some_and(Known::root_splits);
        if !rollouts_likely {
            let weighted = Heuristic::Weighted { weight };
            let at = choose_splitter(
                &self.view,
                &self.geometry,
                &self.memory,
                weighted,
                tolerance,
            );
            if splits_at(&self.view, &self.geometry, at, tolerance) == 0 {
                let plane = self.waiting_plane(items[at]);
                let sides = task.known.as_ref().map_or([None, None], |k| k.sides(plane));
                return (items[at], sides);
            }
        }
        // A polygon's position in the table is its tie order.
        let (by_input, polygons) = self.by_input_order(items);
        let known = task.known.as_ref();
        let (position, sides) =
            super::pilot::best_by_table_rollout(&polygons, weight, tolerance, known);
        (by_input[position], sides)
    }

    /// A node's polygons (`items`) in input order, so that rollouts break ties as the
    /// tree's own nodes do: their builder indices, and the polygons.
    fn by_input_order(&self, items: &[u32]) -> (Vec<u32>, Vec<&Polygon>) {
        let mut by_input: Vec<u32> = items.to_vec();
        by_input.sort_by_key(|&i| self.order[i as usize]);
        let polygons = by_input
            .iter()
            .filter_map(|&i| self.polygons[i as usize].as_ref())
            .collect();
        (by_input, polygons)
    }

    /// The plane of a waiting polygon.
    fn waiting_plane(&self, item: u32) -> &Plane {
        match &self.polygons[item as usize] {
            Some(p) => p.plane(),
            None => unreachable!("waiting polygons are present"),
        }
    }

    /// Sorts the task's polygons by the plane: coplanar ones are returned (same facing,
    /// opposite facing, each in input order), spanning ones split, and the front and back
    /// subtrees pushed as new tasks, carrying what a rollout counted on each side. Where
    /// both sides are large and the builder forks, the back side is returned instead, to
    /// be built by another thread.
    fn partition(
        &mut self,
        task: &Task,
        plane: &Plane,
        id: NodeId,
        known_sides: [Option<Known>; 2],
    ) -> Result<Partitioned, BuildError> {
        let tolerance = self.options.tolerance;
        let mut items = std::mem::take(&mut self.scratch);
        items.clear();
        items.extend_from_slice(&self.indices[task.start..task.end]);
        self.indices.truncate(task.start);
        self.front.clear();
        self.back.clear();
        let (mut same, mut opposite) = (Vec::new(), Vec::new());
        let mut coplanar_items = Vec::new();
        let mut splits = 0;
        for &item in &items {
            let i = item as usize;
            let (center, radius) = self.spheres[i];
            let distance = plane.signed_distance(center);
            let reach = radius + tolerance.get();
            if distance > reach {
                self.front.push(item);
                continue;
            }
            if distance < -reach {
                self.back.push(item);
                continue;
            }
            let Some(polygon) = self.polygons[i].take() else {
                continue;
            };
            match polygon.split(plane, tolerance) {
                Split::Front => self.keep(i, polygon, Side::Front),
                Split::Back => self.keep(i, polygon, Side::Back),
                Split::Coplanar(Facing::Same) => {
                    coplanar_items.push(item);
                    same.push((self.order[i], polygon));
                }
                Split::Coplanar(Facing::Opposite) => {
                    coplanar_items.push(item);
                    opposite.push((self.order[i], polygon));
                }
                Split::Spanning { front, back } => {
                    splits += 1;
                    let f = self.add_piece(front, i);
                    let b = self.add_piece(back, i);
                    self.front.push(f);
                    self.back.push(b);
                }
            }
        }
        self.scratch = items;
        self.total += splits;
        if self.total > self.options.max_fragments {
            return Err(BuildError::TooManyFragments {
                limit: self.options.max_fragments,
            });
        }
        // Without splits, each child is the parent less the coplanar polygons and the
        // other side: when that is little, scores can be carried down (see `select`).
        let removed = |other: &[u32]| {
            (splits == 0 && coplanar_items.len() + other.len() <= MAX_REMOVED)
                .then(|| coplanar_items.iter().chain(other).copied().collect())
        };
        let (for_back, for_front) = (removed(&self.front), removed(&self.back));
        let [front_known, back_known] = known_sides;
        let fork = if self.forks && fork::worth_it(self.front.len(), self.back.len()) {
            Some(self.fork_back(id, task.depth, back_known))
        } else {
            self.push_child(Side::Back, id, task.depth, (for_back, back_known));
            None
        };
        self.push_child(Side::Front, id, task.depth, (for_front, front_known));
        Ok(Partitioned {
            same: in_input_order(same),
            opposite: in_input_order(opposite),
            fork,
        })
    }

    /// Takes the polygons gathered behind the plane out of the builder, in the order the
    /// back child would keep them, to be built as a subtree of their own.
    fn fork_back(&mut self, parent: NodeId, depth: u32, known: Option<Known>) -> Fork {
        let items = std::mem::take(&mut self.back);
        let polygons = items
            .iter()
            .filter_map(|&i| self.polygons[i as usize].take())
            .collect();
        let order = items.iter().map(|&i| self.order[i as usize]).collect();
        self.back = items;
        Fork {
            parent,
            depth: depth + 1,
            polygons,
            order,
            known,
        }
    }

    /// Puts an unsplit polygon back, on one side.
    fn keep(&mut self, i: usize, polygon: Polygon, side: Side) {
        self.polygons[i] = Some(polygon);
        match side {
            Side::Front => self.front.push(i as u32),
            Side::Back => self.back.push(i as u32),
        }
    }

    /// Stores a new piece of polygon `parent` and returns its index.
    fn add_piece(&mut self, polygon: Polygon, parent: usize) -> u32 {
        self.spheres.push(polygon.bounding_sphere());
        self.geometry.push(&polygon);
        self.polygons.push(Some(polygon));
        self.order.push(self.order[parent]);
        self.memory.push_piece(parent as u32);
        (self.polygons.len() - 1) as u32
    }

    /// Pushes the polygons gathered for one side as a new task on top of the stack.
    fn push_child(
        &mut self,
        side: Side,
        parent: NodeId,
        depth: u32,
        (removed, known): (Option<Vec<u32>>, Option<Known>),
    ) {
        let items = match side {
            Side::Front => &self.front,
            Side::Back => &self.back,
        };
        if items.is_empty() {
            return;
        }
        let start = self.indices.len();
        self.indices.extend_from_slice(items);
        self.tasks.push(Task {
            start,
            end: self.indices.len(),
            parent: Some((parent, side)),
            depth: depth + 1,
            removed,
            known,
        });
    }
}

/// A node's fragments (same facing, opposite facing) and, if its back subtree is to be
/// built by another thread, that subtree's polygons.
struct Partitioned {
    same: Vec<Polygon>,
    opposite: Vec<Polygon>,
    fork: Option<Fork>,
}

fn in_input_order(mut polygons: Vec<(u32, Polygon)>) -> Vec<Polygon> {
    polygons.sort_by_key(|(order, _)| *order);
    polygons.into_iter().map(|(_, p)| p).collect()
}

/// Item indices sorted along a Morton (Z-order) curve through their sphere centres, so
/// that runs of consecutive items are spatially compact.
fn morton_order(spheres: &[(DVec3, f64)]) -> Vec<u32> {
    let (lo, hi) = spheres.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), (c, _)| (lo.min(*c), hi.max(*c)),
    );
    let cells = f64::from((1u32 << 21) - 1);
    let scale = (hi - lo).max(DVec3::splat(f64::MIN_POSITIVE));
    let mut keyed: Vec<(u64, u32)> = spheres
        .iter()
        .enumerate()
        .map(|(i, (c, _))| {
            let q = ((*c - lo) / scale * cells).clamp(DVec3::ZERO, DVec3::splat(cells));
            let key =
                interleave(q.x as u64) | interleave(q.y as u64) << 1 | interleave(q.z as u64) << 2;
            (key, i as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// Spreads the low 21 bits of `v` to every third bit.
fn interleave(v: u64) -> u64 {
    let mut x = v & 0x1F_FFFF;
    x = (x | x << 32) & 0x001F_0000_0000_FFFF;
    x = (x | x << 16) & 0x001F_0000_FF00_00FF;
    x = (x | x << 8) & 0x100F_00F0_0F00_F00F;
    x = (x | x << 4) & 0x10C3_0C30_C30C_30C3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleave_spreads_bits() {
        assert_eq!(interleave(0b1), 0b1);
        assert_eq!(interleave(0b11), 0b1001);
        assert_eq!(interleave(0b111), 0b1001001);
        assert_eq!(interleave(0x1F_FFFF).count_ones(), 21);
    }
}
