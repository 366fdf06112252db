//! Central-difference time integration of the nodes.

use crate::lanes::Lanes;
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

/// What the integration of one node component reads besides its position and velocity.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NodeIn {
    /// Net force, N, and lumped mass, kg.
    pub force: f64,
    pub mass: f64,
    /// Whether the component is free (else fixed or prescribed).
    pub free: bool,
    /// Whether the node is `Prescribed`, and its prescribed velocity, m/s.
    pub prescribed: bool,
    pub velocity: f64,
}

/// Advances one component of one node over `dt` (s): the new velocity into `v`, the
/// position into `x`; returns the node's kinetic-energy term `1/2 m v(n-1/2) v(n+1/2)`
/// and the work of the constraint reaction over the step, J. The one node update of every
/// integration path (the same bits wherever it runs).
#[inline(always)]
pub(crate) fn advance(x: &mut f64, v: &mut f64, n: &NodeIn, dt: f64) -> (f64, f64) {
    let m = n.mass;
    let v_old = *v;
    let v_new = if n.free {
        if m > 0.0 {
            v_old + n.force / m * dt
        } else {
            0.0
        }
    } else if n.prescribed {
        n.velocity
    } else {
        0.0
    };
    let mut work = 0.0;
    if !n.free {
        // Reaction needed to impose the motion: m a - f.
        let reaction = m * (v_new - v_old) / dt - n.force;
        work = reaction * 0.5 * (v_old + v_new) * dt;
    }
    *v = v_new;
    *x += v_new * dt;
    (0.5 * m * v_old * v_new, work)
}

/// Partial sums of the integration of some nodes: kinetic energy and constraint work (J),
/// and the lowest node whose velocity is not finite (`usize::MAX`: none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NodeSums {
    pub kinetic_j: f64,
    pub constraint_work_j: f64,
    pub bad: usize,
}

impl Default for NodeSums {
    fn default() -> Self {
        NodeSums {
            kinetic_j: 0.0,
            constraint_work_j: 0.0,
            bad: usize::MAX,
        }
    }
}

impl NodeSums {
    /// Adds `o` after these sums.
    pub(crate) fn add(&mut self, o: &NodeSums) {
        self.kinetic_j += o.kinetic_j;
        self.constraint_work_j += o.constraint_work_j;
        self.bad = self.bad.min(o.bad);
    }

    /// The step's result, or the non-finite velocity that stops the run.
    pub(crate) fn finish(self, time_s: f64, step: u64) -> Result<NodeStep, SolverError> {
        if self.bad != usize::MAX {
            return Err(SolverError::NonFinite {
                what: "velocity",
                node: self.bad,
                time_s,
                step,
            });
        }
        Ok(NodeStep {
            kinetic_j: self.kinetic_j,
            constraint_work_j: self.constraint_work_j,
        })
    }
}

/// What the integration along z reads of every node besides its state: mass (kg), z mask,
/// constraint and prescribed velocity (m/s).
#[derive(Clone, Copy)]
pub(crate) struct NodeConstants<'a> {
    pub mass: &'a [f64],
    pub mask_z: &'a [f64],
    pub constraint: &'a [crate::mesh::Constraint],
    pub prescribed_velocity: &'a [[f64; 3]],
}

/// Advances the z component of the run of nodes `first..first + z.len()` (of nodes that
/// move along z only): `z`, `vz` and `fz` are the run's; the run's sums (in node order)
/// are added to `sums`. Per node the bits of [`integrate_nodes`].
#[inline(always)]
pub(crate) fn integrate_run_z(
    z: &mut [f64],
    vz: &mut [f64],
    fz: &[f64],
    c: &NodeConstants<'_>,
    first: usize,
    dt: f64,
    sums: &mut NodeSums,
) {
    let (mut ke, mut work) = (0.0, 0.0);
    let n = z.len();
    let (vz, fz) = (&mut vz[..n], &fz[..n]);
    for l in 0..n {
        let i = first + l;
        let node = NodeIn {
            force: fz[l],
            mass: c.mass[i],
            free: c.mask_z[i] > 0.0,
            prescribed: c.constraint[i] == crate::mesh::Constraint::Prescribed,
            velocity: c.prescribed_velocity[i][2],
        };
        let (k, w) = advance(&mut z[l], &mut vz[l], &node, dt);
        ke += k;
        work += w;
        if !vz[l].is_finite() {
            // The lowest such node (runs may come in any order).
            sums.bad = sums.bad.min(i);
        }
    }
    sums.kinetic_j += ke;
    sums.constraint_work_j += work;
}

/// Sums of integrations in four lanes (node `l` of a run in lane `l % 4`): kinetic energy
/// and constraint work (J), and whether a velocity came out non-finite.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LaneSums {
    pub kinetic_j: [f64; 4],
    pub constraint_work_j: [f64; 4],
    pub non_finite: bool,
}

impl LaneSums {
    /// The lanes added pairwise, `(l0 + l1) + (l2 + l3)`, after `sums`.
    pub(crate) fn fold_into(&self, sums: &mut NodeSums) {
        let f = |x: &[f64; 4]| (x[0] + x[1]) + (x[2] + x[3]);
        sums.kinetic_j += f(&self.kinetic_j);
        sums.constraint_work_j += f(&self.constraint_work_j);
    }
}

