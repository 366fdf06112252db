//! Time series: the in-memory [`Series`] and the streaming [`SeriesWriter`] CSV.

use super::atomic::{sync_parent, temp_path, write_atomic};
use super::error::ReportError;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The columns every stage CSV starts with, in this order.
pub const REQUIRED_COLUMNS: [&str; 3] = ["time_s", "force_n", "penetration_m"];

/// Name used in errors about a series that is not tied to a file.
const IN_MEMORY: &str = "(in-memory series)";

/// Checks that `columns` start with [`REQUIRED_COLUMNS`], are unique and CSV-safe.
pub fn validate_columns<S: AsRef<str>>(path: &Path, columns: &[S]) -> Result<(), ReportError> {
    let found = columns
        .iter()
        .map(|c| c.as_ref())
        .collect::<Vec<_>>()
        .join(",");
    let bad = |problem: String| ReportError::BadColumns {
        path: path.to_path_buf(),
        found: found.clone(),
        problem,
    };
    for (i, req) in REQUIRED_COLUMNS.iter().enumerate() {
        match columns.get(i) {
            Some(c) if c.as_ref() == *req => {}
            Some(c) => {
                return Err(bad(format!(
                    "column {} is `{}` but must be `{req}`",
                    i + 1,
                    c.as_ref()
                )))
            }
            None => return Err(bad(format!("column {} (`{req}`) is missing", i + 1))),
        }
    }
    for (i, c) in columns.iter().enumerate() {
        let c = c.as_ref();
        if c.is_empty() || c.contains([',', '"', '\n', '\r']) || c.trim() != c {
            return Err(bad(format!("column name `{c}` is empty or not CSV-safe")));
        }
        if columns[..i].iter().any(|o| o.as_ref() == c) {
            return Err(bad(format!("column `{c}` appears twice")));
        }
    }
    Ok(())
}

/// Samples of a time series kept in memory for plots, column-major:
/// `data[j][i]` is column `columns[j]` at sample `i`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Column names; the first three are `time_s,force_n,penetration_m`.
    pub columns: Vec<String>,
    /// One vector per column, all of the same length.
    pub data: Vec<Vec<f64>>,
}

/// Bounds of one stage read off its time series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesSummary {
    /// Largest finite force, N (NaN for an empty series).
    pub peak_force_n: f64,
    /// Time of the largest force, s.
    pub time_of_peak_s: f64,
    /// Trapezoidal time integral of the force, N s.
    pub impulse_ns: f64,
    /// Time from the first to the last sample whose force exceeds the threshold, s.
    pub contact_duration_s: f64,
    /// Largest penetration, m.
    pub max_penetration_m: f64,
    /// Largest `hard_area_m2`, m^2 (NaN when the column is absent).
    pub max_hard_area_m2: f64,
    /// Largest `soft_area_m2`, m^2 (NaN when the column is absent).
    pub max_soft_area_m2: f64,
}

fn finite_max(v: &[f64]) -> f64 {
    v.iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::NAN, |m, x| if m.is_nan() || x > m { x } else { m })
}

impl Series {
    /// An empty series with these columns (validated, see [`validate_columns`]).
    pub fn new<S: AsRef<str>>(columns: &[S]) -> Result<Self, ReportError> {
        validate_columns(Path::new(IN_MEMORY), columns)?;
        Ok(Self {
            columns: columns.iter().map(|c| c.as_ref().to_string()).collect(),
            data: vec![Vec::new(); columns.len()],
        })
    }

    /// Number of samples (rows).
    pub fn len(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of a column by name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// A column by name, or `None` when absent.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.index_of(name)
            .and_then(|j| self.data.get(j))
            .map(Vec::as_slice)
    }

    /// Appends one sample: one value per column, in column order.
    pub fn push_row(&mut self, row: &[f64]) -> Result<(), ReportError> {
        self.check_row(Path::new(IN_MEMORY), row)?;
        self.push_unchecked(row);
        Ok(())
    }

    fn check_row(&self, path: &Path, row: &[f64]) -> Result<(), ReportError> {
        if row.len() != self.columns.len() {
            return Err(ReportError::RowLength {
                path: path.to_path_buf(),
                expected: self.columns.len(),
                got: row.len(),
            });
        }
        Ok(())
    }

