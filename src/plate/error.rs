//! Errors of the crushing plate.

use thiserror::Error;

/// What went wrong with a plate; every message says how to fix it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlateError {
    /// The mesh description is unusable.
    #[error("invalid plate mesh: {0}")]
    InvalidMesh(String),
    /// A material or thickness value is unusable.
    #[error("invalid plate material: {0}")]
    InvalidMaterial(String),
    /// A node id outside the mesh was given.
    #[error("plate node {node} does not exist (the plate has {count} nodes, ids 0..{count})")]
    NodeOutOfRange {
        /// The offending id.
        node: usize,
        /// Number of nodes of the plate.
        count: usize,
    },
    /// A non-finite input value (velocity, force, displacement) was given.
    #[error("{what} must be finite, got {value}")]
    NonFiniteInput {
        /// What the value was meant to be.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// The time step is not a positive finite number.
    #[error("plate time step must be positive and finite, got {0} s")]
    InvalidTimeStep(f64),
    /// The explicit integration produced a non-finite value: the step is too large for the
    /// plate, or a force fed to the plate was not finite.
    #[error(
        "plate became non-finite at node {node} ({quantity}) at t = {time_s} s; \
         reduce the time step below the plate's stable step or check the contact forces"
    )]
    NonFinite {
        /// First node with a non-finite value.
        node: usize,
        /// Which nodal quantity.
        quantity: &'static str,
        /// Time at the end of the failed step, s.
        time_s: f64,
    },
    /// The static solver did not converge.
    #[error(
        "static plate solve did not converge in {iterations} iterations (relative residual \
         {residual:.3e}); constrain the rigid-body motions or allow more iterations"
    )]
    StaticNotConverged {
        /// Iterations done.
        iterations: usize,
        /// Relative residual reached.
        residual: f64,
    },
}
