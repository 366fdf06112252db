use thiserror::Error;

/// Why a step could not be completed. Every variant says when and where.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum SolverError {
    #[error(
        "non-finite {what} at node {node} at t = {time_s:.6e} s (step {step}): the run became \
         unstable; reduce solver.time_step_safety or remove solver.time_step"
    )]
    NonFinite {
        what: &'static str,
        node: usize,
        time_s: f64,
        step: u64,
    },
    #[error(
        "element {element} of block '{block}' inverted (volume {volume_m3:.3e} m3) at t = \
         {time_s:.6e} s (step {step}): the foam is crushed through; add layers or reduce the \
         penetration"
    )]
    Inverted {
        block: String,
        element: usize,
        volume_m3: f64,
        time_s: f64,
        step: u64,
    },
    #[error(
        "energy balance error {error_pct:.1} % at t = {time_s:.6e} s (step {step}), total energy \
         growing: the time step {dt_s:.3e} s is above the stable step {stable_dt_s:.3e} s; \
         reduce solver.time_step_safety or remove solver.time_step"
    )]
    Unstable {
        error_pct: f64,
        time_s: f64,
        step: u64,
        dt_s: f64,
        stable_dt_s: f64,
    },
    #[error("invalid model: {0}")]
    Setup(String),
}
