//! Drawing: order sources, projection and clipping, shading, and the sinks pictures go to.
//!
//! Every picture takes one path, so that any method can draw into any sink and any two
//! pictures can be compared:
//!
//! 1. an [`OrderSource`] puts the polygons in painter's order for the camera (the BSP
//!    tree's walk; [`SceneOrder`] for sinks that test depth themselves);
//! 2. a [`FrameDrawer`] clips them at the near plane and a guard band, projects and shades
//!    them into a [`ProjectedFrame`];
//! 3. a [`FrameSink`] takes the frame: the painter's [`Canvas`], the [`ZBuffer`], the
//!    [`ABuffer`], or a vector picture ([`crate::vector`]).
//!
//! A [`Painter`] is that path with a canvas at its end.
//!
//! Drawn front to back ([`PaintOrder`]), an opaque frame onto a [`Canvas`] takes a second
//! shape of the same path: the order source walks nearest first
//! ([`OrderSource::front_to_back`]), asking the canvas through [`Occlusion`] whether each
//! group of polygons (a BSP subtree's bounding box) is already hidden, and the drawer
//! projects and fills what it is handed in batches, each pixel written once
//! ([`CullingStats`] says what was left out).
//!
//! Without anti-aliasing, both orders fill a polygon that lies inside its band of rows
//! from spans found by tiny-skia's own scan conversion, ported step for step (`scan.rs`),
//! rather than through a tiny-skia path and fill: the pixels are the same, and most of a
//! mesh's fragments cover a few pixels each, where building the path cost more than the
//! pixels.

mod abuffer;
mod canvas;
mod composite;
mod coverage;
mod edge_flags;
mod edges;
mod frame;
mod ids;
mod order;
mod painter;
mod project;
mod rasterise;
mod scan;
mod shade;
mod supersample;
mod vertex_cache;
mod zbuffer;

pub use abuffer::ABuffer;
pub use canvas::Canvas;
pub use edge_flags::EdgeFlags;
pub use edges::{EdgeStyle, classify_edges, with_outline_quads};
pub use frame::{
    CullingSink, CullingStats, FrameDrawer, FrameSink, FrameTimes, RasterSink, project_fragments,
};
pub use ids::IdImage;
pub use order::{FirstOf, GivenOrder, Occlusion, OrderSource, SceneOrder, SceneView};
pub use painter::Painter;
pub use project::{GUARD_BAND, ProjectedFrame, ProjectedPolygon, Projector, ScreenVertex};
pub use shade::{Shader, Shading, face_at, face_colour};
pub use supersample::{MAX_SAMPLES, MAX_SUPERSAMPLE, SupersampledZBuffer};
pub use zbuffer::{DepthPrecision, ZBuffer};

use crate::scene::{Opacity, Scene};

/// How a picture is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaintOptions {
    /// How fragments are coloured.
    pub shading: Shading,
    /// Anti-aliased edges. Ignored for [`Shading::FaceId`], whose colours must stay exact.
    pub anti_alias: bool,
    /// With anti-aliasing of opaque frames: 16-sample coverage masks per pixel (the
    /// default) instead of saturating exact-area coverage. A fragment takes only the
    /// samples no nearer one took, so a hidden surface cannot show where a nearer edge
    /// crosses the pixel; saturating coverage, a little faster, lets it take the pixel's
    /// free share there (a halo of the far side along an occluding edge).
    pub sample_masks: bool,
    /// Which way the painter walks: see [`PaintOrder`].
    pub order: PaintOrder,
    /// The background colour. Face-id images always use black.
    pub background: [u8; 3],
    /// Skip fragments whose front faces away from the eye. Off wherever a translucent
    /// face is seen: the back faces show through it.
    pub cull_back_faces: bool,
    /// Every material's opacity replaced by this one (`--opacity`).
    pub opacity: Option<Opacity>,
    /// Each face's own outline drawn after it, in this style (`--edges`): hidden lines
    /// removed by the painter's order. Painters only; never in face-id images.
    pub edges: Option<EdgeStyle>,
}

/// The painter's drawing order for an opaque frame.
///
/// Front to back, the tree is walked nearest first by a walk that skips every subtree and
/// fragment whose pixels are already finished, each pixel written once (see `frame.rs`).
/// The pictures are the back-to-front painter's, pixel for pixel: without anti-aliasing a
/// polygon covers exactly the pixels tiny-skia would fill for it, and with anti-aliasing
/// the canvas accumulates coverage front to back in either order. Translucent frames and
/// frames with edges are always drawn back to front.
///
/// Back to front is the default: where little is hidden (a single mesh) front to back is
/// slower, since a batch of neighbouring fragments often lies in one band of rows and
/// fewer bands fill at once than when the whole frame is filled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PaintOrder {
    /// Farthest first, every fragment filled: the reference the other order is tested
    /// against, and what the viewer's step-through shows. (With anti-aliasing the canvas
    /// takes the whole frame front to back, culling nothing.)
    #[default]
    BackToFront,
    /// Nearest first with occlusion culling, with or without anti-aliasing.
    FrontToBack,
}

impl PaintOptions {
    /// Whether an opaque frame with these options is drawn front to back with culling.
    #[must_use]
    pub fn culls(&self) -> bool {
        self.order == PaintOrder::FrontToBack
    }
}

impl Default for PaintOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl PaintOptions {
    /// Flat shading, anti-aliased by sample masks, on white, every face drawn.
    pub const DEFAULT: PaintOptions = PaintOptions {
        shading: Shading::Flat,
        anti_alias: true,
        sample_masks: true,
        order: PaintOrder::BackToFront,
        background: [255, 255, 255],
        cull_back_faces: false,
        opacity: None,
        edges: None,
    };

    /// As [`DEFAULT`](Self::DEFAULT) without anti-aliasing: the options frames are timed
    /// with when methods are compared.
    pub const HARD_EDGES: PaintOptions = PaintOptions {
        anti_alias: false,
        ..Self::DEFAULT
    };

    /// Options for a face-id image: id colours, no anti-aliasing, black background.
    #[must_use]
    pub fn face_ids() -> Self {
        Self {
            shading: Shading::FaceId,
            anti_alias: false,
            sample_masks: false,
            order: PaintOrder::BackToFront,
            background: [0, 0, 0],
            cull_back_faces: false,
            opacity: None,
            edges: None,
        }
    }

    /// Whether anything of `scene` drawn with these options lets light through.
    #[must_use]
    pub fn is_translucent(&self, scene: &Scene) -> bool {
        self.shading != Shading::FaceId
            && self.opacity.map_or(!scene.is_opaque(), |o| !o.is_opaque())
    }

    /// The options as actually applied: face-id images force anti-aliasing off, a black
    /// background and no edges.
    #[must_use]
    pub fn effective(self) -> Self {
        match self.shading {
            Shading::FaceId => Self {
                cull_back_faces: self.cull_back_faces,
                order: self.order,
                ..Self::face_ids()
            },
            Shading::Flat | Shading::Unlit => self,
        }
    }
}
