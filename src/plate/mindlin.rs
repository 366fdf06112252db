//! Elastic crushing plate: small-strain Mindlin plate on a uniform grid of MITC4
//! elements, explicit central-difference dynamics with lumped translational mass and
//! rotary inertia.
//!
//! The plate lies in the x-y plane of the patch frame and moves along z only: per node the
//! deflection `w` (m, along +z from the initial mid-surface height `z0_mid`) and the
//! rotations `psi_x`, `psi_y` (rad; in-plane displacement at fibre `z'` is `z' psi`).
//!
//! The lower surface is taken at `z0_mid + w - t/2` above the node's (x, y); its in-plane
//! shift `-t/2 psi` is neglected (small strain, contact forces along z only).
//!
//! Storage: the three DOFs of a node are interleaved (`u[3 n + d]`, `d` = 0: w,
//! 1: psi_x, 2: psi_y) so that the stencil reads nine contiguous values per neighbour
//! row and the nodal update is one flat loop. The plate is linear and the
//! grid uniform, so ONE 12 x 12 element stiffness is computed at construction; it is
//! assembled once into a nine-point nodal stencil ([`NodeStencil`]) that gives `K u` row by
//! row (parallel over node rows for large plates), with no allocation per step.
// Index loops mirror the element and stencil formulas (DOFs p, q; nodes a, b).
#![allow(clippy::needless_range_loop)]

use super::error::PlateError;
use super::mesh::PlateMesh;
use super::mitc4::{self, NDOF_E};
use super::stencil::NodeStencil;

/// Elastic properties and thickness of the plate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlateMaterial {
    /// Density, kg/m^3.
    pub density_kg_m3: f64,
    /// Young's modulus, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson ratio (-1 < nu < 0.5).
    pub poisson_ratio: f64,
    /// Plate thickness, m.
    pub thickness_m: f64,
}

impl PlateMaterial {
    /// The paper's crushing plate material: 0.6 m thick, 2000 kg/m^3, 100 GPa, nu 0.3.
    pub fn paper() -> Self {
        Self {
            density_kg_m3: 2000.0,
            youngs_modulus_pa: 100e9,
            poisson_ratio: 0.3,
            thickness_m: 0.6,
        }
    }

    /// Checks that every value is physical.
    pub fn validate(&self) -> Result<(), PlateError> {
        let positive = [
            ("density_kg_m3", self.density_kg_m3),
            ("youngs_modulus_pa", self.youngs_modulus_pa),
            ("thickness_m", self.thickness_m),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(PlateError::InvalidMaterial(format!(
                    "{name} must be positive and finite, got {v}"
                )));
            }
        }
        let nu = self.poisson_ratio;
        if !(nu > -1.0 && nu < 0.5) {
            return Err(PlateError::InvalidMaterial(format!(
                "poisson_ratio must lie in (-1, 0.5), got {nu}"
            )));
        }
        Ok(())
    }

    /// Bending stiffness `D = E t^3 / (12 (1 - nu^2))`, N m.
    pub fn bending_stiffness(&self) -> f64 {
        let nu = self.poisson_ratio;
        self.youngs_modulus_pa * self.thickness_m.powi(3) / (12.0 * (1.0 - nu * nu))
    }

    /// Shear modulus `G = E / (2 (1 + nu))`, Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Transverse shear stiffness `kappa G t` with `kappa = 5/6`, N/m.
    pub fn shear_stiffness(&self) -> f64 {
        mitc4::SHEAR_FACTOR * self.shear_modulus() * self.thickness_m
    }

    /// Mass per unit area `rho t`, kg/m^2.
    pub fn areal_mass(&self) -> f64 {
        self.density_kg_m3 * self.thickness_m
    }
}

/// A nodal degree of freedom of the plate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dof {
    /// Deflection along z, m.
    W = 0,
    /// Rotation `psi_x` (in-plane x displacement per unit fibre height), rad.
    PsiX = 1,
    /// Rotation `psi_y`, rad.
    PsiY = 2,
}

