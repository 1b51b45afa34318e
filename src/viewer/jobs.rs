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
use crate::bsp::{BspTree, BuildError, BuildOptions, TreeStats};
use crate::scene::{LoadError, Scene, SceneOptions};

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
    /// The scene.
    pub scene: Arc<Scene>,
    /// Its tree.
    pub tree: Arc<BspTree>,
    /// The report's figures for the tree.
    pub stats: TreeStats,
    /// How long the build took (loading not included).
    pub build_time: Duration,
    /// The options it was built with.
    pub options: BuildOptions,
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
    /// Starts `task`. `scene` is the scene to rebuild (ignored when loading); `wake` is
    /// called when the job is done, so that the UI looks at it.
    pub fn start(
        task: Task,
        scene: Option<Arc<Scene>>,
        heuristic: Heuristic,
        seed: u64,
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
                let outcome = run(&task, scene, (heuristic, seed), time, &progress, &cancel);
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
    scene: Option<Arc<Scene>>,
    (heuristic, seed): (Heuristic, u64),
    time: f64,
    progress: &Progress,
    cancel: &AtomicBool,
) -> Result<Built, JobError> {
    let scene = match task {
        Task::Load(source) => {
            progress.loading.store(true, Ordering::Relaxed);
            let options = SceneOptions {
                time,
                ..SceneOptions::default()
            };
            let loaded = crate::scene::load(source, &options)?;
            progress.loading.store(false, Ordering::Relaxed);
            Arc::new(loaded)
        }
        Task::Rebuild => scene.ok_or(JobError::NoScene)?,
    };
    let options = BuildOptions {
        heuristic,
        seed,
        ..BuildOptions::for_scene(&scene)
    };
    progress
        .total
        .store(scene.polygons().len(), Ordering::Relaxed);
    let start = Instant::now();
    let tree = BspTree::build_with_control(scene.polygons().to_vec(), &options, |p| {
        progress.placed.store(p.placed, Ordering::Relaxed);
        progress.total.store(p.total, Ordering::Relaxed);
        if cancel.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    let build_time = start.elapsed();
    let tree = match tree {
        Ok(tree) => tree,
        Err(BuildError::Cancelled) => return Err(JobError::Cancelled),
        Err(source) => {
            return Err(JobError::Build {
                scene: scene.name().to_owned(),
                source,
            });
        }
    };
    Ok(Built {
        stats: tree.stats(),
        tree: Arc::new(tree),
        scene,
        build_time,
        options,
    })
}
