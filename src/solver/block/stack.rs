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
//! - the elements of a stack are walked as SIMD lanes (see `walk.rs`), with the lanes the
//!   CPU has ([`SimdLevel`], detected once);
//! - the stacks are split into fixed parts of [`PART_TILES`] tiles; a node column that only
//!   the stacks of one part touch gets its forces added straight into the node forces, in
//!   stack order, while the part is walked (no race: no other part writes it). The forces
//!   on the other (shared) columns are written per stack and corner, and then each such
//!   node sums the stacks around its column in stack order (a gather, conflict-free in
//!   parallel). Either way a node sums its stacks in the same order, so the forces are the
//!   same bits as a gather of every column.
//!
//! Work is split into fixed tiles of [`TILE`] stacks whose energy sums are added in tile
//! order, so the result is bit-for-bit the same for any number of threads.

use rayon::prelude::*;

use super::states::{GroupFields, FIELDS};
use super::walk::{walk_pair, ForceSink, LevelSums, SetView, SharedNodes, StackNodes};
use super::{BlockStep, ElementParams, HexBlock, Kinematics, Partial, SolverError};
use crate::element::ColumnFootprint;
use crate::lanes::{
    Ladder, LadderOp, LadderPrecision, Lanes, Precision, Real, SimdLevel, MAX_LANES,
};
use crate::material::{ColumnLaw, LawLanes};
use crate::mesh::NodeSet;
use crate::solver::integrator::{
    integrate_free_run_z, integrate_free_run_z_lanes, integrate_run_z, LaneSums, NodeConstants,
    NodeStep, NodeSums,
};

/// Stacks per tile (the unit of parallel work and of the fixed summation order).
const TILE: usize = 16;
/// Tiles per part (the unit of parallel work and of node-column ownership).
const PART_TILES: usize = 4;
/// Node columns per chunk of the gather.
const GATHER_COLUMNS: usize = 64;

/// Rows of a part's level sums: three energies of two sets.
const LEVEL_ROWS: usize = 6;

/// What went wrong in a tile: the first inverted element `(set, element, volume)`.
type Inverted = Option<(usize, usize, f64)>;

/// The slices one part of a pair pass works on: its stacks' forces, the states of both
/// sets and the sums of its tiles.
type PartJob<'a> = (
    usize,
    (
        (
            (
                ((&'a mut [f64], &'a mut [f64]), &'a mut [f64]),
                &'a mut [f64],
            ),
            &'a mut [(Partial, Inverted)],
        ),
        &'a mut NodeSums,
    ),
);

/// The stack layout of a pair of column blocks and the scratch of their pass.
#[derive(Debug, Clone)]
pub(in crate::solver) struct Stacks {
    layout: Layout,
    scratch: Scratch,
    /// The lanes the walks use.
    level: SimdLevel,
}

/// Which nodes and footprints the stacks have.
#[derive(Debug, Clone)]
struct Layout {
    cells: usize,
    levels: usize,
    /// Numbers per field of a stack's element states and per corner of its forces: the
    /// cells and the levels padded to whole lanes (see [`padded_to_lanes`]).
    stride: usize,
    fstride: usize,
    /// Nodes of one set; the second set's nodes follow the first's.
    set_nodes: usize,
    footprint: Vec<ColumnFootprint>,
    /// The same rounded to `f32` once, for the single-precision walk.
    footprint32: Vec<ColumnFootprint<f32>>,
    /// `column * levels` of each corner of each stack.
    base: Vec<[u32; 4]>,
    /// Gather lists: the `(stack * 4 + corner)` entries around each node column.
    col_start: Vec<u32>,
    col_entry: Vec<u32>,
    /// Per node column: whether stacks of more than one part touch it (then it is
    /// gathered).
    shared: Vec<bool>,
    /// Per stack: bit `c` set if corner `c`'s column is not shared (its forces are added
    /// directly).
    direct: Vec<u8>,
    /// Per node column: whether the stacks of one part only touch it (then that part
    /// integrates its nodes as soon as its stacks are walked; the others are integrated
    /// after the gather).
    owned: Vec<bool>,
    /// The owned columns of each part as runs of consecutive columns `[first, count]`:
    /// `own_runs[own_start[p]..own_start[p + 1]]`.
    own_start: Vec<u32>,
    own_runs: Vec<[u32; 2]>,
}

