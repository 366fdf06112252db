//! What moves the plate of a patch.
mod driver;
mod prescribed;
pub use driver::{EndReason, PlateDriver};
pub use prescribed::PrescribedMotion;
