//! Wavefront OBJ loading through tobj, with faces kept as n-gons.

use std::cell::RefCell;
use std::path::Path;

use glam::DVec3;

use super::obj_scan::{FaceKind, Statement, scan};
use super::{LoadError, LoadErrorKind, Scene, SceneBuilder, SceneOptions, mtl};
use crate::geom::{FaceId, MaterialId};

/// Loads an OBJ file, with materials from its `mtllib` libraries next to it.
///
/// Faces keep their vertices as written (no triangulation by tobj); face ids are the
/// indices of the `f` statements in file order. A missing or broken material library is a
/// warning ([`Scene::warnings`]); everything else wrong with the file is an error naming the
/// file and, where it is known, the line.
pub fn load_obj(path: &Path, options: &SceneOptions) -> Result<Scene, LoadError> {
    let file = path.display().to_string();
    let bytes = super::read::read_bounded(path, MAX_OBJ_BYTES)
        .map_err(|e| LoadError::new(file.clone(), None, LoadErrorKind::Io(e)))?;
    let name = path
        .file_stem()
        .map_or_else(|| file.clone(), |s| s.to_string_lossy().into_owned());
    load_obj_bytes(&bytes, &file, &name, path.parent(), options)
}

/// Loads an OBJ file's bytes held in memory, as [`load_obj`] does after reading it:
/// `file` names it in errors, `name` is the scene's name, material libraries are looked up
/// in `material_dir` (or not at all).
pub fn load_obj_bytes(
    bytes: &[u8],
    file: &str,
    name: &str,
    material_dir: Option<&Path>,
    options: &SceneOptions,
) -> Result<Scene, LoadError> {
    let text = decode_text(bytes).map_err(|(line, kind)| LoadError::new(file, line, kind))?;
    load_text(text, file, name, material_dir, options)
}

/// Loads OBJ text held in memory. `name` names the scene and its errors; material
/// libraries are looked up in `material_dir`, or not at all when it is `None`.
pub fn load_obj_str(
    text: &str,
    name: &str,
    material_dir: Option<&Path>,
    options: &SceneOptions,
) -> Result<Scene, LoadError> {
    load_text(
        text.strip_prefix('\u{feff}').unwrap_or(text),
        name,
        name,
        material_dir,
        options,
    )
}

fn load_text(
    text: &str,
    file: &str,
    name: &str,
    material_dir: Option<&Path>,
    options: &SceneOptions,
) -> Result<Scene, LoadError> {
    let error = |line, kind| LoadError::new(file, line, kind);
    let scanned = scan(text).map_err(|e| error(Some(e.line), e.kind))?;
    if !scanned.statements.iter().any(|s| s.kind == FaceKind::Face) {
        return Err(error(None, LoadErrorKind::NoFaces));
    }
    let warnings = RefCell::new(Vec::new());
    let libraries = RefCell::new(Vec::<std::path::PathBuf>::new());
    let opacities = RefCell::new(std::collections::HashMap::new());
    // A library that must stop the load (tobj's callback can only say "no materials").
    let fatal = RefCell::new(None::<LoadError>);
    let load_options = tobj::LoadOptions {
        triangulate: false,
        single_index: false,
        ignore_points: false,
        ignore_lines: false,
    };
    let (models, materials) = tobj::load_obj_buf(&mut text.as_bytes(), &load_options, |lib| {
        let Some(dir) = material_dir else {
            warnings.borrow_mut().push(format!(
                "{file}: material library {} ignored (scene not loaded from a file)",
                lib.display()
            ));
            return Err(tobj::LoadError::OpenFileFailed);
        };
        let path = dir.join(lib);
        let mut seen = libraries.borrow_mut();
        if seen.contains(&path) {
            // Its materials are in already.
            return Ok((Vec::new(), Default::default()));
        }
        if seen.len() >= MAX_LIBRARIES {
            if seen.len() == MAX_LIBRARIES {
                warnings.borrow_mut().push(format!(
                    "{file}: more than {MAX_LIBRARIES} material libraries; the rest are ignored"
                ));
                seen.push(path);
            }
            return Err(tobj::LoadError::OpenFileFailed);
        }
        seen.push(path.clone());
        match mtl::load_library(&path) {
            Ok(loaded) => {
                warnings.borrow_mut().extend(loaded.warnings);
                opacities.borrow_mut().extend(loaded.opacities);
                loaded.result
            }
            Err(e) => {
                fatal.borrow_mut().get_or_insert(e);
                Err(tobj::LoadError::OpenFileFailed)
            }
        }
    })
    .map_err(|e| error(None, LoadErrorKind::Parser(e)))?;
    if let Some(e) = fatal.into_inner() {
        return Err(e);
    }
    let opacities = opacities.into_inner();

    let mut builder = SceneBuilder::new(name);
    let mut warnings = warnings.into_inner();
    let first_material = match materials {
        Ok(list) => {
            let converted: Vec<_> = list
                .iter()
                .map(|m| mtl::convert(m, &opacities, &mut warnings))
                .collect();
            let count = converted.len() as u32;
            (builder.extend_materials(converted), count)
        }
        Err(_) => (0, 0),
    };
    for warning in warnings {
        builder.warn(warning);
    }
    add_faces(&mut builder, &models, &scanned.statements, first_material)
        .map_err(|kind| error(None, kind))?;
    builder.finish(options).map_err(|mut e| {
        e.file = file.to_owned();
        e
    })
}

