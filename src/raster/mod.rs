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
//! projects and fills what it is handed as it comes, each pixel written once
//! ([`CullingStats`] says what was left out). The canvas is split into bands of rows,
//! and each band has a walk of its own, in parallel ([`CullingSink`]).
//!
//! Without anti-aliasing, both orders fill a polygon that lies inside its band of rows
//! from spans found by tiny-skia's own scan conversion, ported step for step (`scan.rs`),
//! rather than through a tiny-skia path and fill: the pixels are the same, and most of a
//! mesh's fragments cover a few pixels each, where building the path cost more than the
//! pixels.
//!
//! With anti-aliasing, an opaque frame is drawn by one of the [`AaMethod`]s: per-pixel
//! sample masks of 4, 16 (the default) or 64 samples (`masks.rs`, with the sample
//! patterns in `samples.rs`) or saturating coverage, both front to back, or tiny-skia's
//! own fill back to front. `compare --supersample` and `bspaint chart` measure each one's
//! error against a supersampled z-buffer.

mod abuffer;
mod backdrop;
mod balance;
mod canvas;
mod colour_sum;
mod composite;
mod coverage;
mod edge_flags;
mod edges;
mod finished;
mod frame;
mod ids;
mod masks;
mod order;
mod painter;
mod project;
mod rasterise;
mod sample_rows;
mod samples;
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
pub use order::{
    BOX_TEST_FROM, FirstOf, GivenOrder, OWN_BOX_TEST_FROM, Occlusion, OrderSource, SceneOrder,
    SceneView,
};
pub use painter::Painter;
pub use project::{GUARD_BAND, ProjectedFrame, ProjectedPolygon, Projector, ScreenVertex};
pub use samples::SampleCount;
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
    /// How an opaque frame is anti-aliased, with `anti_alias` on (see [`AaMethod`]).
    /// Translucent frames always composite 16-sample masks.
    pub aa_method: AaMethod,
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

/// How the painter anti-aliases an opaque frame.
///
/// The methods differ at two kinds of edge pixel. Where two fragments of one surface
/// share an edge, each covers part of the pixel and together they cover all of it: masks
/// and saturating coverage add the parts up exactly, while tiny-skia's fill blends each
/// part over what is drawn, and what lies behind leaks through ("conflation", a seam).
/// Where a nearer edge crosses a pixel and a farther surface lies under the same part,
/// only masks know which part is taken: saturating coverage gives the farther surface the
/// free share (a halo of the far side along occluding edges).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AaMethod {
    /// Per-pixel sample masks, front to back (the default, at 16 samples): a fragment
    /// takes only the samples no nearer fragment took (see `masks.rs`).
    Masks(SampleCount),
    /// Saturating exact-area coverage, front to back: OpenGL's classic polygon
    /// anti-aliasing: exact along long straight edges, with halos at occluding edges.
    Saturate,
    /// tiny-skia's own anti-aliased fill, back to front, every fragment blended over what
    /// is drawn by its coverage: the painter's algorithm with a vector library's
    /// anti-aliasing, seams and all; the baseline the other methods are measured against.
    /// Never culls: it cannot be drawn front to back.
    TinySkia,
}

impl Default for AaMethod {
    fn default() -> Self {
        Self::Masks(SampleCount::default())
    }
}

impl AaMethod {
    /// Every method, masks at each sample count, in the order charts list them.
    pub const ALL: [AaMethod; 5] = [
        Self::TinySkia,
        Self::Saturate,
        Self::Masks(SampleCount::Four),
        Self::Masks(SampleCount::Sixteen),
        Self::Masks(SampleCount::SixtyFour),
    ];

    /// A short name: `tiny-skia`, `saturate`, `masks:4`, `masks:16`, `masks:64`.
    #[must_use]
    pub fn name(self) -> String {
        match self {
            Self::Masks(count) => format!("masks:{}", count.samples()),
            Self::Saturate => "saturate".to_owned(),
            Self::TinySkia => "tiny-skia".to_owned(),
        }
    }

    /// Whether the canvas takes the frame front to back with this method (every method
    /// but tiny-skia's).
    #[must_use]
    pub fn is_front_to_back(self) -> bool {
        self != Self::TinySkia
    }
}

/// The painter's drawing order for an opaque frame.
///
/// Front to back, the tree is walked nearest first by a walk that skips every subtree and
/// fragment whose pixels are already finished, each pixel written once (see `frame.rs`).
/// The pictures are the back-to-front painter's, pixel for pixel: without anti-aliasing a
/// polygon covers exactly the pixels tiny-skia would fill for it, and with anti-aliasing
/// the canvas accumulates coverage front to back in either order. Translucent frames,
/// frames with edges and frames anti-aliased by [`AaMethod::TinySkia`] are always drawn
/// back to front.
///
/// Front to back is the default: it is much faster where much is hidden, and on a single
/// mesh no slower, since each band of rows walks the tree on its own and the bands run in
/// parallel (see [`CullingSink`]). Only an order source that walks nearest first itself
/// ([`OrderSource::walks_nearest_first`], the BSP tree) culls; the others' frames are
/// filled whole, nearest first, each pixel written once.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PaintOrder {
    /// Farthest first, every fragment filled: the reference the other order is tested
    /// against, and what the viewer's step-through shows. (With anti-aliasing by masks or
    /// saturating coverage the canvas takes the whole frame front to back, culling
    /// nothing.)
    BackToFront,
    /// Nearest first with occlusion culling, with or without anti-aliasing.
    #[default]
    FrontToBack,
}

impl PaintOptions {
    /// Whether an opaque frame with these options is drawn front to back with culling:
    /// in that order, unless anti-aliased by tiny-skia's fill.
    #[must_use]
    pub fn culls(&self) -> bool {
        self.order == PaintOrder::FrontToBack
            && (!self.anti_alias || self.aa_method.is_front_to_back())
    }
}

impl Default for PaintOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl PaintOptions {
    /// Flat shading, anti-aliased by 16-sample masks, on white, every face drawn.
    pub const DEFAULT: PaintOptions = PaintOptions {
        shading: Shading::Flat,
        anti_alias: true,
        aa_method: AaMethod::Masks(SampleCount::Sixteen),
        order: PaintOrder::FrontToBack,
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
            aa_method: AaMethod::Masks(SampleCount::Sixteen),
            order: PaintOrder::FrontToBack,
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
