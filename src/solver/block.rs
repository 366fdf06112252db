//! A block of hexahedra sharing one material: element state and the per-step force loop.

use crate::element::{
    self as hex8, column_characteristic_length, column_force_into, column_hourglass_add,
    column_kinematics, ColumnConstants, Hex8,
};
use crate::material::{Material, SolidMaterial};
use crate::mesh::NodeSet;

use super::time_step::{critical_step, element_damping_ratio};
use super::SolverError;

/// How the nodes of a block move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kinematics {
    /// General 3-D motion: six stress components.
    General,
    /// Column elements whose nodes move along z only: three stress components (fast path).
    Column,
}

/// Numerical parameters of the element loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementParams {
    /// Flanagan-Belytschko viscous hourglass coefficient QH (0.1; above 0.15 can go unstable).
    pub hourglass_qh: f64,
    /// Quadratic and linear bulk viscosity coefficients Q1 (1.5) and Q2 (0.06).
    pub bulk_q1: f64,
    pub bulk_q2: f64,
}

impl Default for ElementParams {
    fn default() -> Self {
        ElementParams {
            hourglass_qh: 0.1,
            bulk_q1: 1.5,
            bulk_q2: 0.06,
        }
    }
}

/// Energy increments of one pass over a block, J, and its stable step, s.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BlockStep {
    pub internal_j: f64,
    pub hourglass_j: f64,
    pub damping_j: f64,
    pub stable_dt_s: f64,
}

/// Hexahedra of one material.
#[derive(Debug, Clone)]
pub struct HexBlock {
    pub name: String,
    pub material: Material,
    pub conn: Vec<[u32; 8]>,
    kinematics: Kinematics,
    alive: Vec<bool>,
    alive_list: Vec<u32>,
    /// Initial volume, m3.
    v0: Vec<f64>,
    /// Current volume, m3.
    volume: Vec<f64>,
    /// Foam damper coefficient `a = DAMP rho c L0`, Pa s.
    damper: Vec<f64>,
    /// Stress work done on each element since the start, J.
    work_j: Vec<f64>,
    stress6: Vec<[f64; 6]>,
    stress3: Vec<[f64; 3]>,
    column: Vec<ColumnConstants>,
}

#[inline(always)]
fn gather(nodes: &NodeSet, conn: &[u32; 8], x: &mut Hex8, v: &mut Hex8) {
    for (i, &n) in conn.iter().enumerate() {
        let n = n as usize;
        x[0][i] = nodes.x[n];
        x[1][i] = nodes.y[n];
        x[2][i] = nodes.z[n];
        v[0][i] = nodes.vx[n];
        v[1][i] = nodes.vy[n];
        v[2][i] = nodes.vz[n];
    }
}

impl HexBlock {
    /// A block of the given elements (node order of [`Hex8`]) in the initial configuration of
    /// `nodes`.
    pub fn new(
        name: &str,
        material: Material,
        conn: Vec<[u32; 8]>,
        kinematics: Kinematics,
        nodes: &NodeSet,
    ) -> Result<Self, SolverError> {
        let n = conn.len();
        let mut v0 = Vec::with_capacity(n);
        let mut damper = Vec::with_capacity(n);
        let mut column = Vec::new();
        let mut x = [[0.0; 8]; 3];
        let mut v = [[0.0; 8]; 3];
        for (e, c) in conn.iter().enumerate() {
            if c.iter().any(|&k| k as usize >= nodes.len()) {
                return Err(SolverError::Setup(format!(
                    "block '{name}': element {e} refers to a node beyond the {} nodes",
                    nodes.len()
                )));
            }
            gather(nodes, c, &mut x, &mut v);
            let vol = hex8::volume(&x);
            if !(vol > 0.0) {
                return Err(SolverError::Setup(format!(
                    "block '{name}': element {e} has non-positive volume {vol:.3e} m3 (check the \
                     node order: 0-3 bottom counter-clockwise, 4-7 top)"
                )));
            }
            if kinematics == Kinematics::Column {
                let cc = ColumnConstants::new(&x).map_err(|err| {
                    SolverError::Setup(format!("block '{name}': element {e}: {err}"))
                })?;
                column.push(cc);
            }
            let l0 = hex8::characteristic_length(&x, vol);
            v0.push(vol);
            damper.push(match &material {
                Material::Foam(m) => m.damping_coefficient(l0),
                Material::Elastic(m) => m.damping_coefficient(l0),
                Material::Rigid { .. } => 0.0,
            });
        }
        let (stress6, stress3) = match kinematics {
            Kinematics::General => (vec![[0.0; 6]; n], Vec::new()),
            Kinematics::Column => (Vec::new(), vec![[0.0; 3]; n]),
        };
        Ok(HexBlock {
            name: name.to_string(),
            material,
            conn,
            kinematics,
            alive: vec![true; n],
            alive_list: (0..n as u32).collect(),
            volume: v0.clone(),
            v0,
            damper,
            work_j: vec![0.0; n],
            stress6,
            stress3,
            column,
        })
    }

    pub fn len(&self) -> usize {
        self.conn.len()
    }

