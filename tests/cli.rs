//! The `bspaint` binary: what it writes and prints, and how it refuses bad input.

mod common;

use common::cli::{assert_clean_failure, bspaint, run_ok, scratch, stderr, stdout, summary};

#[test]
fn render_with_no_arguments_draws_the_teapot_to_out_png() {
    let dir = scratch("cli", "default");
    let o = run_ok(&["render"], &dir);
    let image = image::open(dir.join("out.png")).expect("a valid PNG");
    assert_eq!((image.width(), image.height()), (800, 600));
    let s = summary(&o);
    assert_eq!(s["scene"], "teapot");
    assert_eq!(s["polygons"], "992");
    assert_eq!(s["dropped"], "0");
    for key in [
        "fragments",
        "splits",
        "nodes",
        "max_depth",
        "build_ms",
        "draw_ms",
    ] {
        assert!(s.contains_key(key), "missing {key} in {s:?}");
    }
    let (fragments, splits): (usize, usize) = (
        s["fragments"].parse().unwrap(),
        s["splits"].parse().unwrap(),
    );
    assert_eq!(fragments, 992 + splits);
}

#[test]
fn render_writes_the_requested_size_and_takes_negative_coordinates() {
    let dir = scratch("cli", "size");
    run_ok(
        &[
            "render", "cube", "-o", "cube.png", "--size", "123x45", "--eye", "-4,2,-10", "--shade",
            "id",
        ],
        &dir,
    );
    let image = image::open(dir.join("cube.png")).unwrap().to_rgb8();
    assert_eq!(image.dimensions(), (123, 45));
    // An id image: the centre shows a face of the cube (ids 0 to 5, colours 1 to 6).
    let centre = image.get_pixel(61, 22).0;
    assert!(
        centre[0] == 0 && centre[1] == 0 && (1..=6).contains(&centre[2]),
        "{centre:?}"
    );
}

#[test]
fn help_explains_the_camera_flags() {
    let o = run_ok(&["render", "--help"], &scratch("cli", "help"));
    assert!(o.status.success());
    let help = stdout(&o);
    for flag in [
        "--eye",
        "--target",
        "--up",
        "--fov",
        "--size",
        "--near",
        "--far",
        "--shade",
        "--no-aa",
        "--background",
    ] {
        assert!(help.contains(flag), "--help lacks {flag}");
    }
}

/// Runs `render` on an OBJ with the given text; expects failure, no output, and a message
/// containing every one of `needles`.
fn refuses(name: &str, obj: &[u8], needles: &[&str]) {
    let dir = scratch("cli", name);
    std::fs::write(dir.join("scene.obj"), obj).unwrap();
    let o = bspaint(&["render", "scene.obj", "-o", "out.png"], &dir);
    let err = stderr(&o);
    assert!(!o.status.success(), "{name}: should fail");
    assert_eq!(o.status.code(), Some(1), "{name}: {err}");
    assert!(!dir.join("out.png").exists(), "{name}: left an output file");
    assert!(
        err.lines().count() == 1,
        "{name}: one line expected, got {err:?}"
    );
    assert!(!err.contains("panicked"), "{name}: {err}");
    for needle in needles {
        assert!(err.contains(needle), "{name}: {err:?} lacks {needle:?}");
    }
    // Nothing else (no temporary file) is left behind either.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "{name}: {left:?}");
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

#[test]
fn bad_input_gives_one_clear_line_and_no_output() {
    refuses(
        "no-faces",
        b"v 0 0 0\nv 1 0 0\n",
        &["scene.obj", "no faces"],
    );
    refuses(
        "nan",
        format!("{TRIANGLE}v nan 0 0\nf 1 2 3\n").as_bytes(),
        &["scene.obj:4:", "not finite"],
    );
    refuses(
        "inf",
        format!("{TRIANGLE}v 0 -inf 0\nf 1 2 3\n").as_bytes(),
        &["scene.obj:4:", "not finite"],
    );
    refuses(
        "malformed",
        b"v 0 0 0\nv 1 0.0.0 0\nv 0 1 0\nf 1 2 3\n",
        &["scene.obj:2:", "malformed number"],
    );
    refuses(
        "index",
        format!("{TRIANGLE}f 1 2 9\n").as_bytes(),
        &["scene.obj:4:", "out of range"],
    );
    refuses(
        "relative",
        format!("{TRIANGLE}f -1 -2 -4\n").as_bytes(),
        &["scene.obj:4:", "out of range"],
    );
    let utf16: Vec<u8> = [0xFF, 0xFE]
        .into_iter()
        .chain(TRIANGLE.encode_utf16().flat_map(u16::to_le_bytes))
        .collect();
    refuses("utf16", &utf16, &["scene.obj", "UTF-16"]);
    refuses(
        "latin1",
        b"v 0 0 0\n# caf\xe9\nv 1 0 0\n",
        &["scene.obj:2:", "UTF-8"],
    );
    refuses(
        "binary",
        b"\x7fELF\x02\x01\x01\x00\x00\x00\x00\x00\x00\x00\x00\x00",
        &["scene.obj", "not an OBJ"],
    );
    refuses(
        "degenerate",
        format!("{TRIANGLE}f 1 2 2\nf 1 1 1\n").as_bytes(),
        &["scene.obj", "degenerate"],
    );
}

#[test]
fn a_missing_file_is_named() {
    let dir = scratch("cli", "missing");
    let o = bspaint(&["render", "no/such/file.obj"], &dir);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no/such/file.obj"), "{}", stderr(&o));
    assert!(!dir.join("out.png").exists());
}

#[test]
fn an_unwritable_output_is_named_and_nothing_is_left() {
    let dir = scratch("cli", "unwritable");
    let o = bspaint(&["render", "cube", "-o", "missing-dir/out.png"], &dir);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("missing-dir/out.png"), "{}", stderr(&o));
    std::fs::create_dir(dir.join("adir")).unwrap();
    let o = bspaint(&["render", "cube", "-o", "adir"], &dir);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("adir"), "{}", stderr(&o));
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["adir"]);
    assert_eq!(std::fs::read_dir(dir.join("adir")).unwrap().count(), 0);
}

