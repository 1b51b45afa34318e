//! Large subtrees built on other threads.
//!
//! A node whose two sides both hold many polygons hands its back side to another thread:
//! a builder of its own, given the polygons in the order the back child would keep them
//! and their input indices, so that it chooses every plane as the forking builder would
//! have. Once the forking builder's own nodes are done, the subtrees are grafted on and
//! the nodes renumbered into the order one builder makes them (a node, its front subtree,
//! then its back subtree). So the tree is the same, node for node and fragment for
//! fragment, whether anything was forked or not, and on any number of threads.
//!
//! Only the caller's thread forks, and only for the heuristics that score every plane
//! (`fewest-splits`, `weighted:W`, `balanced` and the pilots). `sampled:K` draws a
//! priority for each piece in the order pieces are made, and `random` draws by node
//! number: neither order is known to a subtree built apart. `first` builds too fast for
//! a thread to gain.
//! A rayon worker does not fork either: waiting for its forks, it could hold up the very
//! pool that is to build them.

use std::ops::ControlFlow;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use super::draft::{Draft, DraftNode};
use super::pilot::Known;
use super::{BuildError, BuildOptions, BuildProgress, NodeId};
use crate::geom::Polygon;

/// Both sides of a node must hold at least this many polygons for its back side to be
/// built by another thread: below it, the hand-over costs more than the thread saves.
pub(super) const FORK_MIN_POLYGONS: usize = 1024;

/// The least side that forks: [`FORK_MIN_POLYGONS`], lowered by tests to make many forks
/// in a small scene (forking never changes a tree, so other builds are unaffected).
static FORK_MIN: AtomicUsize = AtomicUsize::new(FORK_MIN_POLYGONS);

/// Whether a node with these many polygons in front and behind forks its back side.
pub(super) fn worth_it(front: usize, back: usize) -> bool {
    front.min(back) >= FORK_MIN.load(Ordering::Relaxed)
}

/// Whether a build with these options, on this thread, may fork: one whose heuristic
/// scores every plane (the rules that pick without scoring build too fast to gain).
pub(super) fn allowed(options: &BuildOptions) -> bool {
    options.heuristic.is_exhaustive(usize::MAX)
        && rayon::current_thread_index().is_none()
        && rayon::current_num_threads() > 1
}

/// How many subtrees this process has handed to other threads.
static FORKS: AtomicUsize = AtomicUsize::new(0);

/// How many subtrees this process's builds have handed to other threads so far: where
/// both sides of a node hold many polygons, the back side builds in parallel with the
/// front, into the same tree as one thread would make.
#[must_use]
pub fn forks_started() -> usize {
    FORKS.load(Ordering::Relaxed)
}

/// A subtree handed to another thread: where it hangs, and its polygons in the order the
/// back child would keep them, with their input indices and what a rollout knew of them.
pub(super) struct Fork {
    pub(super) parent: NodeId,
    pub(super) depth: u32,
    pub(super) polygons: Vec<Polygon>,
    pub(super) order: Vec<u32>,
    pub(super) known: Option<Known>,
}

/// A forked subtree's place and how far its build has got: fragments placed and made.
struct Running {
    parent: NodeId,
    depth: u32,
    polygons: usize,
    progress: Arc<[AtomicUsize; 2]>,
}

/// The subtrees a build has forked.
#[derive(Default)]
pub(super) struct Forks {
    running: Vec<Running>,
    cancel: Arc<AtomicBool>,
    channel: Option<Channel>,
}

type Outcome = (usize, Result<Draft, BuildError>);

struct Channel {
    sender: mpsc::Sender<Outcome>,
    receiver: mpsc::Receiver<Outcome>,
}

