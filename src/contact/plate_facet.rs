//! Penalty contact of facet nodes against the plate's lower surface.
//!
//! The facet nodes move along z only and the plate moves along z only (small-deflection
//! plate), so a node's plan position never changes relative to the plate: the point of the
//! plate's lower surface above every facet node is found once (element and bilinear
//! weights), and the contact search reduces to one gap evaluation per node and step.
//! This is LS-DYNA's node-to-surface penalty contact with the facet nodes as slaves; the
//! plate has no corners that could poke into the facets, so the reverse pass of a
//! surface-to-surface contact finds nothing and is left out.
//!
//! A hull plate tilted against the ice face (an impact whose hull normal is not the crushing
//! axis) is the plate's surface plus the plane `gx x + gy y` ([`PlateFacetContact::set_tilt`]):
//! each node's gap is measured along the crushing axis to the tilted surface, at the node's
//! plan position. The tilt is a rigid rotation of the plate about the patch axis; for an
//! elastic plate its bending is measured along the axis too (small tilts).

use crate::mesh::NodeSet;
use crate::plate::{CrushingPlate, SurfacePoint};

/// One facet node that can touch the plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactNode {
    /// Index into the patch's `NodeSet`.
    pub node: u32,
    /// Penalty stiffness, N/m.
    pub stiffness_n_m: f64,
    /// Where the node sits under the plate.
    pub point: SurfacePoint,
}

/// What one contact pass found.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactStep {
    /// Total force of the ice on the plate, N (pushing the plate away from the ice: +z).
    pub force_n: f64,
    /// Elastic energy in the penalty springs, J.
    pub energy_j: f64,
    /// Moment of the force about the patch axis, N m: `[sum F y, sum F x]` (for the centroid).
    pub moment_nm: [f64; 2],
}

/// Penalty contact between the alive facet top nodes and the plate.
#[derive(Debug, Clone, Default)]
pub struct PlateFacetContact {
    node: Vec<u32>,
    stiffness: Vec<f64>,
    point: Vec<SurfacePoint>,
    /// Initial penetration ignored for each entry, m (LS-DYNA `IGNORE = 1`): a node that
    /// becomes a contact node while already past the plate's surface (fresh ice exposed by
    /// a spall under a penalty-penetrated plate) starts from there; the offset shrinks as
    /// the node backs out and never grows.
    offset: Vec<f64>,
    /// Contact force on each entry in the last pass, N (>= 0).
    force: Vec<f64>,
    /// Slopes `[dz/dx, dz/dy]` of the plate's surface in the patch frame (0: normal to the
    /// crushing axis).
    tilt: [f64; 2],
}

impl PlateFacetContact {
    pub fn new(entries: &[ContactNode]) -> Self {
        PlateFacetContact {
            node: entries.iter().map(|e| e.node).collect(),
            stiffness: entries.iter().map(|e| e.stiffness_n_m).collect(),
            point: entries.iter().map(|e| e.point).collect(),
            offset: vec![0.0; entries.len()],
            force: vec![0.0; entries.len()],
            tilt: [0.0; 2],
        }
    }

    /// Sets the slopes `[dz/dx, dz/dy]` of the plate's surface in the patch frame.
    pub fn set_tilt(&mut self, slopes: [f64; 2]) {
        self.tilt = slopes;
    }

    /// The slopes of the plate's surface, `[dz/dx, dz/dy]`.
    pub fn tilt(&self) -> [f64; 2] {
        self.tilt
    }

    /// z of the (tilted) plate surface above entry `i`, m.
    #[inline]
    fn surface_z<P: CrushingPlate>(&self, i: usize, nodes: &NodeSet, plate: &P) -> f64 {
        let n = self.node[i] as usize;
        plate.lower_surface_z_at(&self.point[i])
            + self.tilt[0] * nodes.x[n]
            + self.tilt[1] * nodes.y[n]
    }

    /// Sets the ignored initial penetration of entry `i` (m, >= 0).
    pub fn set_offset(&mut self, i: usize, offset_m: f64) {
        self.offset[i] = offset_m.max(0.0);
    }

    /// The ignored initial penetration of entry `i`, m.
    pub fn offset(&self, i: usize) -> f64 {
        self.offset[i]
    }

    /// Penetration of entry `i` into the plate now (m, negative when apart).
    pub fn penetration<P: CrushingPlate>(&self, i: usize, nodes: &NodeSet, plate: &P) -> f64 {
        nodes.z[self.node[i] as usize] - self.surface_z(i, nodes, plate)
    }

    pub fn len(&self) -> usize {
        self.node.len()
    }