/// What one explicit step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepInfo {
    /// Time at the end of the step, s.
    pub time_s: f64,
    /// Sum over the nodes with prescribed z-velocity of the force (N, along +z) that the
    /// driver applies to keep them on their prescribed motion. Under a quasi-static load it
    /// balances the contact force: `reaction ~ -sum(add_force)`.
    pub reaction_z_n: f64,
    /// Work done by the driver on the plate during this step, J
    /// (`sum R (v_old + v_new) / 2 dt` over prescribed DOFs).
    pub prescribed_work_j: f64,
    /// Work done on the plate during this step by the forces of `add_force`, J.
    pub external_work_j: f64,
}

/// Kinetic and strain energy at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlateEnergies {
    /// Time of the energies, s.
    pub time_s: f64,
    /// Kinetic energy (translation and rotary inertia), J.
    pub kinetic_j: f64,
    /// Strain energy (bending and transverse shear), J.
    pub strain_j: f64,
}

impl PlateEnergies {
    /// Kinetic plus strain energy, J.
    pub fn total_j(&self) -> f64 {
        self.kinetic_j + self.strain_j
    }
}

/// Result of [`MindlinPlate::solve_static`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticSolveInfo {
    /// Conjugate-gradient iterations used.
    pub iterations: usize,
    /// Final residual `|f - K u|` over the free DOFs, relative to its value at the start.
    pub relative_residual: f64,
}

/// The elastic crushing plate.
#[derive(Clone, Debug)]
pub struct MindlinPlate {
    mesh: PlateMesh,
    mat: PlateMaterial,
    z0_mid_m: f64,
    /// Element stiffness, DOF order (w, psi_x, psi_y) per node, nodes counter-clockwise.
    ke: Box<[[f64; NDOF_E]; NDOF_E]>,
    /// The assembled stiffness as a nine-point nodal stencil (computes `K u`).
    stencil: NodeStencil,
    /// Upper bound of the plate's largest eigenvalue (patch partition), rad^2/s^2.
    lambda_max: f64,
    /// Largest eigenvalue of one element with its lumped masses, rad^2/s^2.
    lambda_element: f64,
    /// Displacements `u[3 n + d]` at the current time (m, rad).
    u: Vec<f64>,
    /// Velocities at the last half step (m/s, rad/s).
    v: Vec<f64>,
    /// Velocities at the half step before (for time-synchronised energies).
    v_prev: Vec<f64>,
    /// Internal forces and moments of the last step (N, N m).
    f_int: Vec<f64>,
    /// The internal forces of the coming step while [`MindlinPlate::step`] forms them.
    f_next: Vec<f64>,
    /// External z-forces, N (cleared by `begin_step`).
    f_ext: Vec<f64>,
    /// Lumped mass per DOF (kg, kg m^2).
    mass: Vec<f64>,
    /// 1 / mass for free DOFs, 0 for prescribed ones.
    inv_mass: Vec<f64>,
    /// Prescribed velocity per DOF (only read where prescribed).
    presc_vel: Vec<f64>,
    /// Prescribed DOF indices (3 n + d), sorted, unique.
    presc_dofs: Vec<usize>,
    /// Diagonal of the assembled stiffness (Jacobi preconditioner).
    k_diag: Vec<f64>,
    time_s: f64,
    last_dt_s: f64,
    prescribed_work_j: f64,
    external_work_j: f64,
}

/// Strain energy `sum_e 1/2 u_e^T K_e u_e` of the displacement field `u - shift_dt * v`.
fn strain_energy_of(
    ke: &[[f64; NDOF_E]; NDOF_E],
    mesh: &PlateMesh,
    u: &[f64],
    v: &[f64],
    shift_dt: f64,
) -> f64 {
    let row = mesh.nx + 1;
    let mut total = 0.0;
    for j in 0..mesh.ny {
        for i in 0..mesh.nx {
            let n0 = j * row + i;
            let n3 = n0 + row;
            let idx = |e: usize| -> usize {
                let (n, d) = (e / 3, e % 3);
                let node = [n0, n0 + 1, n3 + 1, n3][n];
                3 * node + d
            };
            let mut ue = [0.0; NDOF_E];
            for (e, x) in ue.iter_mut().enumerate() {
                let k = idx(e);
                *x = u[k] - shift_dt * v[k];
            }
            let mut s = 0.0;
            for p in 0..NDOF_E {
                let mut kp = 0.0;
                for q in 0..NDOF_E {
                    kp += ke[p][q] * ue[q];
                }
                s += ue[p] * kp;
            }
            total += 0.5 * s;
        }
    }
    total
}