/// [`integrate_run_z`] for runs without `Prescribed` nodes, written so that the compiler
/// vectorises it (four nodes side by side, selects instead of branches): per node the
/// same operations (hence the same bits) as [`advance`], the sums in the four lanes of
/// `acc` (node `l` of the run in lane `l % 4`).
#[inline(always)]
pub(crate) fn integrate_free_run_z(
    z: &mut [f64],
    vz: &mut [f64],
    fz: &[f64],
    mass: &[f64],
    mask_z: &[f64],
    dt: f64,
    acc: &mut LaneSums,
) {
    let n = z.len();
    let (vz, fz, mass, mask) = (&mut vz[..n], &fz[..n], &mass[..n], &mask_z[..n]);
    // `0 v` is 0 for a finite velocity and NaN otherwise: summed, it flags the lanes.
    let mut finite = [0.0f64; 4];
    let mut ke = acc.kinetic_j;
    let mut cw = acc.constraint_work_j;
    macro_rules! nodes {
        ($l:expr, $count:expr) => {{
            let l = $l;
            for j in 0..$count {
                let (m, v_old, f) = (mass[l + j], vz[l + j], fz[l + j]);
                let free = mask[l + j] > 0.0;
                let v_free = v_old + f / m * dt;
                let v_new = if free & (m > 0.0) { v_free } else { 0.0 };
                if !free {
                    // Reaction needed to impose the motion of a constrained node: m a - f
                    // (a free node adds nothing: `cw + 0` is `cw`, which is never -0).
                    let reaction = m * (v_new - v_old) / dt - f;
                    cw[j] += reaction * 0.5 * (v_old + v_new) * dt;
                }
                ke[j] += 0.5 * m * v_old * v_new;
                vz[l + j] = v_new;
                z[l + j] += v_new * dt;
                finite[j] += v_new * 0.0;
            }
        }};
    }
    let whole = n / 4 * 4;
    let mut l = 0;
    while l < whole {
        nodes!(l, 4);
        l += 4;
    }
    nodes!(whole, n - whole);
    acc.kinetic_j = ke;
    acc.constraint_work_j = cw;
    acc.non_finite |= finite.iter().any(|x| *x != 0.0);
}

/// [`integrate_free_run_z`] on 4-lane SIMD values `V` (the lanes are the sum lanes): the
/// same bits.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_free_run_z_lanes<V: Lanes<Scalar = f64>>(
    cx: V::Ctx,
    z: &mut [f64],
    vz: &mut [f64],
    fz: &[f64],
    mass: &[f64],
    mask_z: &[f64],
    dt: f64,
    acc: &mut LaneSums,
) {
    assert_eq!(V::N, 4, "the sums have four lanes");
    let n = z.len();
    let whole = n / 4 * 4;
    let (zero, half, dtv) = (V::splat(cx, 0.0), V::splat(cx, 0.5), V::splat(cx, dt));
    let mut ke = V::load(cx, &acc.kinetic_j);
    let mut cw = V::load(cx, &acc.constraint_work_j);
    let mut finite = zero;
    let mut l = 0;
    while l < whole {
        let (m, v_old, f) = (
            V::load(cx, &mass[l..]),
            V::load(cx, &vz[l..]),
            V::load(cx, &fz[l..]),
        );
        let free = V::load(cx, &mask_z[l..]).gt(zero);
        let v_free = v_old + f / m * dtv;
        let v_new = V::select(V::and(free, m.gt(zero)), v_free, zero);
        if V::first_false(free) < V::N {
            // Some node is constrained: the work of its reaction (the free lanes add 0, and
            // a chunk of free nodes only, most of them, skips the division).
            let reaction = m * (v_new - v_old) / dtv - f;
            let work = reaction * half * (v_old + v_new) * dtv;
            cw = cw + V::select(free, zero, work);
        }
        ke = ke + half * m * v_old * v_new;
        v_new.store(&mut vz[l..]);
        (V::load(cx, &z[l..]) + v_new * dtv).store(&mut z[l..]);
        finite = finite + v_new * zero;
        l += 4;
    }
    ke.store(&mut acc.kinetic_j);
    cw.store(&mut acc.constraint_work_j);
    let mut f = [0.0; 4];
    finite.store(&mut f);
    acc.non_finite |= f.iter().any(|x| *x != 0.0);
    let r = whole..n;
    integrate_free_run_z(
        &mut z[r.clone()],
        &mut vz[r.clone()],
        &fz[r.clone()],
        &mass[r.clone()],
        &mask_z[r],
        dt,
        acc,
    );
}

/// One chunk of the node loop: its index, positions, velocities and partial sums.
type ChunkJob<'a> = (usize, ((&'a mut [f64], &'a mut [f64]), &'a mut NodeSums));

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
    let mut out = NodeSums::default();
    let n = nodes.len();
    let chunk = CHUNK.max(n.div_ceil(MAX_CHUNKS));
    let chunks = n.div_ceil(chunk);
    let parallel = chunks > 1 && rayon::current_num_threads() > 1;
    let comps: &[usize] = if nodes.any_planar { &[0, 1, 2] } else { &[2] };
    let mut parts = [NodeSums::default(); MAX_CHUNKS];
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
        let job = |(c, ((pos, vel), part)): ChunkJob<'_>| {
            let mut p = NodeSums::default();
            let first = c * chunk;
            for (l, (x, v)) in pos.iter_mut().zip(vel.iter_mut()).enumerate() {
                let i = first + l;
                let n = NodeIn {
                    force: force[i],
                    mass: mass[i],
                    free: mask[i] > 0.0,
                    prescribed: cons[i] == crate::mesh::Constraint::Prescribed,
                    velocity: presc[i][k],
                };
                let (ke, work) = advance(x, v, &n, dt);
                p.kinetic_j += ke;
                p.constraint_work_j += work;
                if !v.is_finite() && p.bad == usize::MAX {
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
        // The chunks in order, then the component after the ones before.
        let mut comp = NodeSums::default();
        for p in parts.iter() {
            comp.add(p);
        }
        out.add(&comp);
    }
    out.finish(time_s, step)
}
