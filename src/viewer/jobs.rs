//! Loading scenes and building trees off the UI thread.
//!
//! A [`Job`] runs on its own thread and reports progress through atomics the UI reads
//! each frame. Starting a new job cancels the one before (the build checks after every
//! node), so a user who picks a slow heuristic on a big scene and changes their mind is
//! not kept waiting. The UI keeps showing the previous scene and tree until a job
//! succeeds; a failed job leaves them as they were and reports why.

use std::ops::ControlFlow;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::Heuristic;
use crate::bsp::{BspTree, BuildError, BuildOptions, MovingScene, MovingSceneError, TreeStats};
use crate::scene::{AnimatedScene, LoadError, Scene, SceneOptions};

/// Why a background job gave no scene and tree.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The scene did not load.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The tree could not be built.
    #[error("{scene}: {source}")]
    Build {
        /// The scene's name.
        scene: String,
        /// Why.
        #[source]
        source: BuildError,
    },
    /// A newer job replaced it, or the user cancelled it.
    #[error("cancelled")]
    Cancelled,
    /// A rebuild was asked for before any scene was loaded.
    #[error("no scene is loaded to build a tree for")]
    NoScene,
    /// The job's thread ended without a result.
    #[error("the background job stopped")]
    Stopped,
}

/// A scene with its tree, as a finished job hands them over.
#[derive(Clone)]
pub struct Built {
    /// The scene (an animated one posed at the time it was loaded at).
    pub scene: Arc<Scene>,
    /// Its tree (an animated scene's static tree).
    pub tree: Arc<BspTree>,
    /// For an animated scene: the scene and its trees (static and per object).
    pub animation: Option<AnimatedTrees>,
    /// The report's figures for the tree.
    pub stats: TreeStats,
    /// How long the build took (loading not included).
    pub build_time: Duration,
    /// The options it was built with.
    pub options: BuildOptions,
}

/// An animated scene and the trees its frames are merged from.
#[derive(Clone)]
pub struct AnimatedTrees {
    /// The scene's parts and motions.
    pub animated: Arc<AnimatedScene>,
    /// The static tree and each object's tree, built once.
    pub moving: Arc<MovingScene>,
}

/// What a job does.
#[derive(Clone, Debug, PartialEq)]
pub enum Task {
    /// Load a scene (an OBJ path or a built-in name), then build its tree.
    Load(String),
    /// Build a new tree for the scene already loaded.
    Rebuild,
}

/// A job's progress, shared with its thread.
#[derive(Debug, Default)]
struct Progress {
    loading: AtomicBool,
    placed: AtomicUsize,
    total: AtomicUsize,
}

/// A running job.
pub struct Job {
    /// What it is doing, for the progress line.
    pub description: String,
    progress: Arc<Progress>,
    cancel: Arc<AtomicBool>,
    result: Receiver<Result<Built, JobError>>,
    thread: Option<JoinHandle<()>>,
    started: Instant,
}

/// How far a job has got.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JobProgress {
    /// Still reading the scene.
    Loading,
    /// Building: fragments placed in nodes so far, of those made so far.
    Building {
        /// Fragments placed.
        placed: usize,
        /// Fragments made (grows as polygons are split).
        total: usize,
    },
}

impl Job {
    /// Starts `task`. `scene` is the scene to rebuild, with its animation if it has one
    /// (ignored when loading); the tree is built by `heuristic` with `seed`, with free
    /// planes or not (`separate`); `wake` is called when the job is done, so that the UI
    /// looks at it.
    pub fn start(
        task: Task,
        scene: Option<(Arc<Scene>, Option<Arc<AnimatedScene>>)>,
        heuristic: Heuristic,
        (seed, separate): (u64, bool),
        time: f64,
        wake: impl Fn() + Send + 'static,
    ) -> Self {
        let description = match &task {
            Task::Load(source) => format!("loading {source}"),
            Task::Rebuild => format!("building ({heuristic})"),
        };
        let progress = Arc::new(Progress::default());
        let cancel = Arc::new(AtomicBool::new(false));
        let (send, result) = channel();
        let thread = {
            let (progress, cancel) = (Arc::clone(&progress), Arc::clone(&cancel));
            std::thread::spawn(move || {
                let build = (heuristic, seed, separate);
                let outcome = run(&task, scene, build, time, &progress, &cancel);
                // The receiver is gone when the job was replaced; nobody wants the result.
                let _ = send.send(outcome);
                wake();
            })
        };
        Self {
            description,
            progress,
            cancel,
            result,
            thread: Some(thread),
            started: Instant::now(),
        }
    }

