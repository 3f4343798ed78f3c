//! Writing output files: atomically (a temporary file renamed into place, so that no
//! half-written output is left), and the output directory.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Writes `contents` to `path` atomically: a temporary file in the same directory, then a
/// rename, so an interrupted run never leaves a half-written file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let io = |e: std::io::Error| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(dir) = dir {
        create_output_dir(dir)?;
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let tmp: PathBuf = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(contents)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// Creates the output directory `dir` (and its parents); a file in the way is named as
/// such ("is a file, not a directory"), not as the operating system's "File exists".
pub fn create_output_dir(dir: &Path) -> Result<()> {
    if let Some(file) = dir.ancestors().find(|a| a.is_file()) {
        return Err(Error::Io {
            path: dir.to_path_buf(),
            message: if file == dir {
                "is a file, not a directory: give --out a directory (new or existing)".into()
            } else {
                format!(
                    "cannot be created: {} is a file, not a directory",
                    file.display()
                )
            },
        });
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::Io {
        path: dir.to_path_buf(),
        message: format!("cannot create the directory: {e}"),
    })
}