#[test]
fn a_bad_camera_is_refused() {
    let dir = scratch("cli", "camera");
    let o = bspaint(
        &["render", "cube", "--eye", "0,0,0", "--target", "0,0,0"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("camera"), "{}", stderr(&o));
    let o = bspaint(&["render", "cube", "--eye", "1,2"], &dir);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("X,Y,Z"), "{}", stderr(&o));
    assert!(!dir.join("out.png").exists());
}

#[test]
fn a_missing_material_library_is_a_warning() {
    let dir = scratch("cli", "mtl");
    std::fs::write(
        dir.join("scene.obj"),
        format!("mtllib nowhere.mtl\nusemtl red\n{TRIANGLE}f 1 2 3\n"),
    )
    .unwrap();
    let o = bspaint(&["render", "scene.obj"], &dir);
    assert!(
        stderr(&o).contains("warning:") && stderr(&o).contains("nowhere.mtl"),
        "{}",
        stderr(&o)
    );
    assert!(dir.join("out.png").exists());
}

#[test]
fn compare_ends_with_the_interior_mismatch_and_writes_a_diff() {
    let dir = scratch("cli", "compare");
    let o = run_ok(
        &[
            "compare",
            "crossing",
            "--views",
            "20",
            "--diff",
            "diff.png",
            "--max-interior",
            "0",
            "--size",
            "200x150",
        ],
        &dir,
    );
    let text = stdout(&o);
    assert_eq!(text.lines().last(), Some("interior_mismatch=0"));
    assert!(
        text.contains("worst view:") && text.contains("--eye "),
        "{text}"
    );
    assert!(text.lines().filter(|l| l.contains("near-crossing")).count() >= 4);
    let diff = image::open(dir.join("diff.png")).unwrap();
    assert_eq!((diff.width(), diff.height()), (200, 150));
}

#[test]
fn compare_reproduces_a_view_from_its_flags() {
    let dir = scratch("cli", "compare-one");
    let o = run_ok(
        &[
            "compare", "teapot", "--eye", "0,2,1", "--target", "8,1,0", "--fov", "80", "--size",
            "160x120",
        ],
        &dir,
    );
    let s = summary(&o);
    assert_eq!(s["interior_mismatch"], "0");
    run_ok(
        &["compare", "teapot", "--size", "160x120", "--depth", "f64"],
        &dir,
    );
}

#[test]
fn render_can_use_the_zbuffer() {
    let dir = scratch("cli", "zbuffer");
    run_ok(
        &[
            "render", "cube", "--method", "zbuffer", "--shade", "id", "-o", "z.png", "--size",
            "90x60",
        ],
        &dir,
    );
    let o2 = bspaint(
        &[
            "render", "cube", "--shade", "id", "-o", "b.png", "--size", "90x60",
        ],
        &dir,
    );
    assert!(o2.status.success());
    let (z, b) = (
        image::open(dir.join("z.png")).unwrap().to_rgb8(),
        image::open(dir.join("b.png")).unwrap().to_rgb8(),
    );
    // The same face in the middle of the picture.
    assert_eq!(z.get_pixel(45, 30), b.get_pixel(45, 30));
}

