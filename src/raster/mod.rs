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
mod shade;
mod supersample;
mod zbuffer;

pub use abuffer::ABuffer;
pub use canvas::Canvas;
pub use edge_flags::EdgeFlags;
pub use edges::{EdgeStyle, classify_edges, with_outline_quads};
pub use frame::{CullingStats, FrameDrawer, FrameSink, FrameTimes, RasterSink, project_fragments};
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
    /// With anti-aliasing of opaque frames: 16-sample coverage masks per pixel instead of
    /// saturating exact-area coverage. A fragment takes only the samples no nearer one
    /// took, so a hidden surface cannot show where a nearer edge crosses the pixel.
    pub sample_masks: bool,
    /// Opaque frames drawn nearest first by a walk that skips what is already hidden,
    /// each pixel written once (`--order front-to-back`; see `frame.rs`). Without
    /// anti-aliasing, pixels are sampled at their centres with the top-left rule, as the
    /// z-buffer samples them; with it, the canvas's front-to-back accumulation is the same
    /// as without culling. Translucent frames and frames with edges are drawn back to
    /// front regardless.
    pub front_to_back: bool,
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

impl Default for PaintOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl PaintOptions {
    /// Flat shading, anti-aliased, on white, every face drawn.
    pub const DEFAULT: PaintOptions = PaintOptions {
        shading: Shading::Flat,
        anti_alias: true,
        sample_masks: false,
        front_to_back: false,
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
            front_to_back: false,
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
                front_to_back: self.front_to_back,
                ..Self::face_ids()
            },
            Shading::Flat | Shading::Unlit => self,
        }
    }
}
