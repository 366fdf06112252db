//! One stack of column elements of one set, walked bottom-up in lane chunks.
//!
//! The elements of a stack are consecutive levels over one footprint, and the nodes of
//! each corner column are consecutive in memory (`column * levels + level`), so the
//! bottom and top node values of `N` consecutive elements are two contiguous runs: each
//! chunk reads its node values, its states and its per-element constants as lanes, and
//! the footprint and material constants are the same for every lane. The walk takes as
//! many of the widest lanes as fit, then one chunk of each narrower type of the
//! [`Ladder`] (12 elements: 8 + 4).
//!
//! The force on a node level is the bottom force of the element above plus the top force
//! of the element below: the top forces move up one lane ([`Lanes::shift_in`]) with the
//! last of the previous chunk carried in. A chunk adds its energies as lanes into the rows
//! of its levels ([`LevelSums`]): each level sums its elements stack after stack, so the
//! sums are the same bits for any lane split (one vector add per energy and chunk, where
//! adding the lanes one by one in level order made a chain of scalar additions).
//!
//! Where the two sets of a stack share the lanes of their remainders ([`walk_pair`]),
//! they also walk their whole chunks side by side: one [`Pair`] of vectors, set 0 in the
//! lower one, set 1 in the upper one, so that the footprint constants and the chunk's
//! integer work serve two chunks. Each set reads, computes and stores what its own chunk
//! would ([`chunk_input`], [`column_element`], [`chunk_output`]): the same bits.
//!
//! Dead elements (spalled facets, a set a stage leaves out) exert no force and keep their
//! state, whatever the kernel computes for them: a stack whose elements of a set are all
//! dead is not walked in that set ([`dead_stack`]), and a chunk of dead elements only does
//! not run the kernel ([`ColumnOutput::dead`]). The results are the same bits.

use crate::element::{column_element, ColumnFootprint, ColumnInput, ColumnOutput, ColumnParams};
use crate::lanes::{Ladder, Lanes, Pair, Real, MAX_LANES};
use crate::material::LawLanes;

use super::states::GroupFields;

/// What a walk reads of one set (constants in the kernel's precision `T`).
pub(super) struct SetView<'a, T: Real> {
    pub law: LawLanes<'a, T>,
    pub params: ColumnParams<T>,
    /// Per element of the set: 1 alive / 0 dead, `1 / V0` (1/m3), damper (Pa s), in the
    /// kernel's precision.
    pub live: &'a [T],
    pub inv_v0: &'a [T],
    pub damper: &'a [T],
}

/// The nodes of a stack in one set.
pub(super) struct StackNodes {
    pub z: SharedNodes,
    pub vz: SharedNodes,
    /// Node of level 0 of each corner column (set offset included).
    pub first: [usize; 4],
}

/// The energies of one set's elements per level (J), each row a stack's `stride` levels:
/// a chunk adds its lanes into the rows at its levels (in `f64`), so each level sums its
/// elements stack after stack whatever the lanes' width.
pub(super) struct LevelSums<'a> {
    pub internal: &'a mut [f64],
    pub damping: &'a mut [f64],
    pub hourglass: &'a mut [f64],
}

/// The first inverted element of a walk: `(level, volume in m3)`.
pub(super) type Inversion = Option<(usize, f64)>;

/// Where the forces ON the node levels of a stack's corner columns go: corners whose node
/// column no other part of the pass touches (bit `c` of `direct`) add straight into the
/// node forces; the others are stored per stack in `scratch` (`corner * scratch.len() / 4
/// + level`) for the gather.
pub(super) struct ForceSink<'a> {
    pub scratch: &'a mut [f64],
    pub direct: u8,
    pub nodes: SharedNodes,
}

/// A node array (positions, velocities or forces) shared by the parts of a pass: each part
/// reads and writes the node columns of its own stacks only, and writes only the columns
/// that no other part touches (see `stack.rs`).
#[derive(Clone, Copy)]
pub(super) struct SharedNodes {
    ptr: *mut f64,
    len: usize,
}

