//! Central-difference time integration of the nodes.

use crate::mesh::NodeSet;

use super::SolverError;

/// What one integration of the nodes measured.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NodeStep {
    /// Kinetic energy at the integer step, `1/2 m v(n-1/2) . v(n+1/2)`, J.
    pub kinetic_j: f64,
    /// Work of the constraint reactions (prescribed velocities) over the step, J.
    pub constraint_work_j: f64,
}

/// Advances the nodes one step with the net forces in `nodes.f*`:
/// `v(n+1/2) = v(n-1/2) + f/m dt` on the free components, the prescribed velocity on
/// `Prescribed` nodes, zero on fixed components; then `x(n+1) = x(n) + v(n+1/2) dt`.
///
/// Nodes without mass (not part of any alive element) do not move. A non-finite velocity
/// stops the run with the node and time.
pub fn integrate_nodes(
    nodes: &mut NodeSet,
    dt: f64,
    time_s: f64,
    step: u64,
) -> Result<NodeStep, SolverError> {
    let mut out = NodeStep::default();
    let n = nodes.len();
    let comps: &[usize] = if nodes.any_planar { &[0, 1, 2] } else { &[2] };
    let mut bad = usize::MAX;
    for &k in comps {
        let (pos, vel, force) = match k {
            0 => (&mut nodes.x, &mut nodes.vx, &nodes.fx),
            1 => (&mut nodes.y, &mut nodes.vy, &nodes.fy),
            _ => (&mut nodes.z, &mut nodes.vz, &nodes.fz),
        };
        let mask = &nodes.mask[k];
        let mass = &nodes.mass;
        let presc = &nodes.prescribed_velocity;
        let cons = &nodes.constraint;
        let mut ke = 0.0;
        let mut work = 0.0;
        for i in 0..n {
            let m = mass[i];
            let v_old = vel[i];
            let v_new = if mask[i] > 0.0 {
                if m > 0.0 {
                    v_old + force[i] / m * dt
                } else {
                    0.0
                }
            } else if cons[i] == crate::mesh::Constraint::Prescribed {
                presc[i][k]
            } else {
                0.0
            };
            if mask[i] == 0.0 {
                // Reaction needed to impose the motion: m a - f.
                let reaction = m * (v_new - v_old) / dt - force[i];
                work += reaction * 0.5 * (v_old + v_new) * dt;
            }
            ke += 0.5 * m * v_old * v_new;
            vel[i] = v_new;
            pos[i] += v_new * dt;
            if !v_new.is_finite() && bad == usize::MAX {
                bad = i;
            }
        }
        out.kinetic_j += ke;
        out.constraint_work_j += work;
    }
    if bad != usize::MAX {
        return Err(SolverError::NonFinite {
            what: "velocity",
            node: bad,
            time_s,
            step,
        });
    }
    Ok(out)
}