#[test]
fn materials_colour_the_faces() {
    let dir = scratch("cli", "kd");
    std::fs::write(dir.join("red.mtl"), "newmtl red\nKd 1 0 0\n").unwrap();
    let obj = "mtllib red.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nusemtl red\nf 1 2 3 4\n";
    std::fs::write(dir.join("scene.obj"), obj).unwrap();
    run_ok(
        &["render", "scene.obj", "--eye", "0,0,3", "--size", "64x64"],
        &dir,
    );
    let image = image::open(dir.join("out.png")).unwrap().to_rgb8();
    // Head-on, Lambert is 1: pure red.
    assert_eq!(image.get_pixel(32, 32).0, [255, 0, 0]);
}

/// A one-triangle OBJ using material `glass` from `glass.mtl`, with the library's text.
fn glass_scene(dir: &std::path::Path, mtl: &str) {
    let obj = format!("mtllib glass.mtl\nusemtl glass\n{TRIANGLE}f 1 2 3\n");
    std::fs::write(dir.join("scene.obj"), obj).unwrap();
    std::fs::write(dir.join("glass.mtl"), mtl).unwrap();
}

#[test]
fn an_opacity_that_is_not_a_number_names_the_library_and_line() {
    for (name, mtl, found) in [
        ("d-word", "newmtl glass\nKd 0 0 1\nd clear\n", "clear"),
        ("d-missing", "newmtl glass\nKd 0 0 1\nd\n", "nothing"),
        ("tr-nan", "newmtl glass\nKd 0 0 1\nTr nan\n", "nan"),
    ] {
        let dir = scratch("cli", name);
        glass_scene(&dir, mtl);
        let o = bspaint(&["render", "scene.obj", "-o", "out.png"], &dir);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(err.contains("glass.mtl:3:"), "{name}: {err}");
        assert!(err.contains(&format!("{found:?}")), "{name}: {err}");
        assert!(!dir.join("out.png").exists(), "{name}");
    }
}

#[test]
fn an_opacity_out_of_range_is_clamped_with_a_warning_and_d_wins_over_tr() {
    let dir = scratch("cli", "opacity-clamped");
    glass_scene(&dir, "newmtl glass\nKd 0 0 1\nTr 0.9\nd 1.7\n");
    let o = run_ok(
        &["render", "scene.obj", "--shade", "unlit", "--size", "40x40"],
        &dir,
    );
    let err = stderr(&o);
    assert!(
        err.contains("glass.mtl:4:") && err.contains("clamped to 1"),
        "{err}"
    );
    // d (clamped to 1) wins over Tr: the triangle is opaque blue.
    let picture = image::open(dir.join("out.png")).unwrap().to_rgb8();
    let blue = picture.pixels().filter(|p| p.0 == [0, 0, 255]).count();
    assert!(blue > 100, "{blue} opaque blue pixels");
}

#[test]
fn a_translucent_material_blends_over_the_background() {
    let dir = scratch("cli", "opacity-half");
    glass_scene(&dir, "newmtl glass\nKd 0 0 1\nTr 0.5\n");
    run_ok(
        &[
            "render",
            "scene.obj",
            "--shade",
            "unlit",
            "--size",
            "40x40",
            "--no-aa",
        ],
        &dir,
    );
    let picture = image::open(dir.join("out.png")).unwrap().to_rgb8();
    // Alpha round(255 * 0.5) = 128 of blue over white: 127, 127, 255.
    let blended = picture.pixels().filter(|p| p.0 == [127, 127, 255]).count();
    assert!(blended > 100, "{blended} blended pixels");
}

