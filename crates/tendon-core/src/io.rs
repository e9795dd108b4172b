//! File output that is whole or absent: write to a temporary file beside the target, then rename.

use crate::error::{Result, TendonError};
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically (temporary file in the same directory, fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io_err = |e: std::io::Error| TendonError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let file_name = path.file_name().ok_or_else(|| {
        TendonError::InvalidArgument(format!("{}: not a file path", path.display()))
    })?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io_err)
}

/// Checks, before long work starts, that `path` can be written later as a file (`dir` false) or
/// created and filled as a directory (`dir` true): its nearest existing ancestor is a directory
/// where a probe file can be created (and is removed at once), and the path is not an existing
/// directory (for a file) or an existing non-directory (for a directory). Leaves nothing behind.
pub fn check_writable(path: &Path, dir: bool) -> Result<()> {
    let fail = |message: String| TendonError::Io {
        path: path.display().to_string(),
        message,
    };
    if path.as_os_str().is_empty() {
        return Err(fail("empty path".into()));
    }
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() && !dir => return Err(fail("is a directory".into())),
        Ok(m) if !m.is_dir() && dir => return Err(fail("exists and is not a directory".into())),
        _ => {}
    }
    if !dir && path.file_name().is_none() {
        return Err(fail("not a file path".into()));
    }
    let start = if dir { Some(path) } else { path.parent() };
    let mut base = start
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    while !base.exists() {
        base = match base.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
    }
    if !base.is_dir() {
        return Err(fail(format!("{} is not a directory", base.display())));
    }
    let probe = base.join(format!(".tendon-probe{}", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(fail(format!("cannot write in {}: {e}", base.display()))),
    }
}

#[cfg(test)]
mod check_tests {
    use super::check_writable;
    use std::path::Path;

    #[test]
    fn unwritable_places_are_refused_and_nothing_is_left() {
        let tmp = std::env::temp_dir().join(format!("tendon-io-check-{}", std::process::id()));
        std::fs::create_dir_all(&tmp).unwrap();
        assert!(check_writable(&tmp.join("run.mcap"), false).is_ok());
        assert!(check_writable(&tmp.join("a/b/plots"), true).is_ok());
        assert!(!tmp.join("a").exists(), "no directory created");
        assert!(
            check_writable(&tmp, false).is_err(),
            "a directory is no file"
        );
        std::fs::write(tmp.join("f"), b"x").unwrap();
        assert!(check_writable(&tmp.join("f"), true).is_err());
        assert!(check_writable(&tmp.join("f/run.mcap"), false).is_err());
        assert_eq!(std::fs::read_dir(&tmp).unwrap().count(), 1, "only f");
        assert!(check_writable(Path::new("/proc/x/run.mcap"), false).is_err());
        assert!(check_writable(Path::new("/proc/x"), true).is_err());
        std::fs::remove_dir_all(&tmp).unwrap();
    }
}
