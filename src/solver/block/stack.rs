//! Two column blocks on the same mesh stepped together, one element stack at a time.
//!
//! The process surface is a column mesh: every plan quadrilateral carries a stack of
//! `cells` hexahedra whose nodes are `column * levels + level`, and the M1 and M2 sets are
//! two copies of it (M2's nodes offset by the node count of a set). So
//! - the footprint constants of a stack serve its `cells` elements in both sets: stored
//!   once ([`ColumnFootprint`], 22 numbers per stack instead of 29 per element and set);
//! - walking a stack bottom-up, the top face of an element is the bottom face of the next:
//!   half the node reads, and the two forces on a shared node level are summed in
//!   registers;
//! - the forces are written per stack and corner (no scatter), then every node sums the
//!   stacks around its column in a fixed order (a gather, conflict-free in parallel).
//!
//! Work is split into fixed tiles of [`TILE`] stacks whose energy sums are added in tile
//! order, so the result is bit-for-bit the same for any number of threads.

use rayon::prelude::*;

use super::kernel::ColumnFootprint;
use super::simd::{self, F2, F4};
use super::{column_element, ColumnState, ElementInputs, HexBlock, Partial, SetParams};
use super::{BlockStep, ElementParams, Kinematics, SolverError};
use crate::material::{Material, SolidMaterial};
use crate::mesh::NodeSet;

/// Stacks per tile (the unit of parallel work and of the fixed summation order).
const TILE: usize = 16;
/// Node columns per chunk of the gather.
const GATHER_COLUMNS: usize = 64;

/// What went wrong in a tile: the first inverted element `(set, element, volume)`.
type Inverted = Option<(usize, usize, f64)>;

/// The slices one tile of a pair pass works on: its stacks' forces, the states of both
/// sets and its sums.
type TileJob<'a> = (
    usize,
    (
        (
            (&'a mut [f64], &'a mut [ColumnState]),
            &'a mut [ColumnState],
        ),
        &'a mut (Partial, Inverted),
    ),
);

/// The stack layout of a pair of column blocks and the scratch of their pass.
#[derive(Debug, Clone)]
pub(in crate::solver) struct Stacks {
    layout: Layout,
    scratch: Scratch,
}

/// Which nodes and footprints the stacks have.
#[derive(Debug, Clone)]
struct Layout {
    cells: usize,
    levels: usize,
    /// Nodes of one set; the second set's nodes follow the first's.
    set_nodes: usize,
    footprint: Vec<ColumnFootprint>,
    /// `column * levels` of each corner of each stack.
    base: Vec<[u32; 4]>,
    /// Gather lists: the `(stack * 4 + corner)` entries around each node column.
    col_start: Vec<u32>,
    col_entry: Vec<u32>,
}

/// Per-step buffers of a pair pass.
#[derive(Debug, Clone)]
struct Scratch {
    /// Forces ON the nodes per `(stack, corner, level, set)`, N.
    forces: Vec<f64>,
    tiles: Vec<(Partial, Inverted)>,
}

impl Stacks {
    /// The layout if `b0` and `b1` are column blocks of the same stacked mesh (see the
    /// module docs), else `None`.
    fn new(b0: &HexBlock, b1: &HexBlock, levels: usize, set_nodes: usize) -> Option<Self> {
        let cells = levels.checked_sub(1).filter(|&c| c > 0)?;
        let n = b0.len();
        if b0.kinematics != Kinematics::Column
            || b1.kinematics != Kinematics::Column
            || b1.len() != n
            || !n.is_multiple_of(cells)
            || !set_nodes.is_multiple_of(levels)
        {
            return None;
        }
        let columns = set_nodes / levels;
        let stacks = n / cells;
        let mut footprint = Vec::with_capacity(stacks);
        let mut base = Vec::with_capacity(stacks);
        for s in 0..stacks {
            let j0 = s * cells;
            let mut b = [0u32; 4];
            for c in 0..4 {
                let k = b0.conn[j0][c] as usize;
                if !k.is_multiple_of(levels) || k / levels >= columns {
                    return None;
                }
                b[c] = k as u32;
            }
            let fp = b0.footprint[j0];
            for k in 0..cells {
                let j = j0 + k;
                for c in 0..4 {
                    let bottom = b[c] as usize + k;
                    if b0.conn[j][c] as usize != bottom || b0.conn[j][c + 4] as usize != bottom + 1
                    {
                        return None;
                    }
                }
                if (0..8).any(|i| b1.conn[j][i] as usize != b0.conn[j][i] as usize + set_nodes)
                    || b0.footprint[j] != fp
                    || b1.footprint[j] != fp
                {
                    return None;
                }
            }
            footprint.push(fp);
            base.push(b);
        }
        let mut count = vec![0u32; columns + 1];
        for b in &base {
            for &k in b {
                count[k as usize / levels + 1] += 1;
            }
        }
        for c in 0..columns {
            count[c + 1] += count[c];
        }
        let mut fill = count.clone();
        let mut col_entry = vec![0u32; 4 * stacks];
        for (s, b) in base.iter().enumerate() {
            for (c, &k) in b.iter().enumerate() {
                let col = k as usize / levels;
                col_entry[fill[col] as usize] = (4 * s + c) as u32;
                fill[col] += 1;
            }
        }
        Some(Stacks {
            layout: Layout {
                cells,
                levels,
                set_nodes,
                footprint,
                base,
                col_start: count,
                col_entry,
            },
            scratch: Scratch {
                forces: vec![0.0; stacks * 8 * levels],
                tiles: vec![(Partial::default(), None); stacks.div_ceil(TILE)],
            },
        })
    }
}