/// Per-step buffers of a pair pass.
#[derive(Debug, Clone)]
struct Scratch {
    /// Forces ON the nodes per `(stack, set, corner, level)`, N.
    forces: Vec<f64>,
    tiles: Vec<(Partial, Inverted)>,
    /// Per part, the energies of a tile per set and level (see `TileWalk`), J.
    level_sums: Vec<f64>,
    /// Node integration sums of each part and of each gather chunk.
    part_sums: Vec<NodeSums>,
    gather_sums: Vec<NodeSums>,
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
        let part = |entry: u32| entry as usize / 4 / (PART_TILES * TILE);
        let shared: Vec<bool> = (0..columns)
            .map(|col| {
                let e = &col_entry[count[col] as usize..count[col + 1] as usize];
                e.iter().any(|&x| part(x) != part(e[0]))
            })
            .collect();
        let direct = base
            .iter()
            .map(|b| {
                (0..4)
                    .filter(|&c| !shared[b[c] as usize / levels])
                    .fold(0u8, |m, c| m | (1 << c))
            })
            .collect();
        let parts = stacks.div_ceil(PART_TILES * TILE);
        let owned: Vec<bool> = (0..columns)
            .map(|col| !shared[col] && count[col + 1] > count[col])
            .collect();
        // The owned columns of each part as runs of consecutive columns, in column order
        // (a counting sort by owner).
        let owner = |col: usize| part(col_entry[count[col] as usize]);
        let starts_run = |col: usize| {
            owned[col] && (col == 0 || !owned[col - 1] || owner(col - 1) != owner(col))
        };
        let mut own_start = vec![0u32; parts + 1];
        for col in (0..columns).filter(|&c| starts_run(c)) {
            own_start[owner(col) + 1] += 1;
        }
        for p in 0..parts {
            own_start[p + 1] += own_start[p];
        }
        let mut at = own_start.clone();
        let mut own_runs = vec![[0u32; 2]; own_start[parts] as usize];
        for col in (0..columns).filter(|&c| starts_run(c)) {
            let len = (col..columns)
                .take_while(|&c| owned[c] && owner(c) == owner(col))
                .count();
            own_runs[at[owner(col)] as usize] = [col as u32, len as u32];
            at[owner(col)] += 1;
        }
        Some(Stacks {
            layout: Layout {
                cells,
                levels,
                stride: padded_to_lanes(cells),
                fstride: padded_to_lanes(levels),
                set_nodes,
                footprint32: footprint.iter().map(|f| f.cast()).collect(),
                footprint,
                base,
                col_start: count,
                col_entry,
                shared,
                direct,
                owned,
                own_start,
                own_runs,
            },
            scratch: Scratch {
                forces: vec![0.0; stacks * 8 * padded_to_lanes(levels)],
                tiles: vec![(Partial::default(), None); stacks.div_ceil(TILE)],
                level_sums: vec![0.0; parts * LEVEL_ROWS * padded_to_lanes(cells)],
                part_sums: vec![NodeSums::default(); parts],
                gather_sums: vec![NodeSums::default(); columns.div_ceil(GATHER_COLUMNS)],
            },
            level: SimdLevel::detect(),
        })
    }
}

/// `n` rounded up to a whole number of the widest lanes: a lane chunk that starts inside
/// a stack's run never reaches past its padding.
fn padded_to_lanes(n: usize) -> usize {
    n.div_ceil(MAX_LANES) * MAX_LANES
}

