//! The viewer in a real window: started under Xvfb with Mesa's software OpenGL, it takes
//! a screenshot of itself through eframe's GL backend. The screenshot must show the
//! scene, and where the picture is it must match what `bspaint render` draws with the
//! camera the viewer reports.
//!
//! Needs `Xvfb` (Debian: xvfb) and Mesa (libgl1-mesa-dri, libegl1). Without them the test
//! says so and passes, unless `BSPAINT_REQUIRE_XVFB=1` (as `.ci/run` sets), when their
//! absence is a failure.

#![cfg(feature = "viewer")]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Mutex, MutexGuard};

/// An Xvfb server on its own display, stopped when dropped.
struct Xvfb {
    display: String,
    server: Child,
    /// The tests here run one server at a time: two starting together would pick the same
    /// free display number, and one would talk to the other's server.
    _one_at_a_time: MutexGuard<'static, ()>,
}

static ONE_SERVER: Mutex<()> = Mutex::new(());

impl Xvfb {
    fn start() -> Option<Self> {
        // A test that failed while holding the lock leaves it poisoned; the lock itself
        // is still good.
        let guard = ONE_SERVER.lock().unwrap_or_else(|e| e.into_inner());
        let number = (100..200).find(|n| !Path::new(&format!("/tmp/.X{n}-lock")).exists())?;
        let display = format!(":{number}");
        let server = Command::new("Xvfb")
            .args([&display, "-screen", "0", "1280x800x24", "-nolisten", "tcp"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .ok()?;
        let socket = PathBuf::from(format!("/tmp/.X11-unix/X{number}"));
        // Xvfb is up once its socket exists; a server that never makes one has failed.
        let mut server = server;
        for _ in 0..400 {
            if matches!(server.try_wait(), Ok(Some(_))) {
                return None;
            }
            if socket.exists() {
                return Some(Self {
                    display,
                    server,
                    _one_at_a_time: guard,
                });
            }
            std::thread::sleep(std::time::Duration::from_millis(25));
        }
        let _ = server.kill();
        let _ = server.wait();
        None
    }
}

impl Xvfb {
    /// A server, or `None` (the test then passes as skipped) where Xvfb is missing;
    /// missing is a failure when `BSPAINT_REQUIRE_XVFB=1`.
    fn start_or_skip() -> Option<Self> {
        let required = std::env::var("BSPAINT_REQUIRE_XVFB").is_ok_and(|v| v == "1");
        let xvfb = Self::start();
        assert!(
            xvfb.is_some() || !required,
            "Xvfb could not be started (install xvfb and Mesa)"
        );
        if xvfb.is_none() {
            eprintln!("skipped: Xvfb is not available");
        }
        xvfb
    }

    /// `bspaint view` on this display, with Mesa's software OpenGL.
    fn viewer(&self) -> Command {
        let mut command = bspaint();
        command
            .arg("view")
            .env("DISPLAY", &self.display)
            .env("LIBGL_ALWAYS_SOFTWARE", "1")
            .env_remove("WAYLAND_DISPLAY");
        command
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.server.kill();
        let _ = self.server.wait();
    }
}

fn bspaint() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bspaint"))
}

/// The value of `key=` on a line of the viewer's output.
fn field<'a>(stdout: &'a str, key: &str) -> &'a str {
    stdout
        .lines()
        .find_map(|line| line.strip_prefix(key))
        .unwrap_or_else(|| panic!("no {key} in the viewer's output:\n{stdout}"))
}

/// A fresh directory of this process for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bspaint-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn the_viewer_window_shows_the_painters_picture() {
    let Some(xvfb) = Xvfb::start_or_skip() else {
        return;
    };
    window_matches_render(&xvfb, "window", &[], &[]);
}

#[test]
fn an_orthographic_view_with_outlines_matches_render_too() {
    let Some(xvfb) = Xvfb::start_or_skip() else {
        return;
    };
    window_matches_render(&xvfb, "window-ortho", &["--ortho", "0.3"], &["--edges"]);
}

