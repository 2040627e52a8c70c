//! Outputs of a run: the CSV tables (`csv`), `summary.json` (`json`), the SVG figures
//! (`plot`), the self-contained HTML report (`html`), their rewriting in the case's units
//! (`units`, `--output-units case`), and the writing of files.

pub mod csv;
pub mod html;
pub mod json;
pub mod outputs;
pub mod plot;
pub mod units;

pub use json::Summary;

use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
#[error("{path}: cannot write: {message}")]
pub struct OutputError {
    pub path: PathBuf,
    pub message: String,
}

/// A file that could not be written, as the crate's error (its one line).
impl From<OutputError> for crate::Error {
    fn from(e: OutputError) -> crate::Error {
        crate::Error::Output(e.to_string())
    }
}

/// A figure that could not be drawn, as the crate's error (its one line).
impl From<plot::PlotError> for crate::Error {
    fn from(e: plot::PlotError) -> crate::Error {
        crate::Error::Output(e.to_string())
    }
}

/// Writes `text` to `dir/name`.
pub fn write_file(dir: &Path, name: &str, text: &str) -> Result<PathBuf, OutputError> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| OutputError {
        path: path.clone(),
        message: e.to_string(),
    })?;
    Ok(path)
}

/// Creates the output directory.
pub fn create_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|e| OutputError {
        path: dir.to_path_buf(),
        message: e.to_string(),
    })
}
