//! What the examples share: a scene and a heuristic from the command line.

use bspaint::{Heuristic, Scene, SceneOptions};

/// The scene and heuristic the first two arguments name (or the defaults), and the
/// arguments after them.
pub fn scene_and_heuristic(
    default_scene: &str,
    default_heuristic: &str,
) -> Result<(Scene, Heuristic, std::env::Args), Box<dyn std::error::Error>> {
    let mut args = std::env::args();
    args.next();
    let name = args.next().unwrap_or_else(|| default_scene.to_owned());
    let heuristic: Heuristic = args
        .next()
        .unwrap_or_else(|| default_heuristic.to_owned())
        .parse()?;
    let scene = bspaint::scene::load(&name, &SceneOptions::default())?;
    Ok((scene, heuristic, args))
}
