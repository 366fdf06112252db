//! `report.json`.

use super::atomic::write_atomic;
use super::error::ReportError;
use super::exporter::{ExportContext, Exporter};
use super::types::Report;
use std::path::{Path, PathBuf};

/// File name of the JSON report.
pub const REPORT_JSON: &str = "report.json";

/// Writes `report.json` (pretty-printed).
#[derive(Debug, Clone, Copy, Default)]
pub struct JsonExporter;

/// The report as pretty JSON text with a final newline.
pub fn report_to_json(report: &Report, path: &Path) -> Result<String, ReportError> {
    let mut s = serde_json::to_string_pretty(report).map_err(|source| ReportError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    s.push('\n');
    Ok(s)
}

/// Reads a `report.json` back.
pub fn read_report(path: &Path) -> Result<Report, ReportError> {
    let text = std::fs::read_to_string(path).map_err(|e| ReportError::io("read", path, e))?;
    serde_json::from_str(&text).map_err(|source| ReportError::Json {
        path: path.to_path_buf(),
        source,
    })
}

impl Exporter for JsonExporter {
    fn name(&self) -> &str {
        "json"
    }

    fn export(&self, ctx: &ExportContext, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
        let path = dir.join(REPORT_JSON);
        let text = report_to_json(ctx.report, &path)?;
        write_atomic(&path, text.as_bytes())?;
        Ok(vec![path])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::types::StageReport;

    #[test]
    fn nan_is_written_as_null_and_read_back_as_nan() {
        let r = Report {
            scenario: "s".into(),
            stages: vec![StageReport {
                name: "run".into(),
                peak_force_n: f64::NAN,
                impulse_ns: 3.0,
                ..Default::default()
            }],
            ..Default::default()
        };
        let text = report_to_json(&r, Path::new("report.json")).unwrap();
        assert!(text.contains("\"peak_force_n\": null"), "{text}");
        let back: Report = serde_json::from_str(&text).unwrap();
        assert!(back.stages[0].peak_force_n.is_nan());
        assert_eq!(back.stages[0].impulse_ns, 3.0);
    }

    #[test]
    fn minimal_contract_json_reads() {
        let text = r#"{ "scenario": "x", "stages": [ { "name": "run", "peak_force_n": 1.0,
            "energy": { "balance_error": 0.001 }, "spalls": [ { "time_s": 0.1,
            "penetration_m": 0.01, "facets": ["M1 L1 Q0"] } ], "series_csv": "run.csv" } ],
            "popov": null, "model": { "hexahedra": 5 }, "complete": true }"#;
        let r: Report = serde_json::from_str(text).unwrap();
        assert_eq!(r.stages[0].spalls[0].facets, vec!["M1 L1 Q0"]);
        assert_eq!(r.model.hexahedra, 5);
        assert!(r.complete);
    }
}
