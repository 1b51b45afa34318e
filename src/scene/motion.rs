//! Rigid motions over time: where a moving object is at each moment.
//!
//! A motion gives, for a time `t` (in seconds), a rotation about the object's own origin
//! followed by a translation: `p' = R(t) p + T(t)`. Keyframes interpolate translations
//! linearly and rotations spherically (slerp) and hold the first and last pose outside
//! their range; the built-in motions are periodic.

use glam::{DQuat, DVec3};

/// A rotation followed by a translation: a pose of a rigid object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidPose {
    /// The rotation, about the object's own origin.
    pub rotation: DQuat,
    /// Where the object's origin goes.
    pub translation: DVec3,
}

impl RigidPose {
    /// No motion at all.
    pub const IDENTITY: Self = Self {
        rotation: DQuat::IDENTITY,
        translation: DVec3::ZERO,
    };

    /// A point of the object, posed.
    #[must_use]
    pub fn apply(&self, point: DVec3) -> DVec3 {
        self.rotation * point + self.translation
    }

    /// This pose after `first`: `p -> self(first(p))`.
    #[must_use]
    pub fn after(&self, first: &RigidPose) -> RigidPose {
        RigidPose {
            rotation: (self.rotation * first.rotation).normalize(),
            translation: self.apply(first.translation),
        }
    }
}

/// One pose at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Keyframe {
    /// When, in seconds.
    pub time: f64,
    /// The pose then.
    pub pose: RigidPose,
}

/// How an object moves.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// Poses at given times (in increasing order), interpolated between them.
    Keyframes(Vec<Keyframe>),
    /// Round a circle of `radius` about `centre` in the plane normal to `axis` (the
    /// right-hand rule), once every `period` seconds, turning to keep facing the way it
    /// goes; at time 0 it is `phase` turns along.
    Orbit {
        /// The circle's centre.
        centre: DVec3,
        /// The axis the circle turns about (need not be unit length).
        axis: DVec3,
        /// The circle's radius.
        radius: f64,
        /// Seconds per turn.
        period: f64,
        /// Turns along at time 0.
        phase: f64,
    },
    /// Turning in place, once every `period` seconds, about `axis` through the object's
    /// own origin, which sits at `centre`.
    Spin {
        /// Where the object's origin sits.
        centre: DVec3,
        /// The axis (need not be unit length).
        axis: DVec3,
        /// Seconds per turn.
        period: f64,
        /// Turns along at time 0.
        phase: f64,
    },
}

impl Motion {
    /// The pose at time `t`.
    #[must_use]
    pub fn at(&self, t: f64) -> RigidPose {
        match self {
            Motion::Keyframes(frames) => interpolate(frames, t),
            Motion::Orbit {
                centre,
                axis,
                radius,
                period,
                phase,
            } => {
                let axis = axis.normalize_or(DVec3::Y);
                let turn = DQuat::from_axis_angle(axis, angle(t, *period, *phase));
                // A start on the circle: any direction square to the axis.
                let start = axis.any_orthonormal_vector() * *radius;
                RigidPose {
                    rotation: turn,
                    translation: *centre + turn * start,
                }
            }
            Motion::Spin {
                centre,
                axis,
                period,
                phase,
            } => {
                let turn =
                    DQuat::from_axis_angle(axis.normalize_or(DVec3::Y), angle(t, *period, *phase));
                RigidPose {
                    rotation: turn,
                    translation: *centre,
                }
            }
        }
    }

    /// How long the motion takes to show all it does: a turn's period, or the last
    /// keyframe's time (zero for a single keyframe).
    #[must_use]
    pub fn span(&self) -> f64 {
        match self {
            Motion::Keyframes(frames) => frames.last().map_or(0.0, |k| k.time.max(0.0)),
            Motion::Orbit { period, .. } | Motion::Spin { period, .. } => *period,
        }
    }

