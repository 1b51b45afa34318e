//! One scene through every stage with every invariant checked: the fuzz target's oracle,
//! shared with the regression tests that replay what the fuzzer found.

use super::evaluate::{Timing, evaluate};
use super::reference::{Reference, Truth};
use crate::bsp::{BspTree, BuildOptions, ValidationError};
use crate::camera::CameraSettings;
use crate::lab::method::Renderer;
use crate::raster::PaintOptions;
use crate::scene::Scene;

/// What [`audit`] found wrong. Each variant is a bug in bspaint, not in the input.
#[derive(Debug, thiserror::Error)]
pub enum AuditFailure {
    /// The built tree broke a structural or geometric invariant.
    #[error("tree is not well formed: {0}")]
    Malformed(ValidationError),
    /// The fragments of some face do not cover its area exactly.
    #[error("coverage: {0}")]
    Coverage(ValidationError),
    /// The painter's picture has the wrong size.
    #[error("picture is {got:?}, asked for {want:?}")]
    PictureSize {
        /// The size painted.
        got: (u32, u32),
        /// The size asked for.
        want: (u32, u32),
    },
    /// Interior pixels where the painter shows another face than the reference.
    #[error("{0} interior pixels differ from the reference")]
    Mismatch(usize),
}

/// How an audit ran: `None` fields are stages it could not reach for reasons that are
/// not bugs (a tree over the fragment limit, a scene with no usable camera).
#[derive(Clone, Copy, Debug, Default)]
pub struct Audited {
    /// Fragments in the tree, if it was built within the limit.
    pub fragments: Option<usize>,
    /// Interior pixels compared, if a picture was drawn.
    pub interior_pixels: Option<usize>,
}

/// Builds a tree for `scene` (at most `max_fragments`), validates it and its coverage,
/// paints it from the default camera at `size` and compares every interior pixel with the
/// reference: the 64-bit z-buffer, with the BSP's documented coplanar order deciding
/// between coplanar polygons, which no depth test can.
///
/// # Errors
/// The first invariant found broken.
pub fn audit(
    scene: &Scene,
    max_fragments: usize,
    size: (u32, u32),
) -> Result<Audited, AuditFailure> {
    let options = BuildOptions {
        max_fragments,
        ..BuildOptions::for_scene(scene)
    };
    let Ok(tree) = BspTree::build_scene(scene, &options) else {
        return Ok(Audited::default());
    };
    tree.validate().map_err(AuditFailure::Malformed)?;
    tree.validate_coverage(scene.polygons())
        .map_err(AuditFailure::Coverage)?;
    let mut audited = Audited {
        fragments: Some(tree.fragments().len()),
        interior_pixels: None,
    };
    let settings = CameraSettings {
        size: Some(size),
        ..CameraSettings::default()
    };
    let Ok(camera) = settings.resolve(scene.bounds()) else {
        return Ok(audited);
    };
    let mut renderer = Renderer::bsp(tree);
    let picture = renderer.draw(scene, &camera, &PaintOptions::default());
    let got = (picture.width(), picture.height());
    if got != size {
        return Err(AuditFailure::PictureSize { got, want: size });
    }
    let truth = Truth::new(Reference::CoplanarRule, scene, [camera]);
    let evaluation = evaluate(&mut renderer, scene, &truth, Timing::NONE, |_| {});
    let Some(comparison) = evaluation.views.first().map(|v| &v.comparison) else {
        return Ok(audited);
    };
    if comparison.interior_differing > 0 {
        return Err(AuditFailure::Mismatch(comparison.interior_differing));
    }
    audited.interior_pixels = Some(comparison.interior);
    Ok(audited)
}