    fn push_unchecked(&mut self, row: &[f64]) {
        if self.data.len() != self.columns.len() {
            self.data.resize(self.columns.len(), Vec::new());
        }
        for (col, &v) in self.data.iter_mut().zip(row) {
            col.push(v);
        }
    }

    /// Peak, impulse, duration and maxima. A sample is "in contact" when its force
    /// exceeds `contact_threshold_n` (N).
    pub fn summary(&self, contact_threshold_n: f64) -> SeriesSummary {
        let empty: &[f64] = &[];
        let t = self.column("time_s").unwrap_or(empty);
        let f = self.column("force_n").unwrap_or(empty);
        let d = self.column("penetration_m").unwrap_or(empty);
        let n = t.len().min(f.len());
        let mut peak = f64::NAN;
        let mut t_peak = f64::NAN;
        let mut impulse = 0.0;
        let mut first = None;
        let mut last = None;
        for i in 0..n {
            if f[i].is_finite() && (peak.is_nan() || f[i] > peak) {
                peak = f[i];
                t_peak = t[i];
            }
            if i > 0 && f[i].is_finite() && f[i - 1].is_finite() {
                impulse += 0.5 * (f[i] + f[i - 1]) * (t[i] - t[i - 1]);
            }
            if f[i] > contact_threshold_n {
                first.get_or_insert(t[i]);
                last = Some(t[i]);
            }
        }
        let contact_duration_s = match (first, last) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        SeriesSummary {
            peak_force_n: peak,
            time_of_peak_s: t_peak,
            impulse_ns: impulse,
            contact_duration_s,
            max_penetration_m: finite_max(d),
            max_hard_area_m2: self.column("hard_area_m2").map_or(f64::NAN, finite_max),
            max_soft_area_m2: self.column("soft_area_m2").map_or(f64::NAN, finite_max),
        }
    }
}

/// Writes `v` so that it parses back to the same `f64`: plain decimal for
/// moderate magnitudes, exponent form otherwise; `NaN`, `inf`, `-inf` as Rust spells them.
fn write_f64<W: Write>(w: &mut W, v: f64) -> std::io::Result<()> {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&a) {
        write!(w, "{v}")
    } else {
        write!(w, "{v:e}")
    }
}

fn write_row<W: Write>(w: &mut W, row: &[f64]) -> std::io::Result<()> {
    for (j, &v) in row.iter().enumerate() {
        if j > 0 {
            w.write_all(b",")?;
        }
        write_f64(w, v)?;
    }
    w.write_all(b"\n")
}

/// Renders a whole series as CSV text (header line, then one line per sample).
pub fn series_to_csv(series: &Series) -> Vec<u8> {
    let mut out = Vec::with_capacity(32 * (series.len() + 1) * series.columns.len().max(1));
    out.extend_from_slice(series.columns.join(",").as_bytes());
    out.push(b'\n');
    let mut row = vec![0.0; series.columns.len()];
    for i in 0..series.len() {
        for (j, r) in row.iter_mut().enumerate() {
            *r = series
                .data
                .get(j)
                .and_then(|c| c.get(i))
                .copied()
                .unwrap_or(f64::NAN);
        }
        // Writing into a Vec cannot fail.
        let _ = write_row(&mut out, &row);
    }
    out
}

/// Writes a whole series to `path` atomically.
pub fn write_series_csv(path: &Path, series: &Series) -> Result<(), ReportError> {
    validate_columns(path, &series.columns)?;
    write_atomic(path, &series_to_csv(series))
}

/// Reads a CSV written by [`SeriesWriter`] or [`write_series_csv`].
pub fn read_series_csv(path: &Path) -> Result<Series, ReportError> {
    let text = fs::read_to_string(path).map_err(|e| ReportError::io("read", path, e))?;
    let mut lines = text.lines().enumerate();
    let header = match lines.next() {
        Some((_, h)) => h,
        None => {
            return Err(ReportError::CsvParse {
                path: path.to_path_buf(),
                line: 1,
                message: "the file is empty".into(),
            })
        }
    };
    let columns: Vec<&str> = header.split(',').collect();
    validate_columns(path, &columns)?;
    let mut series = Series {
        columns: columns.iter().map(|c| c.to_string()).collect(),
        data: vec![Vec::new(); columns.len()],
    };
    let mut row = Vec::with_capacity(columns.len());
    for (k, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        row.clear();
        for field in line.split(',') {
            let v: f64 = field.trim().parse().map_err(|_| ReportError::CsvParse {
                path: path.to_path_buf(),
                line: k + 1,
                message: format!("`{field}` is not a number"),
            })?;
            row.push(v);
        }
        if row.len() != columns.len() {
            return Err(ReportError::CsvParse {
                path: path.to_path_buf(),
                line: k + 1,
                message: format!(
                    "{} values but the header has {} columns",
                    row.len(),
                    columns.len()
                ),
            });
        }
        series.push_unchecked(&row);
    }
    Ok(series)
}