impl Forks {
    /// Starts building `fork` on another thread. `others` is how many fragments the rest
    /// of the tree has made so far: the fork may make what the limit leaves.
    pub(super) fn spawn(&mut self, fork: Fork, options: &BuildOptions, others: usize) {
        let channel = self.channel.get_or_insert_with(|| {
            let (sender, receiver) = mpsc::channel();
            Channel { sender, receiver }
        });
        let sender = channel.sender.clone();
        FORKS.fetch_add(1, Ordering::Relaxed);
        let index = self.running.len();
        let progress = Arc::new([AtomicUsize::new(0), AtomicUsize::new(fork.polygons.len())]);
        self.running.push(Running {
            parent: fork.parent,
            depth: fork.depth,
            polygons: fork.polygons.len(),
            progress: progress.clone(),
        });
        let cancel = self.cancel.clone();
        let limit = options.max_fragments;
        let options = BuildOptions {
            root_splitter: None,
            max_fragments: options.max_fragments.saturating_sub(others),
            ..*options
        };
        rayon::spawn(move || {
            let mut control = |p: BuildProgress| {
                progress[0].store(p.placed, Ordering::Relaxed);
                progress[1].store(p.total, Ordering::Relaxed);
                if cancel.load(Ordering::Relaxed) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            };
            // Over the fork's share of the limit is over the build's limit.
            let result = Draft::build_fork(fork, &options, &mut control).map_err(|e| match e {
                BuildError::TooManyFragments { .. } => BuildError::TooManyFragments { limit },
                e => e,
            });
            // The build waits for every fork, so the receiver is still there.
            let _ = sender.send((index, result));
        });
    }

    /// The whole build's progress: the forking builder's (`placed` and `total`) with
    /// every fork's.
    pub(super) fn progress(&self, placed: usize, total: usize) -> BuildProgress {
        let forks = self.forks_progress();
        BuildProgress {
            placed: placed + forks.placed,
            total: total + forks.total,
        }
    }

    /// What the forks have placed, and made beyond their polygons (which the forking
    /// builder counted when it handed them over).
    fn forks_progress(&self) -> BuildProgress {
        let mut progress = BuildProgress {
            placed: 0,
            total: 0,
        };
        for fork in &self.running {
            progress.placed += fork.progress[0].load(Ordering::Relaxed);
            let made = fork.progress[1].load(Ordering::Relaxed);
            progress.total += made.saturating_sub(fork.polygons);
        }
        progress
    }

    /// Stops the forks, waits for them, and gives back `error`.
    pub(super) fn abandon(&mut self, error: BuildError) -> BuildError {
        self.cancel.store(true, Ordering::Relaxed);
        let _ = self.wait(&mut |_| ControlFlow::Continue(()));
        error
    }

    /// Waits for every fork, reporting their progress to `report` as they build (and
    /// stopping them if it breaks): each subtree with where it hangs, in the order they
    /// were forked. The first error in that order, if any.
    pub(super) fn finish(
        mut self,
        mut report: impl FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Result<Vec<(NodeId, u32, Draft)>, BuildError> {
        let outcomes = self.wait(&mut report);
        let mut subtrees = Vec::with_capacity(outcomes.len());
        for (fork, outcome) in self.running.iter().zip(outcomes) {
            subtrees.push((fork.parent, fork.depth, outcome?));
        }
        if self.cancel.load(Ordering::Relaxed) {
            return Err(BuildError::Cancelled);
        }
        Ok(subtrees)
    }

    /// Every fork's outcome, in fork order, once all have finished.
    fn wait(
        &mut self,
        report: &mut dyn FnMut(BuildProgress) -> ControlFlow<()>,
    ) -> Vec<Result<Draft, BuildError>> {
        let Some(channel) = &self.channel else {
            return Vec::new();
        };
        let mut outcomes: Vec<Option<Result<Draft, BuildError>>> =
            self.running.iter().map(|_| None).collect();
        let mut waiting = outcomes.len();
        while waiting > 0 {
            // Report every so often, so that progress bars move and cancelling works.
            match channel.receiver.recv_timeout(Duration::from_millis(25)) {
                Ok((index, outcome)) => {
                    outcomes[index] = Some(outcome);
                    waiting -= 1;
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    unreachable!("the build holds a sender until every fork has reported")
                }
            }
            if report(self.forks_progress()).is_break() {
                self.cancel.store(true, Ordering::Relaxed);
            }
        }
        outcomes
            .into_iter()
            .map(|outcome| outcome.unwrap_or(Err(BuildError::Cancelled)))
            .collect()
    }
}

impl Draft {
    /// Hangs `subtree` behind node `parent`, its root at `depth`: its nodes and fragments
    /// go after this tree's.
    pub(super) fn graft_back(&mut self, parent: NodeId, depth: u32, subtree: Draft) {
        let node_base = self.nodes.len() as u32;
        let fragment_base = self.fragments.len() as u32;
        self.nodes.extend(
            subtree
                .nodes
                .into_iter()
                .map(|node| node.moved(node_base, fragment_base, depth)),
        );
        self.fragments.extend(subtree.fragments);
        self.nodes[parent.index()].back = Some(NodeId(node_base));
    }