/// One set's view of a pair pass.
struct SetView<'a, M> {
    mat: &'a M,
    sp: SetParams,
    alive: &'a [bool],
    inv_v0: &'a [f64],
    damper: &'a [f64],
}

/// Walks a stack of one set bottom-up and writes its corner forces into
/// `f[(corner * levels + level) * 2 + set]` (the stack's `8 * levels` forces); returns the
/// sums of the walk.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn walk<M: SolidMaterial>(
    v: &SetView<'_, M>,
    cstate: &mut [ColumnState],
    set: usize,
    offset: usize,
    fp: &ColumnFootprint,
    base: &[u32; 4],
    j0: usize,
    levels: usize,
    z: &[f64],
    vz: &[f64],
    dt: f64,
    f: &mut [f64],
    err: &mut Inverted,
) -> Partial {
    let mut acc = Partial::default();
    let cells = levels - 1;
    let node = |c: usize, l: usize| offset + base[c] as usize + l;
    let mut zb = [0.0; 4];
    let mut vb = [0.0; 4];
    for c in 0..4 {
        zb[c] = z[node(c, 0)];
        vb[c] = vz[node(c, 0)];
    }
    let mut carry = [0.0; 4];
    let mut fb = [0.0; 4];
    let mut ft = [0.0; 4];
    for k in 0..cells {
        let mut zt = [0.0; 4];
        let mut vt = [0.0; 4];
        for c in 0..4 {
            zt[c] = z[node(c, k + 1)];
            vt[c] = vz[node(c, k + 1)];
        }
        let j = j0 + k;
        if v.alive[j] {
            let inputs = ElementInputs {
                inv_v0: v.inv_v0[j],
                damper: v.damper[j],
            };
            if let Err(vol) = column_element(
                v.mat,
                &v.sp,
                fp,
                [&zb, &zt, &vb, &vt],
                &mut cstate[k],
                inputs,
                dt,
                &mut fb,
                &mut ft,
                &mut acc,
            ) {
                if err.is_none() {
                    *err = Some((set, j, vol));
                }
            }
        } else {
            fb = [0.0; 4];
            ft = [0.0; 4];
        }
        for c in 0..4 {
            f[(c * levels + k) * 2 + set] = carry[c] + fb[c];
            carry[c] = ft[c];
        }
        zb = zt;
        vb = vt;
    }
    for c in 0..4 {
        f[(c * levels + cells) * 2 + set] = carry[c];
    }
    acc
}

/// Walks the stacks of a tile (first stack `s0`) of both sets: their forces `f`, the
/// states of their elements in both sets; adds the sums to `acc` (stack by stack, set 0
/// then set 1) and notes the first inverted element.
trait StackWalker: Sync {
    #[allow(clippy::too_many_arguments)]
    fn walk_tile(
        &self,
        s0: usize,
        f: &mut [f64],
        c0: &mut [ColumnState],
        c1: &mut [ColumnState],
        acc: &mut Partial,
        err: &mut Inverted,
    );
}

/// What a walker needs of the layout.
struct StackGeometry<'a> {
    footprint: &'a [ColumnFootprint],
    base: &'a [[u32; 4]],
    levels: usize,
    set_nodes: usize,
    z: &'a [f64],
    vz: &'a [f64],
    dt: f64,
}