// SAFETY: a `SharedNodes` is only used through `SharedNodes::run` and `SharedNodes::read`,
// whose callers keep to the contract above.
unsafe impl Send for SharedNodes {}
unsafe impl Sync for SharedNodes {}

impl SharedNodes {
    pub(super) fn new(f: &mut [f64]) -> Self {
        SharedNodes {
            ptr: f.as_mut_ptr(),
            len: f.len(),
        }
    }

    /// The `n` values from node `at`, to write.
    ///
    /// # Safety
    /// No other live reference to these nodes' values may exist while the slice is used
    /// (the pass gives each private node column to one part only).
    #[inline(always)]
    #[allow(clippy::mut_from_ref)]
    pub(super) unsafe fn run(&self, at: usize, n: usize) -> &mut [f64] {
        assert!(at + n <= self.len, "node values out of range");
        // SAFETY: in range (checked above); exclusivity is the caller's contract.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(at), n) }
    }

    /// The `n` values from node `at`, to read.
    ///
    /// # Safety
    /// No thread may write these nodes while the slice is used (a part reads the columns
    /// of its own stacks, which only it writes, or shared columns, which nobody writes
    /// during the pass).
    #[inline(always)]
    pub(super) unsafe fn read(&self, at: usize, n: usize) -> &[f64] {
        assert!(at + n <= self.len, "node values out of range");
        // SAFETY: in range (checked above); no writer is the caller's contract.
        unsafe { std::slice::from_raw_parts(self.ptr.add(at), n) }
    }
}

/// Walks the elements `j0 + 0..cells` of a stack of one set (`st`: their states) and
/// puts the forces ON its node levels into `sink` (N); adds the energies into the level
/// rows `lv` and raises `max_inv_dt` (1/s) to the largest inverse step.
///
/// Chunks: as many of each lane type of the ladder as fit, widest first; a remainder of
/// more than half a type's lanes takes one chunk of that type with the lanes beyond the
/// stack masked off (15 elements in 16 single-precision lanes), unless whole chunks of the
/// narrower types of at least 4 lanes cover it (12 in 16: 8 + 4). The states, the forces
/// and the per-element arrays are padded so that a masked chunk reads and writes padding
/// only.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn walk_stack<L: Ladder>(
    ladder: L,
    fp: &ColumnFootprint<L::Scalar>,
    set: &SetView<'_, L::Scalar>,
    j0: usize,
    st: &mut GroupFields<'_>,
    nodes: &StackNodes,
    dt: f64,
    sink: &mut ForceSink<'_>,
    lv: &mut LevelSums<'_>,
    max_inv_dt: &mut f64,
) -> Inversion {
    let cells = st.cells;
    let fstride = sink.scratch.len() / 4;
    assert!(fstride > cells, "forces of a stack");
    if all_dead(set, j0, cells) {
        dead_stack(cells, sink);
        return None;
    }
    let mut carry = [0.0f64; 4];
    let mut k = 0;
    let mut err = None;
    // A remainder that whole chunks of the half and quarter lanes cover exactly, with
    // quarters of at least 4 lanes, takes those instead of one masked chunk of the widest
    // (12 elements in 16 single-precision AVX-512 lanes: 8 + 4, not 16 with a quarter idle
    // and padded copies of the node runs).
    let quarter = <L::Quarter as Lanes>::N;
    macro_rules! chunks {
        ($v:ty, $cx:expr, $may_split:expr) => {{
            let n = <$v as Lanes>::N;
            let e = whole_chunks::<$v>(
                $cx, &mut k, cells, fp, set, j0, st, nodes, dt, sink, &mut carry, lv, max_inv_dt,
            );
            err = err.or(e);
            let split = $may_split && quarter >= 4 && (cells - k) % quarter == 0;
            if 2 * (cells - k) > n && !split {
                let m = cells - k;
                let e = chunk::<$v>(
                    $cx, k, m, fp, set, j0, st, nodes, dt, sink, &mut carry, lv, max_inv_dt,
                );
                err = err.or(e);
                k += m;
            }
        }};
    }
    chunks!(L::Wide, ladder.wide(), true);
    chunks!(L::Half, ladder.half(), false);
    chunks!(L::Quarter, ladder.quarter(), false);
    chunks!(L::One, ladder.one(), false);
    debug_assert_eq!(k, cells, "the chunks cover the stack");
    finish(cells, nodes, sink, &carry);
    err
}

