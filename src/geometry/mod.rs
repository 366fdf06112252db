//! Pyramid process-surface generator: layers of triangular facets (M1/M2 sets), column
//! hexahedra, flat or curved facets (Gagnon 2011, Figures 3, 5, 6 and 14).

pub mod error;
pub mod facet;
pub mod process_surface;
pub mod triangle_mesh;

pub use error::GeometryError;
pub use facet::{valley_shape, FacetId, FacetSet, FacetShape};
pub use process_surface::{
    element_size_for_hex_count, hex_count_per_set, pyramid_set_mesh, quadrant_of, top_surface_z,
    PyramidParams, SetMesh, MAX_HEXES_PER_SET, PAPER_ELEMENT_SIZE_M, PAPER_HEX_COUNT_TOTAL,
};
pub use triangle_mesh::{square_plan_mesh, PlanMesh, TriangleDivisions};
