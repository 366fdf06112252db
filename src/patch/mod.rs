//! The IceCrush process-surface patch: M1 and M2 facet sets on a rigid base, the crushing
//! plate, their contact and the spall schedule, stepped together.

mod config;
mod model;

pub use config::{PatchConfig, PlateConfig};
pub use model::{Patch, PatchSample, PatchStep};