/// Pairs tobj's faces, model by model, with the scanned statements: each `f` statement
/// becomes a face with the next id, each `l` statement is skipped.
fn add_faces(
    builder: &mut SceneBuilder,
    models: &[tobj::Model],
    statements: &[Statement],
    (first_material, material_count): (u32, u32),
) -> Result<(), LoadErrorKind> {
    let mut statements = statements.iter();
    let mut next_face = 0u32;
    for model in models {
        let mesh = &model.mesh;
        let material = match mesh.material_id {
            Some(m) if (m as u32) < material_count => MaterialId(first_material + m as u32),
            _ => MaterialId(0),
        };
        let mut start = 0usize;
        for arity in face_arities(mesh) {
            let end = start + arity;
            let statement = statements.next().ok_or(mismatch())?;
            if statement.kind == FaceKind::Face {
                let indices = mesh.indices.get(start..end).ok_or(mismatch())?;
                let points = indices
                    .iter()
                    .map(|&i| position(mesh, i as usize))
                    .collect::<Option<Vec<_>>>()
                    .ok_or(mismatch())?;
                builder.face_with_id(points, FaceId(next_face), material);
                next_face += 1;
            }
            start = end;
        }
    }
    if statements.next().is_some() {
        return Err(mismatch());
    }
    Ok(())
}

/// The number of indices of each face: tobj leaves `face_arities` empty when every face
/// of a mesh is a triangle.
fn face_arities(mesh: &tobj::Mesh) -> Vec<usize> {
    if mesh.face_arities.is_empty() {
        vec![3; mesh.indices.len() / 3]
    } else {
        mesh.face_arities.iter().map(|&a| a as usize).collect()
    }
}

fn position(mesh: &tobj::Mesh, index: usize) -> Option<DVec3> {
    let p = mesh.positions.get(3 * index..3 * index + 3)?;
    Some(DVec3::new(p[0], p[1], p[2]))
}

/// tobj and the scan disagree about the faces: a bug on our side, reported, not panicked.
fn mismatch() -> LoadErrorKind {
    LoadErrorKind::Parser(tobj::LoadError::GenericFailure)
}

/// The largest OBJ file read: a gibibyte (some forty million triangles).
pub const MAX_OBJ_BYTES: u64 = 1 << 30;

/// The most distinct material libraries one OBJ file may name.
pub const MAX_LIBRARIES: usize = 256;

