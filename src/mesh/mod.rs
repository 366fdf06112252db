//! Nodes of the finite-element model: flat arrays and per-node constraints.

mod box_mesh;
mod constraint;
mod nodes;

pub use box_mesh::box_mesh;
pub use constraint::Constraint;
pub use nodes::NodeSet;
