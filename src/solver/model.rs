//! A standalone finite-element model (nodes + blocks) and the explicit solver that steps it.
//! The process-surface patch (`crate::patch`) reuses the same pieces with contact and a plate.

use crate::mesh::NodeSet;

use super::{integrate_nodes, ElementParams, EnergyAccount, HexBlock, SolverError};

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverParams {
    /// Fraction of the critical step used (0.9).
    pub safety: f64,
    pub element: ElementParams,
    /// A fixed time step, s, instead of the stable one (the run is checked for instability).
    pub fixed_dt_s: Option<f64>,
    /// Energy balance error (fraction) above which a growing total energy counts as
    /// instability (0.05).
    pub instability_threshold: f64,
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams {
            safety: 0.9,
            element: ElementParams::default(),
            fixed_dt_s: None,
            instability_threshold: 0.05,
        }
    }
}

/// Nodes, element blocks and constant nodal loads (N).
#[derive(Debug, Clone)]
pub struct Model {
    pub nodes: NodeSet,
    pub blocks: Vec<HexBlock>,
    /// Constant external nodal forces `(node, [fx, fy, fz])`, N.
    pub loads: Vec<(usize, [f64; 3])>,
}

impl Model {
    pub fn new(nodes: NodeSet, blocks: Vec<HexBlock>) -> Self {
        Model {
            nodes,
            blocks,
            loads: Vec::new(),
        }
    }

    /// Lumped nodal masses from the alive elements of every block.
    pub fn assemble_mass(&mut self) {
        self.nodes.mass.fill(0.0);
        for b in &self.blocks {
            b.add_lumped_mass(&mut self.nodes.mass);
        }
    }

    pub fn element_count(&self) -> usize {
        self.blocks.iter().map(|b| b.len()).sum()
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Time after the step, s.
    pub time_s: f64,
    /// The step just taken, s.
    pub dt_s: f64,
    /// The stable step at the current configuration (before the safety factor), s.
    pub stable_dt_s: f64,
}

/// Central-difference stepping of a [`Model`], with the energy account checked every step.
#[derive(Debug, Clone)]
pub struct ExplicitSolver {
    pub params: SolverParams,
    pub time_s: f64,
    pub steps: u64,
    pub energy: EnergyAccount,
    /// Step used to move the nodes last (the strain increment of the next stress update), s.
    dt_prev_s: f64,
    /// Step to use next, s.
    dt_next_s: f64,
    stable_dt_s: f64,
}

/// Energy-based instability check shared by every stepping loop: a total energy that grows
/// beyond `threshold` of the reference is instability.
pub(crate) fn check_energy(
    energy: &EnergyAccount,
    threshold: f64,
    time_s: f64,
    step: u64,
    dt_s: f64,
    stable_dt_s: f64,
) -> Result<(), SolverError> {
    // The first steps carry start-up transients of tiny energies (a prescribed velocity
    // switched on, say); a real instability grows exponentially and is caught right after.
    const WARM_UP_STEPS: u64 = 2;
    let err = energy.balance_error();
    let nonfinite = !energy.total_j().is_finite() || !err.is_finite();
    if nonfinite || (step > WARM_UP_STEPS && err > threshold) {
        return Err(SolverError::Unstable {
            error_pct: if err.is_finite() {
                100.0 * err
            } else {
                f64::INFINITY
            },
            time_s,
            step,
            dt_s,
            stable_dt_s,
        });
    }
    Ok(())
}

impl ExplicitSolver {
    /// Prepares `model` (masses, initial energy, first stable step).
    pub fn new(params: SolverParams, model: &mut Model) -> Result<Self, SolverError> {
        if !(params.safety > 0.0 && params.safety <= 1.0) {
            return Err(SolverError::Setup(format!(
                "time step safety factor {} must be in (0, 1]",
                params.safety
            )));
        }
        model.assemble_mass();
        let mut stable = f64::INFINITY;
        let nodes = &mut model.nodes;
        nodes.clear_forces();
        for b in &mut model.blocks {
            let s = b.compute_forces(nodes, 0.0, &params.element, 0.0, 0)?;
            stable = stable.min(s.stable_dt_s);
        }
        if !stable.is_finite() {
            return Err(SolverError::Setup(
                "the model has no deformable element".into(),
            ));
        }
        let energy = EnergyAccount {
            kinetic_j: model.nodes.kinetic_energy(),
            initial_j: model.nodes.kinetic_energy(),
            ..Default::default()
        };
        let dt_next_s = params.fixed_dt_s.unwrap_or(params.safety * stable);
        Ok(ExplicitSolver {
            params,
            time_s: 0.0,
            steps: 0,
            energy,
            dt_prev_s: 0.0,
            dt_next_s,
            stable_dt_s: stable,
        })
    }

    /// The step the next call to [`ExplicitSolver::step`] will take, s.
    pub fn next_dt(&self) -> f64 {
        self.dt_next_s
    }

    /// The stable step of the current configuration (no safety factor), s.
    pub fn stable_dt(&self) -> f64 {
        self.stable_dt_s
    }

    /// One central-difference step.
    pub fn step(&mut self, model: &mut Model) -> Result<StepReport, SolverError> {
        let dt = self.dt_next_s;
        let nodes = &mut model.nodes;
        nodes.clear_forces();
        let mut stable = f64::INFINITY;
        for b in &mut model.blocks {
            let s = b.compute_forces(
                nodes,
                self.dt_prev_s,
                &self.params.element,
                self.time_s,
                self.steps,
            )?;
            self.energy.internal_j += s.internal_j;
            self.energy.hourglass_j += s.hourglass_j;
            self.energy.damping_j += s.damping_j;
            stable = stable.min(s.stable_dt_s);
        }
        let mut load_work = 0.0;
        for &(n, f) in &model.loads {
            nodes.fx[n] += f[0];
            nodes.fy[n] += f[1];
            nodes.fz[n] += f[2];
        }
        let v_before: Vec<[f64; 3]> = if model.loads.is_empty() {
            Vec::new()
        } else {
            model
                .loads
                .iter()
                .map(|&(n, _)| [nodes.vx[n], nodes.vy[n], nodes.vz[n]])
                .collect()
        };
        let ns = integrate_nodes(nodes, dt, self.time_s, self.steps)?;
        for (k, &(n, f)) in model.loads.iter().enumerate() {
            let vb = v_before[k];
            let va = [nodes.vx[n], nodes.vy[n], nodes.vz[n]];
            for c in 0..3 {
                load_work += f[c] * 0.5 * (vb[c] + va[c]) * dt;
            }
        }
        self.energy.kinetic_j = ns.kinetic_j;
        self.energy.external_work_j += ns.constraint_work_j + load_work;
        self.time_s += dt;
        self.steps += 1;
        self.dt_prev_s = dt;
        self.stable_dt_s = stable;
        check_energy(
            &self.energy,
            self.params.instability_threshold,
            self.time_s,
            self.steps,
            dt,
            stable,
        )?;
        self.dt_next_s = self
            .params
            .fixed_dt_s
            .unwrap_or(self.params.safety * stable);
        Ok(StepReport {
            time_s: self.time_s,
            dt_s: dt,
            stable_dt_s: stable,
        })
    }
}
