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

/// Nodes per chunk of the integration (the unit of parallel work and of the fixed order in
/// which the energy sums are added).
const CHUNK: usize = 4096;
/// Most chunks (their partial sums live on the stack).
const MAX_CHUNKS: usize = 256;

/// Partial sums of a chunk: kinetic energy, constraint work and the first non-finite node.
#[derive(Debug, Clone, Copy)]
struct Part {
    ke: f64,
    work: f64,
    bad: usize,
}

impl Default for Part {
    fn default() -> Self {
        Part {
            ke: 0.0,
            work: 0.0,
            bad: usize::MAX,
        }
    }
}

/// Advances the nodes one step with the net forces in `nodes.f*`:
/// `v(n+1/2) = v(n-1/2) + f/m dt` on the free components, the prescribed velocity on
/// `Prescribed` nodes, zero on fixed components; then `x(n+1) = x(n) + v(n+1/2) dt`.
///
/// Nodes without mass (not part of any alive element) do not move. A non-finite velocity
/// stops the run with the node and time.
///
/// The nodes go in fixed chunks (in parallel on the current rayon pool when it has more
/// than one thread) whose energy sums are added in chunk order: the result does not depend
/// on the number of threads.
pub fn integrate_nodes(
    nodes: &mut NodeSet,
    dt: f64,
    time_s: f64,
    step: u64,
) -> Result<NodeStep, SolverError> {
    use rayon::prelude::*;
    let mut out = NodeStep::default();
    let n = nodes.len();
    let chunk = CHUNK.max(n.div_ceil(MAX_CHUNKS));
    let chunks = n.div_ceil(chunk);
    let parallel = chunks > 1 && rayon::current_num_threads() > 1;
    let comps: &[usize] = if nodes.any_planar { &[0, 1, 2] } else { &[2] };
    let mut bad = usize::MAX;
    let mut parts = [Part::default(); MAX_CHUNKS];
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
        type Job<'a> = (usize, ((&'a mut [f64], &'a mut [f64]), &'a mut Part));
        let job = |(c, ((pos, vel), part)): Job<'_>| {
            let mut p = Part::default();
            let first = c * chunk;
            for (l, (x, v)) in pos.iter_mut().zip(vel.iter_mut()).enumerate() {
                let i = first + l;
                let m = mass[i];
                let v_old = *v;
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
                    p.work += reaction * 0.5 * (v_old + v_new) * dt;
                }
                p.ke += 0.5 * m * v_old * v_new;
                *v = v_new;
                *x += v_new * dt;
                if !v_new.is_finite() && p.bad == usize::MAX {
                    p.bad = i;
                }
            }
            *part = p;
        };
        let parts = &mut parts[..chunks];
        if parallel {
            pos.par_chunks_mut(chunk)
                .zip(vel.par_chunks_mut(chunk))
                .zip(parts.par_iter_mut())
                .enumerate()
                .for_each(job);
        } else {
            pos.chunks_mut(chunk)
                .zip(vel.chunks_mut(chunk))
                .zip(parts.iter_mut())
                .enumerate()
                .for_each(job);
        }
        let (mut ke, mut work) = (0.0, 0.0);
        for p in parts.iter() {
            ke += p.ke;
            work += p.work;
            bad = bad.min(p.bad);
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