    pub fn is_empty(&self) -> bool {
        self.conn.is_empty()
    }

    pub fn kinematics(&self) -> Kinematics {
        self.kinematics
    }

    pub fn is_alive(&self, e: usize) -> bool {
        self.alive[e]
    }

    pub fn alive_count(&self) -> usize {
        self.alive_list.len()
    }

    /// Kills element `e`: from now on it exerts no force on anything.
    pub fn kill(&mut self, e: usize) {
        if self.alive[e] {
            self.alive[e] = false;
            self.alive_list.retain(|&k| k as usize != e);
        }
    }

    /// Kills many elements at once.
    pub fn kill_many(&mut self, elements: &[usize]) {
        for &e in elements {
            self.alive[e] = false;
        }
        let alive = &self.alive;
        self.alive_list.retain(|&k| alive[k as usize]);
    }

    /// Adds the lumped masses `rho V0 / 8` of the alive elements into `mass`, kg.
    pub fn add_lumped_mass(&self, mass: &mut [f64]) {
        let rho = self.material.density();
        for &e in &self.alive_list {
            let m = rho * self.v0[e as usize] / 8.0;
            for &n in &self.conn[e as usize] {
                mass[n as usize] += m;
            }
        }
    }

    /// Initial volume of element `e`, m3.
    pub fn initial_volume(&self, e: usize) -> f64 {
        self.v0[e]
    }

    /// Current volume of element `e`, m3 (as of the last force pass).
    pub fn volume(&self, e: usize) -> f64 {
        self.volume[e]
    }

    /// Volumetric strain `1 - V/V0` of element `e`.
    pub fn volumetric_strain(&self, e: usize) -> f64 {
        1.0 - self.volume[e] / self.v0[e]
    }

    /// Stress component zz of element `e`, Pa (compression negative).
    pub fn stress_zz(&self, e: usize) -> f64 {
        match self.kinematics {
            Kinematics::General => self.stress6[e][2],
            Kinematics::Column => self.stress3[e][0],
        }
    }

    /// Full stress of element `e` in Voigt order `[xx, yy, zz, xy, yz, zx]`, Pa.
    pub fn stress(&self, e: usize) -> [f64; 6] {
        match self.kinematics {
            Kinematics::General => self.stress6[e],
            Kinematics::Column => {
                let s = self.stress3[e];
                [0.0, 0.0, s[0], 0.0, s[2], s[1]]
            }
        }
    }

    /// Stress work done on element `e` since the start, J.
    pub fn work_j(&self, e: usize) -> f64 {
        self.work_j[e]
    }

    /// Subtracts the internal forces of the alive elements from the node force accumulators
    /// and returns the energy increments of this step and the stable time step.
    pub fn compute_forces(
        &mut self,
        nodes: &mut NodeSet,
        dt_s: f64,
        params: &ElementParams,
        time_s: f64,
        step: u64,
    ) -> Result<BlockStep, SolverError> {
        let material =
            std::mem::replace(&mut self.material, Material::Rigid { density_kg_m3: 0.0 });
        let result = match (&material, self.kinematics) {
            (Material::Rigid { .. }, _) => Ok(BlockStep {
                stable_dt_s: f64::INFINITY,
                ..Default::default()
            }),
            (Material::Foam(m), Kinematics::Column) => {
                self.column_pass(m, nodes, dt_s, params, time_s, step)
            }
            (Material::Elastic(m), Kinematics::Column) => {
                self.column_pass(m, nodes, dt_s, params, time_s, step)
            }
            (Material::Foam(m), Kinematics::General) => {
                self.general_pass(m, nodes, dt_s, params, time_s, step)
            }
            (Material::Elastic(m), Kinematics::General) => {
                self.general_pass(m, nodes, dt_s, params, time_s, step)
            }
        };
        self.material = material;
        result
    }

    fn inverted(&self, e: usize, volume_m3: f64, time_s: f64, step: u64) -> SolverError {
        SolverError::Inverted {
            block: self.name.clone(),
            element: e,
            volume_m3,
            time_s,
            step,
        }
    }

