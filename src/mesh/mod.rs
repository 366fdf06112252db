//! Nodes of the finite-element model: flat arrays and per-node constraints.

mod constraint;
mod nodes;

pub use constraint::Constraint;
pub use nodes::NodeSet;