impl MindlinPlate {
    /// Builds a plate at rest with its mid-surface at `z0_mid_m` (m) and no constraints.
    pub fn new(mesh: PlateMesh, mat: PlateMaterial, z0_mid_m: f64) -> Result<Self, PlateError> {
        mesh.validate()?;
        mat.validate()?;
        if !z0_mid_m.is_finite() {
            return Err(PlateError::NonFiniteInput {
                what: "plate mid-surface height z0_mid_m",
                value: z0_mid_m,
            });
        }
        let [hx, hy] = mesh.element_size();
        let t = mat.thickness_m;
        let ke = mitc4::stiffness(hx, hy, t, mat.youngs_modulus_pa, mat.poisson_ratio);
        let area = hx * hy;
        let m_t = mat.areal_mass() * area / 4.0;
        let m_r = mat.density_kg_m3 * t.powi(3) / 12.0 * area / 4.0;
        let mut m_diag = [0.0; NDOF_E];
        for a in 0..4 {
            m_diag[3 * a] = m_t;
            m_diag[3 * a + 1] = m_r;
            m_diag[3 * a + 2] = m_r;
        }
        let lambda_max = mitc4::grid_max_eigenvalue_bound(&ke, &m_diag, mesh.nx, mesh.ny);
        let lambda_element = mitc4::max_eigenvalue(&ke, &m_diag);

        let nn = mesh.node_count();
        let mut mass = vec![0.0; 3 * nn];
        let mut k_diag = vec![0.0; 3 * nn];
        for j in 0..mesh.ny {
            for i in 0..mesh.nx {
                for (a, &n) in mesh.element_nodes(i, j).iter().enumerate() {
                    for d in 0..3 {
                        mass[3 * n + d] += m_diag[3 * a + d];
                        k_diag[3 * n + d] += ke[3 * a + d][3 * a + d];
                    }
                }
            }
        }
        let inv_mass = mass.iter().map(|m| 1.0 / m).collect();
        Ok(Self {
            mesh,
            mat,
            z0_mid_m,
            ke: Box::new(ke),
            stencil: NodeStencil::new(&ke),
            lambda_max,
            lambda_element,
            u: vec![0.0; 3 * nn],
            v: vec![0.0; 3 * nn],
            v_prev: vec![0.0; 3 * nn],
            f_int: vec![0.0; 3 * nn],
            f_next: vec![0.0; 3 * nn],
            f_ext: vec![0.0; nn],
            mass,
            inv_mass,
            presc_vel: vec![0.0; 3 * nn],
            presc_dofs: Vec::new(),
            k_diag,
            time_s: 0.0,
            last_dt_s: 0.0,
            prescribed_work_j: 0.0,
            external_work_j: 0.0,
        })
    }

    /// The mesh.
    pub fn mesh(&self) -> &PlateMesh {
        &self.mesh
    }

    /// The material.
    pub fn material(&self) -> &PlateMaterial {
        &self.mat
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.mesh.node_count()
    }

    /// Number of elements.
    pub fn element_count(&self) -> usize {
        self.mesh.element_count()
    }

    /// Current time (sum of the steps taken), s.
    pub fn time(&self) -> f64 {
        self.time_s
    }

    /// The element stiffness matrix (12 x 12), DOFs (w, psi_x, psi_y) per node.
    pub fn element_stiffness(&self) -> &[[f64; NDOF_E]; NDOF_E] {
        &self.ke
    }