#[test]
fn a_bad_opacity_flag_is_one_line_exit_one_and_no_output() {
    let dir = scratch("cli", "opacity-flag");
    for bad in ["1.5", "-0.2", "nan", "opaque"] {
        let o = bspaint(
            &["render", "glass", "--opacity", bad, "-o", "out.png"],
            &dir,
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{bad}: {err}");
        assert_eq!(err.lines().count(), 1, "{bad}: {err}");
        assert!(err.contains("--opacity"), "{bad}: {err}");
        assert!(!dir.join("out.png").exists());
    }
}

#[test]
fn compare_on_a_translucent_scene_measures_colour_against_the_a_buffer() {
    let dir = scratch("cli", "compare-glass");
    let o = run_ok(
        &["compare", "glass", "--views", "5", "--size", "160x120"],
        &dir,
    );
    let text = stdout(&o);
    assert!(text.contains("reference=a-buffer"), "{text}");
    assert!(text.contains("max_error=0"), "{text}");
    assert_eq!(summary(&o)["interior_mismatch"], "0");
    // The centroid sort is wrong there, and the comparison says so.
    let o = bspaint(
        &[
            "compare",
            "glass",
            "--method",
            "centroid-sort",
            "--views",
            "5",
            "--size",
            "160x120",
            "--max-interior",
            "0.01",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
}

/// The names in a directory, sorted.
fn files_in(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn svg_and_pdf_by_extension_or_format() {
    let dir = scratch("cli", "vector");
    let o = run_ok(&["render", "cube", "-o", "cube.svg"], &dir);
    let s = summary(&o);
    assert_eq!(
        s["written"], "6",
        "six faces, none hidden from the SVG's order"
    );
    let svg = std::fs::read_to_string(dir.join("cube.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    assert!(svg.contains(r#"viewBox="0 0 800 600""#));
    assert!(!svg.contains("crispEdges"));
    assert_eq!(s["bytes"], svg.len().to_string());
    run_ok(&["render", "cube", "-o", "cube.pdf", "--edges"], &dir);
    let pdf = std::fs::read(dir.join("cube.pdf")).unwrap();
    assert!(pdf.starts_with(b"%PDF-"));
    assert!(String::from_utf8_lossy(&pdf).contains("/MediaBox [0 0 800 600]"));
    run_ok(
        &[
            "render", "cube", "--format", "svg", "-o", "figure", "--no-aa",
        ],
        &dir,
    );
    let crisp = std::fs::read_to_string(dir.join("figure")).unwrap();
    assert!(crisp.contains(r#"shape-rendering="crispEdges""#));
    run_ok(
        &[
            "render", "cube", "--shade", "id", "-o", "ids.svg", "--ortho", "3",
        ],
        &dir,
    );
    let ids = std::fs::read_to_string(dir.join("ids.svg")).unwrap();
    assert!(ids.contains(r##"fill="#000""##), "id pictures are on black");
    assert!(ids.contains(r##"color="#000001""##), "face 0 in colour 1");
    assert_eq!(
        files_in(&dir),
        ["cube.pdf", "cube.svg", "figure", "ids.svg"]
    );
}

#[test]
fn vector_output_refuses_what_it_cannot_write_and_leaves_nothing() {
    let dir = scratch("cli", "vector-bad");
    std::fs::create_dir(dir.join("figures.svg")).unwrap();
    let cases: [(&[&str], &str); 8] = [
        (&["-o", "picture.jpg"], "unknown image format"),
        (&["-o", "picture"], "give --format"),
        (
            &["-o", "picture.png", "--format", "svg"],
            "the extension says png",
        ),
        (&["-o", "figures.svg"], "it is a directory"),
        (&["-o", "missing/picture.svg"], "missing/picture.svg"),
        (&["-o", "picture.svg", "--method", "zbuffer"], "painter's"),
        (&["--edges", "--method", "abuffer"], "painter's"),
        (&["--ortho", "-2"], "--ortho"),
    ];
    for (args, needle) in cases {
        let mut all = vec!["render", "cube"];
        all.extend_from_slice(args);
        assert_clean_failure(&bspaint(&all, &dir), &[needle]);
    }
    let o = bspaint(&["render", "cube", "--edges", "--edge-width", "0"], &dir);
    assert_clean_failure(&o, &["--edge-width"]);
    assert_eq!(files_in(&dir), ["figures.svg"]);
    assert_eq!(
        std::fs::read_dir(dir.join("figures.svg")).unwrap().count(),
        0
    );
}

#[test]
fn render_front_to_back_says_what_it_skipped_and_writes_each_pixel_once() {
    let dir = scratch("cli", "front-to-back");
    let o = run_ok(
        &[
            "render",
            "bunny",
            "--size",
            "160x120",
            "--no-aa",
            "--order",
            "front-to-back",
            "-o",
            "f.png",
        ],
        &dir,
    );
    let s = summary(&o);
    let count = |key: &str| -> usize { s[key].parse().expect(key) };
    let fragments = count("fragments");
    assert!(count("drawn") > 0 && count("drawn") + count("skipped") <= fragments);
    assert!(count("subtrees_skipped") > 0, "{s:?}");
    assert_eq!(s["overdraw"], "1.000");
    assert!(s["pixel_writes"].parse::<u64>().expect("pixel_writes") > 0);
    image::open(dir.join("f.png")).expect("a valid PNG");
    // With anti-aliasing pixel writes are not counted, so they are not reported as 0.
    let o = run_ok(
        &[
            "render", "bunny", "--size", "160x120", "--aa", "-o", "a.png",
        ],
        &dir,
    );
    let s = summary(&o);
    assert!(s["drawn"].parse::<usize>().expect("drawn") > 0, "{s:?}");
    assert!(
        !s.contains_key("pixel_writes") && !s.contains_key("overdraw"),
        "{s:?}"
    );
    // A translucent picture is composited back to front: nothing is skipped.
    let o = run_ok(
        &[
            "render",
            "bunny",
            "--size",
            "160x120",
            "--order",
            "front-to-back",
            "--opacity",
            "0.5",
            "-o",
            "t.png",
        ],
        &dir,
    );
    assert!(!summary(&o).contains_key("drawn"));
    let o = bspaint(&["render", "--order", "sideways"], &dir);
    assert_clean_failure(&o, &["sideways"]);
}

#[test]
fn masks_are_the_default_anti_aliasing_and_the_old_flag_still_runs() {
    let dir = scratch("cli", "masks");
    let draw = |name: &str, flags: &[&str]| {
        let out = format!("{name}.png");
        let mut args = vec!["render", "--size", "160x120", "-o", out.as_str()];
        args.extend_from_slice(flags);
        run_ok(&args, &dir);
        std::fs::read(dir.join(&out)).expect("written")
    };
    let default = draw("default", &[]);
    assert_eq!(default, draw("masks", &["--sample-masks"]));
    assert_ne!(default, draw("saturate", &["--saturate"]));
    let o = bspaint(&["render", "--saturate", "--sample-masks"], &dir);
    assert_clean_failure(&o, &["--saturate"]);
}

#[test]
fn every_anti_aliasing_method_draws_its_own_picture_and_bad_counts_are_refused() {
    let dir = scratch("cli", "aa-methods");
    let draw = |name: &str, flags: &[&str]| {
        let out = format!("{name}.png");
        let mut args = vec!["render", "teapot", "--size", "160x120", "-o", out.as_str()];
        args.extend_from_slice(flags);
        run_ok(&args, &dir);
        std::fs::read(dir.join(&out)).expect("written")
    };
    let pictures = [
        draw("default", &[]),
        draw("four", &["--samples", "4"]),
        draw("sixty-four", &["--aa-method", "masks", "--samples", "64"]),
        draw("saturate", &["--aa-method", "saturate"]),
        draw("tiny-skia", &["--aa-method", "tiny-skia"]),
    ];
    for (i, a) in pictures.iter().enumerate() {
        for b in &pictures[i + 1..] {
            assert_ne!(a, b, "two methods drew the same picture");
        }
    }
    assert_eq!(pictures[0], draw("sixteen", &["--samples", "16"]));
    assert_eq!(pictures[3], draw("saturate-flag", &["--saturate"]));
    let o = bspaint(&["render", "--samples", "8"], &dir);
    assert_clean_failure(&o, &["8 samples", "4, 16 or 64"]);
    let o = bspaint(&["render", "--saturate", "--aa-method", "masks"], &dir);
    assert_clean_failure(&o, &["--saturate"]);
    let o = bspaint(&["render", "--no-aa", "--aa-method", "tiny-skia"], &dir);
    assert_clean_failure(&o, &["--no-aa"]);
    let o = bspaint(&["render", "--no-aa", "--samples", "4"], &dir);
    assert_clean_failure(&o, &["--no-aa", "--samples"]);
    assert!(
        !dir.join("out.png").exists(),
        "a refused command wrote a picture"
    );
}

#[cfg(unix)]
#[test]
fn output_piped_into_a_reader_that_stops_ends_the_command_quietly() {
    // `bspaint render ... | head -c 0`: the summary goes to a closed pipe. A Rust program
    // ignores SIGPIPE and would panic at the first line printed; the command line ends
    // as `cat` does instead, by the signal, after the picture is written whole.
    use std::os::unix::process::ExitStatusExt;
    use std::process::{Command, Stdio};
    let dir = scratch("cli", "closed-pipe");
    let mut child = Command::new(env!("CARGO_BIN_EXE_bspaint"))
        .args(["render", "cube", "--size", "64x48", "-o", "cube.png"])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run bspaint");
    // Closed before the command can print anything.
    drop(child.stdout.take());
    let o = child.wait_with_output().expect("bspaint ends");
    let errors = String::from_utf8_lossy(&o.stderr);
    assert!(!errors.contains("panicked"), "{errors}");
    // SIGPIPE is 13 on every Unix this runs on (Linux, the BSDs, macOS).
    assert_eq!(o.status.signal(), Some(13), "{:?}", o.status);
    let image = image::open(dir.join("cube.png")).expect("the picture, whole");
    assert_eq!((image.width(), image.height()), (64, 48));
}