    pub fn is_empty(&self) -> bool {
        self.node.is_empty()
    }

    /// Node index of entry `i`.
    pub fn node(&self, i: usize) -> usize {
        self.node[i] as usize
    }

    /// Penalty stiffness of entry `i`, N/m.
    pub fn stiffness(&self, i: usize) -> f64 {
        self.stiffness[i]
    }

    /// Contact force on entry `i` in the last pass, N.
    pub fn force(&self, i: usize) -> f64 {
        self.force[i]
    }

    /// Compression of the penalty spring of entry `i` at the current positions (m, >= 0):
    /// the penetration less its ignored part.
    pub fn compression<P: CrushingPlate>(&self, i: usize, nodes: &NodeSet, plate: &P) -> f64 {
        let depth = self.penetration(i, nodes, plate);
        (depth - ignored_penetration(self.offset[i], depth)).max(0.0)
    }

    /// Elastic energy in the penalty springs at the current positions, J (what
    /// [`PlateFacetContact::apply`] would report, without applying anything).
    pub fn energy<P: CrushingPlate>(&self, nodes: &NodeSet, plate: &P) -> f64 {
        let mut e = 0.0;
        for i in 0..self.node.len() {
            let d = self.compression(i, nodes, plate);
            e += 0.5 * self.stiffness[i] * d * d;
        }
        e
    }

    /// Adds the penalty forces to the nodes (the plate only supplies its surface here:
    /// [`PlateFacetContact::load_plate`] then puts the same forces on it).
    pub fn apply<P: CrushingPlate>(&mut self, nodes: &mut NodeSet, plate: &P) -> ContactStep {
        let mut out = ContactStep::default();
        for i in 0..self.node.len() {
            let n = self.node[i] as usize;
            let depth = nodes.z[n] - self.surface_z(i, nodes, plate);
            self.offset[i] = ignored_penetration(self.offset[i], depth);
            let d = depth - self.offset[i];
            if d <= 0.0 {
                self.force[i] = 0.0;
                continue;
            }
            let k = self.stiffness[i];
            let f = k * d;
            self.force[i] = f;
            nodes.fz[n] -= f;
            out.force_n += f;
            out.energy_j += 0.5 * k * d * d;
            out.moment_nm[0] += f * nodes.y[n];
            out.moment_nm[1] += f * nodes.x[n];
        }
        out
    }

    /// Adds the forces of the last [`PlateFacetContact::apply`] to the plate, entry by entry
    /// (after the plate's `begin_step`).
    pub fn load_plate<P: CrushingPlate>(&self, plate: &mut P) {
        for (p, &f) in self.point.iter().zip(&self.force) {
            if f > 0.0 {
                plate.add_force_at(p, f);
            }
        }
    }
}

/// The ignored initial penetration (IGNORE = 1) of a node whose `offset` (m) was ignored so
/// far, at penetration `depth_m`: it only shrinks, as the node backs out of the plate.
#[inline]
fn ignored_penetration(offset_m: f64, depth_m: f64) -> f64 {
    offset_m.min(depth_m.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plate::RigidPlate;

    #[test]
    fn penetrating_nodes_are_pushed_back_equal_and_opposite() {
        let mut nodes = NodeSet::new(vec![0.0, 0.5], vec![0.0, 0.0], vec![0.1, 0.2]);
        let mut plate = RigidPlate::new([2.0, 2.0], [0.0, 0.0], 0.15, 0.0).unwrap();
        let entries: Vec<ContactNode> = (0..2)
            .map(|n| ContactNode {
                node: n,
                stiffness_n_m: 1.0e6,
                point: plate.locate(nodes.x[n as usize], 0.0).unwrap(),
            })
            .collect();
        let mut c = PlateFacetContact::new(&entries);
        nodes.clear_forces();
        plate.begin_step();
        let s = c.apply(&mut nodes, &plate);
        c.load_plate(&mut plate);
        // Only node 1 (z = 0.2) is above the plate's lower surface (0.15): 0.05 m deep.
        let expected = 1.0e6 * 0.05;
        assert!(
            (s.force_n - expected).abs() < 1e-6,
            "force {} vs {expected}",
            s.force_n
        );
        assert!(
            (plate.external_force() - expected).abs() < 1e-6,
            "plate force {}",
            plate.external_force()
        );
        assert!((nodes.fz[1] + expected).abs() < 1e-6 && nodes.fz[0] == 0.0);
        assert!((s.energy_j - 0.5 * 1.0e6 * 0.05 * 0.05).abs() < 1e-9);
    }
}
