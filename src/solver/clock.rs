//! The clock of an explicit run: time, steps, the last and the next time step and the
//! stable step. Closing a step checks the energy account for instability and picks the
//! next step; every stepping loop (the solver, the patch) closes its steps here.

use super::{EnergyAccount, SolverError, SolverParams};

/// Time and steps of an explicit run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepClock {
    /// Time, s.
    pub time_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// Step used to move the nodes last (the strain increment of the next stress update), s.
    pub dt_prev_s: f64,
    /// Step the next step takes, s.
    pub dt_next_s: f64,
    /// Stable step of the current configuration (no safety factor), s.
    pub stable_dt_s: f64,
}

impl StepClock {
    /// The clock at time 0 with the stable step `stable_dt_s` (s) of the initial state.
    pub fn start(stable_dt_s: f64, params: &SolverParams) -> Self {
        StepClock {
            time_s: 0.0,
            steps: 0,
            dt_prev_s: 0.0,
            dt_next_s: next_step(stable_dt_s, params),
            stable_dt_s,
        }
    }

    /// Closes a step of `dt_s` (s) after which the stable step is `stable_dt_s` (s):
    /// advances the time, checks `energy` for instability and picks the next step.
    pub fn close_step(
        &mut self,
        dt_s: f64,
        stable_dt_s: f64,
        energy: &EnergyAccount,
        params: &SolverParams,
    ) -> Result<(), SolverError> {
        self.time_s += dt_s;
        self.steps += 1;
        self.dt_prev_s = dt_s;
        self.stable_dt_s = stable_dt_s;
        check_energy(
            energy,
            params.instability_threshold,
            self.time_s,
            self.steps,
            dt_s,
            stable_dt_s,
        )?;
        self.dt_next_s = next_step(stable_dt_s, params);
        Ok(())
    }
}

/// The fixed step if one is set, else the stable step times the safety factor, s.
fn next_step(stable_dt_s: f64, params: &SolverParams) -> f64 {
    params.fixed_dt_s.unwrap_or(params.safety * stable_dt_s)
}

/// Energy-based instability check: a total energy that grows beyond `threshold` of the
/// reference is instability.
fn check_energy(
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closing_a_step_advances_and_picks_the_safe_step() {
        let params = SolverParams::default();
        let mut c = StepClock::start(1.0e-6, &params);
        assert_eq!(c.dt_next_s, params.safety * 1.0e-6);
        let e = EnergyAccount::default();
        c.close_step(0.9e-6, 2.0e-6, &e, &params).unwrap();
        assert_eq!((c.steps, c.time_s, c.dt_prev_s), (1, 0.9e-6, 0.9e-6));
        assert_eq!(c.dt_next_s, params.safety * 2.0e-6);
        let fixed = SolverParams {
            fixed_dt_s: Some(5.0e-7),
            ..params
        };
        c.close_step(0.9e-6, 2.0e-6, &e, &fixed).unwrap();
        assert_eq!(c.dt_next_s, 5.0e-7);
    }

    #[test]
    fn growing_energy_is_instability() {
        let params = SolverParams::default();
        let mut c = StepClock::start(1.0e-6, &params);
        let e = EnergyAccount {
            initial_j: 1.0,
            kinetic_j: 2.0,
            ..Default::default()
        };
        let mut err = None;
        for _ in 0..5 {
            if let Err(x) = c.close_step(1.0e-6, 1.0e-6, &e, &params) {
                err = Some(x);
                break;
            }
        }
        match err {
            Some(SolverError::Unstable { step, .. }) => assert_eq!(step, 3, "after the warm-up"),
            other => panic!("energy doubled without work was not reported: {other:?}"),
        }
    }
}