/// UTF-8 text from the file's bytes, or the encoding problem and its line.
fn decode_text(bytes: &[u8]) -> Result<&str, (Option<usize>, LoadErrorKind)> {
    if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        return Err((Some(1), LoadErrorKind::Utf16));
    }
    let line_of = |offset: usize| bytes[..offset].iter().filter(|&&b| b == b'\n').count() + 1;
    if let Some(nul) = bytes.iter().position(|&b| b == 0) {
        let kind = if looks_like_utf16(&bytes[..bytes.len().min(512)]) {
            LoadErrorKind::Utf16
        } else {
            LoadErrorKind::Binary
        };
        return Err((Some(line_of(nul)), kind));
    }
    let text = std::str::from_utf8(bytes)
        .map_err(|e| (Some(line_of(e.valid_up_to())), LoadErrorKind::NotUtf8))?;
    Ok(text.strip_prefix('\u{feff}').unwrap_or(text))
}

/// ASCII text saved as UTF-16 without a byte-order mark: zero bytes at every other
/// position (odd for little-endian, even for big-endian) and text bytes between them.
fn looks_like_utf16(sample: &[u8]) -> bool {
    let pairs = sample.len() / 2;
    if pairs < 2 {
        return false;
    }
    let text_byte = |b: u8| b.is_ascii_graphic() || b.is_ascii_whitespace();
    let matches = |zero: usize| {
        let fits = sample
            .chunks_exact(2)
            .filter(|pair| pair[zero] == 0 && text_byte(pair[1 - zero]))
            .count();
        fits * 10 >= pairs * 9
    };
    matches(1) || matches(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> Result<Scene, LoadError> {
        load_obj_str(text, "test.obj", None, &SceneOptions::default())
    }

    #[test]
    fn face_ids_count_f_statements_only() {
        let text = "\
v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n\
o first\nf 1 2 3\nl 1 2 3\ng second\nf 1 2\nf 1 2 3 4\np 1\nf 1 2 5\n";
        let scene = load(text).unwrap();
        let ids: Vec<u32> = scene.polygons().iter().map(|p| p.face().0).collect();
        // f#0 triangle, f#1 degenerate (two points, dropped), f#2 quad, f#3 triangle.
        assert_eq!(ids, [0, 2, 3]);
        assert_eq!(scene.stats().faces, 4);
        assert_eq!(scene.stats().dropped, 1);
        assert_eq!(scene.polygons()[1].vertices().len(), 4);
    }

    #[test]
    fn negative_indices_crlf_and_no_final_newline() {
        let text = "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf -3 -2 -1";
        let scene = load(text).unwrap();
        assert_eq!(scene.polygons().len(), 1);
        assert!((scene.polygons()[0].area() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_line() {
        let e = load("v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n").unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.to_string().starts_with("test.obj:3: "), "{e}");
        let e = load("v 0 0 0\n").unwrap_err();
        assert!(matches!(e.kind, LoadErrorKind::NoFaces), "{e}");
    }

    #[test]
    fn encodings() {
        assert!(matches!(
            decode_text(&[0xFF, 0xFE, b'v', 0]),
            Err((_, LoadErrorKind::Utf16))
        ));
        assert!(matches!(
            decode_text(b"v\x000\x00 \x000\x00"),
            Err((_, LoadErrorKind::Utf16))
        ));
        assert!(matches!(
            decode_text(b"v 0 0 0\n\xC3\x28\n"),
            Err((Some(2), LoadErrorKind::NotUtf8))
        ));
        assert_eq!(decode_text(b"\xEF\xBB\xBFv 0 0 0").unwrap(), "v 0 0 0");
        assert!(matches!(
            decode_text(b"\x7fELF\x02\x01\x01\x00\x00\x00\x00\x00\x00"),
            Err((_, LoadErrorKind::Binary))
        ));
    }
}