    /// The result, once the job is done.
    pub fn poll(&mut self) -> Option<Result<Built, JobError>> {
        match self.result.try_recv() {
            Ok(outcome) => Some(outcome),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Err(JobError::Stopped)),
        }
    }

    /// Blocks until the job is done and returns its result (for tests and screenshots).
    pub fn wait(mut self) -> Result<Built, JobError> {
        if let Some(thread) = self.thread.take()
            && thread.join().is_err()
        {
            return Err(JobError::Stopped);
        }
        self.poll().unwrap_or(Err(JobError::Stopped))
    }

    /// How far the job has got.
    #[must_use]
    pub fn progress(&self) -> JobProgress {
        if self.progress.loading.load(Ordering::Relaxed) {
            JobProgress::Loading
        } else {
            JobProgress::Building {
                placed: self.progress.placed.load(Ordering::Relaxed),
                total: self.progress.total.load(Ordering::Relaxed),
            }
        }
    }

    /// How long the job has been running.
    #[must_use]
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }
}

impl Drop for Job {
    /// A job dropped unfinished (replaced, or the window closed) stops at its next node.
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
}

/// Runs a task: an animated scene is loaded posed at `time` seconds.
fn run(
    task: &Task,
    current: Option<(Arc<Scene>, Option<Arc<AnimatedScene>>)>,
    (heuristic, seed, separate): (Heuristic, u64, bool),
    time: f64,
    progress: &Progress,
    cancel: &AtomicBool,
) -> Result<Built, JobError> {
    let (scene, animated) = match task {
        Task::Load(source) => {
            progress.loading.store(true, Ordering::Relaxed);
            let loaded = load(source, time)?;
            progress.loading.store(false, Ordering::Relaxed);
            loaded
        }
        Task::Rebuild => current.ok_or(JobError::NoScene)?,
    };
    let options = BuildOptions {
        heuristic,
        seed,
        separate,
        ..BuildOptions::for_scene(&scene)
    };
    progress
        .total
        .store(scene.polygons().len(), Ordering::Relaxed);
    let control = |p: crate::bsp::BuildProgress| {
        progress.placed.store(p.placed, Ordering::Relaxed);
        progress.total.store(p.total, Ordering::Relaxed);
        if cancel.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    let failed = |source: BuildError| match source {
        BuildError::Cancelled => JobError::Cancelled,
        source => JobError::Build {
            scene: scene.name().to_owned(),
            source,
        },
    };
    let start = Instant::now();
    let (tree, animation) = match animated {
        None => {
            let tree = BspTree::build_with_control(scene.polygons().to_vec(), &options, control);
            (Arc::new(tree.map_err(failed)?), None)
        }
        Some(animated) => {
            let moving = MovingScene::build_with_control(&animated, &options, control).map_err(
                |e| match e {
                    MovingSceneError::Load(e) => JobError::Load(e),
                    MovingSceneError::Build(e) => failed(e),
                },
            )?;
            let tree = match moving.static_tree() {
                Some(tree) => Arc::clone(tree),
                None => Arc::new(BspTree::build(Vec::new(), &options).map_err(failed)?),
            };
            let moving = Arc::new(moving);
            (tree, Some(AnimatedTrees { animated, moving }))
        }
    };
    let build_time = start.elapsed();
    Ok(Built {
        stats: tree.stats(),
        tree,
        animation,
        scene,
        build_time,
        options,
    })
}

/// Loads a scene: an animated one (built in, or a description) posed at `time`, with its
/// parts and motions; any other as it is.
fn load(source: &str, time: f64) -> Result<(Arc<Scene>, Option<Arc<AnimatedScene>>), LoadError> {
    let options = SceneOptions {
        time,
        ..SceneOptions::default()
    };
    match crate::scene::load_animated(source, &options) {
        Some(animated) => {
            let animated = Arc::new(animated?);
            let scene = animated.pose(time, &options)?;
            Ok((Arc::new(scene), Some(animated)))
        }
        None => Ok((Arc::new(crate::scene::load(source, &options)?), None)),
    }
}
