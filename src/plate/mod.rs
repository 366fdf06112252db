//! The crushing plate above the ice: an elastic MITC4 Mindlin plate with rotary inertia
//! (nodes move along z: deflection and two rotations) or a rigid plate.
//!
//! One step of the driver, for either kind (see [`CrushingPlate`]):
//! `begin_step()` (zero the external forces), contact calls `add_force_at(...)`,
//! `set_prescribed_velocity_all(v)`, then `step(dt)` returns the driver's reaction and
//! the work done. `stable_time_step()` has safety factor 1; multiply by 0.9.

mod crushing;
mod error;
mod mesh;
mod mindlin;
pub mod mitc4;
mod rigid;
mod stencil;

#[cfg(test)]
mod tests_physics;

pub use crushing::{CrushingPlate, Plate, SurfacePoint};
pub use error::PlateError;
pub use mesh::PlateMesh;
pub use mindlin::{Dof, MindlinPlate, PlateEnergies, PlateMaterial, StaticSolveInfo, StepInfo};
pub use rigid::RigidPlate;