    fn column_pass<M: SolidMaterial>(
        &mut self,
        mat: &M,
        nodes: &mut NodeSet,
        dt: f64,
        params: &ElementParams,
        time_s: f64,
        step: u64,
    ) -> Result<BlockStep, SolverError> {
        let rho = mat.density();
        let c = mat.wave_speed();
        let mut out = BlockStep {
            stable_dt_s: f64::INFINITY,
            ..Default::default()
        };
        let mut z = [0.0; 8];
        let mut vz = [0.0; 8];
        let mut f = [0.0; 8];
        for &e in &self.alive_list {
            let e = e as usize;
            let conn = &self.conn[e];
            for i in 0..8 {
                let n = conn[i] as usize;
                z[i] = nodes.z[n];
                vz[i] = nodes.vz[n];
            }
            let cc = &self.column[e];
            let k = column_kinematics(cc, &z, &vz);
            let vol = k.volume_m3;
            if !(vol > 0.0) {
                return Err(self.inverted(e, vol, time_s, step));
            }
            self.volume[e] = vol;
            let eps_v = 1.0 - vol / self.v0[e];
            let s = &mut self.stress3[e];
            let old = *s;
            mat.update_stress_column(s, &k.rate, dt, eps_v);
            let d = k.rate;
            let work = 0.5
                * ((old[0] + s[0]) * d[0]
                    + 2.0 * (old[1] + s[1]) * d[1]
                    + 2.0 * (old[2] + s[2]) * d[2])
                * vol
                * dt;
            self.work_j[e] += work;
            out.internal_j += work;
            // Viscous stresses: the foam damper a D and the bulk viscosity q (on the pressure).
            let a = self.damper[e];
            let l = vol.cbrt();
            let q = hex8::bulk_viscosity(rho, l, c, d[0], params.bulk_q1, params.bulk_q2);
            let total = [s[0] + a * d[0] - q, s[1] + a * d[1], s[2] + a * d[2]];
            out.damping_j +=
                (a * (d[0] * d[0] + 2.0 * d[1] * d[1] + 2.0 * d[2] * d[2]) - q * d[0]) * vol * dt;
            column_force_into(cc, &k, &total, &mut f);
            for fi in f.iter_mut() {
                *fi = -*fi;
            }
            let c_h = hex8::hourglass_coefficient(params.hourglass_qh, rho, c, vol);
            out.hourglass_j += column_hourglass_add(cc, &k, &z, &vz, c_h, &mut f) * dt;
            for i in 0..8 {
                nodes.fz[conn[i] as usize] += f[i];
            }
            let length = column_characteristic_length(cc, &k, &z);
            let xi = element_damping_ratio(a, rho, c, length, d[0], params.bulk_q1, params.bulk_q2);
            out.stable_dt_s = out.stable_dt_s.min(critical_step(length, c, xi));
        }
        Ok(out)
    }

    fn general_pass<M: SolidMaterial>(
        &mut self,
        mat: &M,
        nodes: &mut NodeSet,
        dt: f64,
        params: &ElementParams,
        time_s: f64,
        step: u64,
    ) -> Result<BlockStep, SolverError> {
        let rho = mat.density();
        let c = mat.wave_speed();
        let mut out = BlockStep {
            stable_dt_s: f64::INFINITY,
            ..Default::default()
        };
        let mut x = [[0.0; 8]; 3];
        let mut v = [[0.0; 8]; 3];
        let mut b = [[0.0; 8]; 3];
        let mut f = [[0.0; 8]; 3];
        let mut fh = [[0.0; 8]; 3];
        let mut g = [[0.0; 8]; 4];
        for &e in &self.alive_list {
            let e = e as usize;
            let conn = self.conn[e];
            gather(nodes, &conn, &mut x, &mut v);
            let vol = hex8::b_vectors_into(&x, &mut b);
            if !(vol > 0.0) {
                return Err(self.inverted(e, vol, time_s, step));
            }
            self.volume[e] = vol;
            let d = hex8::strain_rate(&v, &b, vol);
            let eps_v = 1.0 - vol / self.v0[e];
            let s = &mut self.stress6[e];
            let old = *s;
            mat.update_stress(s, &d, dt, eps_v);
            let mut power = 0.0;
            for i in 0..6 {
                let w = if i < 3 { 1.0 } else { 2.0 };
                power += w * 0.5 * (old[i] + s[i]) * d[i];
            }
            let work = power * vol * dt;
            self.work_j[e] += work;
            out.internal_j += work;
            let a = self.damper[e];
            let l = vol.cbrt();
            let tr = d[0] + d[1] + d[2];
            let q = hex8::bulk_viscosity(rho, l, c, tr, params.bulk_q1, params.bulk_q2);
            let mut total = *s;
            let mut dd = 0.0;
            for i in 0..6 {
                total[i] += a * d[i];
                let w = if i < 3 { 1.0 } else { 2.0 };
                dd += w * d[i] * d[i];
            }
            for t in total.iter_mut().take(3) {
                *t -= q;
            }
            out.damping_j += (a * dd - q * tr) * vol * dt;
            hex8::internal_force_into(&total, &b, &mut f);
            hex8::hourglass_shape_into(&x, &b, vol, &mut g);
            let c_h = hex8::hourglass_coefficient(params.hourglass_qh, rho, c, vol);
            for comp in fh.iter_mut() {
                comp.fill(0.0);
            }
            out.hourglass_j += hex8::hourglass_force_into(&v, &g, c_h, &mut fh) * dt;
            for i in 0..8 {
                let n = conn[i] as usize;
                nodes.fx[n] += fh[0][i] - f[0][i];
                nodes.fy[n] += fh[1][i] - f[1][i];
                nodes.fz[n] += fh[2][i] - f[2][i];
            }
            let length = hex8::characteristic_length(&x, vol);
            let xi = element_damping_ratio(a, rho, c, length, tr, params.bulk_q1, params.bulk_q2);
            out.stable_dt_s = out.stable_dt_s.min(critical_step(length, c, xi));
        }
        Ok(out)
    }
}