/// What the tiles of a pair pass share: the layout, both sets, the node state and the step
/// (constants in the kernel's precision `T`).
struct PairView<'a, T: Real> {
    footprint: &'a [ColumnFootprint<T>],
    base: &'a [[u32; 4]],
    direct: &'a [u8],
    levels: usize,
    stride: usize,
    fstride: usize,
    set_nodes: usize,
    sets: [SetView<'a, T>; 2],
    /// The node positions, velocities and forces (both sets): read by the walks, written
    /// on the direct corners and the owned columns.
    z: SharedNodes,
    vz: SharedNodes,
    fz: SharedNodes,
    dt: f64,
    /// The node integration that follows the forces, if the pass does it.
    integrate: Option<Integration<'a>>,
}

/// The integration of the nodes over the next step within a pair pass.
struct Integration<'a> {
    /// The step, s.
    dt: f64,
    nodes: NodeConstants<'a>,
    /// Whether some node is `Prescribed` (then the runs take the general node update).
    any_prescribed: bool,
}

/// Integrates the nodes of both sets in runs of consecutive node columns `[first, count]`
/// (columns that no other thread touches now) and puts their sums into `out`.
struct IntegrateColumns<'v, 'a, T: Real> {
    view: &'v PairView<'a, T>,
    int: &'v Integration<'a>,
    runs: &'v [[u32; 2]],
    out: &'v mut NodeSums,
}

impl<T: Real> LadderOp<f64> for IntegrateColumns<'_, '_, T> {
    type Output = ();

    #[inline(always)]
    fn run<L: Ladder<Scalar = f64>>(self, ladder: L) {
        let (g, int) = (self.view, self.int);
        let (levels, n) = (g.levels, g.set_nodes);
        let mut lanes = LaneSums::default();
        let mut exact = NodeSums::default();
        for &[col, count] in self.runs {
            for set in 0..2 {
                let (a, len) = (set * n + col as usize * levels, count as usize * levels);
                // SAFETY: the caller's contract: no other thread touches these columns.
                let (z, vz, fz) = unsafe { (g.z.run(a, len), g.vz.run(a, len), g.fz.read(a, len)) };
                if int.any_prescribed {
                    integrate_run_z(z, vz, fz, &int.nodes, a, int.dt, &mut exact);
                } else {
                    let c = &int.nodes;
                    let (m, mask) = (&c.mass[a..a + len], &c.mask_z[a..a + len]);
                    // Four sum lanes: the ladder's 4-lane type where it has one.
                    if <L::Wide as Lanes>::N == 4 {
                        integrate_free_run_z_lanes::<L::Wide>(
                            ladder.wide(),
                            z,
                            vz,
                            fz,
                            m,
                            mask,
                            int.dt,
                            &mut lanes,
                        );
                    } else if <L::Half as Lanes>::N == 4 {
                        integrate_free_run_z_lanes::<L::Half>(
                            ladder.half(),
                            z,
                            vz,
                            fz,
                            m,
                            mask,
                            int.dt,
                            &mut lanes,
                        );
                    } else {
                        integrate_free_run_z(z, vz, fz, m, mask, int.dt, &mut lanes);
                    }
                }
            }
        }
        if !int.any_prescribed {
            lanes.fold_into(&mut exact);
            if lanes.non_finite {
                // The lowest node whose velocity is not finite.
                for &[col, count] in self.runs {
                    for set in 0..2 {
                        let (a, len) = (set * n + col as usize * levels, count as usize * levels);
                        // SAFETY: as above.
                        let vz = unsafe { g.vz.read(a, len) };
                        if let Some(i) = vz.iter().position(|v| !v.is_finite()) {
                            exact.bad = exact.bad.min(a + i);
                        }
                    }
                }
            }
        }
        *self.out = exact;
    }
}

/// One tile's walk: its first stack, its forces, both sets' states and its sums.
struct TileWalk<'a, 'b, T: Real> {
    view: &'b PairView<'a, T>,
    s0: usize,
    f: &'b mut [f64],
    states: [&'b mut [f64]; 2],
    /// `LEVEL_ROWS` rows of `stride` values (overwritten).
    level_sums: &'b mut [f64],
    out: &'b mut (Partial, Inverted),
}

impl<T: Real> LadderOp<T> for TileWalk<'_, '_, T> {
    type Output = ();

