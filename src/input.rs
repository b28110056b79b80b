//! Reading input files with a size limit: a vehicle file is a few
//! kilobytes and a torque curve of 10,000 points a quarter of a megabyte,
//! so anything larger than [`MAX_INPUT_BYTES`] is refused after reading
//! just past the limit, never read whole (`/dev/zero`, a log file named by
//! mistake).

use std::io::{self, Read};
use std::path::Path;

/// The largest input file vperf reads: 4 MiB.
pub const MAX_INPUT_BYTES: u64 = 4 << 20;

/// The text of the limit for messages.
pub(crate) const LIMIT_TEXT: &str = "4 MiB";

/// Why an input could not be read.
#[derive(Debug)]
pub(crate) enum ReadError {
    /// The reader failed.
    Io(io::Error),
    /// More than [`MAX_INPUT_BYTES`].
    TooLarge,
}

/// Everything `r` gives, up to [`MAX_INPUT_BYTES`].
pub(crate) fn read_limited(r: impl Read) -> Result<Vec<u8>, ReadError> {
    let mut bytes = Vec::new();
    r.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(ReadError::TooLarge);
    }
    Ok(bytes)
}

/// The file at `path`, up to [`MAX_INPUT_BYTES`].
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, ReadError> {
    read_limited(std::fs::File::open(path).map_err(ReadError::Io)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_input_is_refused_after_the_limit() {
        // An endless reader of zeros, like /dev/zero: refused, and read
        // only to one byte past the limit.
        let endless = io::repeat(0);
        assert!(matches!(read_limited(endless), Err(ReadError::TooLarge)));
        let at_limit = io::repeat(b'x').take(MAX_INPUT_BYTES);
        assert_eq!(
            read_limited(at_limit).unwrap().len() as u64,
            MAX_INPUT_BYTES
        );
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn dev_zero_is_refused() {
        assert!(matches!(
            read_file(Path::new("/dev/zero")),
            Err(ReadError::TooLarge)
        ));
    }
}
