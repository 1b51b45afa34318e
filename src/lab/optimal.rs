//! How far each heuristic is from the best tree: on small scenes (the hard cases, and
//! patches of the teapot and the bunny), the fewest fragments of any auto-partition
//! ([`fewest_fragments`]) against each heuristic's tree.

use serde::Serialize;

use crate::bsp::optimal::{OptimalError, fewest_fragments};
use crate::bsp::{BspTree, BuildError, BuildOptions, Heuristic};
use crate::geom::Polygon;
use crate::rng::SplitMix64;
use crate::scene::{LoadError, Scene, SceneOptions};

/// Regions the search may visit per scene before it gives up.
pub const BUDGET: u64 = 20_000_000;

/// One heuristic on one small scene against the optimum.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GapRow {
    /// The scene (or patch) name.
    pub scene: String,
    /// Polygons in.
    pub polygons: usize,
    /// The heuristic.
    pub heuristic: Heuristic,
    /// Its tree's fragments.
    pub fragments: usize,
    /// The fewest fragments any auto-partition has.
    pub optimal: usize,
    /// `fragments / optimal - 1`, as a percentage.
    pub gap_percent: f64,
}

/// `n` triangles of a mesh around one (drawn from `seed`): those whose centroids lie
/// nearest its centroid, a connected-looking patch of the surface.
#[must_use]
pub fn patch(scene: &Scene, n: usize, seed: u64) -> Vec<Polygon> {
    let polygons = scene.polygons();
    if polygons.is_empty() {
        return Vec::new();
    }
    let centre = polygons[SplitMix64::new(seed).below(polygons.len())].centroid();
    let mut by_distance: Vec<&Polygon> = polygons.iter().collect();
    by_distance.sort_by(|a, b| {
        let (da, db) = (a.centroid().distance(centre), b.centroid().distance(centre));
        da.total_cmp(&db)
    });
    by_distance.into_iter().take(n).cloned().collect()
}

/// The small scenes of the gap table: the hard cases, and patches of 20 triangles of the
/// teapot and the bunny, by name and polygons.
pub fn small_scenes() -> Result<Vec<(String, Vec<Polygon>, Scene)>, LoadError> {
    let mut out = Vec::new();
    for name in [
        "seed",
        "cube",
        "crossing",
        "cyclic",
        "pierce:4",
        "cyclic:4",
        "coplanar:4",
    ] {
        let scene = crate::scene::load(name, &SceneOptions::default())?;
        out.push((name.to_owned(), scene.polygons().to_vec(), scene));
    }
    for mesh in ["teapot", "bunny"] {
        let scene = crate::scene::load(mesh, &SceneOptions::default())?;
        for seed in 1..=3 {
            let polygons = patch(&scene, 20, seed);
            out.push((format!("{mesh}-patch-{seed}"), polygons, scene.clone()));
        }
    }
    Ok(out)
}

/// Each heuristic's gap to the optimum on each small scene.
pub fn gap_rows(
    heuristics: &[Heuristic],
    mut progress: impl FnMut(&GapRow),
) -> Result<Vec<GapRow>, GapError> {
    let mut rows = Vec::new();
    for (name, polygons, scene) in small_scenes()? {
        // The optimum is over auto-partitions, so the heuristics are held to those too.
        let options = BuildOptions {
            separate: false,
            ..BuildOptions::for_scene(&scene)
        };
        let mut built = Vec::with_capacity(heuristics.len());
        for &heuristic in heuristics {
            let tree = BspTree::build(polygons.clone(), &options.with_heuristic(heuristic))?;
            built.push((heuristic, tree.fragments().len()));
        }
        // The best heuristic's tree bounds the search from the start.
        let known = built.iter().map(|&(_, fragments)| fragments).min();
        let optimal = fewest_fragments(&polygons, options.tolerance, known, BUDGET)?.fragments;
        for (heuristic, fragments) in built {
            let row = GapRow {
                scene: name.clone(),
                polygons: polygons.len(),
                heuristic,
                fragments,
                optimal,
                gap_percent: 100.0 * (fragments as f64 / optimal.max(1) as f64 - 1.0),
            };
            progress(&row);
            rows.push(row);
        }
    }
    Ok(rows)
}

/// Why the gap table could not be made.
#[derive(Debug, thiserror::Error)]
pub enum GapError {
    /// A scene did not load.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A tree could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A search did not finish within its budget.
    #[error(transparent)]
    Optimal(#[from] OptimalError),
}
