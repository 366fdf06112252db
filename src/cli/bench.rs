//! `bench`: times the paper-resolution pyramid model (see [`icecrush::workflow::bench`]).

use anyhow::Result;
use icecrush::geometry::PAPER_ELEMENT_SIZE_M;
use icecrush::lanes::Precision;
use icecrush::workflow::{self, BenchOptions, BenchShape};

/// Validated `bench` options.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchConfig {
    /// Time steps to time, >= 1.
    pub steps: usize,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Mesh density relative to the paper: facet element size
    /// [`PAPER_ELEMENT_SIZE_M`] (0.04 m, the paper's element count) / `scale`.
    pub scale: f64,
    /// The process-surface shape on the paper's base (default the pyramid).
    pub shape: BenchShape,
    /// Arithmetic of the element kernel.
    pub precision: Precision,
}

/// Runs the benchmark and returns its `key: value` lines (`hexahedra`, `shells`, `nodes`,
/// `steps`, `wall_s`, `steps_per_s`, `ns_per_element_step`, `time_step_s`,
/// `projected_full_run_s`, `peak_memory_mib`, `threads`, `precision`, `simd`, and on more
/// than one thread `thread_round_trip_ns`, before and after the run).
pub fn bench(config: &BenchConfig) -> Result<Vec<(String, String)>> {
    let options = BenchOptions {
        steps: config.steps,
        threads: config.threads,
        element_size_m: PAPER_ELEMENT_SIZE_M / config.scale,
        shape: config.shape,
        precision: config.precision,
        ..BenchOptions::default()
    };
    Ok(workflow::bench(&options)?.lines())
}
