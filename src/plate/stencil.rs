//! Assembled stiffness of the uniform plate grid as a nine-point nodal stencil.
//!
//! On a uniform grid the assembled stiffness row of a node only depends on which of its
//! four neighbouring elements exist (nine node kinds: interior, four edges, four
//! corners). Each node row of `K u` is then `sum` over the 3 x 3 neighbour nodes of a 3 x 3
//! block times their displacements: 81 multiply-adds per node, no scatter, and node rows
//! are independent (parallel without colouring). This is about half the work of
//! `f_e = K_e u_e` per element plus the scatter.
// Index loops mirror the element and stencil formulas (DOFs p, q; nodes a, b).
#![allow(clippy::needless_range_loop)]

use super::mesh::PlateMesh;
use super::mitc4::NDOF_E;
use crate::lanes::SimdLevel;

/// Node count from which the rows are computed on the rayon pool.
const PARALLEL_MIN_NODES: usize = 2048;

/// A column of a 3 x 3 block, padded to 4 so the column update is a 4-wide axpy.
type Col = [f64; 4];

/// The nine-point stencil: `cols[kind][(dj + 1) * 9 + (di + 1) * 3 + c]` is column `c`
/// (w, psi_x, psi_y of the neighbour at offset (di, dj)) of the block coupling a node of
/// `kind = 3 * cy + cx` (0: first, 1: inner, 2: last column/row) to that neighbour.
#[derive(Clone, Debug)]
pub struct NodeStencil {
    cols: Box<[[Col; 27]; 9]>,
    /// The interior kind as a convolution along a row.
    conv: Box<RowConvolution>,
}

/// Column/row class of index `i` among `0..=n`: 0 first, 2 last, 1 in between.
#[inline]
fn class(i: usize, n: usize) -> usize {
    if i == 0 {
        0
    } else if i == n {
        2
    } else {
        1
    }
}

impl NodeStencil {
    /// Assembles the nine node kinds from the element stiffness (DOFs w, psi_x, psi_y per
    /// node, nodes counter-clockwise from the lower-left one).
    pub fn new(ke: &[[f64; NDOF_E]; NDOF_E]) -> Self {
        // Offsets (ox, oy) of the element's local nodes from its lower-left node.
        const LOCAL: [(usize, usize); 4] = [(0, 0), (1, 0), (1, 1), (0, 1)];
        let mut cols = Box::new([[[0.0; 4]; 27]; 9]);
        for cy in 0..3 {
            for cx in 0..3 {
                let kind = 3 * cy + cx;
                // Element with lower-left node at offset (ex, ey) in {-1, 0} from our node.
                for (ex, ey) in [(-1i32, -1i32), (0, -1), (0, 0), (-1, 0)] {
                    let x_ok = (ex == -1 && cx != 0) || (ex == 0 && cx != 2);
                    let y_ok = (ey == -1 && cy != 0) || (ey == 0 && cy != 2);
                    if !(x_ok && y_ok) {
                        continue;
                    }
                    let me = LOCAL
                        .iter()
                        .position(|&(ox, oy)| ox as i32 == -ex && oy as i32 == -ey)
                        .expect("our node is a node of the element");
                    for (b, &(ox, oy)) in LOCAL.iter().enumerate() {
                        let di = ox as i32 + ex;
                        let dj = oy as i32 + ey;
                        let k = ((dj + 1) * 3 + (di + 1)) as usize;
                        for c in 0..3 {
                            for r in 0..3 {
                                cols[kind][3 * k + c][r] += ke[3 * me + r][3 * b + c];
                            }
                        }
                    }
                }
            }
        }
        let conv = row_convolution(&cols[4]);
        Self { cols, conv }
    }

    /// Adds `K u` into `f` (both interleaved, length `3 * node_count`).
    pub fn add_forces(&self, mesh: &PlateMesh, u: &[f64], f: &mut [f64]) {
        let stride = 3 * (mesh.nx + 1);
        let job = |(j, f_row): (usize, &mut [f64])| self.add_row(mesh, u, j, f_row);
        if mesh.node_count() >= PARALLEL_MIN_NODES {
            use rayon::prelude::*;
            f.par_chunks_mut(stride).enumerate().for_each(job);
        } else {
            f.chunks_mut(stride).enumerate().for_each(job);
        }
    }

    /// Adds `K u` for the nodes of row `j` into `f_row` (length `3 * (nx + 1)`).
    fn add_row(&self, mesh: &PlateMesh, u: &[f64], j: usize, f_row: &mut [f64]) {
        let (nx, ny) = (mesh.nx, mesh.ny);
        let stride = 3 * (nx + 1);
        let cy = class(j, ny);
        let row = |jj: usize| &u[jj * stride..(jj + 1) * stride];
        let rows: [Option<&[f64]>; 3] = [
            (j > 0).then(|| row(j - 1)),
            Some(row(j)),
            (j < ny).then(|| row(j + 1)),
        ];
        // Edge columns (and every node of an edge row) by the general path.
        let general = |i: usize, f_row: &mut [f64]| {
            let cols = &self.cols[3 * cy + class(i, nx)];
            let mut acc = [0.0; 4];
            for (dj, r) in rows.iter().enumerate() {
                let Some(r) = r else { continue };
                for di in 0..3 {
                    if (i == 0 && di == 0) || (i == nx && di == 2) {
                        continue;
                    }
                    let ii = i + di - 1;
                    for c in 0..3 {
                        let col = &cols[9 * dj + 3 * di + c];
                        let x = r[3 * ii + c];
                        for q in 0..4 {
                            acc[q] += col[q] * x;
                        }
                    }
                }
            }
            for q in 0..3 {
                f_row[3 * i + q] += acc[q];
            }
        };
        if cy != 1 || nx < 2 {
            for i in 0..=nx {
                general(i, f_row);
            }
            return;
        }
        general(0, f_row);
        general(nx, f_row);
        // Interior nodes: all nine neighbours exist. Blocks of `BLOCK` nodes with the
        // three rows' DOFs split by component, so that the block's nodes are the lanes.
        let (r0, r1, r2) = (rows[0].unwrap_or(&[]), row(j), rows[2].unwrap_or(&[]));
        let level = SimdLevel::detect();
        let mut i0 = 1;
        while i0 < nx {
            let n = BLOCK.min(nx - i0);
            level.vectorize(InteriorBlock {
                conv: &self.conv,
                rows: [r0, r1, r2],
                i0,
                n,
                f_row: &mut *f_row,
            });
            i0 += n;
        }
    }
}