    /// Whether every number in the motion is finite, the periods positive and the
    /// keyframes in increasing time: what the description loader checks.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        match self {
            Motion::Keyframes(frames) => {
                !frames.is_empty()
                    && frames.iter().all(|k| {
                        k.time.is_finite()
                            && k.pose.translation.is_finite()
                            && k.pose.rotation.is_finite()
                    })
                    && frames.windows(2).all(|w| w[0].time < w[1].time)
            }
            Motion::Orbit {
                centre,
                axis,
                radius,
                period,
                phase,
            } => radius.is_finite() && turning_is_valid(*centre, *axis, *period, *phase),
            Motion::Spin {
                centre,
                axis,
                period,
                phase,
            } => turning_is_valid(*centre, *axis, *period, *phase),
        }
    }
}

/// Whether a turning motion's numbers are finite and its period positive.
fn turning_is_valid(centre: DVec3, axis: DVec3, period: f64, phase: f64) -> bool {
    centre.is_finite()
        && axis.is_finite()
        && period.is_finite()
        && period > 0.0
        && phase.is_finite()
}

/// The angle, in radians, after `t` seconds of one turn per `period`, `phase` turns in.
fn angle(t: f64, period: f64, phase: f64) -> f64 {
    std::f64::consts::TAU * ((t / period + phase) % 1.0)
}

/// The pose at `t` between the keyframes around it; the first or last outside them.
fn interpolate(frames: &[Keyframe], t: f64) -> RigidPose {
    let (Some(first), Some(last)) = (frames.first(), frames.last()) else {
        return RigidPose::IDENTITY;
    };
    if t <= first.time {
        return first.pose;
    }
    if t >= last.time {
        return last.pose;
    }
    let next = frames.partition_point(|k| k.time <= t);
    let (a, b) = (&frames[next - 1], &frames[next]);
    let s = (t - a.time) / (b.time - a.time);
    RigidPose {
        rotation: a.pose.rotation.slerp(b.pose.rotation, s).normalize(),
        translation: a.pose.translation.lerp(b.pose.translation, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-9
    }

    #[test]
    fn keyframes_interpolate_and_hold_their_ends() {
        let turn = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2);
        let motion = Motion::Keyframes(vec![
            Keyframe {
                time: 1.0,
                pose: RigidPose::IDENTITY,
            },
            Keyframe {
                time: 3.0,
                pose: RigidPose {
                    rotation: turn,
                    translation: DVec3::new(4.0, 0.0, 0.0),
                },
            },
        ]);
        assert_eq!(motion.at(0.0), RigidPose::IDENTITY);
        let middle = motion.at(2.0);
        assert!(close(middle.translation, DVec3::new(2.0, 0.0, 0.0)));
        // Half of a quarter turn about y takes +x to 45 degrees.
        let x = middle.rotation * DVec3::X;
        assert!(
            close(x, DVec3::new(0.5f64.sqrt(), 0.0, -(0.5f64.sqrt()))),
            "{x}"
        );
        assert!(close(motion.at(9.0).translation, DVec3::new(4.0, 0.0, 0.0)));
    }

    #[test]
    fn an_orbit_stays_on_its_circle_and_comes_round_each_period() {
        let centre = DVec3::new(1.0, 2.0, 3.0);
        let motion = Motion::Orbit {
            centre,
            axis: DVec3::Y,
            radius: 5.0,
            period: 4.0,
            phase: 0.25,
        };
        for i in 0..16 {
            let t = f64::from(i) * 0.37;
            let p = motion.at(t).apply(DVec3::ZERO);
            assert!(((p - centre).length() - 5.0).abs() < 1e-9, "{t}");
            assert!((p.y - centre.y).abs() < 1e-9, "{t}");
            assert!(close(p, motion.at(t + 4.0).apply(DVec3::ZERO)), "{t}");
        }
        assert!(!close(
            motion.at(0.0).apply(DVec3::ZERO),
            motion.at(2.0).apply(DVec3::ZERO)
        ));
    }

    #[test]
    fn a_spin_keeps_its_axis_fixed() {
        let centre = DVec3::new(0.0, 0.0, 2.0);
        let motion = Motion::Spin {
            centre,
            axis: DVec3::Z,
            period: 2.0,
            phase: 0.0,
        };
        let on_axis = DVec3::Z * 3.0;
        assert!(close(motion.at(0.7).apply(on_axis), centre + on_axis));
        // Half a turn later, +x of the object points along -x.
        assert!(close(motion.at(1.0).apply(DVec3::X), centre - DVec3::X));
    }
}