/// Scalar walks of each set (any solid materials).
struct ScalarWalker<'a, M0, M1> {
    s0: SetView<'a, M0>,
    s1: SetView<'a, M1>,
    st: &'a StackGeometry<'a>,
}

impl<M0: SolidMaterial, M1: SolidMaterial> StackWalker for ScalarWalker<'_, M0, M1> {
    fn walk_tile(
        &self,
        s0: usize,
        f: &mut [f64],
        c0: &mut [ColumnState],
        c1: &mut [ColumnState],
        acc: &mut Partial,
        err: &mut Inverted,
    ) {
        let g = self.st;
        let cells = g.levels - 1;
        let stacks = f
            .chunks_mut(8 * g.levels)
            .zip(c0.chunks_mut(cells))
            .zip(c1.chunks_mut(cells));
        for (ls, ((f, c0), c1)) in stacks.enumerate() {
            let s = s0 + ls;
            let (fp, b, j0) = (&g.footprint[s], &g.base[s], s * cells);
            let p0 = walk(
                &self.s0, c0, 0, 0, fp, b, j0, g.levels, g.z, g.vz, g.dt, f, err,
            );
            let p1 = walk(
                &self.s1,
                c1,
                1,
                g.set_nodes,
                fp,
                b,
                j0,
                g.levels,
                g.z,
                g.vz,
                g.dt,
                f,
                err,
            );
            acc.add(&p0);
            acc.add(&p1);
        }
    }
}

/// Lane walks of two foam sets: two stacks (four lanes) at a time, a last odd stack with
/// two lanes.
struct PairWalker<'a> {
    p2: simd::LaneParams<F2>,
    p4: simd::FourParams,
    avx: bool,
    sets: [simd::SetArrays<'a>; 2],
    st: &'a StackGeometry<'a>,
}

impl PairWalker<'_> {
    /// Adds a lane walk's sums and first errors for `n` stacks, in stack and set order.
    fn collect(out: simd::LaneOut, n: usize, acc: &mut Partial, err: &mut Inverted) {
        let (sums, errs) = out;
        for i in 0..2 * n {
            acc.add(&sums[i]);
            if let (None, Some((j, v))) = (*err, errs[i]) {
                *err = Some((i % 2, j, v));
            }
        }
    }
}

impl StackWalker for PairWalker<'_> {
    fn walk_tile(
        &self,
        s0: usize,
        f: &mut [f64],
        c0: &mut [ColumnState],
        c1: &mut [ColumnState],
        acc: &mut Partial,
        err: &mut Inverted,
    ) {
        let g = self.st;
        let cells = g.levels - 1;
        let n = c0.len() / cells;
        let mut fs = f.chunks_mut(8 * g.levels);
        let mut a = c0.chunks_mut(cells);
        let mut b = c1.chunks_mut(cells);
        let mut next = |s: usize| {
            let (f, a, b) = (fs.next(), a.next(), b.next());
            simd::LaneStack {
                fp: &g.footprint[s],
                base: &g.base[s],
                j0: s * cells,
                cstate: [a.expect("a stack"), b.expect("a stack")],
                f: f.expect("a stack"),
            }
        };
        let mut ls = 0;
        while ls + 2 <= n {
            let s = s0 + ls;
            let mut pair = [next(s), next(s + 1)];
            let out = simd::walk_four(
                &self.p4,
                &mut pair,
                &self.sets,
                g.levels,
                g.set_nodes,
                g.z,
                g.vz,
                g.dt,
            );
            Self::collect(out, 2, acc, err);
            ls += 2;
        }
        if ls < n {
            let mut one = [next(s0 + ls)];
            let out = simd::walk_best(
                self.avx,
                &self.p2,
                &mut one,
                &self.sets,
                g.levels,
                g.set_nodes,
                g.z,
                g.vz,
                g.dt,
            );
            Self::collect(out, 1, acc, err);
        }
    }
}

