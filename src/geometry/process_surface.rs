//! The pyramid process-surface generator (Gagnon 2011, Figures 3, 5, 6 and 14).
//!
//! Patch frame: `z` is the crushing axis (up, towards the plate); the square base of side
//! `base_m` is centred at `x = y = 0`. The top of layer 1 is the four-sided pyramid
//!
//! ```text
//! z_top(x, y) = tan(slope) * (base/2 - max(|x|, |y|)) - valley_depth * s(x, y)
//! ```
//!
//! (edges at `z = 0`, apex at `tan(slope) * base/2`, `s` from
//! [`valley_shape`](super::facet::valley_shape) for curved facets, `s = 0` for flat ones).
//! Every layer has the same vertical thickness `t`: the top of layer `k` is
//! `z_top - (k - 1) t`, its bottom `z_top - k t`; the rigid bulk-ice base sits below the
//! bottom of the last layer.
//!
//! The mesh is one continuous column mesh per set: the plan-view mesh of
//! [`square_plan_mesh`] is extruded down through
//! `layers * elements_per_layer` hexahedra, every plan node carrying a column of nodes
//! (node `i + 4` exactly above node `i`). Side neighbours in a layer and a layer and the
//! one below share nodes, so tied facets are tied by construction.
//!
//! Mesh size: the paper's 44,200 hexahedra (22,100 per set, 6 layers of 2 elements) are
//! reached within 5 % at `element_size_m` = [`PAPER_ELEMENT_SIZE_M`] (0.04 m; counts
//! p = 14, q = 10 per quadrant triangle, 22,848 hexahedra per set, +3.4 %), the value of
//! [`PyramidParams::paper`]. In this generator `element_size_m` is the mean element
//! edge length along each edge family (see [`super::triangle_mesh`]); the elements are
//! skewed quads, so the square root of the mean plan area is smaller: 0.034 m at the
//! paper size. [`element_size_for_hex_count`] finds the size for any other count.

use super::error::GeometryError;
use super::facet::{FacetId, FacetSet, FacetShape};
use super::triangle_mesh::{square_plan_mesh, TriangleDivisions};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Hexahedra in the paper's model, both sets (SOLID164 facets).
pub const PAPER_HEX_COUNT_TOTAL: usize = 44_200;

/// Element size (m) at which the paper geometry has about [`PAPER_HEX_COUNT_TOTAL`]
/// hexahedra (45,696, +3.4 %).
pub const PAPER_ELEMENT_SIZE_M: f64 = 0.04;

/// Largest mesh the generator builds, hexahedra per set (about 0.5 GB of mesh arrays).
pub const MAX_HEXES_PER_SET: u64 = 5_000_000;

/// Geometry and mesh parameters of the pyramid process surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PyramidParams {
    /// Side of the square base, m (paper: 1.47 m).
    pub base_m: f64,
    /// Slope of the facet tops up towards the centre, degrees (paper: about 8).
    pub slope_deg: f64,
    /// Active layers (paper: 6).
    pub layers: usize,
    /// Vertical thickness of each layer, m (paper: 0.04 m).
    pub layer_thickness_m: f64,
    /// Target in-plane element edge length, m (see the module docs; paper: 0.04 m).
    pub element_size_m: f64,
    /// Hexahedra through the thickness of each layer (paper: 2).
    pub elements_per_layer: usize,
    /// Flat or curved (Figure 14) facets.
    pub facet: FacetShape,
}

impl PyramidParams {
    /// The paper's model: 1.47 m base, 8 degree slope, 6 layers of 0.04 m, two elements
    /// per layer, flat facets, about 22,100 hexahedra per set.
    pub fn paper() -> Self {
        Self {
            base_m: 1.47,
            slope_deg: 8.0,
            layers: 6,
            layer_thickness_m: 0.04,
            element_size_m: PAPER_ELEMENT_SIZE_M,
            elements_per_layer: 2,
            facet: FacetShape::Flat,
        }
    }

