//! Writing images: PNG through the `image` crate, SVG and PDF from [`crate::vector`], all
//! atomically.
//!
//! The picture goes to a temporary file beside the target, which is renamed over the
//! target only once fully written, so a failure never leaves a partial file behind.

use std::io::Write;
use std::path::{Path, PathBuf};

use tiny_skia::Pixmap;

/// An image could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{}: cannot write: {source}", path.display())]
pub struct OutputError {
    /// The file that could not be written.
    pub path: PathBuf,
    /// Why.
    #[source]
    pub source: std::io::Error,
}

/// The file formats a picture can be written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ImageFormat {
    /// Pixels, from the canvas.
    Png,
    /// Vectors: an SVG document.
    Svg,
    /// Vectors: a one-page PDF.
    Pdf,
}

/// No format could be chosen for an output path.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FormatError {
    /// The extension names no format and none was given.
    #[error("{}: unknown image format (use .png, .svg or .pdf, or give --format)", .0.display())]
    Unknown(PathBuf),
    /// The extension names one format and `--format` another.
    #[error("{}: the extension says {extension} but --format says {given}", path.display())]
    Conflict {
        /// The output path.
        path: PathBuf,
        /// The format its extension names.
        extension: ImageFormat,
        /// The format asked for.
        given: ImageFormat,
    },
}

impl ImageFormat {
    /// The format an extension names (any case), if any.
    #[must_use]
    pub fn from_extension(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "png" => Some(Self::Png),
            "svg" => Some(Self::Svg),
            "pdf" => Some(Self::Pdf),
            _ => None,
        }
    }

    /// The format to write `path` in: the one given, or the one its extension names.
    ///
    /// # Errors
    /// If neither names a format, or they name different ones.
    pub fn for_path(path: &Path, given: Option<Self>) -> Result<Self, FormatError> {
        match (Self::from_extension(path), given) {
            (Some(extension), Some(given)) if extension != given => Err(FormatError::Conflict {
                path: path.to_owned(),
                extension,
                given,
            }),
            (_, Some(format)) | (Some(format), None) => Ok(format),
            (None, None) => Err(FormatError::Unknown(path.to_owned())),
        }
    }

    /// The vector format, for SVG and PDF.
    #[must_use]
    pub fn vector(self) -> Option<crate::vector::VectorFormat> {
        match self {
            Self::Png => None,
            Self::Svg => Some(crate::vector::VectorFormat::Svg),
            Self::Pdf => Some(crate::vector::VectorFormat::Pdf),
        }
    }
}

impl std::fmt::Display for ImageFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Png => "png",
            Self::Svg => "svg",
            Self::Pdf => "pdf",
        })
    }
}

/// Writes a vector picture as SVG or PDF to `path`, atomically.
pub fn write_vector(
    picture: &crate::vector::VectorPicture,
    format: crate::vector::VectorFormat,
    path: &Path,
) -> Result<(), OutputError> {
    write_atomically(path, &crate::vector::encode(picture, format))
}

/// The pixmap as straight (not premultiplied) RGBA.
#[must_use]
pub fn to_rgba_image(pixmap: &Pixmap) -> image::RgbaImage {
    let mut data = Vec::with_capacity(pixmap.data().len());
    for p in pixmap.pixels() {
        let c = p.demultiply();
        data.extend_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
    }
    image::RgbaImage::from_raw(pixmap.width(), pixmap.height(), data)
        .unwrap_or_else(|| image::RgbaImage::new(pixmap.width(), pixmap.height()))
}

/// Writes the pixmap as PNG to `path`, atomically.
pub fn write_png(pixmap: &Pixmap, path: &Path) -> Result<(), OutputError> {
    write_rgba_image(&to_rgba_image(pixmap), path)
}

/// Writes straight RGBA pixels, `width` by `height`, as PNG to `path`, atomically.
pub fn write_rgba_png(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[u8],
) -> Result<(), OutputError> {
    let image =
        image::RgbaImage::from_raw(width, height, rgba.to_vec()).ok_or_else(|| OutputError {
            path: path.to_owned(),
            source: std::io::Error::other(format!(
                "{} bytes is not a {width}x{height} image",
                rgba.len()
            )),
        })?;
    write_rgba_image(&image, path)
}

fn write_rgba_image(rgba: &image::RgbaImage, path: &Path) -> Result<(), OutputError> {
    let mut bytes = Vec::new();
    rgba.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .map_err(|e| OutputError {
        path: path.to_owned(),
        source: std::io::Error::other(e),
    })?;
    write_atomically(path, &bytes)
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let error = |source| OutputError {
        path: path.to_owned(),
        source,
    };
    if path.is_dir() {
        return Err(error(std::io::Error::other("it is a directory")));
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    };
    let file_name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let temporary = dir.join(format!(".{file_name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result.map_err(error)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_comes_from_the_extension_or_the_flag_and_they_must_agree() {
        let path = Path::new;
        assert_eq!(
            ImageFormat::for_path(path("a.SVG"), None),
            Ok(ImageFormat::Svg)
        );
        assert_eq!(
            ImageFormat::for_path(path("a.pdf"), None),
            Ok(ImageFormat::Pdf)
        );
        assert_eq!(
            ImageFormat::for_path(path("figure"), Some(ImageFormat::Pdf)),
            Ok(ImageFormat::Pdf)
        );
        assert!(matches!(
            ImageFormat::for_path(path("a.jpg"), None),
            Err(FormatError::Unknown(_))
        ));
        assert!(matches!(
            ImageFormat::for_path(path("a.png"), Some(ImageFormat::Svg)),
            Err(FormatError::Conflict { .. })
        ));
    }
}
