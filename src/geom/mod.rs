//! Geometry in `f64`: planes, convex polygons, classification and splitting.
//!
//! This is the only module that makes "on the plane" decisions; it makes them all with one
//! explicit [`Tolerance`].

mod aabb;
mod clip;
mod gap;
mod outline;
mod packed;
mod plane;
mod polygon;
mod polygon_ref;
mod sphere;
mod tolerance;
mod triangulate;
mod viewpoint;

pub use aabb::{Aabb, CoarseBox};
pub use clip::{Cut, clip_convex, clip_convex_by};
pub use gap::balanced_gap;
pub use outline::{FaceOutlines, OutlineSegment};
pub use packed::PackedPolygons;
pub(crate) use packed::Packer;
pub use plane::{Plane, PointSide, side_of_distance};
pub use polygon::{
    Classification, FaceId, Facing, MaterialId, PointSides, Polygon, PolygonError, Split,
    polygon_area, sides_of,
};
pub(crate) use polygon::{
    RingPieces, RingSplit, dedup_ring, face_plane, remove_spikes, split_ring,
};
pub use polygon_ref::{PolygonRef, Vertices};
pub use sphere::{Sphere, SphereSide};
pub use tolerance::Tolerance;
pub use triangulate::ear_clip;
pub use viewpoint::Viewpoint;