/// The element pass of both sets (tiles of stacks, in parallel on more than one thread)
/// and the gather of their forces into `fz`.
fn pair_pass<W: StackWalker>(
    layout: &Layout,
    st: &mut Scratch,
    walker: &W,
    c0_all: &mut [ColumnState],
    c1_all: &mut [ColumnState],
    fz: &mut [f64],
) -> (Partial, Inverted) {
    let (cells, levels) = (layout.cells, layout.levels);
    let job = |(t, (((f, c0), c1), out)): TileJob<'_>| {
        let mut acc = Partial::default();
        let mut err = None;
        walker.walk_tile(t * TILE, f, c0, c1, &mut acc, &mut err);
        *out = (acc, err);
    };
    let (fchunk, schunk) = (TILE * 8 * levels, TILE * cells);
    let parallel = rayon::current_num_threads() > 1;
    if parallel {
        st.forces
            .par_chunks_mut(fchunk)
            .zip(c0_all.par_chunks_mut(schunk))
            .zip(c1_all.par_chunks_mut(schunk))
            .zip(st.tiles.par_iter_mut())
            .enumerate()
            .for_each(job);
    } else {
        st.forces
            .chunks_mut(fchunk)
            .zip(c0_all.chunks_mut(schunk))
            .zip(c1_all.chunks_mut(schunk))
            .zip(st.tiles.iter_mut())
            .enumerate()
            .for_each(job);
    }
    let mut total = Partial::default();
    let mut first = None;
    for (p, e) in &st.tiles {
        total.add(p);
        if first.is_none() {
            first = *e;
        }
    }
    gather(layout, &st.forces, fz, parallel);
    (total, first)
}

/// Adds the stack forces to the nodes: each node sums the stacks around its column in the
/// order of the gather lists.
fn gather(st: &Layout, forces: &[f64], fz: &mut [f64], parallel: bool) {
    let (levels, n) = (st.levels, st.set_nodes);
    let (fz0, fz1) = fz.split_at_mut(n);
    let chunk = GATHER_COLUMNS * levels;
    let job = |(t, (a, b)): (usize, (&mut [f64], &mut [f64]))| {
        for lc in 0..a.len() / levels {
            let col = t * GATHER_COLUMNS + lc;
            let (a, b) = (
                &mut a[lc * levels..(lc + 1) * levels],
                &mut b[lc * levels..(lc + 1) * levels],
            );
            for &entry in &st.col_entry[st.col_start[col] as usize..st.col_start[col + 1] as usize]
            {
                let e = entry as usize;
                let src = &forces[2 * e * levels..2 * (e + 1) * levels];
                for l in 0..levels {
                    a[l] += src[2 * l];
                    b[l] += src[2 * l + 1];
                }
            }
        }
    };
    if parallel {
        fz0.par_chunks_mut(chunk)
            .zip(fz1.par_chunks_mut(chunk))
            .enumerate()
            .for_each(job);
    } else {
        fz0.chunks_mut(chunk)
            .zip(fz1.chunks_mut(chunk))
            .enumerate()
            .for_each(job);
    }
}

impl HexBlock {
    /// Prepares `blocks` to be stepped together by [`HexBlock::compute_pair_forces`] on
    /// their shared stacked column mesh: both are column blocks, element `j` of either is
    /// level `j % (levels - 1)` of stack `j / (levels - 1)` with nodes
    /// `column * levels + level` (plus `set_nodes` for the second block) and the same
    /// footprint in both. Returns whether the layout was recognised (otherwise the pair is
    /// stepped block by block, with the same physics).
    pub fn pair_stacks(blocks: &mut [HexBlock; 2], levels: usize, set_nodes: usize) -> bool {
        let stacks = Stacks::new(&blocks[0], &blocks[1], levels, set_nodes);
        let found = stacks.is_some();
        blocks[0].stacks = stacks.map(Box::new);
        found
    }

    /// Makes `blocks` step block by block again (the reference path; same physics, forces
    /// summed in element order).
    pub fn unstack(blocks: &mut [HexBlock; 2]) {
        blocks[0].stacks = None;
    }

    /// Whether `blocks` step stack by stack (see [`HexBlock::pair_stacks`]).
    pub fn is_stacked(blocks: &[HexBlock; 2]) -> bool {
        blocks[0].stacks.is_some()
    }

    /// [`HexBlock::compute_forces`] of both blocks of a pair, combined: the energy
    /// increments are summed and the stable step is the smaller one. Stacked pairs run in
    /// parallel on the current rayon pool with results independent of its size.
    pub fn compute_pair_forces(
        blocks: &mut [HexBlock; 2],
        nodes: &mut NodeSet,
        dt_s: f64,
        params: &ElementParams,
        time_s: f64,
        step: u64,
    ) -> Result<BlockStep, SolverError> {
        Self::pair_forces(blocks, nodes, dt_s, params, time_s, step, true)
    }