/// Streams a time series to a CSV file while the run goes, and keeps the samples
/// in memory for the plots.
///
/// Rows go through a buffered writer into a temporary file next to the final one
/// (`.<name>.partial.<pid>`). [`SeriesWriter::finish`] flushes, fsyncs and renames it
/// to the final name. If the writer is dropped without `finish` (an error path, a
/// panic unwinding, an interrupted run), `Drop` flushes the rows written so far and
/// still moves them to the final name, so an aborted run leaves a readable partial CSV.
#[derive(Debug)]
pub struct SeriesWriter {
    path: PathBuf,
    tmp: PathBuf,
    out: Option<BufWriter<File>>,
    series: Series,
}

impl SeriesWriter {
    /// Creates the (temporary) file and writes the header. The columns must start
    /// with `time_s,force_n,penetration_m`. A file of that name left by an earlier
    /// run is removed first.
    pub fn create<S: AsRef<str>>(
        path: impl Into<PathBuf>,
        columns: &[S],
    ) -> Result<Self, ReportError> {
        let path = path.into();
        validate_columns(&path, columns)?;
        let tmp = temp_path(&path, "partial");
        // A CSV left by an earlier run in the same folder would not belong to this run.
        match fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(ReportError::io("remove the old", &path, e))
            }
            _ => {}
        }
        let file = File::create(&tmp).map_err(|e| ReportError::io("create", &tmp, e))?;
        let mut out = BufWriter::with_capacity(1 << 16, file);
        let series = Series {
            columns: columns.iter().map(|c| c.as_ref().to_string()).collect(),
            data: vec![Vec::new(); columns.len()],
        };
        let header = series.columns.join(",");
        if let Err(e) = writeln!(out, "{header}") {
            drop(out);
            let _ = fs::remove_file(&tmp);
            return Err(ReportError::io("write", &tmp, e));
        }
        Ok(Self {
            path,
            tmp,
            out: Some(out),
            series,
        })
    }

    /// Appends one sample (one value per column, in column order) to the file and
    /// to the in-memory series.
    pub fn push(&mut self, row: &[f64]) -> Result<(), ReportError> {
        self.series.check_row(&self.path, row)?;
        if let Some(out) = self.out.as_mut() {
            write_row(out, row).map_err(|e| ReportError::io("write", &self.tmp, e))?;
        }
        self.series.push_unchecked(row);
        Ok(())
    }

    /// Pushes buffered rows to the operating system (the file stays under its
    /// temporary name until `finish` or drop).
    pub fn flush(&mut self) -> Result<(), ReportError> {
        if let Some(out) = self.out.as_mut() {
            out.flush()
                .map_err(|e| ReportError::io("write", &self.tmp, e))?;
        }
        Ok(())
    }

    /// The samples so far.
    pub fn series(&self) -> &Series {
        &self.series
    }

    /// The final file name.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, fsyncs and renames the file to its final name; returns the samples.
    pub fn finish(mut self) -> Result<Series, ReportError> {
        self.close()?;
        Ok(std::mem::take(&mut self.series))
    }

    fn close(&mut self) -> Result<(), ReportError> {
        if let Some(out) = self.out.take() {
            let file = out
                .into_inner()
                .map_err(|e| ReportError::io("write", &self.tmp, e.into_error()))?;
            file.sync_all()
                .map_err(|e| ReportError::io("sync", &self.tmp, e))?;
            drop(file);
            fs::rename(&self.tmp, &self.path)
                .map_err(|e| ReportError::io("rename into place", &self.path, e))?;
            sync_parent(&self.path);
        }
        Ok(())
    }
}

