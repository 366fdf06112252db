//! The exporter trait and [`export_all`].

use super::csv::Series;
use super::error::ReportError;
use super::json::JsonExporter;
use super::markdown::MarkdownExporter;
use super::plot::PlotExporter;
use super::pressure_map::PressureMap;
use super::types::Report;
use std::fs;
use std::path::{Path, PathBuf};

/// Everything an exporter may read.
#[derive(Debug, Clone, Copy)]
pub struct ExportContext<'a> {
    /// The report.
    pub report: &'a Report,
    /// Time series per stage: `(stage name, samples)`, in stage order.
    pub series: &'a [(String, &'a Series)],
    /// Pressure maps of all stages.
    pub maps: &'a [PressureMap],
    /// The scenario TOML as given, echoed in the markdown report.
    pub scenario_text: Option<&'a str>,
}

/// Writes one kind of output file into the report folder.
pub trait Exporter {
    /// Short name, for messages.
    fn name(&self) -> &str;
    /// Writes this exporter's files into `dir` (which exists) and returns their paths.
    fn export(&self, ctx: &ExportContext, dir: &Path) -> Result<Vec<PathBuf>, ReportError>;
}

/// The exporters [`export_all`] runs, in order: JSON first (the most important file),
/// then plots, then the markdown report that embeds the plots.
pub fn default_exporters() -> Vec<Box<dyn Exporter>> {
    vec![
        Box::new(JsonExporter),
        Box::new(PlotExporter),
        Box::new(MarkdownExporter),
    ]
}

/// Creates `dir` if needed and runs every default exporter. All exporters run even
/// if one fails (so a plot error still leaves report.json and report.md); the first
/// error is returned in that case.
pub fn export_all(ctx: &ExportContext, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    export_with(&default_exporters(), ctx, dir)
}

/// [`export_all`] with a chosen list of exporters (e.g. without plots).
pub fn export_with(
    exporters: &[Box<dyn Exporter>],
    ctx: &ExportContext,
    dir: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    fs::create_dir_all(dir).map_err(|e| ReportError::io("create the folder", dir, e))?;
    let mut written = Vec::new();
    let mut first_err = None;
    for ex in exporters {
        match ex.export(ctx, dir) {
            Ok(mut files) => written.append(&mut files),
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    match first_err {
        Some(e) => Err(e),
        None => Ok(written),
    }
}
