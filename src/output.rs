//! Writing images: PNG through the `image` crate, atomically.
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
