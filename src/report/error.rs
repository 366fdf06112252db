//! Errors of the report module. Every message names the file concerned and the fix.

use std::path::PathBuf;

/// What went wrong while writing or reading report files.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file-system operation failed.
    #[error("could not {action} `{}`: {source}; check that the output folder exists, is writable and has free space (choose another one with --out DIR)", path.display())]
    Io {
        /// What was being done ("create", "write", "rename", ...).
        action: &'static str,
        /// The file or folder concerned.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },

    /// The columns of a time series are not usable.
    #[error("time series `{}`: {problem} (columns given: `{found}`); the header must start with `time_s,force_n,penetration_m`, name each column once, without commas, quotes or line breaks", path.display())]
    BadColumns {
        /// The CSV file concerned.
        path: PathBuf,
        /// The columns that were given, comma separated.
        found: String,
        /// What is wrong with them.
        problem: String,
    },

    /// A row of a time series has the wrong number of values.
    #[error("time series `{}`: a row has {got} values but the header has {expected} columns; push exactly one value per column", path.display())]
    RowLength {
        /// The CSV file concerned.
        path: PathBuf,
        /// Number of columns in the header.
        expected: usize,
        /// Number of values in the row.
        got: usize,
    },

    /// A CSV file could not be parsed back.
    #[error("time series `{}`, line {line}: {message}; the file must be a comma-separated table with one header line, as written by SeriesWriter", path.display())]
    CsvParse {
        /// The CSV file concerned.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What was wrong.
        message: String,
    },

    /// JSON encoding or decoding failed.
    #[error("report `{}`: {source}; the file must be a report.json written by icecrush (regenerate it with `icecrush-impact run` or `plan`)", path.display())]
    Json {
        /// The JSON file concerned.
        path: PathBuf,
        /// The serde_json error.
        #[source]
        source: serde_json::Error,
    },

    /// A plot could not be drawn or encoded.
    #[error("could not draw plot `{}`: {message}; check that the output folder is writable and the series hold finite values", path.display())]
    Plot {
        /// The PNG file concerned.
        path: PathBuf,
        /// The plotting library's message.
        message: String,
    },

    /// The embedded font could not be registered.
    #[error("could not register the embedded plot font (assets/DejaVuSans.ttf): {message}; rebuild icecrush with an intact assets/DejaVuSans.ttf")]
    Font {
        /// What went wrong.
        message: String,
    },

    /// A pressure map's arrays do not match its grid size.
    #[error("pressure map of stage `{stage}` at t = {time_s} s: {message}; give nx*ny pressures (row-major, y outer) and as many hard flags, with dx_m, dy_m > 0")]
    MapShape {
        /// Stage the map belongs to.
        stage: String,
        /// Time of the map, s.
        time_s: f64,
        /// What does not match.
        message: String,
    },
}

impl ReportError {
    /// Shorthand for an [`ReportError::Io`].
    pub fn io(action: &'static str, path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            action,
            path: path.into(),
            source,
        }
    }
}