    /// [`HexBlock::compute_pair_forces`]; `paired` takes two foam elements per two-lane
    /// pass (else each set is walked on its own, the scalar reference).
    pub(crate) fn pair_forces(
        blocks: &mut [HexBlock; 2],
        nodes: &mut NodeSet,
        dt_s: f64,
        params: &ElementParams,
        time_s: f64,
        step: u64,
        paired: bool,
    ) -> Result<BlockStep, SolverError> {
        let stacked = match &blocks[0].stacks {
            Some(st) => {
                nodes.len() == 2 * st.layout.set_nodes
                    && !blocks[0].material.is_rigid()
                    && !blocks[1].material.is_rigid()
            }
            None => false,
        };
        if !stacked {
            let a = blocks[0].compute_forces(nodes, dt_s, params, time_s, step)?;
            let b = blocks[1].compute_forces(nodes, dt_s, params, time_s, step)?;
            return Ok(BlockStep {
                internal_j: a.internal_j + b.internal_j,
                hourglass_j: a.hourglass_j + b.hourglass_j,
                damping_j: a.damping_j + b.damping_j,
                stable_dt_s: a.stable_dt_s.min(b.stable_dt_s),
            });
        }
        let mut stacks = blocks[0].stacks.take().expect("checked above");
        let Stacks { layout, scratch } = &mut *stacks;
        let (first, second) = blocks.split_at_mut(1);
        let (b0, b1) = (&mut first[0], &mut second[0]);
        let (z, vz, fz) = (&nodes.z, &nodes.vz, &mut nodes.fz);
        let geometry = StackGeometry {
            footprint: &layout.footprint,
            base: &layout.base,
            levels: layout.levels,
            set_nodes: layout.set_nodes,
            z,
            vz,
            dt: dt_s,
        };
        macro_rules! view {
            ($b:ident, $m:ident) => {
                SetView {
                    mat: $m,
                    sp: SetParams::new($m, params),
                    alive: &$b.alive,
                    inv_v0: &$b.inv_v0,
                    damper: &$b.damper,
                }
            };
        }
        macro_rules! scalar {
            ($m0:ident, $m1:ident) => {
                pair_pass(
                    layout,
                    scratch,
                    &ScalarWalker {
                        s0: view!(b0, $m0),
                        s1: view!(b1, $m1),
                        st: &geometry,
                    },
                    &mut b0.cstate,
                    &mut b1.cstate,
                    fz,
                )
            };
        }
        let (sum, err) = match (&b0.material, &b1.material) {
            (Material::Foam(m0), Material::Foam(m1))
                if paired && simd::LaneCurve::<F2>::new([m0, m1]).is_some() =>
            {
                let sp = [SetParams::new(m0, params), SetParams::new(m1, params)];
                let walker = PairWalker {
                    p2: simd::LaneParams::new([&sp[0], &sp[1]], [m0, m1], dt_s)
                        .expect("curves checked above"),
                    p4: simd::FourParams::new(
                        simd::LaneParams::<F4>::new([&sp[0], &sp[1]], [m0, m1], dt_s)
                            .expect("curves checked above"),
                    ),
                    avx: simd::avx_available(),
                    sets: [
                        simd::SetArrays {
                            alive: &b0.alive,
                            inv_v0: &b0.inv_v0,
                            damper: &b0.damper,
                        },
                        simd::SetArrays {
                            alive: &b1.alive,
                            inv_v0: &b1.inv_v0,
                            damper: &b1.damper,
                        },
                    ],
                    st: &geometry,
                };
                pair_pass(layout, scratch, &walker, &mut b0.cstate, &mut b1.cstate, fz)
            }
            (Material::Foam(m0), Material::Foam(m1)) => scalar!(m0, m1),
            (Material::Foam(m0), Material::Elastic(m1)) => scalar!(m0, m1),
            (Material::Elastic(m0), Material::Foam(m1)) => scalar!(m0, m1),
            (Material::Elastic(m0), Material::Elastic(m1)) => scalar!(m0, m1),
            _ => unreachable!("rigid blocks are stepped block by block"),
        };
        b0.stacks = Some(stacks);
        if let Some((set, e, vol)) = err {
            return Err(blocks[set].inverted(e, vol, time_s, step));
        }
        Ok(sum.block_step())
    }
}
