//! Hostile input: each gives a clear error or a right picture, in bounded time and
//! memory, and never a panic.

mod common;

use common::cli::{assert_clean_failure, bspaint, run_ok, scratch, stderr};

/// A face of `n` vertices round a circle, alternating between radius 1 and `inner`.
fn ring_obj(n: usize, inner: f64) -> String {
    let mut text = String::new();
    for i in 0..n {
        let a = std::f64::consts::TAU * i as f64 / n as f64;
        let r = if i % 2 == 0 { 1.0 } else { inner };
        text.push_str(&format!("v {:.12} {:.12} 0\n", r * a.cos(), r * a.sin()));
    }
    text.push('f');
    for i in 1..=n {
        text.push_str(&format!(" {i}"));
    }
    text.push('\n');
    text
}

#[test]
fn a_face_with_a_hundred_thousand_vertices_draws() {
    let dir = scratch("hostile", "big-face");
    // Convex (a circle) and concave (a star): both come out.
    for (name, inner) in [("circle.obj", 1.0), ("star.obj", 0.6)] {
        std::fs::write(dir.join(name), ring_obj(100_000, inner)).unwrap();
        let o = run_ok(
            &[
                "render", name, "--eye", "0,0,3", "--shade", "id", "--size", "64x64", "-o",
                "out.png",
            ],
            &dir,
        );
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let image = image::open(dir.join("out.png")).unwrap().to_rgb8();
        // Face 0 (colour 1) fills the middle.
        assert_eq!(image.get_pixel(32, 32).0, [0, 0, 1], "{name}");
    }
}

#[test]
fn devices_directories_and_pipes_are_not_read() {
    let dir = scratch("hostile", "devices");
    let o = bspaint(&["render", "/dev/zero"], &dir);
    assert_clean_failure(&o, &["/dev/zero", "not a regular file"]);
    std::fs::create_dir(dir.join("adir.obj")).unwrap();
    let o = bspaint(&["render", "adir.obj"], &dir);
    assert_clean_failure(&o, &["adir.obj"]);
    assert!(!dir.join("out.png").exists());
}

#[test]
fn material_libraries_that_are_devices_repeats_or_too_many() {
    let dir = scratch("hostile", "mtllib");
    std::fs::write(dir.join("red.mtl"), "newmtl red\nKd 1 0 0\n").unwrap();
    let mut obj = String::from("mtllib /dev/zero\n");
    for _ in 0..2000 {
        obj.push_str("mtllib red.mtl\n");
    }
    for i in 0..300 {
        obj.push_str(&format!("mtllib missing{i}.mtl\n"));
    }
    obj.push_str("mtllib scene.obj\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    std::fs::write(dir.join("scene.obj"), obj).unwrap();
    let o = bspaint(
        &[
            "render",
            "scene.obj",
            "--eye",
            "0.3,0.3,2",
            "--target",
            "0.3,0.3,0",
            "--size",
            "32x32",
        ],
        &dir,
    );
    let err = stderr(&o);
    assert!(
        err.contains("/dev/zero") && err.contains("not a regular file"),
        "{err}"
    );
    assert!(err.contains("more than 256 material libraries"), "{err}");
    // Warnings are bounded: one per library tried, not one per statement.
    assert!(
        err.lines().count() < 300,
        "{} warning lines",
        err.lines().count()
    );
    let image = image::open(dir.join("out.png")).unwrap().to_rgb8();
    assert_eq!(
        image.get_pixel(16, 16).0,
        [255, 0, 0],
        "red.mtl was loaded once and used"
    );
}

#[test]
fn binary_garbage_is_refused_without_a_panic() {
    let dir = scratch("hostile", "garbage");
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    for (i, len) in [16usize, 1000, 100_000].into_iter().enumerate() {
        let bytes: Vec<u8> = (0..len)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 24) as u8
            })
            .collect();
        let name = format!("garbage{i}.obj");
        std::fs::write(dir.join(&name), bytes).unwrap();
        let o = bspaint(&["render", &name], &dir);
        assert_clean_failure(&o, &[&name]);
    }
    assert!(!dir.join("out.png").exists());
}

#[test]
fn fragment_explosion_stops_at_the_limit() {
    let dir = scratch("hostile", "explosion");
    let o = bspaint(&["render", "soup:2000", "--max-fragments", "5000"], &dir);
    assert_clean_failure(&o, &["5000", "--max-fragments"]);
    assert!(!dir.join("out.png").exists());
}

#[test]
fn a_million_faces_load_and_meet_the_guard() {
    let dir = scratch("hostile", "million");
    // A 707 x 707 grid of quads split into triangles: 999,698 faces, about 30 MB.
    let n = 707usize;
    let mut obj = String::with_capacity(32 << 20);
    for i in 0..=n {
        for j in 0..=n {
            obj.push_str(&format!("v {i} {} {j}\n", (i * 7 + j * 13) % 17));
        }
    }
    let w = n + 1;
    for i in 0..n {
        for j in 0..n {
            let a = i * w + j + 1;
            obj.push_str(&format!(
                "f {a} {} {}\nf {a} {} {}\n",
                a + w,
                a + w + 1,
                a + w + 1,
                a + 1
            ));
        }
    }
    std::fs::write(dir.join("million.obj"), obj).unwrap();
    // Loading works; a limit below the face count then stops the build at once, naming it.
    let o = bspaint(
        &["render", "million.obj", "--max-fragments", "999000"],
        &dir,
    );
    assert_clean_failure(&o, &["999000", "--max-fragments"]);
    assert!(!dir.join("out.png").exists());
}

#[test]
fn moving_scenes_stop_at_the_fragment_limit_and_bad_swarms_say_why() {
    let dir = scratch("hostile", "moving");
    // The bars straddle the wall: merging them needs more than 20 fragments.
    let o = bspaint(
        &[
            "render",
            "straddle",
            "--method",
            "moving",
            "--max-fragments",
            "20",
        ],
        &dir,
    );
    assert_clean_failure(&o, &["20 fragments", "--max-fragments"]);
    for (name, why) in [
        ("swarm:0", "number of spheres"),
        ("swarm:5:9", "subdivisions"),
        ("swarm:2:1:1", "subdivisions"),
    ] {
        let o = bspaint(&["render", name, "--method", "moving"], &dir);
        assert_clean_failure(&o, &[name, why]);
    }
    assert!(!dir.join("out.png").exists());
    // And a good one draws, reporting the update.
    let o = run_ok(
        &["render", "straddle", "--method", "moving", "--time", "2"],
        &dir,
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("method=moving/fewest-splits") && out.contains("update_ms="),
        "{out}"
    );
}

#[test]
fn the_aa_error_needs_an_opaque_scene_and_says_so() {
    let dir = scratch("hostile", "supersample");
    let o = bspaint(&["compare", "glass", "--supersample", "4"], &dir);
    assert_clean_failure(&o, &["--supersample", "A-buffer"]);
    let o = bspaint(&["compare", "cube", "--supersample", "40"], &dir);
    assert_clean_failure(&o, &["40"]);
    let o = run_ok(
        &["compare", "cube", "--size", "120x90", "--supersample", "4"],
        &dir,
    );
    let out = String::from_utf8_lossy(&o.stdout);
    for key in [
        "reference=zbuffer/ss4",
        "edge_pixels=",
        "aa_p99=",
        "noaa_p99=",
    ] {
        assert!(out.contains(key), "{key}: {out}");
    }
}