impl Drop for SeriesWriter {
    fn drop(&mut self) {
        // Best effort: keep whatever rows were computed before the abort.
        let _ = self.close();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("icecrush_csv_{tag}_{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn columns_must_start_with_required_ones() {
        let p = Path::new("x.csv");
        assert!(validate_columns(p, &["time_s", "force_n", "penetration_m", "a"]).is_ok());
        let e = validate_columns(p, &["force_n", "time_s", "penetration_m"]).unwrap_err();
        assert!(e.to_string().contains("x.csv"), "{e}");
        assert!(validate_columns(p, &["time_s", "force_n"]).is_err());
        assert!(validate_columns(p, &["time_s", "force_n", "penetration_m", "a", "a"]).is_err());
        assert!(validate_columns(p, &["time_s", "force_n", "penetration_m", "a,b"]).is_err());
    }

    #[test]
    fn numbers_round_trip_through_csv_text() {
        let vals = [
            0.0,
            -0.0,
            1.0,
            0.1 + 0.2,
            -3.5e7,
            1.234_567_890_123e-9,
            6.02e23,
            f64::MIN_POSITIVE,
            f64::MAX,
        ];
        for &v in &vals {
            let mut b = Vec::new();
            write_f64(&mut b, v).unwrap();
            let s = String::from_utf8(b).unwrap();
            let back: f64 = s.parse().unwrap();
            assert_eq!(
                back.to_bits(),
                v.to_bits(),
                "{v} written as {s} read as {back}"
            );
            assert!(s.len() < 30, "{v} written too long: {s}");
        }
        let mut b = Vec::new();
        write_f64(&mut b, f64::NAN).unwrap();
        assert!(String::from_utf8(b)
            .unwrap()
            .parse::<f64>()
            .unwrap()
            .is_nan());
    }

    #[test]
    fn writer_finish_and_read_back() {
        let d = tmp_dir("finish");
        let p = d.join("s.csv");
        let mut w = SeriesWriter::create(&p, &["time_s", "force_n", "penetration_m", "x"]).unwrap();
        for i in 0..100 {
            let t = i as f64 * 1e-3;
            w.push(&[t, 1e6 * t, 0.01 * t, f64::NAN]).unwrap();
        }
        let err = w.push(&[1.0, 2.0]).unwrap_err();
        assert!(
            matches!(
                err,
                ReportError::RowLength {
                    expected: 4,
                    got: 2,
                    ..
                }
            ),
            "{err}"
        );
        assert!(!p.exists(), "final file must not exist before finish");
        let s = w.finish().unwrap();
        assert_eq!(s.len(), 100);
        let back = read_series_csv(&p).unwrap();
        assert_eq!(back.columns, s.columns);
        assert_eq!(back.len(), 100, "rows read back");
        for j in 0..3 {
            assert_eq!(back.data[j], s.data[j], "column {j} round trip");
        }
        assert!(back.column("x").unwrap().iter().all(|v| v.is_nan()));
        let names: Vec<_> = fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["s.csv".to_string()], "no temp file left");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn summary_of_a_triangle_pulse() {
        // Force rises linearly to 2 MN at t = 0.5 s, falls to 0 at 1.0 s:
        // impulse = 0.5 * 2e6 * 1.0 = 1e6 N s.
        let mut s = Series::new(&["time_s", "force_n", "penetration_m", "hard_area_m2"]).unwrap();
        for i in 0..=1000 {
            let t = i as f64 * 1e-3;
            let f = 2e6 * (1.0 - (t - 0.5).abs() / 0.5);
            s.push_row(&[t, f, 0.1 * (1.0 - (t - 1.0).powi(2)), 0.2 * t])
                .unwrap();
        }
        let m = s.summary(1.0);
        assert!(
            (m.peak_force_n - 2e6).abs() < 1.0,
            "peak {}",
            m.peak_force_n
        );
        assert!(
            (m.time_of_peak_s - 0.5).abs() < 1e-9,
            "t_peak {}",
            m.time_of_peak_s
        );
        assert!(
            (m.impulse_ns - 1e6).abs() / 1e6 < 1e-6,
            "impulse {}",
            m.impulse_ns
        );
        assert!(
            (m.contact_duration_s - 0.998).abs() < 1e-9,
            "duration {}",
            m.contact_duration_s
        );
        assert!(
            (m.max_penetration_m - 0.1).abs() < 1e-12,
            "d_max {}",
            m.max_penetration_m
        );
        assert!((m.max_hard_area_m2 - 0.2).abs() < 1e-12);
        assert!(m.max_soft_area_m2.is_nan(), "absent column gives NaN");
    }
}
