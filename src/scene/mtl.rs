//! Material libraries (MTL): read through tobj, after a check that keeps tobj from
//! panicking. Opacity (`d`, or `Tr` = 1 - `d`) is read here, with the line of every
//! problem: a value outside 0..1 is clamped with a warning, a value that is not a number is
//! an error. Anything else wrong is a warning: the faces fall back to the default grey.

use std::collections::HashMap;
use std::path::Path;

use super::{LoadError, LoadErrorKind, Material, Opacity};

/// The largest material library read: 64 MiB.
pub const MAX_MTL_BYTES: u64 = 64 << 20;

/// The outcome of loading one material library: its materials (possibly none), their
/// opacities by name, and warnings naming the file and line of anything wrong.
pub(crate) struct MtlLoad {
    pub result: tobj::MTLLoadResult,
    pub opacities: HashMap<String, Opacity>,
    pub warnings: Vec<String>,
}

/// Loads the material library at `path` for tobj's material loader.
///
/// A missing or broken library is not an error for the scene: its faces fall back to the
/// default material. The failure comes back as a warning and as tobj's error value. An
/// opacity that is not a number is an error.
pub(crate) fn load_library(path: &Path) -> Result<MtlLoad, LoadError> {
    let shown = path.display();
    let failed = |message: String| {
        Ok(MtlLoad {
            result: Err(tobj::LoadError::OpenFileFailed),
            opacities: HashMap::new(),
            warnings: vec![format!(
                "{shown}: {message}; faces using its materials are drawn in the default grey"
            )],
        })
    };
    let bytes = match super::read::read_bounded(path, MAX_MTL_BYTES) {
        Ok(bytes) => bytes,
        Err(e) => return failed(format!("cannot read material library: {e}")),
    };
    let Ok(text) = std::str::from_utf8(&bytes) else {
        return failed("material library is not UTF-8 text".to_owned());
    };
    if let Some((line, keyword)) = first_short_colour(text) {
        return failed(format!(
            "line {line}: `{keyword}` needs three numbers; material library ignored"
        ));
    }
    let (opacities, mut warnings) = read_opacities(text, &shown.to_string())?;
    // tobj reads the rest; it would refuse the library over `d -halo 0.5`, read above.
    let without_opacity: String = text
        .split('\n')
        .filter(|line| !matches!(line.split_whitespace().next(), Some("d" | "Tr")))
        .flat_map(|line| [line, "\n"])
        .collect();
    let result = tobj::load_mtl_buf(&mut without_opacity.as_bytes());
    if let Err(e) = &result {
        warnings.push(format!("{shown}: cannot parse material library ({e})"));
    }
    Ok(MtlLoad {
        result,
        opacities,
        warnings,
    })
}

/// The opacity of every material of the library that sets one, by name, and warnings for
/// values outside 0..1 (clamped). `d` wins over `Tr` when a material has both.
fn read_opacities(
    text: &str,
    file: &str,
) -> Result<(HashMap<String, Opacity>, Vec<String>), LoadError> {
    let mut from_d: HashMap<String, Opacity> = HashMap::new();
    let mut from_tr: HashMap<String, Opacity> = HashMap::new();
    let mut warnings = Vec::new();
    let mut material: Option<String> = None;
    for (index, line) in text.split('\n').enumerate() {
        let trimmed = line.trim();
        let mut words = trimmed.split_whitespace();
        let keyword = words.next();
        if keyword == Some("newmtl") {
            // As tobj names it: the rest of the line.
            material = Some(trimmed["newmtl".len()..].trim().to_owned());
            continue;
        }
        let (Some(keyword @ ("d" | "Tr")), Some(name)) = (keyword, &material) else {
            continue;
        };
        let mut value = words.next();
        if keyword == "d" && value == Some("-halo") {
            value = words.next();
        }
        let line = index + 1;
        let opacity = parse_opacity(keyword, value, &mut |warning| {
            warnings.push(format!("{file}:{line}: {warning}"));
        })
        .map_err(|kind| LoadError::new(file, Some(line), kind))?;
        match keyword {
            "d" => from_d.insert(name.clone(), opacity),
            _ => from_tr.insert(name.clone(), opacity),
        };
    }
    from_tr.extend(from_d);
    Ok((from_tr, warnings))
}

