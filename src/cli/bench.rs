//! `bench`: the thin wrapper the lead connects to the solver's benchmark.

use anyhow::Result;

/// Validated `bench` options.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchConfig {
    /// Time steps to time, >= 1.
    pub steps: usize,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Mesh density relative to the paper: facet element size 0.03 m / `scale`.
    pub scale: f64,
}

/// Run the benchmark and return its `key: value` lines (`hexahedra`, `shells`, `steps`,
/// `ns_per_element_step`, `projected_full_run_s`, `peak_memory_mib`, `threads`).
///
/// Not connected to the solver yet: the lead replaces the body with a call to
/// `icecrush::workflow::bench`.
pub fn bench(config: &BenchConfig) -> Result<Vec<(String, String)>> {
    let _ = config;
    anyhow::bail!("bench: not wired")
}