/// Interior nodes per block of a row, and the block's DOFs (the lanes of a block).
const BLOCK: usize = 8;
const LANES: usize = 3 * BLOCK;
/// Taps of the row convolution: DOF offsets -2..=8 from the block's first DOF (of node
/// `i0 - 1`).
const TAPS: usize = 11;
/// Values of a neighbour row a block reads (with zeros past the row's ends).
const WINDOW: usize = LANES + TAPS - 1;

/// The interior stencil as a convolution along a row: DOF `m` (node `i0 + m / 3`,
/// component `q = m % 3`) of a block gets `sum_r conv[r][tap][m] u_r[3 (i0 - 1) + m + tap - 2]`
/// over the three neighbour rows `r`, with `conv[r][tap][m]` the stencil coefficient of
/// value `k = tap - 2 + q` of the nine-value window (0 where `k` is outside it). The
/// coefficients repeat every three DOFs, so a block of whole nodes has fixed lanes.
type RowConvolution = [[[f64; LANES]; TAPS]; 3];

/// The [`RowConvolution`] of the interior node kind.
fn row_convolution(cols: &[Col; 27]) -> Box<RowConvolution> {
    let mut conv = Box::new([[[0.0; LANES]; TAPS]; 3]);
    for (r, taps) in conv.iter_mut().enumerate() {
        for (tap, lanes) in taps.iter_mut().enumerate() {
            for (m, x) in lanes.iter_mut().enumerate() {
                let k = tap as i32 - 2 + (m % 3) as i32;
                if (0..9).contains(&k) {
                    *x = cols[9 * r + k as usize][m % 3];
                }
            }
        }
    }
    conv
}

/// Interior nodes `i0..i0 + n` (`n <= BLOCK`) of a row: per DOF the same sums in the
/// same order as the node-by-node form `acc_q += (K0_qk a_k + K1_qk b_k) + K2_qk c_k` over
/// `k = 0..9` (the extra taps have zero coefficients and add exact zeros to a sum that
/// is never `-0`), for the block's DOFs side by side.
struct InteriorBlock<'a> {
    conv: &'a RowConvolution,
    rows: [&'a [f64]; 3],
    i0: usize,
    n: usize,
    f_row: &'a mut [f64],
}

impl pulp::NullaryFnOnce for InteriorBlock<'_> {
    type Output = ();

    #[inline(always)]
    fn call(self) {
        let InteriorBlock {
            conv,
            rows,
            i0,
            n,
            f_row,
        } = self;
        // w[r][x] = u_r[3 (i0 - 1) - 2 + x], zero outside the row: the row itself where
        // the window lies inside it, a zero-padded copy only at the row's ends (a copy of
        // a run of unknown length is a call, and vector loads of just-copied values stall).
        let start = 3 * (i0 - 1) as isize - 2;
        let outside = rows.map(|r| start < 0 || start + WINDOW as isize > r.len() as isize);
        let mut pad = [[0.0f64; WINDOW]; 3];
        for ((wr, r), _) in pad.iter_mut().zip(rows).zip(outside).filter(|(_, o)| *o) {
            let lo = start.max(0) as usize;
            let hi = (start + WINDOW as isize).min(r.len() as isize) as usize;
            let at = (lo as isize - start) as usize;
            wr[at..at + hi - lo].copy_from_slice(&r[lo..hi]);
        }
        let window = |i: usize| -> &[f64; WINDOW] {
            if outside[i] {
                &pad[i]
            } else {
                rows[i][start as usize..][..WINDOW].try_into().unwrap()
            }
        };
        let w = [window(0), window(1), window(2)];
        let mut acc = [0.0f64; LANES];
        for tap in 0..TAPS {
            let (ca, cb, cc) = (&conv[0][tap], &conv[1][tap], &conv[2][tap]);
            let a: &[f64; LANES] = w[0][tap..tap + LANES].try_into().unwrap();
            let b: &[f64; LANES] = w[1][tap..tap + LANES].try_into().unwrap();
            let c: &[f64; LANES] = w[2][tap..tap + LANES].try_into().unwrap();
            for m in 0..LANES {
                acc[m] += ca[m] * a[m] + cb[m] * b[m] + cc[m] * c[m];
            }
        }
        let out = &mut f_row[3 * i0..3 * (i0 + n)];
        for (f, x) in out.iter_mut().zip(&acc) {
            *f += *x;
        }
    }
}