    /// Stack by stack, set 0 then set 1, the first inverted element kept. The energies of
    /// each set are summed per level over the tile's stacks, stack after stack (a lane
    /// vector adds into the rows of its levels), then over the levels in order: sums
    /// independent of the lanes' width.
    #[inline(always)]
    fn run<L: Ladder<Scalar = T>>(self, ladder: L) {
        let g = self.view;
        let (fstride, stride, cells) = (g.fstride, g.stride, g.levels - 1);
        let [c0, c1] = self.states;
        let stacks = self
            .f
            .chunks_mut(8 * fstride)
            .zip(c0.chunks_mut(FIELDS * stride))
            .zip(c1.chunks_mut(FIELDS * stride));
        let mut acc = Partial::default();
        let mut err = None;
        self.level_sums.fill(0.0);
        let (rows0, rows1) = self.level_sums.split_at_mut(LEVEL_ROWS / 2 * stride);
        let mut rows = [rows0, rows1].map(|r| {
            let (internal, rest) = r.split_at_mut(stride);
            let (damping, hourglass) = rest.split_at_mut(stride);
            LevelSums {
                internal,
                damping,
                hourglass,
            }
        });
        // The two sets share the lanes of their remainders (see `walk_pair`) in single
        // precision only: in double precision the shared chunk would give the same bits
        // per element, but that is checked on no machine with the remainders it needs
        // (AVX-512: 12 = 8 + 4), so double keeps the one-set walk of the golden series.
        let pairs = std::mem::size_of::<T>() == 4
            && matches!(
                (&g.sets[0].law, &g.sets[1].law),
                (LawLanes::Foam(_), LawLanes::Foam(_))
                    | (LawLanes::Elastic(_), LawLanes::Elastic(_))
            );
        for (ls, ((f, c0), c1)) in stacks.enumerate() {
            let s = self.s0 + ls;
            let (fp, base, j0) = (&g.footprint[s], &g.base[s], s * cells);
            let (f0, f1) = f.split_at_mut(4 * fstride);
            let nodes = [0, 1].map(|set| StackNodes {
                z: g.z,
                vz: g.vz,
                first: base.map(|b| set * g.set_nodes + b as usize),
            });
            let mut fields = [
                GroupFields::split(c0, cells, stride),
                GroupFields::split(c1, cells, stride),
            ];
            let sink = |scratch| ForceSink {
                scratch,
                direct: g.direct[s],
                nodes: g.fz,
            };
            let mut sinks = [sink(f0), sink(f1)];
            let e = walk_pair(
                ladder,
                fp,
                [&g.sets[0], &g.sets[1]],
                pairs,
                j0,
                &mut fields,
                [&nodes[0], &nodes[1]],
                g.dt,
                &mut sinks,
                &mut rows,
                &mut acc.max_inv_dt,
            );
            for (set, e) in e.into_iter().enumerate() {
                if let (None, Some((k, v))) = (err, e) {
                    err = Some((set, j0 + k, v));
                }
            }
        }
        for r in &rows {
            for l in 0..cells {
                acc.internal_j += r.internal[l];
                acc.damping_j += r.damping[l];
                acc.hourglass_j += r.hourglass[l];
            }
        }
        *self.out = (acc, err);
    }
}

/// The element pass of both sets (tiles of stacks, in parallel on more than one thread),
/// the gather of their forces into the node forces and, if the view says so, the
/// integration of the nodes: each part integrates its owned node columns as soon as its
/// stacks are walked, the gather chunks the others after their forces are summed. Returns
/// the element sums, the first inverted element and the node sums (parts in order, then
/// gather chunks in order: independent of the number of threads).
fn pair_pass<T: LadderPrecision>(
    layout: &Layout,
    st: &mut Scratch,
    level: SimdLevel,
    view: &PairView<'_, T>,
    c0_all: &mut [f64],
    c1_all: &mut [f64],
) -> (Partial, Inverted, NodeSums) {
    let (stride, fstride) = (layout.stride, layout.fstride);
    let (fchunk, schunk) = (TILE * 8 * fstride, TILE * FIELDS * stride);
    // A part's tiles one after the other (its direct node columns are summed in stack
    // order), then its owned columns.
    let job = |(p, (((((f, c0), c1), lv), outs), sums)): PartJob<'_>| {
        let tiles = f
            .chunks_mut(fchunk)
            .zip(c0.chunks_mut(schunk))
            .zip(c1.chunks_mut(schunk))
            .zip(outs.iter_mut());
        for (lt, (((f, c0), c1), out)) in tiles.enumerate() {
            let walk = TileWalk {
                view,
                s0: (p * PART_TILES + lt) * TILE,
                f,
                states: [c0, c1],
                level_sums: &mut *lv,
                out,
            };
            level.run(walk);
        }
        if let Some(int) = &view.integrate {
            let runs =
                &layout.own_runs[layout.own_start[p] as usize..layout.own_start[p + 1] as usize];
            // Owned columns: only this part's stacks touch them, and they are walked.
            level.run::<f64, _>(IntegrateColumns {
                view,
                int,
                runs,
                out: sums,
            });
        }
    };
    let (fpart, spart, lpart) = (
        PART_TILES * fchunk,
        PART_TILES * schunk,
        LEVEL_ROWS * stride,
    );
    let parallel = rayon::current_num_threads() > 1;
    if parallel {
        st.forces
            .par_chunks_mut(fpart)
            .zip(c0_all.par_chunks_mut(spart))
            .zip(c1_all.par_chunks_mut(spart))
            .zip(st.level_sums.par_chunks_mut(lpart))
            .zip(st.tiles.par_chunks_mut(PART_TILES))
            .zip(st.part_sums.par_iter_mut())
            .enumerate()
            .for_each(job);
    } else {
        st.forces
            .chunks_mut(fpart)
            .zip(c0_all.chunks_mut(spart))
            .zip(c1_all.chunks_mut(spart))
            .zip(st.level_sums.chunks_mut(lpart))
            .zip(st.tiles.chunks_mut(PART_TILES))
            .zip(st.part_sums.iter_mut())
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
    gather(
        layout,
        level,
        &st.forces,
        view,
        &mut st.gather_sums,
        parallel,
    );
    let mut sums = NodeSums::default();
    if view.integrate.is_some() {
        for s in st.part_sums.iter().chain(st.gather_sums.iter()) {
            sums.add(s);
        }
    }
    (total, first, sums)
}

/// Adds the stack forces of the shared node columns `cols` to the node forces `fz` (both
/// sets): each node sums the stacks around its column in the order of the gather lists
/// (compiled for the CPU's vector instructions: a level run is a few vector adds).
struct GatherColumns<'a> {
    st: &'a Layout,
    forces: &'a [f64],
    fz: SharedNodes,
    cols: std::ops::Range<usize>,
}