    /// Check every parameter; the error names the first one that is out of range.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let bad = |name, value: f64, requirement| {
            Err(GeometryError::InvalidParameter {
                name,
                value,
                requirement,
            })
        };
        if !(self.base_m.is_finite() && self.base_m > 0.0) {
            return bad("base_m", self.base_m, "must be a finite length > 0 m");
        }
        if !(self.slope_deg.is_finite() && (0.0..=45.0).contains(&self.slope_deg)) {
            return bad(
                "slope_deg",
                self.slope_deg,
                "must be in [0, 45] degrees (the paper uses 8)",
            );
        }
        if self.layers == 0 || self.layers > u16::MAX as usize {
            return bad(
                "layers",
                self.layers as f64,
                "must be an integer in [1, 65535] (the paper uses 6)",
            );
        }
        if !(self.layer_thickness_m.is_finite() && self.layer_thickness_m > 0.0) {
            return bad(
                "layer_thickness_m",
                self.layer_thickness_m,
                "must be a finite thickness > 0 m (the paper uses 0.04)",
            );
        }
        if !(self.element_size_m.is_finite() && self.element_size_m > 0.0) {
            return bad(
                "element_size_m",
                self.element_size_m,
                "must be a finite length > 0 m (0.04 gives the paper's mesh)",
            );
        }
        if self.elements_per_layer == 0 || self.elements_per_layer > 1000 {
            return bad(
                "elements_per_layer",
                self.elements_per_layer as f64,
                "must be an integer in [1, 1000] (the paper uses 2)",
            );
        }
        if let FacetShape::Curved { valley_depth_m } = self.facet {
            if !(valley_depth_m.is_finite() && valley_depth_m >= 0.0) {
                return bad(
                    "facet.valley_depth_m",
                    valley_depth_m,
                    "must be a finite depth >= 0 m",
                );
            }
        }
        let hexes = hex_count_u64(self);
        if hexes > MAX_HEXES_PER_SET {
            return Err(GeometryError::TooManyElements {
                hexes,
                limit: MAX_HEXES_PER_SET,
            });
        }
        Ok(())
    }

    /// Half the base side, m.
    pub fn half_base_m(&self) -> f64 {
        0.5 * self.base_m
    }

    /// Height of the apex above the base edges, `tan(slope) * base / 2`, m
    /// (paper: 0.1033 m).
    pub fn apex_height_m(&self) -> f64 {
        self.slope_deg.to_radians().tan() * self.half_base_m()
    }

    /// Plan-view division counts of each quadrant triangle.
    pub fn divisions(&self) -> TriangleDivisions {
        TriangleDivisions::for_element_size(self.half_base_m(), self.element_size_m)
    }
}

/// Hexahedra per set without building the mesh (saturating, no validation).
fn hex_count_u64(p: &PyramidParams) -> u64 {
    let d = p.divisions();
    let (pp, qq) = (d.p as u128, d.q as u128);
    let n = 4 * (2 * pp * qq + pp * pp) * p.layers as u128 * p.elements_per_layer as u128;
    n.min(u64::MAX as u128) as u64
}

/// Hexahedra per set the parameters give (after validation).
pub fn hex_count_per_set(p: &PyramidParams) -> Result<usize, GeometryError> {
    p.validate()?;
    Ok(hex_count_u64(p) as usize)
}

/// The element size (m) whose mesh has the hexahedron count per set closest to
/// `hexes_per_set`, for the other parameters of `p` (its `element_size_m` is ignored).
///
/// The count is a step function of the size; the returned size lies in the middle of its
/// step, away from the jumps. Ties go to the larger size. For the paper
/// (`hexes_per_set = 22_100`) this gives p = 14, q = 10 (22,848 per set).
pub fn element_size_for_hex_count(
    p: &PyramidParams,
    hexes_per_set: usize,
) -> Result<f64, GeometryError> {
    let mut probe = *p;
    probe.element_size_m = p.half_base_m();
    probe.validate()?;
    if hexes_per_set == 0 || hexes_per_set as u64 > MAX_HEXES_PER_SET {
        return Err(GeometryError::InvalidParameter {
            name: "hexes_per_set",
            value: hexes_per_set as f64,
            requirement: "must be in [1, 5,000,000]",
        });
    }
    let (lp, lq) = TriangleDivisions::family_lengths_m(p.half_base_m());
    let per_triangle = hexes_per_set as f64 / (4.0 * p.layers as f64 * p.elements_per_layer as f64);
    // p^2 <= per_triangle bounds the counts worth trying; go somewhat beyond.
    let kmax = (per_triangle.sqrt() * 2.0).ceil() as usize + 2;
    let mut breaks: Vec<f64> = (1..=kmax)
        .flat_map(|k| [lp / k as f64, lq / k as f64])
        .collect();
    breaks.push(2.0 * lp.max(lq));
    breaks.sort_by(|a, b| b.total_cmp(a));
    breaks.dedup();
    let mut best: Option<(f64, f64)> = None; // (|error|, size)
    for w in breaks.windows(2) {
        let e = 0.5 * (w[0] + w[1]);
        probe.element_size_m = e;
        let n = hex_count_u64(&probe) as f64;
        let err = (n - hexes_per_set as f64).abs();
        if best.is_none_or(|(b, _)| err < b) {
            best = Some((err, e));
        }
    }
    // `breaks` has at least two entries, so `best` is set.
    Ok(best.map_or(p.half_base_m(), |(_, e)| e))
}

