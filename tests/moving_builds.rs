//! The static tree of a moving scene is built once, never while objects move. Alone in
//! its test binary, so no other test's builds are counted.

use std::sync::Arc;

use bspaint::bsp::{MovingFrame, MovingScene, Placement, builds_started};
use bspaint::scene::{ORBIT_PERIOD, load_animated};
use bspaint::{BuildOptions, Heuristic, SceneOptions};

#[test]
fn frames_build_no_tree() {
    let animated = load_animated("orbit", &SceneOptions::default())
        .unwrap()
        .unwrap();
    let rest = animated.pose(0.0, &SceneOptions::default()).unwrap();
    let options = BuildOptions::for_scene(&rest).with_heuristic(Heuristic::Sampled { k: 8 });
    let before = builds_started();
    let moving = Arc::new(MovingScene::build(&animated, &options).unwrap());
    let objects = animated.parts().iter().filter(|p| p.moving).count() as u64;
    // One static tree and one tree per object.
    assert_eq!(builds_started() - before, 1 + objects);
    let built = builds_started();
    let mut frame = MovingFrame::new(moving, Placement::Exact);
    for step in 0..100 {
        let stats = frame
            .update(ORBIT_PERIOD * f64::from(step) / 100.0)
            .unwrap();
        assert!(stats.nodes > 0);
    }
    assert_eq!(builds_started(), built, "a frame built a tree");
}
