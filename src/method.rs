//! Every hidden-surface method behind one interface, so any two can be timed and compared.

use std::fmt;
use std::str::FromStr;
use std::time::Instant;

use tiny_skia::Pixmap;

use crate::bsp::{BspTree, BuildError, BuildOptions, Heuristic};
use crate::camera::Camera;
use crate::depth_sort::{SortKey, depth_sorted, newell_order};
use crate::raster::{
    DepthPrecision, FrameTimes, IdImage, PaintOptions, Painter, ReferenceRenderer, Shading,
};
use crate::scene::Scene;

/// A hidden-surface method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// The painter's algorithm over a BSP tree built with the heuristic.
    Bsp(Heuristic),
    /// The painter's algorithm over a depth sort of whole polygons.
    DepthSort(SortKey),
    /// Newell, Newell and Sancha's depth sort with overlap tests, without splitting.
    Newell,
    /// The z-buffer reference.
    ZBuffer(DepthPrecision),
}

impl Method {
    /// The methods a comparison chart shows: the BSP painter per heuristic, the depth
    /// sorts and the z-buffer at both depth precisions.
    #[must_use]
    pub fn catalogue() -> Vec<Method> {
        let mut methods: Vec<Method> = Heuristic::catalogue()
            .into_iter()
            .map(Method::Bsp)
            .collect();
        methods.extend([
            Method::DepthSort(SortKey::Centroid),
            Method::DepthSort(SortKey::FarthestVertex),
            Method::Newell,
            Method::ZBuffer(DepthPrecision::F32),
            Method::ZBuffer(DepthPrecision::F64),
        ]);
        methods
    }

    /// Whether the method is one of the painters (it draws polygons in an order).
    #[must_use]
    pub fn is_painter(&self) -> bool {
        !matches!(self, Method::ZBuffer(_))
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Method::Bsp(h) => write!(f, "bsp/{h}"),
            Method::DepthSort(SortKey::Centroid) => write!(f, "centroid-sort"),
            Method::DepthSort(SortKey::FarthestVertex) => write!(f, "farthest-sort"),
            Method::Newell => write!(f, "newell"),
            Method::ZBuffer(DepthPrecision::F32) => write!(f, "zbuffer/f32"),
            Method::ZBuffer(DepthPrecision::F64) => write!(f, "zbuffer/f64"),
        }
    }
}

/// A method name that [`Method::from_str`] does not know.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown method {0:?}: expected bsp, bsp/HEURISTIC, centroid-sort, farthest-sort, newell, zbuffer, zbuffer/f32 or zbuffer/f64"
)]
pub struct ParseMethodError(String);

impl FromStr for Method {
    type Err = ParseMethodError;

    /// Parses the names [`Display`](fmt::Display) writes; `bsp` alone is
    /// `bsp/fewest-splits` and `zbuffer` alone `zbuffer/f32`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || ParseMethodError(s.to_owned());
        match s.split_once('/') {
            None => match s {
                "bsp" => Ok(Method::Bsp(Heuristic::default())),
                "centroid-sort" => Ok(Method::DepthSort(SortKey::Centroid)),
                "farthest-sort" => Ok(Method::DepthSort(SortKey::FarthestVertex)),
                "newell" => Ok(Method::Newell),
                "zbuffer" => Ok(Method::ZBuffer(DepthPrecision::F32)),
                _ => Err(bad()),
            },
            Some(("bsp", h)) => h.parse().map(Method::Bsp).map_err(|_| bad()),
            Some(("zbuffer", "f32")) => Ok(Method::ZBuffer(DepthPrecision::F32)),
            Some(("zbuffer", "f64")) => Ok(Method::ZBuffer(DepthPrecision::F64)),
            _ => Err(bad()),
        }
    }
}

/// A method ready to draw a scene: the tree built (for the BSP painter) and buffers
/// kept from frame to frame.
#[derive(Debug)]
pub struct Renderer {
    method: Method,
    tree: Option<BspTree>,
    painter: Painter,
    reference: ReferenceRenderer,
    times: FrameTimes,
}

