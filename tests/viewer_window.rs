//! The viewer in a real window: started under Xvfb with Mesa's software OpenGL, it takes
//! a screenshot of itself through eframe's GL backend. The screenshot must show the
//! scene, and where the picture is it must match what `bspaint render` draws with the
//! camera the viewer reports.
//!
//! Needs `Xvfb` (Debian: xvfb) and Mesa (libgl1-mesa-dri, libegl1). Without them the test
//! says so and passes, unless `BSPAINT_REQUIRE_XVFB=1` (as `.ci/run` sets), when their
//! absence is a failure.

#![cfg(feature = "viewer")]

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, ChildStdout, Command, Stdio};
use std::sync::{Mutex, MutexGuard, mpsc};
use std::time::Duration;

/// An Xvfb server on its own display, stopped when dropped.
struct Xvfb {
    display: String,
    server: Child,
    /// The tests here run one window at a time: each viewer draws with Mesa's software
    /// renderer, and two together on a 2-core machine only slow each other down.
    _one_at_a_time: MutexGuard<'static, ()>,
}

static ONE_SERVER: Mutex<()> = Mutex::new(());

/// How long a server may take to come up on a busy machine before it counts as failed.
const SERVER_START_LIMIT: Duration = Duration::from_secs(30);

impl Xvfb {
    /// A running server, or why there is none.
    ///
    /// The server picks its own display number (`-displayfd`) and tells it once it
    /// accepts connections. Choosing a number here by looking for a free lock file is not
    /// enough: a server in another container on the same machine can hold that number's
    /// abstract socket without any lock file here, and a second server on it fails at once
    /// (CI failed so once).
    fn start() -> Result<Self, String> {
        // A test that failed while holding the lock leaves it poisoned; the lock itself
        // is still good.
        let guard = ONE_SERVER.lock().unwrap_or_else(|e| e.into_inner());
        let log = std::env::temp_dir().join(format!("bspaint-xvfb-{}.log", std::process::id()));
        let log_file =
            std::fs::File::create(&log).map_err(|e| format!("{}: {e}", log.display()))?;
        let server = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1280x800x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::piped())
            .stderr(log_file)
            .spawn();
        let mut server = match server {
            Ok(server) => server,
            Err(e) => {
                let _ = std::fs::remove_file(&log);
                return Err(format!("Xvfb could not be run: {e}"));
            }
        };
        let number = server.stdout.take().and_then(read_line_within_limit);
        let outcome = match number {
            Some(number) => Ok(Self {
                display: format!(":{number}"),
                server,
                _one_at_a_time: guard,
            }),
            None => {
                let _ = server.kill();
                let _ = server.wait();
                let said = std::fs::read_to_string(&log).unwrap_or_default();
                Err(format!(
                    "Xvfb ended or reported no display within {SERVER_START_LIMIT:?}; it said:\n{said}"
                ))
            }
        };
        let _ = std::fs::remove_file(&log);
        outcome
    }

    /// A server, or `None` (the test then passes as skipped) where Xvfb cannot be started;
    /// that is a failure when `BSPAINT_REQUIRE_XVFB=1`.
    fn start_or_skip() -> Option<Self> {
        let required = std::env::var("BSPAINT_REQUIRE_XVFB").is_ok_and(|v| v == "1");
        match Self::start() {
            Ok(xvfb) => Some(xvfb),
            Err(why) if required => {
                panic!("Xvfb could not be started (install xvfb and Mesa): {why}")
            }
            Err(why) => {
                eprintln!("skipped: Xvfb is not available: {why}");
                None
            }
        }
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

/// The display number a server writes on its `-displayfd`, or `None` if it closes the pipe
/// (it failed) or says nothing within [`SERVER_START_LIMIT`].
fn read_line_within_limit(pipe: ChildStdout) -> Option<u32> {
    let (sender, receiver) = mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = BufReader::new(pipe).read_line(&mut line);
        let _ = sender.send(line);
    });
    let line = receiver.recv_timeout(SERVER_START_LIMIT).ok()?;
    line.trim().parse().ok()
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
