//! The study crate's one error type: what went wrong, named so that a user can act
//! on it (the file, the key path, the operation), and typed so that a caller can
//! match the kind.

use std::path::PathBuf;

/// Every failure of `quadleg study` and `quadleg map`.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario that cannot be run as written: `origin` is its file, `message`
    /// names the key path (`fixed.control_period`) and what was expected.
    #[error("{origin}: {message}")]
    Scenario { origin: String, message: String },
    /// The model refused a configuration, or a run failed.
    #[error(transparent)]
    Model(#[from] quadleg_core::Error),
    /// One run of the study failed: `run` names it (controller, deviation, mass).
    #[error("{run}: {source}")]
    Run {
        run: String,
        #[source]
        source: quadleg_core::Error,
    },
    /// A run's ROS 2 bag could not be written.
    #[error("cannot write the recording {}: {message}", path.display())]
    Recording { path: PathBuf, message: String },
    /// A file-system operation failed: `op` says which, in words ("create the
    /// output directory", "write").
    #[error("cannot {op} {}: {source}", path.display())]
    Io {
        op: &'static str,
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The output directory holds something this command did not write, or is
    /// not a directory; nothing was run and nothing was changed.
    #[error("{}: {reason}", out.display())]
    OutputInTheWay { out: PathBuf, reason: String },
    /// The map's Parquet table could not be written.
    #[error("cannot write the Parquet table {}: {source}", path.display())]
    Parquet {
        path: PathBuf,
        #[source]
        source: parquet::errors::ParquetError,
    },
    /// A figure could not be drawn.
    #[error("cannot draw the figure {name}: {message}")]
    Figure { name: String, message: String },
    /// A map table given with `--table` is not this scenario's, or is unreadable.
    #[error("{}: {message}", path.display())]
    Table { path: PathBuf, message: String },
    /// A study's summary given with `quadleg map --study` is unreadable.
    #[error("{} is not a study's summary.json: {message}", path.display())]
    Summary { path: PathBuf, message: String },
    /// A summary or a plan could not be encoded as JSON.
    #[error("cannot encode JSON: {0}")]
    Json(#[from] serde_json::Error),
}

impl Error {
    /// An [`Error::Io`] maker for `map_err`: `op` and `path` say what failed.
    pub fn io(op: &'static str, path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { op, path, source }
    }
}
