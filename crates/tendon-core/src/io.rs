//! File output that is whole or absent: write to a temporary file beside the target, then rename
//! ([`write_atomic`] for bytes at hand, [`AtomicFile`] for a file streamed while it is made).

use crate::error::{Result, TendonError};
use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically (temporary file in the same directory, fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes).map_err(|e| f.error(e))?;
    f.commit()
}

/// A file written whole or not at all, streamed: the bytes go to a temporary file beside
/// `path` (buffered), and [`AtomicFile::commit`] syncs it and renames it to `path`. Dropped
/// without a commit (an error, a panic), it removes the temporary file and leaves `path` as it
/// was. With [`AtomicFile::sync_every`] the data already written is also handed to the disk
/// every so many bytes, so the final sync has little left to wait for.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    file: Option<BufWriter<File>>,
    written: u64,
    synced: u64,
    sync_every: Option<u64>,
}

impl AtomicFile {
    /// The temporary file of `path` while it is written: `.NAME.tmpPID` in the same directory
    /// (for a process that must remove it itself when it exits without unwinding).
    pub fn temporary_path(path: &Path) -> Result<PathBuf> {
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let file_name = path.file_name().ok_or_else(|| {
            TendonError::InvalidArgument(format!("{}: not a file path", path.display()))
        })?;
        Ok(dir.join(format!(
            ".{}.tmp{}",
            file_name.to_string_lossy(),
            std::process::id()
        )))
    }

    /// Creates the temporary file for `path` ([`AtomicFile::temporary_path`]).
    pub fn create(path: &Path) -> Result<AtomicFile> {
        let tmp = Self::temporary_path(path)?;
        let file = File::create(&tmp).map_err(|e| io_error(path, e))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp,
            file: Some(BufWriter::with_capacity(1 << 16, file)),
            written: 0,
            synced: 0,
            sync_every: None,
        })
    }

    /// Also syncs the data written so far whenever another `bytes` bytes have been written.
    pub fn sync_every(mut self, bytes: u64) -> AtomicFile {
        self.sync_every = Some(bytes.max(1));
        self
    }

    /// The target path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The error of an I/O failure on this file, naming its target path.
    pub fn error(&self, e: std::io::Error) -> TendonError {
        io_error(&self.path, e)
    }

    fn inner(&mut self) -> &mut BufWriter<File> {
        self.file.as_mut().expect("present until commit")
    }

    /// Flushes, syncs and renames the file to its target path.
    pub fn commit(mut self) -> Result<()> {
        let mut w = self.file.take().expect("present until commit");
        let result = (|| {
            w.flush()?;
            w.get_ref().sync_all()?;
            std::fs::rename(&self.tmp, &self.path)
        })();
        drop(w);
        if let Err(e) = result {
            let _ = std::fs::remove_file(&self.tmp);
            return Err(io_error(&self.path, e));
        }
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner().write(buf)?;
        self.written += n as u64;
        if let Some(every) = self.sync_every
            && self.written - self.synced >= every
        {
            let w = self.inner();
            w.flush()?;
            w.get_ref().sync_data()?;
            self.synced = self.written;
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner().flush()
    }
}

impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.inner().seek(pos)
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

fn io_error(path: &Path, e: std::io::Error) -> TendonError {
    TendonError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("tendon-io-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// A streamed file appears only at its commit, with every byte (also those rewritten after
    /// a seek, as the MCAP writer does), and periodic syncs change nothing in it.
    #[test]
    fn an_atomic_file_appears_whole_at_its_commit() {
        let d = scratch_dir("commit");
        let path = d.join("out.bin");
        std::fs::write(&path, b"old").unwrap();
        let mut f = AtomicFile::create(&path).unwrap().sync_every(1000);
        let data: Vec<u8> = (0..10_000u32).map(|i| (i % 251) as u8).collect();
        f.write_all(&data).unwrap();
        f.seek(SeekFrom::Start(2)).unwrap();
        f.write_all(b"XY").unwrap();
        f.seek(SeekFrom::End(0)).unwrap();
        f.write_all(b"end").unwrap();
        assert_eq!(
            std::fs::read(&path).unwrap(),
            b"old",
            "not before the commit"
        );
        f.commit().unwrap();
        let mut want = data.clone();
        want[2..4].copy_from_slice(b"XY");
        want.extend_from_slice(b"end");
        assert_eq!(std::fs::read(&path).unwrap(), want);
        assert_eq!(entries(&d), ["out.bin"]);
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// Dropped without a commit (an error on the way), the file leaves nothing behind and the
    /// target as it was.
    #[test]
    fn an_uncommitted_atomic_file_leaves_nothing() {
        let d = scratch_dir("drop");
        let path = d.join("out.bin");
        std::fs::write(&path, b"old").unwrap();
        let mut f = AtomicFile::create(&path).unwrap();
        f.write_all(&[7; 100_000]).unwrap();
        assert_eq!(
            entries(&d).len(),
            2,
            "the temporary file exists while it is written"
        );
        drop(f);
        assert_eq!(entries(&d), ["out.bin"]);
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        let err = AtomicFile::create(&d.join("missing").join("x")).unwrap_err();
        assert!(err.to_string().contains("missing"), "{err}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
