//! The single tolerance that decides "on the plane".

use super::Aabb;

/// The distance within which a point counts as lying on a plane: `|n·p + d| <= eps`.
///
/// It is a length in scene units. Every geometric decision in the crate (classification,
/// splitting, planarity and degeneracy of input faces) goes through one value of this type,
/// so a build is reproducible from its [`Tolerance`] alone. The invariant (finite, positive)
/// lives in the type: construct it with [`Tolerance::new`] or [`Tolerance::for_bounds`].
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Tolerance(f64);

impl Tolerance {
    /// Default tolerance as a fraction of the scene's bounding-box diagonal.
    pub const DEFAULT_RELATIVE: f64 = 1e-6;

    /// How many units in the last place of the largest coordinate the tolerance covers at
    /// least. Far from the origin, `n·p + d` loses digits to cancellation: with coordinates
    /// near 1e9 the rounding error alone is about 1e-7, so a purely relative tolerance on a
    /// small scene there would call a shared vertex "off the plane".
    pub const COORDINATE_ULPS: f64 = 64.0;

    /// A tolerance of `eps` scene units; `None` unless `eps` is finite and positive.
    #[must_use]
    pub fn new(eps: f64) -> Option<Self> {
        (eps.is_finite() && eps > 0.0).then_some(Self(eps))
    }

    /// The default tolerance for a scene with these bounds:
    /// [`DEFAULT_RELATIVE`](Self::DEFAULT_RELATIVE) times the diagonal, but never below
    /// [`COORDINATE_ULPS`](Self::COORDINATE_ULPS) units in the last place of the largest
    /// coordinate. An empty or degenerate box gives `DEFAULT_RELATIVE` itself.
    #[must_use]
    pub fn for_bounds(bounds: &Aabb) -> Self {
        Self::relative_to(bounds, Self::DEFAULT_RELATIVE)
    }

    /// `fraction` of the diagonal of `bounds`, with the same floor as
    /// [`for_bounds`](Self::for_bounds); `None` unless `fraction` is finite and positive.
    #[must_use]
    pub fn try_relative(bounds: &Aabb, fraction: f64) -> Option<Self> {
        (fraction.is_finite() && fraction > 0.0).then(|| Self::relative_to(bounds, fraction))
    }

    fn relative_to(bounds: &Aabb, fraction: f64) -> Self {
        let relative = fraction * bounds.diagonal();
        let floor = Self::COORDINATE_ULPS * f64::EPSILON * bounds.max_abs_coordinate();
        Self::new(relative.max(floor)).unwrap_or(Self(fraction))
    }

    /// The tolerance in scene units.
    #[must_use]
    pub fn get(self) -> f64 {
        self.0
    }
}

impl std::fmt::Display for Tolerance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.3e}", self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn rejects_non_positive_and_non_finite() {
        assert!(Tolerance::new(0.0).is_none());
        assert!(Tolerance::new(-1.0).is_none());
        assert!(Tolerance::new(f64::NAN).is_none());
        assert!(Tolerance::new(f64::INFINITY).is_none());
        assert_eq!(Tolerance::new(0.5).map(Tolerance::get), Some(0.5));
    }

    #[test]
    fn default_is_proportional_to_the_diagonal() {
        let small = Aabb::from_points([DVec3::ZERO, DVec3::new(3.0, 4.0, 0.0)]).unwrap();
        let big = Aabb::from_points([DVec3::ZERO, DVec3::new(300.0, 400.0, 0.0)]).unwrap();
        let (a, b) = (Tolerance::for_bounds(&small), Tolerance::for_bounds(&big));
        assert!((a.get() - 5.0 * Tolerance::DEFAULT_RELATIVE).abs() < 1e-18);
        assert!((b.get() / a.get() - 100.0).abs() < 1e-9);
    }

    #[test]
    fn far_from_the_origin_the_floor_covers_rounding() {
        let offset = DVec3::splat(1e9);
        let bounds = Aabb::from_points([offset, offset + DVec3::ONE]).unwrap();
        let eps = Tolerance::for_bounds(&bounds).get();
        // One unit in the last place at 1e9 is about 1.2e-7; the floor is 64 of them.
        assert!(eps > 1e-6, "eps {eps}");
        assert!(eps < 1e-4, "eps {eps}");
    }
}
