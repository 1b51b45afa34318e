//! A line-by-line check of OBJ text before it goes to tobj.
//!
//! tobj parses the file, but it reports *what* went wrong without saying *where*, accepts
//! `nan` and `inf` as coordinates, and treats `l` statements with three indices as faces.
//! This scan runs first and (1) rejects bad numbers, non-finite coordinates and out-of-range
//! indices with the line they are on, and (2) records the kind of each face-like statement
//! in order, so the loader can give each `f` statement its face id and skip `l` statements.

use super::LoadErrorKind;

/// Which statement produced one of tobj's faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FaceKind {
    /// An `f` statement: a face, which gets the next face id.
    Face,
    /// An `l` statement: a line, not a face.
    Line,
}

/// One `f` or `l` statement: its kind and 1-based line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Statement {
    pub kind: FaceKind,
    pub line: usize,
}

/// What the scan found: every `f`/`l` statement in file order.
#[derive(Clone, Debug, Default)]
pub(crate) struct ObjScan {
    pub statements: Vec<Statement>,
}

/// A problem found by the scan, with its 1-based line.
#[derive(Debug)]
pub(crate) struct ScanError {
    pub line: usize,
    pub kind: LoadErrorKind,
}

/// How many vertices, texture coordinates and normals have been seen so far.
#[derive(Clone, Copy, Debug, Default)]
struct Counts {
    vertices: usize,
    texcoords: usize,
    normals: usize,
}

/// Scans OBJ text. Lines are split as `BufRead::lines` splits them (on `\n`, dropping a
/// trailing `\r`), so line numbers match what tobj reads.
pub(crate) fn scan(text: &str) -> Result<ObjScan, ScanError> {
    let totals = count_all(text);
    let mut seen = Counts::default();
    let mut result = ObjScan::default();
    for (index, line) in text.split('\n').enumerate() {
        let line_no = index + 1;
        let at = |kind| ScanError {
            line: line_no,
            kind,
        };
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                check_vertex(words).map_err(at)?;
                seen.vertices += 1;
            }
            Some("vt") => {
                check_floats(words, 2).map_err(at)?;
                seen.texcoords += 1;
            }
            Some("vn") => {
                check_floats(words, 3).map_err(at)?;
                seen.normals += 1;
            }
            Some(keyword @ ("f" | "l")) => {
                check_indices(words, seen, totals).map_err(at)?;
                let kind = if keyword == "f" {
                    FaceKind::Face
                } else {
                    FaceKind::Line
                };
                result.statements.push(Statement {
                    kind,
                    line: line_no,
                });
            }
            _ => {}
        }
    }
    Ok(result)
}

fn count_all(text: &str) -> Counts {
    let mut counts = Counts::default();
    for line in text.split('\n') {
        match line.split_whitespace().next() {
            Some("v") => counts.vertices += 1,
            Some("vt") => counts.texcoords += 1,
            Some("vn") => counts.normals += 1,
            _ => {}
        }
    }
    counts
}

fn parse_float(word: &str) -> Result<f64, LoadErrorKind> {
    word.parse::<f64>()
        .map_err(|_| LoadErrorKind::MalformedNumber(word.to_owned()))
}

/// `v x y z [w | r g b]`: three finite coordinates, an optional non-zero finite w, or a
/// colour (ignored).
fn check_vertex<'a>(words: impl Iterator<Item = &'a str>) -> Result<(), LoadErrorKind> {
    let words: Vec<&str> = words.collect();
    if !matches!(words.len(), 3 | 4 | 6) {
        return Err(LoadErrorKind::VertexArity(words.len()));
    }
    for word in &words[..3] {
        let value = parse_float(word)?;
        if !value.is_finite() {
            return Err(LoadErrorKind::NonFinite((*word).to_owned()));
        }
    }
    if let [_, _, _, w] = words[..] {
        let w = parse_float(w)?;
        if w == 0.0 {
            return Err(LoadErrorKind::ZeroW);
        }
        if !w.is_finite() {
            return Err(LoadErrorKind::NonFinite(w.to_string()));
        }
    }
    Ok(())
}

