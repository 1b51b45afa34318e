//! The lab around the core: other drawing methods to compare with, the checks that say
//! whether a picture is right, and the measurements built on them.
//!
//! - [`baselines`]: drawing orders without a tree (depth sorts, Newell's method), as
//!   [`OrderSource`](crate::raster::OrderSource)s.
//! - [`method`]: every method (an order source and a sink) behind one [`Renderer`].
//! - [`check`]: the one evaluation path: a method over a set of views against a
//!   reference, pixel by pixel.
//! - [`report`], [`experiment`], [`stability`], and `chart` (cargo feature `charts`):
//!   split counts and balance, speed against accuracy, the hard cases where methods fail,
//!   and the pictures of them; [`table`] writes any of their rows as CSV.
//! - [`frames`]: frame time against depth complexity (both drawing orders) and against
//!   anti-aliasing error (each way of anti-aliasing).
//! - [`memory`]: the process's peak memory, reset before each build it measures.
//! - [`optimal`]: each heuristic's gap to the fewest fragments any auto-partition has, on
//!   small scenes.
//!
//! Nothing in the core (geometry, scenes, camera, tree, raster) imports from here.
//!
//! [`Renderer`]: method::Renderer

pub mod baselines;
#[cfg(feature = "charts")]
pub mod chart;
pub mod check;
pub mod experiment;
pub mod frames;
pub mod memory;
pub mod method;
pub mod optimal;
pub mod report;
pub mod stability;
pub mod table;