/// Whether every element `j0 + 0..cells` of the set is dead (spalled, or of a set the
/// stage leaves out).
#[inline(always)]
fn all_dead<T: Real>(set: &SetView<'_, T>, j0: usize, cells: usize) -> bool {
    let dead = T::of(0.0);
    set.live[j0..j0 + cells].iter().all(|&l| l == dead)
}

/// Whether every lane of a chunk's live flags (1 alive, 0 dead) is dead: then the chunk
/// skips the kernel ([`ColumnOutput::dead`]).
#[inline(always)]
fn all_lanes_dead<V: Lanes>(cx: V::Ctx, live: V) -> bool {
    V::first_false(live.le(V::splat(cx, 0.0))) == V::N
}

/// A stack of dead elements: no kernel, no node reads. Its elements keep their state and
/// add nothing to the energies or to the largest inverse step; the forces on its node
/// levels are zero, so the direct corners get nothing (adding `+0` to a node force never
/// changes its bits: the forces start at `+0`) and the gathered corners' rows are zeroed,
/// as the chunks would store them.
#[inline(always)]
fn dead_stack(cells: usize, sink: &mut ForceSink<'_>) {
    let fstride = sink.scratch.len() / 4;
    for c in 0..4 {
        if sink.direct & (1 << c) == 0 {
            sink.scratch[c * fstride..=c * fstride + cells].fill(0.0);
        }
    }
}

/// The top force of the last element onto the top node level of the stack, N.
#[inline(always)]
fn finish(cells: usize, nodes: &StackNodes, sink: &mut ForceSink<'_>, carry: &[f64; 4]) {
    let fstride = sink.scratch.len() / 4;
    for c in 0..4 {
        if sink.direct & (1 << c) != 0 {
            // SAFETY: a direct corner's node column belongs to this part only.
            unsafe { sink.nodes.run(nodes.first[c] + cells, 1)[0] += carry[c] };
        } else {
            sink.scratch[c * fstride + cells] = carry[c];
        }
    }
}

