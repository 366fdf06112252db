//! Errors of the rigid-body coupling.

/// Errors of the rigid-body coupling. Every message says what to change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CouplingError {
    /// A body description is not physical.
    #[error("invalid {body} body: {reason}")]
    InvalidBody {
        /// `"ship"` or `"ice"`.
        body: &'static str,
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// The impact site or normal is unusable.
    #[error("invalid impact geometry: {0}")]
    InvalidGeometry(String),
    /// The rigid-body time step is not a positive finite number.
    #[error("invalid time step {0} s: give a finite dt_s > 0 (e.g. the FEM step)")]
    InvalidTimeStep(f64),
    /// The patch load handed to [`RigidBodyPair::step`](super::RigidBodyPair::step) is not usable.
    #[error("invalid patch load: {0}")]
    InvalidLoad(String),
    /// An estimator or fit parameter is out of range.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// The rigid-body state stopped being finite (a load blew up).
    #[error(
        "rigid-body state became non-finite at t = {time_s} s: check the patch force \
         (finite, physically sized) and reduce dt_s"
    )]
    NonFiniteState {
        /// Simulated time when it was detected (s).
        time_s: f64,
    },
    /// A shape description is unusable.
    #[error("invalid shape: {0}")]
    InvalidShape(String),
    /// The shapes never touch along the relative motion.
    #[error("no contact: {0}")]
    NoContact(String),
    /// The shapes overlap at the start.
    #[error(
        "the ship and ice shapes already overlap by {depth_m} m at t = 0: move the bodies \
         apart along their relative velocity"
    )]
    Overlap {
        /// Penetration depth at t = 0 (m).
        depth_m: f64,
    },
}
