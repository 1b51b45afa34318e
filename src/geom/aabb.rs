//! Axis-aligned bounding boxes.

use glam::DVec3;

/// An axis-aligned box with `min <= max` on every axis and finite corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    min: DVec3,
    max: DVec3,
}

impl Aabb {
    /// The smallest box holding every point; `None` for no points or a non-finite point.
    #[must_use]
    pub fn from_points(points: impl IntoIterator<Item = DVec3>) -> Option<Self> {
        let mut points = points.into_iter();
        let first = points.next()?;
        let mut bounds = Self {
            min: first,
            max: first,
        };
        for p in points {
            bounds.min = bounds.min.min(p);
            bounds.max = bounds.max.max(p);
        }
        (bounds.min.is_finite() && bounds.max.is_finite()).then_some(bounds)
    }

    /// The corner with the smallest coordinates.
    #[must_use]
    pub fn min(&self) -> DVec3 {
        self.min
    }

    /// The corner with the largest coordinates.
    #[must_use]
    pub fn max(&self) -> DVec3 {
        self.max
    }

    /// The centre of the box.
    #[must_use]
    pub fn center(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }

    /// The length of the box's diagonal.
    #[must_use]
    pub fn diagonal(&self) -> f64 {
        (self.max - self.min).length()
    }

    /// The largest absolute value of any coordinate of the box.
    #[must_use]
    pub fn max_abs_coordinate(&self) -> f64 {
        self.min.abs().max(self.max.abs()).max_element()
    }

    /// Whether `p` lies inside the box or on its boundary.
    #[must_use]
    pub fn contains(&self, p: DVec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// The smallest box holding both (either may be absent).
    #[must_use]
    pub fn union(a: Option<Self>, b: Option<Self>) -> Option<Self> {
        match (a, b) {
            (Some(a), Some(b)) => Some(Self {
                min: a.min.min(b.min),
                max: a.max.max(b.max),
            }),
            (a, None) => a,
            (None, b) => b,
        }
    }

    /// A box holding every finite point: a bound that rules nothing out.
    #[must_use]
    pub fn everywhere() -> Self {
        Self {
            min: DVec3::splat(f64::MIN),
            max: DVec3::splat(f64::MAX),
        }
    }

    /// The box's eight corners.
    #[must_use]
    pub fn corners(&self) -> [DVec3; 8] {
        std::array::from_fn(|i| {
            DVec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            )
        })
    }
}

/// An axis-aligned box in single precision, rounded outward from an [`Aabb`]: it holds
/// everything the box it was made from holds, in half the bytes. For data read far more
/// often than written, where a box a little too large only costs a conservative answer (a
/// front-to-back walk's subtree boxes, read scattered over a large tree).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoarseBox {
    min: [f32; 3],
    max: [f32; 3],
}

impl CoarseBox {
    /// The smallest single-precision box holding `bounds`; infinite on a side beyond
    /// `f32`'s range.
    #[must_use]
    pub fn around(bounds: &Aabb) -> Self {
        Self {
            min: bounds.min.to_array().map(round_down),
            max: bounds.max.to_array().map(round_up),
        }
    }

    /// The box in double precision; `None` if a side is infinite (beyond `f32`'s range).
    #[must_use]
    pub fn to_aabb(&self) -> Option<Aabb> {
        let (min, max) = (
            DVec3::from_array(self.min.map(f64::from)),
            DVec3::from_array(self.max.map(f64::from)),
        );
        (min.is_finite() && max.is_finite()).then_some(Aabb { min, max })
    }
}

/// The greatest `f32` at most `v` (an `f64` to `f32` conversion rounds to nearest).
fn round_down(v: f64) -> f32 {
    let near = v as f32;
    if f64::from(near) > v {
        near.next_down()
    } else {
        near
    }
}

/// The least `f32` at least `v`.
fn round_up(v: f64) -> f32 {
    let near = v as f32;
    if f64::from(near) < v {
        near.next_up()
    } else {
        near
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_coarse_box_holds_the_box_it_was_made_from_and_no_more_than_it_must() {
        // Coordinates no `f32` holds exactly, on both sides of zero, large and small, and
        // one it does hold (0.5).
        let bounds = Aabb::from_points([
            DVec3::new(0.1, -1e-7, 1_234.567_890_1),
            DVec3::new(-3.3, 0.5, 1e9 + 1.0),
        ])
        .expect("a box");
        let coarse = CoarseBox::around(&bounds).to_aabb().expect("finite");
        for corner in bounds.corners() {
            assert!(coarse.contains(corner), "{corner:?}");
        }
        // Each side the nearest single-precision value outward: one step in would cut
        // into the box.
        for axis in 0..3 {
            let (low, high) = (coarse.min()[axis] as f32, coarse.max()[axis] as f32);
            assert!(f64::from(low.next_up()) > bounds.min()[axis], "axis {axis}");
            assert!(
                f64::from(high.next_down()) < bounds.max()[axis],
                "axis {axis}"
            );
        }
        assert_eq!(coarse.max().y, 0.5, "held exactly, kept");
        let far = Aabb::from_points([DVec3::ZERO, DVec3::splat(1e300)]).expect("a box");
        assert_eq!(CoarseBox::around(&far).to_aabb(), None, "beyond f32");
    }
}