/// Index of the quadrant holding plan point `(x, y)` (0 south, 1 east, 2 north, 3 west).
///
/// Half-open angular sectors counter-clockwise: quadrant 0 holds polar angles
/// `[-135, -45)` degrees, 1 `[-45, 45)`, 2 `[45, 135)`, 3 `[135, 225)`; so a point on a
/// diagonal belongs to the quadrant counter-clockwise after it. The centre (and NaN)
/// give 0.
pub fn quadrant_of(x: f64, y: f64) -> usize {
    if x > 0.0 && y >= -x && y < x {
        1
    } else if y > 0.0 && x <= y && x > -y {
        2
    } else if x < 0.0 && y <= -x && y > x {
        3
    } else {
        0
    }
}

/// Analytic top surface of layer 1 at plan point `(x, y)`, m (with the facet curvature).
/// Defined (extrapolated) outside the base too. No validation: pass valid parameters.
pub fn top_surface_z(p: &PyramidParams, x: f64, y: f64) -> f64 {
    let h = p.half_base_m();
    let d = x.abs().max(y.abs());
    p.slope_deg.to_radians().tan() * (h - d) - p.facet.depression_m(x, y, h)
}

/// One set's mesh (M1 and M2 are two copies of it, built by the patch assembly).
///
/// Node numbering: node `column * levels + level`, where `column` is the plan-view node
/// (numbered in order of first use by the plan quads, so neighbours are close) and
/// `level` counts node layers from the bottom: level 0 lies on the rigid base (the
/// bottom of the last layer), level `levels - 1` on the top of layer 1. A column's nodes
/// are contiguous.
///
/// Hexahedron order: by layer (1 first), then quadrant (0..=3), then plan quad (as in
/// [`PlanMesh`](super::triangle_mesh::PlanMesh)), then the elements through the layer
/// from the top down. So each facet owns the contiguous range
/// [`facet_hexes`](Self::facet_hexes).
#[derive(Debug, Clone)]
pub struct SetMesh {
    /// Node x, m.
    pub x: Vec<f64>,
    /// Node y, m.
    pub y: Vec<f64>,
    /// Node z, m.
    pub z: Vec<f64>,
    /// Column hexahedra: nodes 0-3 bottom counter-clockwise seen from `+z`, 4-7 top,
    /// node `i + 4` exactly above node `i`.
    pub hexes: Vec<[u32; 8]>,
    /// Layer of each hexahedron (1-based).
    pub hex_layer: Vec<u16>,
    /// Quadrant of each hexahedron (0..=3).
    pub hex_quadrant: Vec<u8>,
    /// Nodes on the rigid base (the bottom of the last layer), ascending: fixed.
    pub base_nodes: Vec<u32>,
    /// Plan-view area of each hexahedron, m^2.
    pub footprint_area: Vec<f64>,
    /// Plan-view nodes (columns).
    pub columns: usize,
    /// Nodes per column: `layers * elements_per_layer + 1`.
    pub levels: usize,
    /// Active layers.
    pub layers: usize,
    /// Hexahedra through each layer.
    pub elements_per_layer: usize,
    /// Hexahedra per facet (the same for every facet).
    pub hexes_per_facet: usize,
    /// Plan-view division counts of each quadrant triangle.
    pub divisions: TriangleDivisions,
}

