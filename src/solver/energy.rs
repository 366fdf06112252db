/// The energy account of an explicit run, J. Updated every step.
///
/// `kinetic_j` uses the central-difference product form `1/2 m v(n-1/2) . v(n+1/2)` and the
/// internal energy the mid-step stress, so a linear elastic system conserves
/// `kinetic + internal` to round-off.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergyAccount {
    /// Kinetic energy of the deformable nodes and the plate.
    pub kinetic_j: f64,
    /// Stress work in the elements (elastic + crushing) since the start.
    pub internal_j: f64,
    /// Work of the hourglass viscosity.
    pub hourglass_j: f64,
    /// Work of the foam damper and the bulk viscosity.
    pub damping_j: f64,
    /// Kinetic + strain energy of the plate.
    pub plate_j: f64,
    /// Elastic energy stored in the penalty contact springs.
    pub contact_j: f64,
    /// Work done on the model by prescribed motion and external loads.
    pub external_work_j: f64,
    /// Energy carried away by spalled material: the kinetic energy of nodes that lost their
    /// elements and the elastic energy of the penalty contacts that died with them.
    pub removed_j: f64,
    /// Total energy at the start.
    pub initial_j: f64,
}

impl EnergyAccount {
    /// Everything the model holds or has dissipated.
    pub fn total_j(&self) -> f64 {
        self.kinetic_j
            + self.internal_j
            + self.plate_j
            + self.hourglass_j
            + self.damping_j
            + self.contact_j
            + self.removed_j
    }

    /// `(total - initial - external work) / reference`, as a fraction; the reference is the
    /// largest of the initial energy, the external work and the total.
    pub fn balance_error(&self) -> f64 {
        let reference = self
            .initial_j
            .abs()
            .max(self.external_work_j.abs())
            .max(self.total_j().abs());
        if reference <= 1e-30 {
            return 0.0;
        }
        (self.total_j() - self.initial_j - self.external_work_j) / reference
    }
}
