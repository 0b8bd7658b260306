//! Reading the text files users give (scenes, material files, DMTA and profile CSV) without
//! trusting them: only regular files, at most [`MAX_INPUT_BYTES`], so `/dev/zero`, a FIFO or a
//! mistaken multi-gigabyte file is refused with a message instead of filling memory.

use std::io::{Error, ErrorKind, Read};
use std::path::Path;

/// Largest input file read: 256 MB (a 40-term material file is 3 kB, a dense DMTA set 1 MB).
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// The text of the regular file `path`, at most [`MAX_INPUT_BYTES`] long.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(Error::new(ErrorKind::InvalidInput, "not a regular file"));
    }
    let too_large = || {
        Error::new(
            ErrorKind::InvalidData,
            format!("larger than the {} MB an input file may be", MAX_INPUT_BYTES >> 20),
        )
    };
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_large());
    }
    let mut text = String::new();
    std::fs::File::open(path)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_string(&mut text)?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_large());
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_are_read() {
        let e = read_text(Path::new("/dev/zero")).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
        assert!(read_text(Path::new("/")).is_err());
        assert!(read_text(Path::new("/no/such/file")).is_err());
        let here = concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml");
        assert!(read_text(Path::new(here)).unwrap().contains("fe-core"));
    }
}