impl SetMesh {
    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.x.len()
    }

    /// Node id of `column` at `level` (level 0 on the base); `None` if out of range.
    pub fn node(&self, column: usize, level: usize) -> Option<u32> {
        (column < self.columns && level < self.levels)
            .then(|| (column * self.levels + level) as u32)
    }

    /// Level of the top surface of `layer` (1-based); the bottom is this minus
    /// `elements_per_layer`. `None` for a layer that does not exist.
    pub fn layer_top_level(&self, layer: usize) -> Option<usize> {
        (1..=self.layers)
            .contains(&layer)
            .then(|| self.levels - 1 - (layer - 1) * self.elements_per_layer)
    }

    /// Hexahedra of the facet in `layer` (1-based) and `quadrant`; `None` if either does
    /// not exist.
    pub fn facet_hexes(&self, layer: usize, quadrant: usize) -> Option<Range<usize>> {
        if !(1..=self.layers).contains(&layer) || quadrant > 3 {
            return None;
        }
        let start = ((layer - 1) * 4 + quadrant) * self.hexes_per_facet;
        Some(start..start + self.hexes_per_facet)
    }

    /// The facet of hexahedron `hex` in `set`; `None` if `hex` is out of range.
    pub fn hex_facet(&self, hex: usize, set: FacetSet) -> Option<FacetId> {
        Some(FacetId::new(
            set,
            *self.hex_layer.get(hex)? as usize,
            *self.hex_quadrant.get(hex)? as usize,
        ))
    }
}

/// Build one set's mesh of the pyramid process surface.
pub fn pyramid_set_mesh(p: &PyramidParams) -> Result<SetMesh, GeometryError> {
    p.validate()?;
    let div = p.divisions();
    let plan = square_plan_mesh(p.half_base_m(), div);
    let columns = plan.x.len();
    let epl = p.elements_per_layer;
    let cells = p.layers * epl; // hexahedra per column
    let levels = cells + 1;
    let dz = p.layer_thickness_m / epl as f64;

    let n_nodes = columns * levels;
    let mut x = Vec::with_capacity(n_nodes);
    let mut y = Vec::with_capacity(n_nodes);
    let mut z = Vec::with_capacity(n_nodes);
    for c in 0..columns {
        let (px, py) = (plan.x[c], plan.y[c]);
        let top = top_surface_z(p, px, py);
        for level in 0..levels {
            // Depth below the top in element heights.
            let m = (cells - level) as f64;
            x.push(px);
            y.push(py);
            z.push(top - m * dz);
        }
    }
    let base_nodes: Vec<u32> = (0..columns).map(|c| (c * levels) as u32).collect();

    let quad_area: Vec<f64> = plan
        .quads
        .iter()
        .map(|q| {
            let mut a2 = 0.0;
            for k in 0..4 {
                let (i, j) = (q[k] as usize, q[(k + 1) % 4] as usize);
                a2 += plan.x[i] * plan.y[j] - plan.x[j] * plan.y[i];
            }
            0.5 * a2
        })
        .collect();

    let n_hex = plan.quads.len() * cells;
    let mut hexes = Vec::with_capacity(n_hex);
    let mut hex_layer = Vec::with_capacity(n_hex);
    let mut hex_quadrant = Vec::with_capacity(n_hex);
    let mut footprint_area = Vec::with_capacity(n_hex);
    let lv = levels as u32;
    for layer in 1..=p.layers {
        for quadrant in 0..4 {
            let range =
                quadrant * plan.quads_per_quadrant..(quadrant + 1) * plan.quads_per_quadrant;
            for (q, area) in plan.quads[range.clone()].iter().zip(&quad_area[range]) {
                for s in 0..epl {
                    // Top level of this element: below the top of the layer by s elements.
                    let top = (cells - (layer - 1) * epl - s) as u32;
                    let bot = top - 1;
                    hexes.push([
                        q[0] * lv + bot,
                        q[1] * lv + bot,
                        q[2] * lv + bot,
                        q[3] * lv + bot,
                        q[0] * lv + top,
                        q[1] * lv + top,
                        q[2] * lv + top,
                        q[3] * lv + top,
                    ]);
                    hex_layer.push(layer as u16);
                    hex_quadrant.push(quadrant as u8);
                    footprint_area.push(*area);
                }
            }
        }
    }

    Ok(SetMesh {
        x,
        y,
        z,
        hexes,
        hex_layer,
        hex_quadrant,
        base_nodes,
        footprint_area,
        columns,
        levels,
        layers: p.layers,
        elements_per_layer: epl,
        hexes_per_facet: plan.quads_per_quadrant * epl,
        divisions: div,
    })
}
