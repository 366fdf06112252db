//! Contact between the crushing plate and the facets.

mod plate_facet;

pub use plate_facet::{ContactNode, ContactStep, PlateFacetContact};
