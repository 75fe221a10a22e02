//! Output files that appear whole or not at all.
//!
//! [`OutputFile`] writes to a temporary file in the destination's directory and renames it
//! over the destination in [`OutputFile::persist`], so a reader never sees half a file and
//! an interrupted run leaves nothing behind (the temporary file is removed on drop). An
//! existing destination is refused unless `force` is set, both when the file is opened
//! (to fail before a long run) and at the rename (without `force` the rename itself refuses
//! to replace a file that appeared meanwhile).

use std::fmt;
use std::fs::File;
use std::io;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

/// Why an output file could not be written.
#[derive(Debug)]
pub enum OutputError {
    /// The destination exists and `force` was not given.
    Exists {
        /// The destination.
        path: PathBuf,
    },
    /// The operating system refused a step.
    Io {
        /// The destination.
        path: PathBuf,
        /// What failed.
        source: io::Error,
    },
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Exists { path } => write!(
                f,
                "{} already exists (pass --force to overwrite it)",
                path.display()
            ),
            Self::Io { path, source } => write!(f, "cannot write {}: {source}", path.display()),
        }
    }
}

impl std::error::Error for OutputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Exists { .. } => None,
            Self::Io { source, .. } => Some(source),
        }
    }
}

/// A file being written to a temporary name beside its destination.
#[derive(Debug)]
pub struct OutputFile {
    temp: NamedTempFile,
    path: PathBuf,
    force: bool,
}

impl OutputFile {
    /// Opens a temporary file beside `path`; fails if `path` exists and `force` is false.
    pub fn create(path: &Path, force: bool) -> Result<Self, OutputError> {
        let io_error = |source| OutputError::Io {
            path: path.to_path_buf(),
            source,
        };
        if !force && path.symlink_metadata().is_ok() {
            return Err(OutputError::Exists {
                path: path.to_path_buf(),
            });
        }
        let file_name = path.file_name().ok_or_else(|| {
            io_error(io::Error::new(
                io::ErrorKind::InvalidInput,
                "the path names no file",
            ))
        })?;
        let dir = match path.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        };
        let mut prefix = std::ffi::OsString::from(".");
        prefix.push(file_name);
        prefix.push(".");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // A temporary file is private (0600); the output is an ordinary file (0666 less
        // the umask), as if it had been created directly.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let temp = builder.tempfile_in(dir).map_err(io_error)?;
        Ok(Self {
            temp,
            path: path.to_path_buf(),
            force,
        })
    }

    /// The destination.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary file, for writing.
    pub fn file_mut(&mut self) -> &mut File {
        self.temp.as_file_mut()
    }

    /// Flushes the data to disk and renames the temporary file to the destination.
    pub fn persist(self) -> Result<PathBuf, OutputError> {
        let path = self.path;
        if let Err(source) = self.temp.as_file().sync_all() {
            return Err(OutputError::Io { path, source });
        }
        let persisted = if self.force {
            self.temp.persist(&path)
        } else {
            self.temp.persist_noclobber(&path)
        };
        match persisted {
            Ok(_) => Ok(path),
            Err(e) if e.error.kind() == io::ErrorKind::AlreadyExists => {
                Err(OutputError::Exists { path })
            }
            Err(e) => Err(OutputError::Io {
                path,
                source: e.error,
            }),
        }
    }
}

impl io::Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.temp.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.temp.flush()
    }
}

impl io::Seek for OutputFile {
    fn seek(&mut self, pos: io::SeekFrom) -> io::Result<u64> {
        self.temp.seek(pos)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn temp_names(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .map(|entries| {
                entries
                    .filter_map(Result::ok)
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|name| name.ends_with(".tmp"))
                    .collect()
            })
            .unwrap_or_default()
    }

    #[test]
    fn persist_renames_the_temporary_file_into_place() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        let mut out = OutputFile::create(&path, false).unwrap();
        out.write_all(b"hello").unwrap();
        assert!(!path.exists(), "nothing at the destination before persist");
        assert_eq!(temp_names(dir.path()).len(), 1);
        out.persist().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"hello");
        assert!(temp_names(dir.path()).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn the_output_is_readable_by_others_like_any_new_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let reference = dir.path().join("plain.txt");
        std::fs::write(&reference, b"x").unwrap();
        let path = dir.path().join("out.txt");
        OutputFile::create(&path, false).unwrap().persist().unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&path), mode(&reference));
    }

    #[test]
    fn an_existing_file_is_refused_without_force_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, b"old").unwrap();
        let err = OutputFile::create(&path, false).unwrap_err();
        assert!(matches!(err, OutputError::Exists { .. }));
        assert!(err.to_string().contains("--force"), "{err}");
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
    }

    #[test]
    fn a_file_appearing_during_the_run_is_not_clobbered() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        let mut out = OutputFile::create(&path, false).unwrap();
        out.write_all(b"new").unwrap();
        std::fs::write(&path, b"old").unwrap();
        assert!(matches!(out.persist(), Err(OutputError::Exists { .. })));
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        assert!(temp_names(dir.path()).is_empty(), "temporary file removed");
    }

    #[test]
    fn force_overwrites() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, b"old").unwrap();
        let mut out = OutputFile::create(&path, true).unwrap();
        out.write_all(b"new").unwrap();
        out.persist().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
    }

    #[test]
    fn dropping_without_persist_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        drop(OutputFile::create(&path, false).unwrap());
        assert!(!path.exists());
        assert!(temp_names(dir.path()).is_empty());
    }

    #[test]
    fn a_missing_directory_names_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no/such/dir/out.txt");
        let err = OutputFile::create(&path, false).unwrap_err();
        assert!(matches!(err, OutputError::Io { .. }));
        assert!(err.to_string().contains("no/such/dir/out.txt"), "{err}");
    }
}