/// Opens the viewer on the bunny with `camera` and `style` flags, screenshots it, and
/// checks that the picture in the window is what `render` draws with the camera flags the
/// viewer printed and the same `style` flags.
fn window_matches_render(xvfb: &Xvfb, name: &str, camera_flags: &[&str], style: &[&str]) {
    let dir = scratch(name);
    let screenshot = dir.join("window.png");
    let output = xvfb
        .viewer()
        .args(["bunny", "--size", "1000x700"])
        .args(camera_flags)
        .args(style)
        .arg("--screenshot")
        .arg(&screenshot)
        .output()
        .expect("the viewer runs");
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "viewer failed: {}\n{stdout}",
        String::from_utf8_lossy(&output.stderr)
    );
    let window = image::open(&screenshot).expect("screenshot").to_rgb8();
    assert_eq!(window.dimensions(), (1000, 700), "the window's inner size");

    // Not blank: the picture area holds the white background and many shades of grey,
    // and the side panel is egui's dark theme.
    let rect: Vec<u32> = field(&stdout, "picture=")
        .split(',')
        .map(|v| v.parse().expect("a number"))
        .collect();
    let [x0, y0, width, height] = rect[..] else {
        panic!("picture= needs four numbers: {rect:?}");
    };
    let shades: std::collections::HashSet<[u8; 3]> = (y0..y0 + height)
        .flat_map(|y| (x0..x0 + width).map(move |x| (x, y)))
        .map(|(x, y)| window.get_pixel(x, y).0)
        .collect();
    assert!(
        shades.len() > 100,
        "only {} colours in the picture",
        shades.len()
    );
    assert!(
        window.get_pixel(3, 400).0.iter().all(|&c| c < 80),
        "the side panel is drawn"
    );

    // Where the picture is, the window shows exactly what `render` draws.
    let reference = dir.join("render.png");
    let camera = field(&stdout, "camera=");
    assert_eq!(
        camera.contains("--ortho"),
        camera_flags.contains(&"--ortho"),
        "the printed camera keeps the projection: {camera}"
    );
    let rendered = bspaint()
        .args(["render", "bunny"])
        .args(camera.split_whitespace())
        .args(style)
        .arg("-o")
        .arg(&reference)
        .output()
        .expect("render runs");
    assert!(
        rendered.status.success(),
        "{}",
        String::from_utf8_lossy(&rendered.stderr)
    );
    let reference = image::open(&reference).expect("render output").to_rgb8();
    assert_eq!(reference.dimensions(), (width, height));
    // The frame figures are drawn over the picture's corner, on a dark backdrop; that
    // rectangle is the viewer's own, not the painter's, and is compared for darkness only.
    let overlay: Vec<u32> = field(&stdout, "overlay=")
        .split(',')
        .map(|v| v.parse().expect("a number"))
        .collect();
    let [ox, oy, ow, oh] = overlay[..] else {
        panic!("overlay= needs four numbers: {overlay:?}");
    };
    assert!(
        ow * oh < width * height / 20,
        "the figures cover little of the picture"
    );
    let in_overlay = |x: u32, y: u32| (ox..ox + ow).contains(&x) && (oy..oy + oh).contains(&y);
    let backdrop = window.get_pixel(ox + 2, oy + oh / 2).0;
    assert!(
        backdrop.iter().all(|&c| c < 140),
        "the figures' backdrop is dark over white: {backdrop:?}"
    );
    let mut worst = 0u8;
    for (x, y, expected) in reference.enumerate_pixels() {
        if in_overlay(x0 + x, y0 + y) {
            continue;
        }
        let shown = window.get_pixel(x0 + x, y0 + y);
        let difference = shown
            .0
            .iter()
            .zip(expected.0)
            .map(|(a, b)| a.abs_diff(b))
            .max();
        worst = worst.max(difference.unwrap_or(0));
    }
    // The texture is shown one texel per pixel; at most a rounding step of the GL colour
    // path may separate the two.
    assert!(
        worst <= 2,
        "the window differs from render by up to {worst} levels"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scripted_screenshot_of_a_missing_scene_fails_and_writes_nothing() {
    let Some(xvfb) = Xvfb::start_or_skip() else {
        return;
    };
    let dir = scratch("window-missing");
    let screenshot = dir.join("window.png");
    let missing = dir.join("no-such-scene.obj");
    // (It used to wait for a picture that never came.)
    let output = xvfb
        .viewer()
        .arg(&missing)
        .arg("--screenshot")
        .arg(&screenshot)
        .output()
        .expect("the viewer runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "a missing scene must fail");
    assert!(stderr.contains("no-such-scene.obj"), "{stderr}");
    assert!(!screenshot.exists(), "no screenshot of a failure");
    let _ = std::fs::remove_dir_all(&dir);
}
