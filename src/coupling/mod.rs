//! What moves the plate: the rigid-body side of a ship / bergy-bit impact.
//!
//! - [`body`]: the body description ([`BodySpec`]), inertia helpers, the impact site
//!   ([`ImpactGeometry`]) and its tangent frame.
//! - [`rigid_bodies`]: [`RigidBodyPair`], the ship and the ice mass as two rapier3d-f64
//!   rigid bodies driven by the process-surface patch load ([`PatchLoad`]).
//! - [`mod@effective_mass`]: the effective mass of the pair along the impact normal.
//! - [`popov`]: the Popov / IACS energy-method estimate and the pressure-area fit.
//! - [`site`]: the impact site found from the two bodies' shapes with parry3d-f64.
//!
//! Frames: world coordinates are right-handed; the impact normal `n` is the outward normal
//! of the ice at the site (it points from the ice towards the ship), which is the patch
//! frame's `+z` (see `docs/architecture.md`). The patch tangent axes `t1, t2` come from
//! [`tangent_axes`], with `(t1, t2, n)` right-handed.

pub mod body;
mod driver;
pub mod effective_mass;
mod impact_driver;
pub mod popov;
mod prescribed;
pub mod rigid_bodies;
pub mod site;

pub use body::{box_inertia, ellipsoid_inertia, tangent_axes, BodySpec, ImpactGeometry};
pub use driver::{EndReason, PlateDriver};
pub use effective_mass::effective_mass;
pub use impact_driver::RigidBodyDriver;
pub use popov::{
    fit_pressure_area, popov_estimate, pyramid_area_coefficient, PopovEstimate, PressureAreaFit,
};
pub use prescribed::PrescribedMotion;
pub use rigid_bodies::{BodyState, ContactFrame, PatchLoad, RigidBodyPair};
pub use site::{find_impact_site, IceShape, ImpactSite, ShipShape};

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
    /// The patch load handed to [`RigidBodyPair::step`] is not usable.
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
