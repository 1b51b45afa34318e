//! Reading scene files without trusting them: regular files of bounded size only.

use std::path::Path;

/// Reads a regular file of at most `limit` bytes. Devices, pipes and directories are
/// refused (`/dev/zero` would never end), and so are larger files, before reading them.
pub(super) fn read_bounded(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let file = std::fs::File::open(path)?;
    let metadata = file.metadata()?;
    if !metadata.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    if metadata.len() > limit {
        return Err(std::io::Error::other(format!(
            "the file is {} bytes; the limit is {limit}",
            metadata.len()
        )));
    }
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    // `take` guards against a file that grows while it is read.
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::other(format!(
            "the file grew past the limit of {limit} bytes"
        )));
    }
    Ok(bytes)
}