/// The opacity one `d` or `Tr` statement gives (`Tr` is transparency, `1 - d`).
fn parse_opacity(
    keyword: &str,
    value: Option<&str>,
    warn: &mut dyn FnMut(String),
) -> Result<Opacity, LoadErrorKind> {
    let bad = || LoadErrorKind::BadOpacity {
        keyword: keyword.to_owned(),
        found: value.unwrap_or("nothing").to_owned(),
    };
    let number = value
        .and_then(|v| v.parse::<f32>().ok())
        .filter(|v| v.is_finite())
        .ok_or_else(bad)?;
    let clamped = number.clamp(0.0, 1.0);
    if clamped != number {
        warn(format!(
            "`{keyword}` {number} is outside 0..1; clamped to {clamped}"
        ));
    }
    let opacity = if keyword == "Tr" {
        1.0 - clamped
    } else {
        clamped
    };
    Opacity::new(opacity).ok_or_else(bad)
}

/// tobj's MTL parser panics on a colour line with fewer than three values; find the first.
fn first_short_colour(text: &str) -> Option<(usize, &str)> {
    text.split('\n').enumerate().find_map(|(i, line)| {
        let mut words = line.split_whitespace();
        let keyword = words.next()?;
        let is_colour = matches!(keyword, "Ka" | "Kd" | "Ks" | "Ke");
        (is_colour && words.count() < 3).then_some((i + 1, keyword))
    })
}

/// Our material from tobj's: the diffuse colour, clamped to `[0, 1]` (a missing or
/// non-finite `Kd` gives the default grey and a warning), and the opacity read for its name.
pub(crate) fn convert(
    material: &tobj::Material,
    opacities: &HashMap<String, Opacity>,
    warnings: &mut Vec<String>,
) -> Material {
    let diffuse = match material.diffuse {
        Some(kd) if kd.iter().all(|c| c.is_finite()) => kd.map(|c| c.clamp(0.0, 1.0) as f32),
        Some(_) => {
            warnings.push(format!(
                "material {:?}: Kd is not finite; using the default grey",
                material.name
            ));
            Material::DEFAULT_DIFFUSE
        }
        None => Material::DEFAULT_DIFFUSE,
    };
    Material {
        name: material.name.clone(),
        diffuse,
        opacity: opacities
            .get(&material.name)
            .copied()
            .unwrap_or(Opacity::OPAQUE),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opacities(text: &str) -> Result<(HashMap<String, Opacity>, Vec<String>), LoadError> {
        read_opacities(text, "glass.mtl")
    }

    #[test]
    fn opacity_is_d_or_one_minus_tr_and_d_wins() {
        let text = "newmtl a\nd 0.25\nnewmtl b\nTr 0.75\nnewmtl c\nTr 0.9\nd 0.5\n\
                    newmtl d\nd -halo 0.3\nnewmtl e\nKd 1 0 0\n";
        let (found, warnings) = opacities(text).unwrap();
        let get = |name: &str| found.get(name).map(|o| o.get());
        assert_eq!(get("a"), Some(0.25));
        assert_eq!(get("b"), Some(0.25));
        assert_eq!(get("c"), Some(0.5), "d wins over Tr, whatever the order");
        assert!((get("d").unwrap() - 0.3).abs() < 1e-6);
        assert_eq!(get("e"), None, "no statement: opaque");
        assert!(warnings.is_empty(), "{warnings:?}");
    }

    #[test]
    fn out_of_range_is_clamped_with_a_warning_naming_the_line() {
        let (found, warnings) = opacities("newmtl a\nd 1.5\nnewmtl b\nTr -2\n").unwrap();
        assert_eq!(found["a"], Opacity::OPAQUE);
        assert_eq!(found["b"], Opacity::OPAQUE);
        assert_eq!(warnings.len(), 2);
        assert!(warnings[0].starts_with("glass.mtl:2: `d` 1.5 is outside 0..1"));
        assert!(warnings[1].starts_with("glass.mtl:4: `Tr` -2 is outside 0..1"));
    }

    #[test]
    fn a_value_that_is_not_a_number_is_an_error_naming_the_line() {
        for (text, found) in [
            ("newmtl a\nKd 1 1 1\nd half\n", "half"),
            ("newmtl a\nd\n", "nothing"),
            ("newmtl a\nd nan\n", "nan"),
            ("newmtl a\nTr inf\n", "inf"),
        ] {
            let error = opacities(text).expect_err(text).to_string();
            assert!(error.starts_with("glass.mtl:"), "{error}");
            assert!(error.contains(&format!("found {found:?}")), "{error}");
        }
        let error = opacities("newmtl a\nKd 1 1 1\nd half\n").unwrap_err();
        assert_eq!(error.line, Some(3));
    }

    #[test]
    fn finds_short_colour_lines() {
        assert_eq!(
            first_short_colour("newmtl a\nKd 1 0 0\nKs 1 1\n"),
            Some((3, "Ks"))
        );
        assert_eq!(first_short_colour("newmtl a\nKd 1 0 0\n"), None);
    }
}