impl pulp::NullaryFnOnce for GatherColumns<'_> {
    type Output = ();

    #[inline(always)]
    fn call(self) {
        let GatherColumns {
            st,
            forces,
            fz,
            cols,
        } = self;
        let (levels, n) = (st.levels, st.set_nodes);
        for col in cols {
            if !st.shared[col] {
                continue;
            }
            // SAFETY: after the element pass; the gather chunks are disjoint column runs.
            let (a, b) = unsafe {
                (
                    fz.run(col * levels, levels),
                    fz.run(n + col * levels, levels),
                )
            };
            for &entry in &st.col_entry[st.col_start[col] as usize..st.col_start[col + 1] as usize]
            {
                let (stack, corner) = (entry as usize / 4, entry as usize % 4);
                let at = |set: usize| ((stack * 2 + set) * 4 + corner) * st.fstride;
                let (s0, s1) = (&forces[at(0)..][..levels], &forces[at(1)..][..levels]);
                for (a, s) in a.iter_mut().zip(s0) {
                    *a += *s;
                }
                for (b, s) in b.iter_mut().zip(s1) {
                    *b += *s;
                }
            }
        }
    }
}

/// Adds the stack forces of the shared node columns to the nodes: each node sums the
/// stacks around its column in the order of the gather lists. Then, if the view
/// integrates, advances the nodes of every column that no part owns (sums per chunk into
/// `sums`).
fn gather<T: Real>(
    st: &Layout,
    level: SimdLevel,
    forces: &[f64],
    view: &PairView<'_, T>,
    sums: &mut [NodeSums],
    parallel: bool,
) {
    let (levels, n) = (st.levels, st.set_nodes);
    let columns = n / levels;
    let job = |(t, out): (usize, &mut NodeSums)| {
        let cols = t * GATHER_COLUMNS..((t + 1) * GATHER_COLUMNS).min(columns);
        level.vectorize(GatherColumns {
            st,
            forces,
            fz: view.fz,
            cols: cols.clone(),
        });
        if let Some(int) = &view.integrate {
            // The columns of the chunk that no part owns, as runs of consecutive columns.
            let mut runs = [[0u32; 2]; GATHER_COLUMNS];
            let mut k = 0;
            for col in cols.filter(|&c| !st.owned[c]) {
                if k > 0 && runs[k - 1][0] + runs[k - 1][1] == col as u32 {
                    runs[k - 1][1] += 1;
                } else {
                    runs[k] = [col as u32, 1];
                    k += 1;
                }
            }
            // The gather chunks are disjoint column runs, after the element pass.
            level.run::<f64, _>(IntegrateColumns {
                view,
                int,
                runs: &runs[..k],
                out,
            });
        }
    };
    if parallel {
        sums.par_iter_mut().enumerate().for_each(job);
    } else {
        sums.iter_mut().enumerate().for_each(job);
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
        if let Some(st) = &stacks {
            for b in blocks.iter_mut() {
                b.cstate.regroup(st.layout.cells, st.layout.stride);
            }
        }
        blocks[0].stacks = stacks.map(Box::new);
        found
    }

    /// Makes `blocks` step block by block again (the reference path; same physics, forces
    /// summed in element order).
    pub fn unstack(blocks: &mut [HexBlock; 2]) {
        blocks[0].stacks = None;
    }

    /// Makes the stack walks of `blocks` use at most the SIMD instructions of `level` (they
    /// use the widest the CPU has by default). For comparisons: every level gives the same
    /// bits. No effect on blocks that are not stacked.
    pub fn use_simd(blocks: &mut [HexBlock; 2], level: SimdLevel) {
        if let Some(st) = &mut blocks[0].stacks {
            st.level = SimdLevel::detect().capped(level);
        }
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
        Self::pair_forces(blocks, nodes, dt_s, None, params, time_s, step, true).map(|r| r.0)
    }

    /// [`HexBlock::compute_pair_forces`], then [`integrate_nodes`](crate::solver::integrate_nodes)
    /// over `dt_next_s` (s) with the net forces: the same forces and the same node state
    /// bit for bit. A stacked pair whose nodes move along z only integrates each node
    /// column as soon as its forces are complete, in the same pass (while its values are
    /// still in the cache); the energy sums then go in the pass's fixed order (parts, then
    /// gather chunks), so they too are independent of the number of threads.
    #[allow(clippy::too_many_arguments)]
    pub fn step_pair(
        blocks: &mut [HexBlock; 2],
        nodes: &mut NodeSet,
        dt_s: f64,
        dt_next_s: f64,
        params: &ElementParams,
        time_s: f64,
        step: u64,
    ) -> Result<(BlockStep, NodeStep), SolverError> {
        let (s, sums) = Self::pair_forces(
            blocks,
            nodes,
            dt_s,
            Some(dt_next_s),
            params,
            time_s,
            step,
            true,
        )?;
        let ns = match sums {
            Some(sums) => sums.finish(time_s, step)?,
            None => crate::solver::integrate_nodes(nodes, dt_next_s, time_s, step)?,
        };
        Ok((s, ns))
    }

    /// [`HexBlock::compute_pair_forces`]; `lanes` walks the stacks with the SIMD lanes the
    /// CPU has, else with plain numbers (the same bits in double precision). With
    /// `dt_next_s`, a stacked pass over nodes that move along z only also integrates the
    /// nodes and returns their sums (else `None`: the caller integrates).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn pair_forces(
        blocks: &mut [HexBlock; 2],
        nodes: &mut NodeSet,
        dt_s: f64,
        dt_next_s: Option<f64>,
        params: &ElementParams,
        time_s: f64,
        step: u64,
        lanes: bool,
    ) -> Result<(BlockStep, Option<NodeSums>), SolverError> {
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
            return Ok((
                BlockStep {
                    internal_j: a.internal_j + b.internal_j,
                    hourglass_j: a.hourglass_j + b.hourglass_j,
                    damping_j: a.damping_j + b.damping_j,
                    stable_dt_s: a.stable_dt_s.min(b.stable_dt_s),
                },
                None,
            ));
        }
        let mut stacks = blocks[0].stacks.take().expect("checked above");
        let Stacks {
            layout,
            scratch,
            level,
        } = &mut *stacks;
        let level = if lanes { *level } else { SimdLevel::Scalar };
        let (first, second) = blocks.split_at_mut(1);
        let (b0, b1) = (&mut first[0], &mut second[0]);
        let integrate = dt_next_s.filter(|_| !nodes.any_planar);
        let any_prescribed = nodes.any_prescribed;
        let NodeSet {
            z,
            vz,
            fz,
            mass,
            constraint,
            prescribed_velocity,
            mask,
            ..
        } = nodes;
        let node_constants = NodeConstants {
            mass,
            mask_z: &mask[2],
            constraint,
            prescribed_velocity,
        };
        let (z, vz, fz) = (
            SharedNodes::new(z),
            SharedNodes::new(vz),
            SharedNodes::new(fz),
        );
        let (c0, c1) = (b0.cstate.data_mut(), b1.cstate.data_mut());
        macro_rules! pass {
            ($t:ty, $footprint:expr) => {{
                macro_rules! set {
                    ($b:ident) => {{
                        let m = $b.material.as_solid().expect("checked above");
                        SetView {
                            law: ColumnLaw::of(&$b.material)
                                .expect("checked above")
                                .lanes::<$t>(dt_s),
                            params: params.column(m).cast::<$t>(),
                            live: <$t>::pick_slice(&$b.live, &$b.live32),
                            inv_v0: <$t>::pick_slice(&$b.inv_v0, &$b.inv_v0_32),
                            damper: <$t>::pick_slice(&$b.damper, &$b.damper32),
                        }
                    }};
                }
                let view = PairView {
                    footprint: $footprint,
                    base: &layout.base,
                    direct: &layout.direct,
                    levels: layout.levels,
                    stride: layout.stride,
                    fstride: layout.fstride,
                    set_nodes: layout.set_nodes,
                    sets: [set!(b0), set!(b1)],
                    z,
                    vz,
                    fz,
                    dt: dt_s,
                    integrate: integrate.map(|dt| Integration {
                        dt,
                        nodes: node_constants,
                        any_prescribed,
                    }),
                };
                pair_pass(layout, scratch, level, &view, c0, c1)
            }};
        }
        let (sum, err, node_sums) = match params.precision {
            Precision::Double => pass!(f64, &layout.footprint),
            Precision::Single => pass!(f32, &layout.footprint32),
        };
        blocks[0].stacks = Some(stacks);
        if let Some((set, e, vol)) = err {
            return Err(blocks[set].inverted(e, vol, time_s, step));
        }
        Ok((sum.block_step(), integrate.map(|_| node_sums)))
    }
}