    /// The tree with its nodes (and their fragments) in the order one builder makes
    /// them: each node, then its front subtree, then its back subtree.
    pub(super) fn in_preorder(self) -> Draft {
        let mut order = Vec::with_capacity(self.nodes.len());
        let mut new_id = vec![0u32; self.nodes.len()];
        let mut stack: Vec<NodeId> = self.root().into_iter().collect();
        while let Some(id) = stack.pop() {
            new_id[id.index()] = order.len() as u32;
            order.push(id);
            let node = &self.nodes[id.index()];
            stack.extend(node.back);
            stack.extend(node.front);
        }
        let mut old_fragments: Vec<Option<Polygon>> =
            self.fragments.into_iter().map(Some).collect();
        let mut fragments = Vec::with_capacity(old_fragments.len());
        let renumber = |id: Option<NodeId>| id.map(|NodeId(i)| NodeId(new_id[i as usize]));
        let nodes = order
            .iter()
            .map(|&id| {
                let node = &self.nodes[id.index()];
                let start = fragments.len() as u32;
                fragments.extend(
                    (node.start..node.end).filter_map(|i| old_fragments[i as usize].take()),
                );
                DraftNode {
                    start,
                    same_end: start + (node.same_end - node.start),
                    end: fragments.len() as u32,
                    front: renumber(node.front),
                    back: renumber(node.back),
                    ..node.clone()
                }
            })
            .collect();
        Draft {
            nodes,
            fragments,
            ..self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsp::{BspTree, Heuristic};
    use crate::scene::{SceneOptions, builtin};

    #[test]
    fn many_forks_graft_into_the_tree_one_thread_makes() {
        let Some(Ok(teapot)) = builtin("teapot", &SceneOptions::default()) else {
            panic!("no teapot");
        };
        // One piece (no free planes), and forks down to sides of 64 polygons: forks
        // inside the forking builder's own subtrees, so that the grafted subtrees must be
        // put back in order.
        let options = BuildOptions {
            separate: false,
            ..BuildOptions::for_scene(&teapot).with_heuristic(Heuristic::Weighted { weight: 8.0 })
        };
        FORK_MIN.store(64, Ordering::Relaxed);
        let before = forks_started();
        let forked = BspTree::build_scene(&teapot, &options);
        let forks = forks_started() - before;
        FORK_MIN.store(FORK_MIN_POLYGONS, Ordering::Relaxed);
        let forked = forked.expect("build");
        assert!(forks >= 3, "{forks} forks");
        forked.assert_well_formed();
        let one_thread = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("pool")
            .install(|| BspTree::build_scene(&teapot, &options).expect("build"));
        assert_eq!(forked.nodes(), one_thread.nodes());
        assert_eq!(forked.fragments(), one_thread.fragments());
    }
}