    fn check_node(&self, node: usize) -> Result<(), PlateError> {
        if node < self.node_count() {
            Ok(())
        } else {
            Err(PlateError::NodeOutOfRange {
                node,
                count: self.node_count(),
            })
        }
    }

    fn check_finite(what: &'static str, value: f64) -> Result<(), PlateError> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(PlateError::NonFiniteInput { what, value })
        }
    }

    /// Prescribes the velocity of one DOF (m/s or rad/s) from the next step on.
    pub fn prescribe_dof_velocity(
        &mut self,
        node: usize,
        dof: Dof,
        velocity: f64,
    ) -> Result<(), PlateError> {
        self.check_node(node)?;
        Self::check_finite("prescribed velocity", velocity)?;
        let k = 3 * node + dof as usize;
        self.presc_vel[k] = velocity;
        self.inv_mass[k] = 0.0;
        if let Err(pos) = self.presc_dofs.binary_search(&k) {
            self.presc_dofs.insert(pos, k);
        }
        Ok(())
    }

    /// Prescribes the z-velocity of a node (m/s) from now on (e.g. the 4 corners); its
    /// rotations stay free.
    pub fn prescribe_velocity(&mut self, node: usize, vz_m_s: f64) -> Result<(), PlateError> {
        self.prescribe_dof_velocity(node, Dof::W, vz_m_s)
    }

    /// Holds one DOF of a node still (zero prescribed velocity): a support.
    pub fn fix(&mut self, node: usize, dof: Dof) -> Result<(), PlateError> {
        self.prescribe_dof_velocity(node, dof, 0.0)
    }

    /// Sets the velocity (m/s) of every node whose z-velocity is prescribed; the driver
    /// calls it every step. Prescribed rotations are not touched.
    pub fn set_prescribed_velocity_all(&mut self, vz_m_s: f64) {
        for &k in &self.presc_dofs {
            if k % 3 == 0 {
                self.presc_vel[k] = vz_m_s;
            }
        }
    }

    /// True when DOF `k` (`3 n + d`) has a prescribed velocity.
    pub fn is_prescribed_dof(&self, k: usize) -> bool {
        self.presc_dofs.binary_search(&k).is_ok()
    }

    /// Nodes whose z-velocity is prescribed.
    pub fn prescribed_nodes(&self) -> impl Iterator<Item = usize> + '_ {
        self.presc_dofs
            .iter()
            .filter(|&&k| k % 3 == 0)
            .map(|&k| k / 3)
    }

    /// Initial condition: every node (prescribed ones included) moves along z at `vz_m_s`,
    /// rotations at rest. Starting a prescribed-corner run this way avoids the start-up
    /// transient of a plate that is jerked into motion.
    pub fn set_uniform_velocity(&mut self, vz_m_s: f64) -> Result<(), PlateError> {
        Self::check_finite("uniform plate velocity", vz_m_s)?;
        for n in 0..self.node_count() {
            self.v[3 * n] = vz_m_s;
            self.v[3 * n + 1] = 0.0;
            self.v[3 * n + 2] = 0.0;
        }
        self.v_prev.copy_from_slice(&self.v);
        Ok(())
    }

    /// Sets the displacement of one node: deflection `w` (m) and rotations (rad).
    pub fn set_node_displacement(
        &mut self,
        node: usize,
        w_m: f64,
        psi_x: f64,
        psi_y: f64,
    ) -> Result<(), PlateError> {
        self.check_node(node)?;
        for v in [w_m, psi_x, psi_y] {
            Self::check_finite("node displacement", v)?;
        }
        self.u[3 * node..3 * node + 3].copy_from_slice(&[w_m, psi_x, psi_y]);
        Ok(())
    }

    /// Sets the velocity of one node (m/s, rad/s); prescribed DOFs take their prescribed
    /// value again at the next step.
    pub fn set_node_velocity(
        &mut self,
        node: usize,
        vz_m_s: f64,
        omega_x: f64,
        omega_y: f64,
    ) -> Result<(), PlateError> {
        self.check_node(node)?;
        for v in [vz_m_s, omega_x, omega_y] {
            Self::check_finite("node velocity", v)?;
        }
        self.v[3 * node..3 * node + 3].copy_from_slice(&[vz_m_s, omega_x, omega_y]);
        self.v_prev[3 * node..3 * node + 3].copy_from_slice(&[vz_m_s, omega_x, omega_y]);
        Ok(())
    }

    /// Deflection `w` of node `n` (m, along +z).
    pub fn displacement(&self, n: usize) -> f64 {
        self.u[3 * n]
    }

    /// Rotations `(psi_x, psi_y)` of node `n`, rad.
    pub fn rotation(&self, n: usize) -> [f64; 2] {
        [self.u[3 * n + 1], self.u[3 * n + 2]]
    }

    /// z-velocity of node `n` at the last half step, m/s.
    pub fn velocity_z(&self, n: usize) -> f64 {
        self.v[3 * n]
    }

    /// All displacements, interleaved `[w, psi_x, psi_y]` per node.
    pub fn displacements(&self) -> &[f64] {
        &self.u
    }

    /// All velocities, interleaved like [`Self::displacements`].
    pub fn velocities(&self) -> &[f64] {
        &self.v
    }

    /// Lumped mass per DOF, interleaved (kg for w, kg m^2 for rotations).
    pub fn lumped_masses(&self) -> &[f64] {
        &self.mass
    }

    /// z of the lower surface at node `n` (`z0_mid + w - t/2`), m.
    #[inline]
    pub fn lower_surface_z(&self, n: usize) -> f64 {
        self.z0_mid_m + self.u[3 * n] - 0.5 * self.mat.thickness_m
    }

    /// z of the lower surface at a point given by [`PlateMesh::locate`], m.
    #[inline]
    pub fn lower_surface_z_at(&self, nodes: &[usize; 4], weights: &[f64; 4]) -> f64 {
        let mut w = 0.0;
        for k in 0..4 {
            w += weights[k] * self.u[3 * nodes[k]];
        }
        self.z0_mid_m + w - 0.5 * self.mat.thickness_m
    }

    /// z-velocity of the plate at a point given by [`PlateMesh::locate`], m/s.
    #[inline]
    pub fn velocity_z_at(&self, nodes: &[usize; 4], weights: &[f64; 4]) -> f64 {
        let mut v = 0.0;
        for k in 0..4 {
            v += weights[k] * self.v[3 * nodes[k]];
        }
        v
    }

    /// Adds an external z-force (N) to node `n` for the coming step.
    ///
    /// # Panics
    /// If `n` is not a node of the plate (ids come from [`PlateMesh::locate`] or the mesh).
    #[inline]
    pub fn add_force(&mut self, n: usize, fz_n: f64) {
        self.f_ext[n] += fz_n;
    }

    /// Spreads a z-force (N) over the nodes of a located point with its weights.
    #[inline]
    pub fn add_force_at(&mut self, nodes: &[usize; 4], weights: &[f64; 4], fz_n: f64) {
        for k in 0..4 {
            self.f_ext[nodes[k]] += weights[k] * fz_n;
        }
    }

    /// Adds a uniform pressure `q_pa` (Pa, along +z) as nodal forces `q` x tributary area
    /// (the consistent load of the bilinear deflection field).
    pub fn add_uniform_pressure(&mut self, q_pa: f64) {
        for n in 0..self.node_count() {
            self.f_ext[n] += q_pa * self.mesh.tributary_area(n);
        }
    }

    /// External z-forces accumulated for the coming step, N.
    pub fn external_forces(&self) -> &[f64] {
        &self.f_ext
    }

    /// Zeroes the external forces (start of a step, before contact adds its forces).
    pub fn begin_step(&mut self) {
        self.f_ext.fill(0.0);
    }

    /// Writes `K u` (internal forces and moments) for the displacement vector `u`
    /// (interleaved, length `3 * node_count`) into `f` (same length).
    pub fn internal_forces_into(&self, u: &[f64], f: &mut [f64]) -> Result<(), PlateError> {
        let n = 3 * self.node_count();
        if u.len() != n || f.len() != n {
            return Err(PlateError::InvalidMesh(format!(
                "internal_forces_into needs vectors of length {n} (3 x nodes), got {} and {}",
                u.len(),
                f.len()
            )));
        }
        f.fill(0.0);
        self.stencil.add_forces(&self.mesh, u, f);
        Ok(())
    }

    /// One central-difference step of `dt_s` (s): internal forces from the current
    /// displacements, then `v += (f_ext - f_int) / m dt`, `u += v dt`; prescribed DOFs take
    /// their prescribed velocity. Returns the driver's reaction and the work done.
    pub fn step(&mut self, dt_s: f64) -> Result<StepInfo, PlateError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(PlateError::InvalidTimeStep(dt_s));
        }
        let mut f = std::mem::take(&mut self.f_next);
        self.internal_forces_of_step(&mut f);
        let step = self.step_with_internal(dt_s, &mut f);
        self.f_next = f;
        step
    }

    /// The first half of [`MindlinPlate::step`]: the internal forces `K u` of the coming
    /// step into `f` (N and N m, resized to the DOFs). It only reads the plate, so it can
    /// run while the contact pass reads the plate's surface.
    pub fn internal_forces_of_step(&self, f: &mut Vec<f64>) {
        f.resize(self.f_int.len(), 0.0);
        f.fill(0.0);
        self.stencil.add_forces(&self.mesh, &self.u, f);
    }

    /// The second half of [`MindlinPlate::step`] over `dt_s` (s), with the internal forces
    /// `f_int` that [`MindlinPlate::internal_forces_of_step`] formed since the last step
    /// (the plate keeps them; `f_int` gets the previous ones back).
    pub fn step_with_internal(
        &mut self,
        dt_s: f64,
        f_int: &mut Vec<f64>,
    ) -> Result<StepInfo, PlateError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(PlateError::InvalidTimeStep(dt_s));
        }
        if f_int.len() != self.f_int.len() {
            return Err(PlateError::InvalidMesh(format!(
                "step_with_internal needs {} internal forces (3 x nodes), got {}",
                self.f_int.len(),
                f_int.len()
            )));
        }
        std::mem::swap(&mut self.f_int, f_int);
        self.v_prev.copy_from_slice(&self.v);

        let mut reaction = 0.0;
        let mut presc_work = 0.0;
        for &k in &self.presc_dofs {
            let v_new = self.presc_vel[k];
            let v_old = self.v[k];
            let f_ext = if k % 3 == 0 { self.f_ext[k / 3] } else { 0.0 };
            let r = self.mass[k] * (v_new - v_old) / dt_s + self.f_int[k] - f_ext;
            if k % 3 == 0 {
                reaction += r;
            }
            presc_work += r * 0.5 * (v_old + v_new) * dt_s;
            self.v[k] = v_new;
        }

        let mut ext_work = 0.0;
        // A non-finite velocity or force always makes the displacement non-finite, so
        // checking `u` suffices; `&=` of booleans keeps the loop free of FP reductions.
        let mut finite = true;
        let nodes = self
            .u
            .chunks_exact_mut(3)
            .zip(self.v.chunks_exact_mut(3))
            .zip(self.f_int.chunks_exact(3))
            .zip(self.inv_mass.chunks_exact(3))
            .zip(self.v_prev.chunks_exact(3))
            .zip(&self.f_ext);
        for (((((u, v), fi), im), vp), &fz) in nodes {
            let fe = [fz, 0.0, 0.0];
            for d in 0..3 {
                let vn = v[d] + (fe[d] - fi[d]) * im[d] * dt_s;
                v[d] = vn;
                u[d] += vn * dt_s;
                finite &= u[d].is_finite();
            }
            ext_work += fz * 0.5 * (vp[0] + v[0]) * dt_s;
        }
        self.time_s += dt_s;
        self.last_dt_s = dt_s;
        if !(finite && ext_work.is_finite() && reaction.is_finite()) {
            return Err(self.non_finite_error());
        }
        self.prescribed_work_j += presc_work;
        self.external_work_j += ext_work;
        Ok(StepInfo {
            time_s: self.time_s,
            reaction_z_n: reaction,
            prescribed_work_j: presc_work,
            external_work_j: ext_work,
        })
    }

    fn non_finite_error(&self) -> PlateError {
        const NAMES: [&str; 3] = ["w", "psi_x", "psi_y"];
        for n in 0..self.node_count() {
            if !self.f_ext[n].is_finite() {
                return PlateError::NonFinite {
                    node: n,
                    quantity: "external force",
                    time_s: self.time_s,
                };
            }
            for d in 0..3 {
                let k = 3 * n + d;
                if !self.u[k].is_finite() || !self.v[k].is_finite() {
                    return PlateError::NonFinite {
                        node: n,
                        quantity: NAMES[d],
                        time_s: self.time_s,
                    };
                }
            }
        }
        // Overflow of the check sum only: report the largest value.
        let (k, _) =
            self.u
                .iter()
                .chain(self.v.iter())
                .enumerate()
                .fold((0, 0.0_f64), |best, (k, &x)| {
                    if x.abs() > best.1 {
                        (k, x.abs())
                    } else {
                        best
                    }
                });
        let k = k % self.u.len();
        PlateError::NonFinite {
            node: k / 3,
            quantity: NAMES[k % 3],
            time_s: self.time_s,
        }
    }

    /// Critical central-difference step `2 / omega_max` (s) with safety factor 1.0; the
    /// caller multiplies by its own factor (0.9). `omega_max` is a rigorous upper bound of
    /// the plate's highest angular frequency, whatever DOFs are held, tight to about 1 %
    /// (see [`mitc4::grid_max_eigenvalue_bound`]).
    pub fn stable_time_step(&self) -> f64 {
        2.0 / self.lambda_max.sqrt()
    }

    /// The upper bound of the plate's highest angular frequency used for the step, rad/s.
    pub fn max_frequency_bound(&self) -> f64 {
        self.lambda_max.sqrt()
    }

    /// Highest angular frequency of a single element with its lumped masses, rad/s
    /// (a looser bound than [`Self::max_frequency_bound`]).
    pub fn max_element_frequency(&self) -> f64 {
        self.lambda_element.sqrt()
    }

    /// Kinetic energy `1/2 sum m v^2` with the half-step velocities (translation and
    /// rotary inertia), J.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self
            .mass
            .iter()
            .zip(&self.v)
            .map(|(m, v)| m * v * v)
            .sum::<f64>()
    }

    /// Strain energy `1/2 u^T K u` of the current displacements, J (one pass over the
    /// elements, about the cost of a step: call it at output intervals).
    pub fn strain_energy(&self) -> f64 {
        strain_energy_of(&self.ke, &self.mesh, &self.u, &self.v, 0.0)
    }

    /// Kinetic and strain energy at the same instant, the start of the last step `t_n`:
    /// `u_n = u - v dt`, `v_n = (v(n-1/2) + v(n+1/2)) / 2`. Unlike
    /// `kinetic_energy() + strain_energy()` (half a step apart, an error of order
    /// `omega dt`), their sum is conserved to order `(omega dt)^2` in free vibration.
    pub fn synchronized_energies(&self) -> PlateEnergies {
        let kinetic = 0.125
            * self
                .mass
                .iter()
                .zip(self.v.iter().zip(&self.v_prev))
                .map(|(m, (a, b))| m * (a + b) * (a + b))
                .sum::<f64>();
        let strain = strain_energy_of(&self.ke, &self.mesh, &self.u, &self.v, self.last_dt_s);
        PlateEnergies {
            time_s: self.time_s - self.last_dt_s,
            kinetic_j: kinetic,
            strain_j: strain,
        }
    }

    /// The energy that central differences conserve exactly in a linear undamped system,
    /// `1/2 v(n+1/2)' M v(n+1/2) + 1/2 u_n' K u_(n+1)` (J), with `u_n` the displacements
    /// at the start of the last step (their internal forces are kept from the step, so this
    /// costs one pass over the nodes). It is positive definite exactly when the step is
    /// below the critical step, and its change equals `prescribed_work + external_work`
    /// to round-off; it differs from kinetic + strain energy by order `omega dt`.
    pub fn integrator_energy(&self) -> f64 {
        let cross: f64 = self.f_int.iter().zip(&self.u).map(|(f, u)| f * u).sum();
        self.kinetic_energy() + 0.5 * cross
    }

    /// Cumulative work of the driver on the prescribed DOFs, J.
    pub fn prescribed_work(&self) -> f64 {
        self.prescribed_work_j
    }

    /// Cumulative work of the external forces (`add_force`), J.
    pub fn external_work(&self) -> f64 {
        self.external_work_j
    }

    /// Deflection of the centre node (m, along +z).
    pub fn centre_displacement(&self) -> f64 {
        self.u[3 * self.mesh.centre_node()]
    }

    /// Mean deflection of the four corner nodes (m, along +z).
    pub fn corner_displacement(&self) -> f64 {
        0.25 * self
            .mesh
            .corner_nodes()
            .iter()
            .map(|&n| self.u[3 * n])
            .sum::<f64>()
    }

    /// Total translational mass `rho t A`, kg.
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().step_by(3).sum()
    }

    /// Static equilibrium `K u = f_ext` by Jacobi-preconditioned conjugate gradients on
    /// the free DOFs; prescribed DOFs keep their current displacement, the current
    /// displacements are the first guess and the iteration stops when the residual has
    /// dropped by `rel_tol`. Velocities are left alone. For tests and initial states
    /// (allocates its work vectors).
    pub fn solve_static(
        &mut self,
        rel_tol: f64,
        max_iter: usize,
    ) -> Result<StaticSolveInfo, PlateError> {
        let n = self.u.len();
        let free: Vec<bool> = self.inv_mass.iter().map(|&x| x != 0.0).collect();
        let mut rhs = vec![0.0; n];
        for (k, r) in rhs.iter_mut().enumerate() {
            if k % 3 == 0 && free[k] {
                *r = self.f_ext[k / 3];
            }
        }
        let mut r = vec![0.0; n];
        self.stencil.add_forces(&self.mesh, &self.u, &mut r);
        for k in 0..n {
            r[k] = if free[k] { rhs[k] - r[k] } else { 0.0 };
        }
        let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
        let f_norm = norm(&r).max(1e-300);
        let mut z: Vec<f64> = (0..n).map(|k| r[k] / self.k_diag[k]).collect();
        let mut p = z.clone();
        let mut q = vec![0.0; n];
        let mut rz: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
        let mut res = norm(&r) / f_norm;
        for it in 0..max_iter {
            if res <= rel_tol {
                return Ok(StaticSolveInfo {
                    iterations: it,
                    relative_residual: res,
                });
            }
            q.fill(0.0);
            self.stencil.add_forces(&self.mesh, &p, &mut q);
            for k in 0..n {
                if !free[k] {
                    q[k] = 0.0;
                }
            }
            let pq: f64 = p.iter().zip(&q).map(|(a, b)| a * b).sum();
            if pq.is_nan() || pq <= 0.0 {
                return Err(PlateError::StaticNotConverged {
                    iterations: it,
                    residual: res,
                });
            }
            let alpha = rz / pq;
            for k in 0..n {
                self.u[k] += alpha * p[k];
                r[k] -= alpha * q[k];
                z[k] = r[k] / self.k_diag[k];
            }
            let rz_new: f64 = r.iter().zip(&z).map(|(a, b)| a * b).sum();
            let beta = rz_new / rz;
            rz = rz_new;
            for k in 0..n {
                p[k] = z[k] + beta * p[k];
            }
            res = norm(&r) / f_norm;
        }
        if res <= rel_tol {
            Ok(StaticSolveInfo {
                iterations: max_iter,
                relative_residual: res,
            })
        } else {
            Err(PlateError::StaticNotConverged {
                iterations: max_iter,
                residual: res,
            })
        }
    }
}
