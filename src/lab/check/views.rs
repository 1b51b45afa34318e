//! A deterministic set of camera positions that exercise what can go wrong.

use glam::DVec3;

use crate::camera::{Camera, CameraSettings};
use crate::geom::Plane;
use crate::rng::SplitMix64;
use crate::scene::Scene;

/// What a check view is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ViewKind {
    /// Outside the scene, looking at its centre from around a sphere.
    Orbit,
    /// Inside the scene's bounding box, looking at another point in it.
    Inside,
    /// Exactly on a splitting plane (within tolerance).
    OnPlane,
    /// Close in front of a polygon.
    Close,
    /// Just off a polygon with the near plane far enough out to cut it and its
    /// neighbours.
    NearCrossing,
}

impl ViewKind {
    /// The kinds in the order the views cycle through them.
    pub const ALL: [ViewKind; 5] = [
        ViewKind::Orbit,
        ViewKind::Inside,
        ViewKind::OnPlane,
        ViewKind::Close,
        ViewKind::NearCrossing,
    ];

    /// A short name for tables.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ViewKind::Orbit => "orbit",
            ViewKind::Inside => "inside",
            ViewKind::OnPlane => "on-plane",
            ViewKind::Close => "close",
            ViewKind::NearCrossing => "near-crossing",
        }
    }
}

/// One check view: its kind and camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckView {
    /// Why this view was chosen.
    pub kind: ViewKind,
    /// The camera.
    pub camera: Camera,
}

/// `count` views of the scene, cycling through every [`ViewKind`]; the same arguments give
/// the same views. `planes` are the splitting planes to stand on (for
/// [`ViewKind::OnPlane`]); with none, those views stand on polygon planes instead.
#[must_use]
pub fn check_views(
    scene: &Scene,
    planes: &[Plane],
    count: usize,
    size: (u32, u32),
) -> Vec<CheckView> {
    let mut views = Vec::with_capacity(count);
    let mut attempt = 0u64;
    while views.len() < count && attempt < 20 * count as u64 + 20 {
        let kind = ViewKind::ALL[views.len() % ViewKind::ALL.len()];
        let mut rng = SplitMix64::for_stream(0x5EED_0F5E_E5C0, attempt);
        attempt += 1;
        let orbit_index = (
            views.len() / ViewKind::ALL.len(),
            count.div_ceil(ViewKind::ALL.len()),
        );
        if let Some(camera) = make_view(kind, scene, planes, size, orbit_index, &mut rng) {
            views.push(CheckView { kind, camera });
        }
    }
    views
}

fn make_view(
    kind: ViewKind,
    scene: &Scene,
    planes: &[Plane],
    size: (u32, u32),
    (index, of): (usize, usize),
    rng: &mut SplitMix64,
) -> Option<Camera> {
    let bounds = scene.bounds();
    let (center, radius) = (bounds.center(), 0.5 * bounds.diagonal());
    let in_box = |rng: &mut SplitMix64| {
        let t = DVec3::new(
            rng.range(0.1, 0.9),
            rng.range(0.1, 0.9),
            rng.range(0.1, 0.9),
        );
        bounds.min() + (bounds.max() - bounds.min()) * t
    };
    let polygon = |rng: &mut SplitMix64| &scene.polygons()[rng.below(scene.polygons().len())];
    let mut settings = CameraSettings {
        size: Some(size),
        ..CameraSettings::default()
    };
    let (eye, target) = match kind {
        ViewKind::Orbit => {
            let eye = center + spiral_direction(index, of.max(1)) * radius * rng.range(2.2, 3.5);
            (eye, center)
        }
        ViewKind::Inside => (in_box(rng), in_box(rng)),
        ViewKind::OnPlane => {
            let plane = match planes.len() {
                0 => *polygon(rng).plane(),
                n => planes[rng.below(n)],
            };
            let p = in_box(rng);
            let eye = p - plane.normal() * plane.signed_distance(p);
            (eye, in_box(rng))
        }
        ViewKind::Close => {
            let p = polygon(rng);
            let n = p.plane().normal() * if rng.unit() < 0.5 { 1.0 } else { -1.0 };
            let eye = p.centroid() + n * radius * rng.range(0.005, 0.05);
            let sideways = n.any_orthonormal_vector() * radius * rng.range(-0.3, 0.3);
            (eye, p.centroid() - n * radius * 0.5 + sideways)
        }
        ViewKind::NearCrossing => {
            let p = polygon(rng);
            let n = p.plane().normal() * if rng.unit() < 0.5 { 1.0 } else { -1.0 };
            let eye = p.centroid() + n * radius * 0.02;
            settings.near = Some(radius * rng.range(0.05, 0.2));
            let along = n.any_orthonormal_vector();
            (eye, eye + along * radius - n * radius * 0.3)
        }
    };
    settings.eye = Some(eye);
    settings.target = Some(target);
    settings.up = Some(up_for(target - eye));
    if kind == ViewKind::Orbit {
        // Outside: a depth range just covering the scene.
        return settings.resolve(bounds).ok();
    }
    let far = eye.distance(center) + radius * 1.01;
    settings.far = Some(far);
    settings.near.get_or_insert(radius * 1e-3);
    settings.resolve(bounds).ok()
}

/// The `index`-th of `count` directions spread evenly over the sphere (a Fibonacci spiral).
fn spiral_direction(index: usize, count: usize) -> DVec3 {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let y = 1.0 - 2.0 * (index as f64 + 0.5) / count as f64;
    let r = (1.0 - y * y).sqrt();
    let a = golden * index as f64 + 0.4;
    DVec3::new(r * a.cos(), y, r * a.sin())
}

/// `+y`, unless the view is nearly vertical: then `+z`.
fn up_for(forward: DVec3) -> DVec3 {
    let f = forward.normalize_or(DVec3::Z);
    if f.y.abs() > 0.99 { DVec3::Z } else { DVec3::Y }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{SceneOptions, load};

    #[test]
    fn views_are_deterministic_and_of_every_kind() {
        let scene = load("teapot", &SceneOptions::default()).unwrap();
        let a = check_views(&scene, &[], 20, (64, 48));
        let b = check_views(&scene, &[], 20, (64, 48));
        assert_eq!(a, b);
        assert_eq!(a.len(), 20);
        for kind in ViewKind::ALL {
            assert_eq!(a.iter().filter(|v| v.kind == kind).count(), 4);
        }
        let bounds = scene.bounds();
        for v in a.iter().filter(|v| v.kind == ViewKind::Inside) {
            assert!(bounds.contains(v.camera.eye()));
        }
    }
}