fn check_floats<'a>(
    words: impl Iterator<Item = &'a str>,
    count: usize,
) -> Result<(), LoadErrorKind> {
    let mut found = 0;
    for word in words.take(count) {
        parse_float(word)?;
        found += 1;
    }
    if found < count {
        return Err(LoadErrorKind::MalformedNumber(format!(
            "{found} values where {count} are needed"
        )));
    }
    Ok(())
}

/// Each word is `v`, `v/vt`, `v//vn` or `v/vt/vn` with 1-based or negative (relative)
/// indices, resolved the way tobj resolves them.
fn check_indices<'a>(
    words: impl Iterator<Item = &'a str>,
    seen: Counts,
    totals: Counts,
) -> Result<(), LoadErrorKind> {
    for word in words {
        let parts: Vec<&str> = word.split('/').collect();
        if parts.len() > 3 || parts[0].is_empty() {
            return Err(LoadErrorKind::MalformedIndex(word.to_owned()));
        }
        let kinds = [
            ("vertex", seen.vertices, totals.vertices),
            ("texture coordinate", seen.texcoords, totals.texcoords),
            ("normal", seen.normals, totals.normals),
        ];
        for (part, (what, so_far, total)) in parts.iter().zip(kinds) {
            if part.is_empty() {
                continue;
            }
            let index: i64 = part
                .parse()
                .map_err(|_| LoadErrorKind::MalformedIndex(word.to_owned()))?;
            check_index(index, what, so_far, total)?;
        }
    }
    Ok(())
}

/// A positive index may point anywhere in the file (tobj resolves them after reading);
/// a negative one counts back from the entries read so far; zero is never valid.
fn check_index(
    index: i64,
    what: &'static str,
    so_far: usize,
    total: usize,
) -> Result<(), LoadErrorKind> {
    let ok = match index {
        0 => false,
        i if i > 0 => i.unsigned_abs() <= total as u64,
        i => i.unsigned_abs() <= so_far as u64,
    };
    if ok {
        Ok(())
    } else {
        let count = if index < 0 { so_far } else { total };
        Err(LoadErrorKind::IndexOutOfRange { what, index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err_line(text: &str) -> (usize, String) {
        let e = scan(text).unwrap_err();
        (e.line, e.kind.to_string())
    }

    #[test]
    fn records_faces_and_lines_in_order() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2 3\r\nf -3 -2 -1\n";
        let s = scan(text).unwrap();
        let kinds: Vec<_> = s.statements.iter().map(|s| (s.kind, s.line)).collect();
        assert_eq!(
            kinds,
            [
                (FaceKind::Face, 4),
                (FaceKind::Line, 5),
                (FaceKind::Face, 6)
            ]
        );
    }

    #[test]
    fn reports_the_line_of_each_problem() {
        assert_eq!(err_line("v 0 0 0\nv 1 x 0\n").0, 2);
        let (line, msg) = err_line("v 0 0 0\nv nan 0 0\n");
        assert_eq!(line, 2);
        assert!(msg.contains("not finite"), "{msg}");
        assert_eq!(err_line("v 0 0 0\nv inf 0 0\n").0, 2);
        let (line, msg) = err_line("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n");
        assert_eq!(line, 5);
        assert!(msg.contains("out of range"), "{msg}");
        assert_eq!(err_line("v 0 0 0\nf 1 -2 1\n").0, 2);
        assert_eq!(err_line("v 0 0 0\nf 0 1 1\n").0, 2);
        assert_eq!(err_line("v 0 0 0\nf 1/2/3/4 1 1\n").0, 2);
        assert_eq!(err_line("v 0 0 0\nf 1/1 1 1\n").0, 2);
        assert_eq!(err_line("v 0 0\n").0, 1);
        assert_eq!(err_line("v 0 0 0 0\n").0, 1);
    }

    #[test]
    fn accepts_texture_and_normal_indices_in_range() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2//1 3/1\n";
        assert_eq!(scan(text).unwrap().statements.len(), 1);
    }
}