impl Renderer {
    /// Prepares `method` for `scene`; `options` are used (with the method's heuristic) if
    /// it needs a tree.
    pub fn new(method: Method, scene: &Scene, options: &BuildOptions) -> Result<Self, BuildError> {
        match method {
            Method::Bsp(heuristic) => {
                let tree = BspTree::build_scene(scene, &options.with_heuristic(heuristic))?;
                Ok(Self::bsp(tree))
            }
            _ => Ok(Self::make(method, None)),
        }
    }

    /// The BSP painter around an already built tree.
    #[must_use]
    pub fn bsp(tree: BspTree) -> Self {
        Self::make(Method::Bsp(tree.heuristic()), Some(tree))
    }

    fn make(method: Method, tree: Option<BspTree>) -> Self {
        let precision = match method {
            Method::ZBuffer(p) => p,
            _ => DepthPrecision::F32,
        };
        Self {
            method,
            tree,
            painter: Painter::new(),
            reference: ReferenceRenderer::new(precision),
            times: FrameTimes::default(),
        }
    }

    /// The method.
    #[must_use]
    pub fn method(&self) -> Method {
        self.method
    }

    /// The tree, for the BSP painter.
    #[must_use]
    pub fn tree(&self) -> Option<&BspTree> {
        self.tree.as_ref()
    }

    /// Draws one frame. The z-buffer has no anti-aliasing and ignores back-face culling.
    pub fn draw(&mut self, scene: &Scene, camera: &Camera, options: &PaintOptions) -> Pixmap {
        match self.method {
            Method::ZBuffer(_) => {
                let options = options.effective();
                let zbuffer = self.reference.render(scene, camera, options.shading);
                let pixmap = match options.shading {
                    Shading::Flat => zbuffer.colour_pixmap(options.background),
                    Shading::FaceId => zbuffer.ids().to_pixmap(),
                };
                self.times = self.reference.times();
                pixmap
            }
            _ => {
                let pixmap = self.paint(scene, camera, options).clone();
                self.times = self.painter.times();
                pixmap
            }
        }
    }

    /// Draws one frame and returns only the time it took, by stage, without copying the
    /// picture out (for timing runs).
    pub fn time_frame(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        options: &PaintOptions,
    ) -> FrameTimes {
        match self.method {
            Method::ZBuffer(_) => {
                self.reference
                    .render(scene, camera, options.effective().shading);
                self.times = self.reference.times();
            }
            _ => {
                self.paint(scene, camera, options);
                self.times = self.painter.times();
            }
        }
        self.times
    }

    /// The face-id image of one frame.
    pub fn ids(&mut self, scene: &Scene, camera: &Camera) -> IdImage {
        match self.method {
            Method::ZBuffer(_) => self
                .reference
                .render(scene, camera, Shading::FaceId)
                .ids()
                .clone(),
            _ => IdImage::from_pixmap(self.paint(scene, camera, &PaintOptions::face_ids())),
        }
    }

    /// How long the stages of the last frame took.
    #[must_use]
    pub fn times(&self) -> FrameTimes {
        self.times
    }

    fn paint(&mut self, scene: &Scene, camera: &Camera, options: &PaintOptions) -> &Pixmap {
        let start = Instant::now();
        if let Some(tree) = &self.tree {
            return self.painter.paint_bsp(tree, scene, camera, options);
        }
        let order = match self.method {
            Method::DepthSort(key) => depth_sorted(scene.polygons(), camera.eye(), key),
            Method::Newell => newell_order(scene.polygons(), camera, scene.tolerance()),
            // The z-buffer does not paint; a BSP renderer always has its tree.
            Method::ZBuffer(_) | Method::Bsp(_) => scene.polygons().iter().collect(),
        };
        self.painter
            .paint_ordered(order, start, scene, camera, options)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in Method::catalogue() {
            assert_eq!(m.to_string().parse::<Method>(), Ok(m));
        }
        assert_eq!("bsp".parse(), Ok(Method::Bsp(Heuristic::FewestSplits)));
        assert!("bsp/nope".parse::<Method>().is_err());
        assert!("zbuffer/f16".parse::<Method>().is_err());
    }
}