/// Both sets of a stack ([`walk_stack`] of set 0, then of set 1: the same level sums, the
/// same largest inverse step and the same forces). When the widest lanes leave a remainder of
/// at most half their count in each set and `pairs` (the sets' laws share lanes), the two
/// remainders share one chunk of the widest lanes: set 0 in the lower half, set 1 in the
/// upper half (12 elements in 8 single-precision AVX2 lanes: 8 + 8 + one shared chunk
/// instead of 8 + 4 + 8 + 4), and the whole chunks of the two sets are walked as pairs
/// ([`pair_whole_chunk`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn walk_pair<L: Ladder>(
    ladder: L,
    fp: &ColumnFootprint<L::Scalar>,
    sets: [&SetView<'_, L::Scalar>; 2],
    pairs: bool,
    j0: usize,
    st: &mut [GroupFields<'_>; 2],
    nodes: [&StackNodes; 2],
    dt: f64,
    sinks: &mut [ForceSink<'_>; 2],
    lv: &mut [LevelSums<'_>; 2],
    max_inv_dt: &mut f64,
) -> [Inversion; 2] {
    let cells = st[0].cells;
    let n = <L::Wide as Lanes>::N;
    let full = cells / n * n;
    let r = cells - full;
    // (A set whose elements are all dead here walks alone: no shared chunk for the other.)
    let one_dead = all_dead(sets[0], j0, cells) || all_dead(sets[1], j0, cells);
    if pairs && !one_dead && full == 0 && n >= 4 && 2 * cells > n {
        return walk_pair_halves(ladder, fp, sets, j0, st, nodes, dt, sinks, lv, max_inv_dt);
    }
    if !(pairs && n >= 2 && r > 0 && 2 * r <= n) || one_dead {
        let mut err = [None, None];
        for (i, e) in err.iter_mut().enumerate() {
            *e = walk_stack(
                ladder,
                fp,
                sets[i],
                j0,
                &mut st[i],
                nodes[i],
                dt,
                &mut sinks[i],
                &mut lv[i],
                max_inv_dt,
            );
        }
        return err;
    }
    let cx = ladder.wide();
    let mut carry = [[0.0f64; 4]; 2];
    let mut err = [None, None];
    let mut k = 0;
    while k < full {
        let e = pair_whole_chunk::<L::Wide>(
            cx, k, fp, sets, j0, st, nodes, dt, sinks, &mut carry, lv, max_inv_dt,
        );
        for i in 0..2 {
            err[i] = err[i].or(e[i]);
        }
        k += n;
    }
    let e = pair_chunk::<L::Wide>(
        cx, full, r, fp, sets, j0, st, nodes, dt, sinks, &mut carry, lv, max_inv_dt,
    );
    for i in 0..2 {
        err[i] = err[i].or(e[i]);
        finish(cells, nodes[i], &mut sinks[i], &carry[i]);
    }
    err
}

/// Both sets of a stack shorter than the widest lanes (`N / 2 < cells < N`, 12 elements
/// in 16 single-precision AVX-512 lanes), side by side: chunks of the widest lanes with
/// `N / 2` elements of each set (set 0 in the lower half, set 1 in the upper one), then the
/// rest in one shared chunk of the next narrower lanes when it fits in half of them
/// (12 + 12 elements: one chunk of 16 lanes and one of 8, instead of two of 16 with a
/// quarter of the lanes idle, and no padded copies of the node runs).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn walk_pair_halves<L: Ladder>(
    ladder: L,
    fp: &ColumnFootprint<L::Scalar>,
    sets: [&SetView<'_, L::Scalar>; 2],
    j0: usize,
    st: &mut [GroupFields<'_>; 2],
    nodes: [&StackNodes; 2],
    dt: f64,
    sinks: &mut [ForceSink<'_>; 2],
    lv: &mut [LevelSums<'_>; 2],
    max_inv_dt: &mut f64,
) -> [Inversion; 2] {
    let cells = st[0].cells;
    let h = <L::Wide as Lanes>::N / 2;
    let mut carry = [[0.0f64; 4]; 2];
    let mut err = [None, None];
    let mut k = 0;
    // One shared chunk of lanes `$v` from level `k`, `$m` elements of each set.
    macro_rules! shared {
        ($v:ty, $cx:expr, $m:expr) => {{
            let e = pair_chunk::<$v>(
                $cx, k, $m, fp, sets, j0, st, nodes, dt, sinks, &mut carry, lv, max_inv_dt,
            );
            for i in 0..2 {
                err[i] = err[i].or(e[i]);
            }
        }};
    }
    while cells - k >= h {
        shared!(L::Wide, ladder.wide(), h);
        k += h;
    }
    let r = cells - k;
    if r > 0 {
        if 2 * r <= <L::Half as Lanes>::N {
            shared!(L::Half, ladder.half(), r);
        } else {
            shared!(L::Wide, ladder.wide(), r);
        }
    }
    for i in 0..2 {
        finish(cells, nodes[i], &mut sinks[i], &carry[i]);
    }
    err
}

/// Whole chunks `k..k + V::N` of both sets of a stack as one [`Pair`] (set 0 the lower
/// vector, set 1 the upper one): per set the loads, operations and stores of [`chunk`],
/// so the same bits, with the footprint constants and the chunk's integer work shared.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_whole_chunk<V: Lanes>(
    cx: V::Ctx,
    k: usize,
    fp: &ColumnFootprint<V::Scalar>,
    sets: [&SetView<'_, V::Scalar>; 2],
    j0: usize,
    st: &mut [GroupFields<'_>; 2],
    nodes: [&StackNodes; 2],
    dt: f64,
    sinks: &mut [ForceSink<'_>; 2],
    carry: &mut [[f64; 4]; 2],
    lv: &mut [LevelSums<'_>; 2],
    max_inv_dt: &mut f64,
) -> [Inversion; 2] {
    let n = V::N;
    let (i0, l0) = chunk_input::<V>(cx, k, n, sets[0], j0, &st[0], nodes[0]);
    let (i1, l1) = chunk_input::<V>(cx, k, n, sets[1], j0, &st[1], nodes[1]);
    let dead = all_lanes_dead(cx, l0) && all_lanes_dead(cx, l1);
    let (o0, o1) = if dead {
        (ColumnOutput::dead(cx), ColumnOutput::dead(cx))
    } else {
        let inp = ColumnInput::pair(&i0, &i1);
        let out = column_element::<Pair<V>>(
            cx,
            fp,
            [&sets[0].params, &sets[1].params],
            [&sets[0].law, &sets[1].law],
            &inp,
            dt,
        );
        out.halves()
    };
    let [s0, s1] = st;
    let [k0, k1] = sinks;
    let [c0, c1] = carry;
    let [lv0, lv1] = lv;
    [
        chunk_output(cx, k, n, s0, nodes[0], k0, c0, lv0, max_inv_dt, &i0, l0, o0),
        chunk_output(cx, k, n, s1, nodes[1], k1, c1, lv1, max_inv_dt, &i1, l1, o1),
    ]
}

/// Elements `k..k + m` of both sets of a stack in one chunk (`m <= V::N / 2`): set 0 in
/// lanes `0..m`, set 1 in lanes `N/2..N/2 + m`, the other lanes masked off. Per element
/// the operations of [`chunk`], per set the energies into its level rows.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_chunk<V: Lanes>(
    cx: V::Ctx,
    k: usize,
    m: usize,
    fp: &ColumnFootprint<V::Scalar>,
    sets: [&SetView<'_, V::Scalar>; 2],
    j0: usize,
    st: &mut [GroupFields<'_>; 2],
    nodes: [&StackNodes; 2],
    dt: f64,
    sinks: &mut [ForceSink<'_>; 2],
    carry: &mut [[f64; 4]; 2],
    lv: &mut [LevelSums<'_>; 2],
    max_inv_dt: &mut f64,
) -> [Inversion; 2] {
    let (n, h) = (V::N, V::N / 2);
    let cells = st[0].cells;
    let zero = V::splat(cx, 0.0);
    let [s0, s1] = st;
    let mut inp = ColumnInput {
        dz: [zero; 4],
        zs: [zero; 4],
        dv: [zero; 4],
        vs: [zero; 4],
        stress: [
            V::load2(cx, &s0.szz[k..], &s1.szz[k..]),
            V::load2(cx, &s0.sxz[k..], &s1.sxz[k..]),
            V::load2(cx, &s0.syz[k..], &s1.syz[k..]),
        ],
        inv_v0: V::load2_s(cx, &sets[0].inv_v0[j0 + k..], &sets[1].inv_v0[j0 + k..]),
        damper: V::load2_s(cx, &sets[0].damper[j0 + k..], &sets[1].damper[j0 + k..]),
    };
    for c in 0..4 {
        // The node runs of corner `c` in both sets; a masked chunk that would read past
        // the column reads a zero-padded copy. (Macros, not closures: closures are not
        // inlined into the SIMD context.)
        macro_rules! corner {
            ($z0:expr, $v0:expr, $z1:expr, $v1:expr) => {{
                let (z0, v0, z1, v1): (&[f64], &[f64], &[f64], &[f64]) = ($z0, $v0, $z1, $v1);
                inp.dz[c] = V::load_diff2(cx, &z0[1..], z0, &z1[1..], z1);
                inp.zs[c] = V::load_sum2(cx, &z0[1..], z0, &z1[1..], z1);
                inp.dv[c] = V::load_diff2(cx, &v0[1..], v0, &v1[1..], v1);
                inp.vs[c] = V::load_sum2(cx, &v0[1..], v0, &v1[1..], v1);
            }};
        }
        let (b0, b1) = (nodes[0].first[c] + k, nodes[1].first[c] + k);
        let (n0, n1) = (&nodes[0], &nodes[1]);
        if k + h <= cells {
            // SAFETY: levels `k..=k + h` of a column of this stack (see `StackNodes`).
            unsafe {
                corner!(
                    n0.z.read(b0, h + 1),
                    n0.vz.read(b0, h + 1),
                    n1.z.read(b1, h + 1),
                    n1.vz.read(b1, h + 1)
                )
            };
        } else {
            let mut pad = [[0.0; MAX_LANES + 1]; 4];
            // SAFETY: as above, levels `k..=k + m`.
            unsafe {
                pad[0][..=m].copy_from_slice(n0.z.read(b0, m + 1));
                pad[1][..=m].copy_from_slice(n0.vz.read(b0, m + 1));
                pad[2][..=m].copy_from_slice(n1.z.read(b1, m + 1));
                pad[3][..=m].copy_from_slice(n1.vz.read(b1, m + 1));
            }
            corner!(&pad[0], &pad[1], &pad[2], &pad[3]);
        }
    }
    let live = V::load2_s(cx, &sets[0].live[j0 + k..], &sets[1].live[j0 + k..]);
    // Dead (spalled) elements only: no kernel (as in `chunk`).
    let out = if all_lanes_dead(cx, live) {
        ColumnOutput::dead(cx)
    } else {
        column_element(
            cx,
            fp,
            [&sets[0].params, &sets[1].params],
            [&sets[0].law, &sets[1].law],
            &inp,
            dt,
        )
    };
    // Lanes `0..m` and `h..h + m` hold elements.
    let one = V::splat(cx, 1.0);
    let used = V::select(
        V::lanes_below(cx, m),
        one,
        V::select(
            V::lanes_below(cx, h),
            zero,
            V::select(V::lanes_below(cx, h + m), one, zero),
        ),
    );
    let ok = V::and(V::and(live.gt(zero), out.volume.gt(zero)), used.gt(zero));
    let mut err = [None, None];
    if V::first_false(ok) < n {
        let (mut l, mut v) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
        live.store(&mut l);
        out.volume.store(&mut v);
        for (i, e) in err.iter_mut().enumerate() {
            *e = (0..m)
                .find(|&j| l[i * h + j] > 0.0 && !(v[i * h + j] > 0.0))
                .map(|j| (k + j, v[i * h + j]));
        }
    }
    macro_rules! pick {
        ($new:expr, $old:expr) => {
            V::select(ok, $new, $old)
        };
    }
    pick!(out.stress[0], inp.stress[0]).store2(&mut s0.szz[k..], &mut s1.szz[k..]);
    pick!(out.stress[1], inp.stress[1]).store2(&mut s0.sxz[k..], &mut s1.sxz[k..]);
    pick!(out.stress[2], inp.stress[2]).store2(&mut s0.syz[k..], &mut s1.syz[k..]);
    let old_volume = V::load2(cx, &s0.volume[k..], &s1.volume[k..]);
    pick!(out.volume, old_volume).store2(&mut s0.volume[k..], &mut s1.volume[k..]);
    let work = pick!(out.work_j, zero);
    work.add_to_first2(&mut s0.work[k..], &mut s1.work[k..], m);
    let (damping, hourglass) = (pick!(out.damping_j, zero), pick!(out.hourglass_j, zero));
    let [l0, l1] = lv;
    work.add_to_first2(&mut l0.internal[k..], &mut l1.internal[k..], m);
    damping.add_to_first2(&mut l0.damping[k..], &mut l1.damping[k..], m);
    hourglass.add_to_first2(&mut l0.hourglass[k..], &mut l1.hourglass[k..], m);
    *max_inv_dt = max_inv_dt.max(pick!(out.inv_dt, zero).reduce_max());
    let [k0, k1] = sinks;
    let direct = k0.direct;
    debug_assert_eq!(direct, k1.direct, "both sets of a stack share the corners");
    let fstride = k0.scratch.len() / 4;
    for c in 0..4 {
        let (fb, ft) = (pick!(out.fb[c], zero), pick!(out.ft[c], zero));
        let level = fb + ft.shift_in2(cx, carry[0][c], carry[1][c]);
        if direct & (1 << c) != 0 {
            // SAFETY: a direct corner's node column belongs to this part only (in both
            // sets); the `m` levels lie inside it.
            let (a, b) = unsafe {
                (
                    k0.nodes.run(nodes[0].first[c] + k, m),
                    k1.nodes.run(nodes[1].first[c] + k, m),
                )
            };
            level.add_to_first2(a, b, m);
        } else {
            let (a, b) = (
                &mut k0.scratch[c * fstride + k..],
                &mut k1.scratch[c * fstride + k..],
            );
            level.store2(a, b);
        }
        carry[0][c] = ft.lane(m - 1);
        carry[1][c] = ft.lane(h + m - 1);
    }
    err
}

/// Elements from `*k` of the stack in whole chunks of `V::N` lanes while at least `V::N` are
/// left ([`chunk`] each; `*k` ends past the last of them); the first inversion found.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn whole_chunks<V: Lanes>(
    cx: V::Ctx,
    k: &mut usize,
    cells: usize,
    fp: &ColumnFootprint<V::Scalar>,
    set: &SetView<'_, V::Scalar>,
    j0: usize,
    st: &mut GroupFields<'_>,
    nodes: &StackNodes,
    dt: f64,
    sink: &mut ForceSink<'_>,
    carry: &mut [f64; 4],
    lv: &mut LevelSums<'_>,
    max_inv_dt: &mut f64,
) -> Inversion {
    let n = V::N;
    let mut err = None;
    while cells - *k >= n {
        let e = chunk::<V>(
            cx, *k, n, fp, set, j0, st, nodes, dt, sink, carry, lv, max_inv_dt,
        );
        err = err.or(e);
        *k += n;
    }
    err
}

/// Elements `k..k + m` of the stack (`m <= V::N`; lanes `m..` masked off).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn chunk<V: Lanes>(
    cx: V::Ctx,
    k: usize,
    m: usize,
    fp: &ColumnFootprint<V::Scalar>,
    set: &SetView<'_, V::Scalar>,
    j0: usize,
    st: &mut GroupFields<'_>,
    nodes: &StackNodes,
    dt: f64,
    sink: &mut ForceSink<'_>,
    carry: &mut [f64; 4],
    lv: &mut LevelSums<'_>,
    max_inv_dt: &mut f64,
) -> Inversion {
    let (inp, live) = chunk_input::<V>(cx, k, m, set, j0, st, nodes);
    // A chunk of dead (spalled) elements only skips the kernel: its lanes keep their
    // state and add zero forces and energies, as below for any dead lane.
    let out = if all_lanes_dead(cx, live) {
        ColumnOutput::dead(cx)
    } else {
        column_element(cx, fp, [&set.params; 2], [&set.law; 2], &inp, dt)
    };
    chunk_output(
        cx, k, m, st, nodes, sink, carry, lv, max_inv_dt, &inp, live, out,
    )
}

/// What the kernel reads of elements `k..k + m` of the stack (`m <= V::N`), and their
/// live flags (1 alive, 0 dead).
#[inline(always)]
fn chunk_input<V: Lanes>(
    cx: V::Ctx,
    k: usize,
    m: usize,
    set: &SetView<'_, V::Scalar>,
    j0: usize,
    st: &GroupFields<'_>,
    nodes: &StackNodes,
) -> (ColumnInput<V>, V) {
    let n = V::N;
    let zero = V::splat(cx, 0.0);
    let mut inp = ColumnInput {
        dz: [zero; 4],
        zs: [zero; 4],
        dv: [zero; 4],
        vs: [zero; 4],
        stress: [
            V::load(cx, &st.szz[k..]),
            V::load(cx, &st.sxz[k..]),
            V::load(cx, &st.syz[k..]),
        ],
        inv_v0: V::load_s(cx, &set.inv_v0[j0 + k..]),
        damper: V::load_s(cx, &set.damper[j0 + k..]),
    };
    // The node runs of a corner column; a masked chunk that would read past the column
    // reads a zero-padded copy.
    for c in 0..4 {
        let b = nodes.first[c] + k;
        // (A macro, not a closure: closures are not inlined into the SIMD context.)
        macro_rules! corner {
            ($zr:expr, $vr:expr) => {{
                let (zr, vr): (&[f64], &[f64]) = ($zr, $vr);
                inp.dz[c] = V::load_diff(cx, &zr[1..], zr);
                inp.zs[c] = V::load_sum(cx, &zr[1..], zr);
                inp.dv[c] = V::load_diff(cx, &vr[1..], vr);
                inp.vs[c] = V::load_sum(cx, &vr[1..], vr);
            }};
        }
        if k + n <= st.cells {
            // SAFETY: levels `k..=k + n` of a column of this stack (see `StackNodes`).
            unsafe { corner!(nodes.z.read(b, n + 1), nodes.vz.read(b, n + 1)) };
        } else {
            let mut pad = [[0.0; MAX_LANES + 1]; 2];
            // SAFETY: as above, levels `k..=k + m`.
            unsafe {
                pad[0][..=m].copy_from_slice(nodes.z.read(b, m + 1));
                pad[1][..=m].copy_from_slice(nodes.vz.read(b, m + 1));
            }
            corner!(&pad[0], &pad[1]);
        }
    }
    let live = V::load_s(cx, &set.live[j0 + k..]);
    (inp, live)
}

/// Stores what the kernel gave (`out`) for elements `k..k + m` of the stack, which read
/// `inp`: the states, the energies, the forces on the node levels and the largest inverse
/// step. A dead or inverted element keeps its state and exerts no force; the first
/// inverted one is returned.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn chunk_output<V: Lanes>(
    cx: V::Ctx,
    k: usize,
    m: usize,
    st: &mut GroupFields<'_>,
    nodes: &StackNodes,
    sink: &mut ForceSink<'_>,
    carry: &mut [f64; 4],
    lv: &mut LevelSums<'_>,
    max_inv_dt: &mut f64,
    inp: &ColumnInput<V>,
    live: V,
    out: ColumnOutput<V>,
) -> Inversion {
    let n = V::N;
    let fstride = sink.scratch.len() / 4;
    let zero = V::splat(cx, 0.0);
    let mut ok = V::and(live.gt(zero), out.volume.gt(zero));
    if m < n {
        ok = V::and(ok, V::lanes_below(cx, m));
    }
    let all = V::first_false(ok) == n;
    let mut err = None;
    if !all {
        // A dead or an inverted element (or a lane beyond the stack): it keeps its state
        // and exerts no force.
        let (mut l, mut v) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
        live.store(&mut l);
        out.volume.store(&mut v);
        err = (0..m)
            .find(|&i| l[i] > 0.0 && !(v[i] > 0.0))
            .map(|i| (k + i, v[i]));
    }
    let keep = |x: V| if all { x } else { V::select(ok, x, zero) };
    let pick = |new: V, old: V| if all { new } else { V::select(ok, new, old) };
    pick(out.stress[0], inp.stress[0]).store(&mut st.szz[k..]);
    pick(out.stress[1], inp.stress[1]).store(&mut st.sxz[k..]);
    pick(out.stress[2], inp.stress[2]).store(&mut st.syz[k..]);
    let volume = if all {
        out.volume
    } else {
        V::select(ok, out.volume, V::load(cx, &st.volume[k..]))
    };
    volume.store(&mut st.volume[k..]);
    let work = keep(out.work_j);
    work.add_to(&mut st.work[k..]);
    // (Lanes past `m` are zero and add into the rows' padding.)
    work.add_to(&mut lv.internal[k..]);
    keep(out.damping_j).add_to(&mut lv.damping[k..]);
    keep(out.hourglass_j).add_to(&mut lv.hourglass[k..]);
    *max_inv_dt = max_inv_dt.max(keep(out.inv_dt).reduce_max());
    for c in 0..4 {
        let (fb, ft) = (keep(out.fb[c]), keep(out.ft[c]));
        let level = fb + ft.shift_in(cx, carry[c]);
        if sink.direct & (1 << c) != 0 {
            // SAFETY: a direct corner's node column belongs to this part only; the `m`
            // levels lie inside it.
            level.add_to_first(unsafe { sink.nodes.run(nodes.first[c] + k, m) }, m);
        } else {
            level.store(&mut sink.scratch[c * fstride + k..]);
        }
        carry[c] = if m == n { ft.last() } else { ft.lane(m - 1) };
    }
    err
}
