//! Playing an animated scene: the moving scene's trees (built once, by the job that loaded
//! it), the frame they are merged into at the current time, and the clock.
//!
//! Each time the clock moves, the frame is updated in place: the objects are posed and
//! merged into the static tree ([`MovingFrame::update`]), which never rebuilds a tree.
//! The posed scene itself (every polygon where it is at this time) is made only for what
//! needs it: the z-buffer and A-buffer references, and face outlines.

use std::sync::Arc;

use crate::bsp::{BuildError, MovingFrame, MovingScene, Placement, UpdateStats};
use crate::geom::Aabb;
use crate::scene::{AnimatedScene, LoadError, Scene, SceneOptions};

/// Slowest and fastest playback, times real time.
pub const SPEEDS: std::ops::RangeInclusive<f64> = 0.05..=8.0;

/// An animated scene being played.
pub struct Playback {
    animated: Arc<AnimatedScene>,
    /// The frame at `time`: shared with a diff's renderer only while it draws.
    frame: Arc<MovingFrame>,
    time: f64,
    /// The time `frame` was last updated to (`None` before the first update).
    updated: Option<f64>,
    /// Whether the clock runs.
    pub playing: bool,
    /// Seconds of scene time per second of real time.
    pub speed: f64,
    duration: f64,
    reach: Aabb,
    /// The scene posed at a time, made when something needed it.
    posed: Option<(f64, Arc<Scene>)>,
}

/// What the controls show of the playback.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaybackState {
    /// The current time, seconds.
    pub time: f64,
    /// The time the clock wraps around at.
    pub duration: f64,
    /// Whether the clock runs.
    pub playing: bool,
    /// Seconds of scene time per second of real time.
    pub speed: f64,
    /// What the last update did.
    pub update: Option<UpdateStats>,
}

impl Playback {
    /// Playback of `animated`, whose trees are `moving`, from `time`.
    #[must_use]
    pub fn new(animated: Arc<AnimatedScene>, moving: Arc<MovingScene>, time: f64) -> Self {
        let duration = animated.duration();
        Self {
            reach: moving.reach(duration),
            frame: Arc::new(MovingFrame::new(moving, Placement::Exact)),
            animated,
            time,
            updated: None,
            playing: false,
            speed: 1.0,
            duration,
            posed: None,
        }
    }

    /// The current time, seconds.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Jumps to `time`, wrapped into the scene's duration.
    pub fn seek(&mut self, time: f64) {
        if time.is_finite() {
            self.time = time.rem_euclid(self.duration);
        }
    }

    /// Moves the clock on by `seconds` of real time, if it runs.
    pub fn tick(&mut self, seconds: f64) {
        if self.playing {
            self.seek(self.time + seconds * self.speed);
        }
    }

    /// Brings the frame to the current time; `true` if it changed.
    pub fn update(&mut self) -> Result<bool, BuildError> {
        if self.updated == Some(self.time) {
            return Ok(false);
        }
        Arc::make_mut(&mut self.frame).update(self.time)?;
        self.updated = Some(self.time);
        Ok(true)
    }

    /// The frame at the current time (once [`update`](Self::update)d).
    #[must_use]
    pub fn frame(&self) -> &Arc<MovingFrame> {
        &self.frame
    }

    /// The scene posed at the current time, made once per time.
    pub fn posed(&mut self) -> Result<Arc<Scene>, LoadError> {
        if let Some((time, scene)) = &self.posed
            && *time == self.time
        {
            return Ok(Arc::clone(scene));
        }
        let options = SceneOptions {
            tolerance: Some(self.frame.moving_scene().tolerance()),
            time: self.time,
        };
        let scene = Arc::new(self.animated.pose(self.time, &options)?);
        self.posed = Some((self.time, Arc::clone(&scene)));
        Ok(scene)
    }

    /// A box holding the scene at every time: what the camera's depth range is fitted to.
    #[must_use]
    pub fn reach(&self) -> &Aabb {
        &self.reach
    }

    /// What the controls show.
    #[must_use]
    pub fn state(&self) -> PlaybackState {
        PlaybackState {
            time: self.time,
            duration: self.duration,
            playing: self.playing,
            speed: self.speed,
            update: self.updated.map(|_| self.frame.stats()),
        }
    }
}
