//! Scenario TOML schema and validation (under construction).
/// Validated scenario (placeholder until the scenario module lands).
#[derive(Debug, Clone)]
pub struct Scenario;
