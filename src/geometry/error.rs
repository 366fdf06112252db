//! Errors of the process-surface generator.

use thiserror::Error;

/// Why a pyramid process surface cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// A parameter is out of its range; `name` is the field of `PyramidParams`.
    #[error("pyramid parameter `{name}` = {value} is invalid: it {requirement}")]
    InvalidParameter {
        /// Field name, e.g. `slope_deg`.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy (and so how to fix it).
        requirement: &'static str,
    },
    /// The mesh would be too large to build.
    #[error(
        "the pyramid mesh would have {hexes} hexahedra per set, more than the limit of {limit}: \
         increase `element_size_m` or reduce `layers` / `elements_per_layer`"
    )]
    TooManyElements {
        /// Hexahedra per set that the parameters ask for.
        hexes: u64,
        /// Largest allowed count per set.
        limit: u64,
    },
}
