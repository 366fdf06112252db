//! A standalone finite-element model (nodes + blocks) and the explicit solver that steps it.
//! The process-surface patch (`crate::patch`) reuses the same pieces with contact and a plate.

use crate::mesh::NodeSet;

use super::{integrate_nodes, ElementParams, EnergyAccount, HexBlock, SolverError, StepClock};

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
    pub energy: EnergyAccount,
    clock: StepClock,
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
        Ok(ExplicitSolver {
            clock: StepClock::start(stable, &params),
            params,
            energy,
        })
    }

    /// Time, s.
    pub fn time_s(&self) -> f64 {
        self.clock.time_s
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.clock.steps
    }

    /// The step the next call to [`ExplicitSolver::step`] will take, s.
    pub fn next_dt(&self) -> f64 {
        self.clock.dt_next_s
    }

    /// The stable step of the current configuration (no safety factor), s.
    pub fn stable_dt(&self) -> f64 {
        self.clock.stable_dt_s
    }

    /// One central-difference step.
    pub fn step(&mut self, model: &mut Model) -> Result<StepReport, SolverError> {
        let c = self.clock;
        let dt = c.dt_next_s;
        let nodes = &mut model.nodes;
        nodes.clear_forces();
        let mut stable = f64::INFINITY;
        for b in &mut model.blocks {
            let s =
                b.compute_forces(nodes, c.dt_prev_s, &self.params.element, c.time_s, c.steps)?;
            self.energy.internal_j += s.internal_j;
            self.energy.hourglass_j += s.hourglass_j;
            self.energy.damping_j += s.damping_j;
            stable = stable.min(s.stable_dt_s);
        }
        // Work of the loads with the mid-step velocity: dt/2 (f.v(n-1/2) + f.v(n+1/2)).
        let load_power = |nodes: &NodeSet| -> f64 {
            let mut p = 0.0;
            for &(n, f) in &model.loads {
                p += f[0] * nodes.vx[n] + f[1] * nodes.vy[n] + f[2] * nodes.vz[n];
            }
            p
        };
        for &(n, f) in &model.loads {
            nodes.fx[n] += f[0];
            nodes.fy[n] += f[1];
            nodes.fz[n] += f[2];
        }
        let power_before = load_power(nodes);
        let ns = integrate_nodes(nodes, dt, c.time_s, c.steps)?;
        let load_work = 0.5 * dt * (power_before + load_power(nodes));
        self.energy.kinetic_j = ns.kinetic_j;
        self.energy.external_work_j += ns.constraint_work_j + load_work;
        self.clock
            .close_step(dt, stable, &self.energy, &self.params)?;
        Ok(StepReport {
            time_s: self.clock.time_s,
            dt_s: dt,
            stable_dt_s: stable,
        })
    }
}
