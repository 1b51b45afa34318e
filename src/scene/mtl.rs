//! Material libraries (MTL): read through tobj, after a check that keeps tobj from
//! panicking, with every problem turned into a warning.

use std::path::Path;

use super::Material;

/// The largest material library read: 64 MiB.
pub const MAX_MTL_BYTES: u64 = 64 << 20;

/// The outcome of loading one material library: its materials (possibly none) and
/// warnings naming the file and line of anything wrong.
pub(crate) struct MtlLoad {
    pub result: tobj::MTLLoadResult,
    pub warnings: Vec<String>,
}

/// Loads the material library at `path` for tobj's material loader.
///
/// A missing or broken library is not an error for the scene: its faces fall back to the
/// default material. The failure comes back as a warning and as tobj's error value.
pub(crate) fn load_library(path: &Path) -> MtlLoad {
    let shown = path.display();
    let failed = |message: String| MtlLoad {
        result: Err(tobj::LoadError::OpenFileFailed),
        warnings: vec![format!(
            "{shown}: {message}; faces using its materials are drawn in the default grey"
        )],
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
    let result = tobj::load_mtl_buf(&mut text.as_bytes());
    let warnings = match &result {
        Ok(_) => Vec::new(),
        Err(e) => vec![format!("{shown}: cannot parse material library ({e})")],
    };
    MtlLoad { result, warnings }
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

/// Our material from tobj's: the diffuse colour, clamped to `[0, 1]`; a missing or
/// non-finite `Kd` gives the default grey and a warning.
pub(crate) fn convert(material: &tobj::Material, warnings: &mut Vec<String>) -> Material {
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
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_short_colour_lines() {
        assert_eq!(
            first_short_colour("newmtl a\nKd 1 0 0\nKs 1 1\n"),
            Some((3, "Ks"))
        );
        assert_eq!(first_short_colour("newmtl a\nKd 1 0 0\n"), None);
    }
}
