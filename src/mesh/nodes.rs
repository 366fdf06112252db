use super::Constraint;

/// The nodes of a model as structure-of-arrays: positions (m), velocities (m/s), net forces (N),
/// lumped masses (kg) and a constraint per node.
///
/// Forces are accumulators: cleared by [`NodeSet::clear_forces`] at the start of a step, then
/// element kernels subtract their internal forces and contact adds its forces.
#[derive(Debug, Clone, Default)]
pub struct NodeSet {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub vx: Vec<f64>,
    pub vy: Vec<f64>,
    pub vz: Vec<f64>,
    pub fx: Vec<f64>,
    pub fy: Vec<f64>,
    pub fz: Vec<f64>,
    /// Lumped mass, kg (assembled from the elements by the model).
    pub mass: Vec<f64>,
    pub(crate) constraint: Vec<Constraint>,
    /// Velocity of `Prescribed` nodes, m/s (ignored for the others).
    pub prescribed_velocity: Vec<[f64; 3]>,
    /// Per-component masks derived from the constraints (1 = free).
    pub(crate) mask: [Vec<f64>; 3],
    /// True when some node can move in x or y (otherwise the integrator only touches z).
    pub(crate) any_planar: bool,
    /// True when some node is `Prescribed`.
    pub(crate) any_prescribed: bool,
}

impl NodeSet {
    /// Nodes at the given positions, at rest, free, without mass.
    pub fn new(x: Vec<f64>, y: Vec<f64>, z: Vec<f64>) -> Self {
        let n = x.len();
        assert!(
            y.len() == n && z.len() == n,
            "coordinate arrays differ in length"
        );
        let mut set = NodeSet {
            x,
            y,
            z,
            vx: vec![0.0; n],
            vy: vec![0.0; n],
            vz: vec![0.0; n],
            fx: vec![0.0; n],
            fy: vec![0.0; n],
            fz: vec![0.0; n],
            mass: vec![0.0; n],
            constraint: vec![Constraint::Free; n],
            prescribed_velocity: vec![[0.0; 3]; n],
            mask: [vec![1.0; n], vec![1.0; n], vec![1.0; n]],
            any_planar: true,
            any_prescribed: false,
        };
        set.refresh_masks();
        set
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    pub fn constraint(&self, i: usize) -> Constraint {
        self.constraint[i]
    }

    pub fn constraints(&self) -> &[Constraint] {
        &self.constraint
    }

    /// Sets the constraint of node `i`; a constrained component's velocity becomes zero (or the
    /// prescribed velocity).
    pub fn set_constraint(&mut self, i: usize, c: Constraint) {
        self.constraint[i] = c;
        let m = c.masks();
        for (k, mk) in m.iter().enumerate() {
            self.mask[k][i] = *mk;
        }
        self.any_planar = self.any_planar || m[0] > 0.0 || m[1] > 0.0;
        self.any_prescribed |= c == Constraint::Prescribed;
        self.apply_constraint_to_velocity(i);
    }

    /// Sets the constraint of many nodes at once.
    pub fn set_constraints(&mut self, nodes: impl IntoIterator<Item = usize>, c: Constraint) {
        for i in nodes {
            self.set_constraint(i, c);
        }
        self.refresh_masks();
    }

    /// Prescribes the velocity (m/s) of node `i` from the next step on and makes it
    /// `Prescribed`. The integrator imposes it, so the work of a velocity jump is booked.
    pub fn prescribe(&mut self, i: usize, v: [f64; 3]) {
        self.prescribed_velocity[i] = v;
        self.constraint[i] = Constraint::Prescribed;
        self.any_prescribed = true;
        for k in 0..3 {
            self.mask[k][i] = 0.0;
        }
    }

    fn apply_constraint_to_velocity(&mut self, i: usize) {
        let p = self.prescribed_velocity[i];
        let (vx, vy, vz) = (&mut self.vx[i], &mut self.vy[i], &mut self.vz[i]);
        match self.constraint[i] {
            Constraint::Free => {}
            Constraint::AlongZ => {
                *vx = 0.0;
                *vy = 0.0;
            }
            Constraint::Fixed => {
                *vx = 0.0;
                *vy = 0.0;
                *vz = 0.0;
            }
            Constraint::Prescribed => {
                *vx = p[0];
                *vy = p[1];
                *vz = p[2];
            }
        }
    }

    /// Recomputes the derived masks and the planar flag.
    pub fn refresh_masks(&mut self) {
        self.any_planar = false;
        self.any_prescribed = self.constraint.contains(&Constraint::Prescribed);
        for i in 0..self.len() {
            let m = self.constraint[i].masks();
            for (k, mk) in m.iter().enumerate() {
                self.mask[k][i] = *mk;
            }
            self.any_planar |= m[0] > 0.0 || m[1] > 0.0;
        }
    }

    /// Zeroes the force accumulators.
    pub fn clear_forces(&mut self) {
        self.fz.fill(0.0);
        if self.any_planar {
            self.fx.fill(0.0);
            self.fy.fill(0.0);
        }
    }

    /// Kinetic energy 1/2 m v^2, J, of the current velocities.
    pub fn kinetic_energy(&self) -> f64 {
        let mut e = 0.0;
        for i in 0..self.len() {
            let v2 = self.vx[i] * self.vx[i] + self.vy[i] * self.vy[i] + self.vz[i] * self.vz[i];
            e += 0.5 * self.mass[i] * v2;
        }
        e
    }

    /// Total momentum, kg m/s.
    pub fn momentum(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        for i in 0..self.len() {
            p[0] += self.mass[i] * self.vx[i];
            p[1] += self.mass[i] * self.vy[i];
            p[2] += self.mass[i] * self.vz[i];
        }
        p
    }

    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }
}
