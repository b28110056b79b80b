//! Writing results: to standard output, or atomically to a file (a temporary
//! file in the same folder, renamed into place), so a failed run never leaves
//! a partial file behind.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// The temporary sibling of `path` that is renamed into place: unique
/// within the process too, so two outputs of one run never share one.
fn temp_path(path: &Path) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.{n}.tmp", std::process::id()))
}

/// Where an output really goes. A device, pipe or anything under `/dev`
/// or `/proc` (`/dev/stdout` is a link to `/proc/self/fd/1`, which may be
/// a redirected file) is written in place, appending, since renaming over
/// it would replace the device or the link for every process. A symbolic
/// link to an ordinary file is followed, so the file, not the link, is
/// replaced.
fn resolve(path: &Path) -> (PathBuf, bool) {
    let system = |p: &Path| p.starts_with("/dev") || p.starts_with("/proc");
    let special = |p: &Path| fs::metadata(p).is_ok_and(|m| !m.is_file() && !m.is_dir());
    let is_link = fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    if special(path) || (is_link && system(path)) {
        return (path.to_path_buf(), true);
    }
    if is_link {
        if let Ok(real) = fs::canonicalize(path) {
            return if system(&real) || special(&real) {
                (path.to_path_buf(), true)
            } else {
                (real, false)
            };
        }
    }
    (path.to_path_buf(), false)
}

/// A file written to its temporary sibling but not yet in place. Several
/// outputs of one run (CSV, JSON, PNG) are staged first and committed
/// together, so a run that fails on any of them leaves none behind.
#[must_use = "a staged file is removed unless it is committed"]
pub struct Staged {
    path: PathBuf,
    pending: Pending,
    committed: bool,
}

/// Where a staged output waits.
enum Pending {
    /// A temporary sibling, renamed over the target on commit.
    Temp(PathBuf),
    /// The bytes, for a target that is not a regular file (`/dev/null`,
    /// `/dev/stdout`, a FIFO): renaming over it would replace the device
    /// with a file, so it is written in place on commit.
    Direct(Vec<u8>),
}

impl Staged {
    /// The file this will become.
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// Puts the output in place.
    pub fn commit(mut self) -> io::Result<()> {
        match &self.pending {
            Pending::Temp(tmp) => fs::rename(tmp, &self.path)?,
            Pending::Direct(bytes) => fs::OpenOptions::new()
                .append(true)
                .open(&self.path)?
                .write_all(bytes)?,
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let (false, Pending::Temp(tmp)) = (self.committed, &self.pending) {
            // Best effort: the temporary file may already be gone.
            let _ = fs::remove_file(tmp);
        }
    }
}

/// Writes `body` to the temporary sibling of `path` (to memory when `path`
/// is an existing device or pipe); on error nothing is left behind.
pub fn stage<F>(path: &Path, body: F) -> io::Result<Staged>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let (path, in_place) = resolve(path);
    if in_place {
        let mut bytes = Vec::new();
        body(&mut bytes)?;
        return Ok(Staged {
            path,
            pending: Pending::Direct(bytes),
            committed: false,
        });
    }
    let tmp = temp_path(&path);
    let staged = Staged {
        path,
        pending: Pending::Temp(tmp.clone()),
        committed: false,
    };
    let mut w = BufWriter::new(fs::File::create(&tmp)?);
    body(&mut w)?;
    // Flushed, not synced: the rename already guarantees that a reader sees
    // the old file or the whole new one, which is what a failed run must
    // not break; an fsync per file (guarding only against a power cut)
    // doubled the cost of a fleet run.
    w.into_inner().map_err(|e| e.into_error())?;
    Ok(staged)
}

/// Writes `path` through `body`; on any error the temporary file is removed
/// and `path` is untouched (the tests' shorthand for [`stage`] and commit).
#[cfg(test)]
pub fn atomic<F>(path: &Path, body: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    stage(path, body)?.commit()
}

/// Writes to standard output; a closed pipe (`| head`) is not an error.
pub fn stdout<F>(body: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let out = io::stdout();
    let mut w = BufWriter::new(out.lock());
    match body(&mut w).and_then(|_| w.flush()) {
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        r => r,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn a_device_target_is_written_in_place_not_replaced() {
        // `-o /dev/null` must leave /dev/null a device: renaming a temporary
        // file over it would turn it into a regular file for every process.
        let null = Path::new("/dev/null");
        atomic(null, |w| w.write_all(b"discarded")).unwrap();
        let m = fs::metadata(null).unwrap();
        assert!(!m.is_file(), "/dev/null became a regular file");
        assert_eq!(fs::read(null).unwrap(), b"");
    }

    #[cfg(unix)]
    #[test]
    fn a_link_is_followed_not_replaced() {
        let dir = std::env::temp_dir().join(format!("vperf-link-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let (target, link) = (dir.join("target.csv"), dir.join("link.csv"));
        fs::write(&target, b"old").unwrap();
        std::os::unix::fs::symlink(&target, &link).unwrap();
        atomic(&link, |w| w.write_all(b"new")).unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read(&target).unwrap(), b"new");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failed_body_leaves_no_file() {
        let dir = std::env::temp_dir().join(format!("vperf-write-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let p = dir.join("out.csv");
        let r = atomic(&p, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("boom"))
        });
        assert!(r.is_err());
        assert!(!p.exists());
        assert_eq!(
            fs::read_dir(&dir).unwrap().count(),
            0,
            "temporary file left behind"
        );
        atomic(&p, |w| w.write_all(b"ok")).unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"ok");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn staged_file_appears_only_on_commit() {
        let dir = std::env::temp_dir().join(format!("vperf-stage-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a.csv"), dir.join("b.png"));
        let sa = stage(&a, |w| w.write_all(b"a")).unwrap();
        assert!(!a.exists(), "visible before commit");
        // Dropped uncommitted (a later output failed): nothing remains.
        drop(sa);
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
        let sa = stage(&a, |w| w.write_all(b"a")).unwrap();
        let sb = stage(&b, |w| w.write_all(b"b")).unwrap();
        sa.commit().unwrap();
        sb.commit().unwrap();
        assert_eq!(fs::read(&a).unwrap(), b"a");
        assert_eq!(fs::read(&b).unwrap(), b"b");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 2);
        fs::remove_dir_all(&dir).unwrap();
    }
}
