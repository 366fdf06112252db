//! Four-node rectangular Mindlin plate element with MITC4 assumed transverse shear.
//!
//! Degrees of freedom per node, in this order: `w` (m, along z), `psi_x`, `psi_y`
//! (rad). The in-plane displacement at fibre `z'` from the mid-surface is
//! `(u, v) = z' (psi_x, psi_y)`, so
//! - curvatures `k_xx = d psi_x/dx`, `k_yy = d psi_y/dy`, `k_xy = d psi_x/dy + d psi_y/dx`,
//! - transverse shear `g_xz = psi_x + dw/dx`, `g_yz = psi_y + dw/dy`
//!   (the Kirchhoff limit is `psi = -grad w`).
//!
//! Bending: bilinear fields, 2 x 2 Gauss quadrature (exact for a rectangle), plane-stress
//! `D = E t^3 / (12 (1 - nu^2))`.
//! Shear (Bathe-Dvorkin MITC4): `g_xz` is sampled at the midpoints of the two edges
//! parallel to x (`xi = 0, eta = -+1`) and interpolated linearly in `eta`; `g_yz` at the
//! midpoints of the edges parallel to y (`xi = -+1, eta = 0`), linear in `xi`. On a
//! rectangle this removes shear locking for thin plates while keeping the element free of
//! spurious zero-energy modes. Shear stiffness `kappa G t`, `kappa = 5/6`. The assumed
//! field is quadratic at most in the products, so 2 x 2 Gauss integrates it exactly.
// Index loops mirror the element and stencil formulas (DOFs p, q; nodes a, b).
#![allow(clippy::needless_range_loop)]

/// Element DOFs: 4 nodes x (w, psi_x, psi_y).
pub const NDOF_E: usize = 12;

/// Shear correction factor.
pub const SHEAR_FACTOR: f64 = 5.0 / 6.0;

/// Element-local node coordinates (xi, eta), counter-clockwise from (-1, -1).
const NODE_XI: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];
const NODE_ETA: [f64; 4] = [-1.0, -1.0, 1.0, 1.0];

/// Bilinear shape functions and their derivatives with respect to (xi, eta).
fn shape(xi: f64, eta: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let mut n = [0.0; 4];
    let mut dxi = [0.0; 4];
    let mut deta = [0.0; 4];
    for a in 0..4 {
        n[a] = 0.25 * (1.0 + NODE_XI[a] * xi) * (1.0 + NODE_ETA[a] * eta);
        dxi[a] = 0.25 * NODE_XI[a] * (1.0 + NODE_ETA[a] * eta);
        deta[a] = 0.25 * NODE_ETA[a] * (1.0 + NODE_XI[a] * xi);
    }
    (n, dxi, deta)
}

/// Row of `g_xz = psi_x + dw/dx` at (xi, eta) with respect to the 12 element DOFs.
fn gxz_row(xi: f64, eta: f64, hx: f64) -> [f64; NDOF_E] {
    let (n, dxi, _) = shape(xi, eta);
    let mut r = [0.0; NDOF_E];
    for a in 0..4 {
        r[3 * a] = dxi[a] * 2.0 / hx;
        r[3 * a + 1] = n[a];
    }
    r
}

/// Row of `g_yz = psi_y + dw/dy` at (xi, eta).
fn gyz_row(xi: f64, eta: f64, hy: f64) -> [f64; NDOF_E] {
    let (n, _, deta) = shape(xi, eta);
    let mut r = [0.0; NDOF_E];
    for a in 0..4 {
        r[3 * a] = deta[a] * 2.0 / hy;
        r[3 * a + 2] = n[a];
    }
    r
}

/// Adds `scale * a^T C b` (rows `a`, `b` of strain-displacement matrices) into `k`.
fn add_outer(k: &mut [[f64; NDOF_E]; NDOF_E], a: &[f64; NDOF_E], b: &[f64; NDOF_E], scale: f64) {
    for p in 0..NDOF_E {
        if a[p] == 0.0 {
            continue;
        }
        for q in 0..NDOF_E {
            k[p][q] += scale * a[p] * b[q];
        }
    }
}

/// Stiffness matrix (12 x 12, N/m, N, N m per unit DOF) of a rectangular MITC4 Mindlin
/// element of size `hx` by `hy` (m), thickness `t` (m), Young's modulus `e` (Pa) and
/// Poisson ratio `nu`.
pub fn stiffness(hx: f64, hy: f64, t: f64, e: f64, nu: f64) -> [[f64; NDOF_E]; NDOF_E] {
    let d = e * t.powi(3) / (12.0 * (1.0 - nu * nu));
    let g = e / (2.0 * (1.0 + nu));
    let ks = SHEAR_FACTOR * g * t;
    let jac = 0.25 * hx * hy; // dA = jac dxi deta
    let gp = 1.0 / 3.0_f64.sqrt();
    let gauss = [(-gp, -gp), (gp, -gp), (gp, gp), (-gp, gp)];
    let mut k = [[0.0; NDOF_E]; NDOF_E];

    for &(xi, eta) in &gauss {
        let (_, dxi, deta) = shape(xi, eta);
        // Bending strain rows.
        let mut kxx = [0.0; NDOF_E];
        let mut kyy = [0.0; NDOF_E];
        let mut kxy = [0.0; NDOF_E];
        for a in 0..4 {
            let dx = dxi[a] * 2.0 / hx;
            let dy = deta[a] * 2.0 / hy;
            kxx[3 * a + 1] = dx;
            kyy[3 * a + 2] = dy;
            kxy[3 * a + 1] = dy;
            kxy[3 * a + 2] = dx;
        }
        let w = jac * d; // Gauss weights are 1
        add_outer(&mut k, &kxx, &kxx, w);
        add_outer(&mut k, &kyy, &kyy, w);
        add_outer(&mut k, &kxx, &kyy, w * nu);
        add_outer(&mut k, &kyy, &kxx, w * nu);
        add_outer(&mut k, &kxy, &kxy, w * 0.5 * (1.0 - nu));

        // MITC4 assumed shear: tying points A (0,-1), C (0,1) for g_xz; D (-1,0), B (1,0) for g_yz.
        let ga = gxz_row(0.0, -1.0, hx);
        let gc = gxz_row(0.0, 1.0, hx);
        let gd = gyz_row(-1.0, 0.0, hy);
        let gb = gyz_row(1.0, 0.0, hy);
        let mut gxz = [0.0; NDOF_E];
        let mut gyz = [0.0; NDOF_E];
        for p in 0..NDOF_E {
            gxz[p] = 0.5 * (1.0 - eta) * ga[p] + 0.5 * (1.0 + eta) * gc[p];
            gyz[p] = 0.5 * (1.0 - xi) * gd[p] + 0.5 * (1.0 + xi) * gb[p];
        }
        add_outer(&mut k, &gxz, &gxz, jac * ks);
        add_outer(&mut k, &gyz, &gyz, jac * ks);
    }
    // Remove round-off asymmetry.
    for p in 0..NDOF_E {
        for q in 0..p {
            let s = 0.5 * (k[p][q] + k[q][p]);
            k[p][q] = s;
            k[q][p] = s;
        }
    }
    k
}

/// Largest eigenvalue (rad^2/s^2) of `K v = lambda M v` for one element with the diagonal
/// lumped mass `m_diag` (kg for w, kg m^2 for the rotations; all > 0).
///
/// For lumped masses assembled from element contributions the largest eigenvalue of the
/// assembled (and of any constrained) plate is at most this value (Irons' element
/// eigenvalue theorem). For thin plates the bound is tight (the highest modes are
/// single-DOF-kind checkerboards that every element sees alike); for thick plates it is
/// about 30 % high, see [`grid_max_eigenvalue_bound`].
pub fn max_eigenvalue(k: &[[f64; NDOF_E]; NDOF_E], m_diag: &[f64; NDOF_E]) -> f64 {
    patch_max_eigenvalue(k, m_diag, 1, 1)
}

/// Largest eigenvalue (rad^2/s^2) of a free `px` by `py` patch of identical elements with
/// element lumped masses `m_diag` (dense symmetric eigen-solution, `3 (px+1) (py+1)` DOFs).
pub fn patch_max_eigenvalue(
    k: &[[f64; NDOF_E]; NDOF_E],
    m_diag: &[f64; NDOF_E],
    px: usize,
    py: usize,
) -> f64 {
    let row = px + 1;
    let ndof = 3 * row * (py + 1);
    let nodes = |i: usize, j: usize| {
        let n0 = j * row + i;
        [n0, n0 + 1, n0 + row + 1, n0 + row]
    };
    let mut mass = vec![0.0; ndof];
    for j in 0..py {
        for i in 0..px {
            for (a, &n) in nodes(i, j).iter().enumerate() {
                for d in 0..3 {
                    mass[3 * n + d] += m_diag[3 * a + d];
                }
            }
        }
    }
    let mut s = nalgebra::DMatrix::<f64>::zeros(ndof, ndof);
    for j in 0..py {
        for i in 0..px {
            let en = nodes(i, j);
            for p in 0..NDOF_E {
                let gp = 3 * en[p / 3] + p % 3;
                for q in 0..NDOF_E {
                    let gq = 3 * en[q / 3] + q % 3;
                    s[(gp, gq)] += k[p][q] / (mass[gp] * mass[gq]).sqrt();
                }
            }
        }
    }
    s.symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(0.0, f64::max)
}

/// Splits `n` elements into `ceil(n / max)` parts whose sizes differ by at most one;
/// returns the distinct sizes.
fn part_sizes(n: usize, max: usize) -> Vec<usize> {
    let parts = n.div_ceil(max);
    let base = n / parts;
    let mut sizes = vec![base];
    if !n.is_multiple_of(parts) {
        sizes.push(base + 1);
    }
    sizes
}

/// Largest patch edge used by [`grid_max_eigenvalue_bound`] (a 243-DOF dense problem).
pub const MAX_PATCH: usize = 8;

/// Upper bound (rad^2/s^2) of the largest eigenvalue of an `nx` by `ny` grid of identical
/// elements with lumped masses, free or with any DOFs held.
///
/// The grid is partitioned into patches of at most [`MAX_PATCH`] x [`MAX_PATCH`]
/// elements. Because `K = sum_P K_P` and `M = sum_P M_P` over the patches, every
/// Rayleigh quotient obeys `u'Ku / u'Mu <= max_P lambda_max(K_P, M_P)`, so the result is
/// a rigorous bound (holding DOFs only lowers the largest eigenvalue, by interlacing).
/// Grids of at most 8 x 8 elements are solved exactly; larger ones are within about 1 %
/// of the infinite-grid value (the element bound alone is ~30 % high for a thick plate).
pub fn grid_max_eigenvalue_bound(
    k: &[[f64; NDOF_E]; NDOF_E],
    m_diag: &[f64; NDOF_E],
    nx: usize,
    ny: usize,
) -> f64 {
    let mut lam: f64 = 0.0;
    for &px in &part_sizes(nx, MAX_PATCH) {
        for &py in &part_sizes(ny, MAX_PATCH) {
            lam = lam.max(patch_max_eigenvalue(k, m_diag, px, py));
        }
    }
    lam
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matvec(k: &[[f64; NDOF_E]; NDOF_E], u: &[f64; NDOF_E]) -> [f64; NDOF_E] {
        let mut f = [0.0; NDOF_E];
        for p in 0..NDOF_E {
            f[p] = (0..NDOF_E).map(|q| k[p][q] * u[q]).sum();
        }
        f
    }

    #[test]
    fn part_sizes_cover_the_grid() {
        assert_eq!(part_sizes(80, 8), vec![8]);
        assert_eq!(part_sizes(10, 8), vec![5]);
        assert_eq!(part_sizes(17, 8), vec![5, 6]);
        assert_eq!(part_sizes(3, 8), vec![3]);
    }

    #[test]
    fn patch_bound_lies_between_the_grid_value_and_the_element_bound() {
        // Thick plate: 4 x 4 grid solved exactly vs partitions of it.
        let (h, t) = (0.1, 0.3);
        let k = stiffness(h, h, t, 1e11, 0.3);
        let (mt, mr) = (
            2000.0 * t * h * h / 4.0,
            2000.0 * t.powi(3) / 12.0 * h * h / 4.0,
        );
        let mut m = [0.0; NDOF_E];
        for a in 0..4 {
            m[3 * a..3 * a + 3].copy_from_slice(&[mt, mr, mr]);
        }
        let exact = patch_max_eigenvalue(&k, &m, 4, 4);
        let by_2x2 = patch_max_eigenvalue(&k, &m, 2, 2);
        let element = max_eigenvalue(&k, &m);
        assert!(
            exact <= by_2x2 * (1.0 + 1e-12) && by_2x2 <= element * (1.0 + 1e-12),
            "4x4 grid {exact:e} <= 2x2 patch {by_2x2:e} <= element {element:e} violated"
        );
        assert_eq!(grid_max_eigenvalue_bound(&k, &m, 4, 4), exact);
    }

    #[test]
    fn rigid_modes_are_free_of_strain() {
        let (hx, hy) = (0.4, 0.25);
        let k = stiffness(hx, hy, 0.1, 1e9, 0.3);
        let scale = k.iter().flatten().fold(0.0_f64, |a, &b| a.max(b.abs()));
        let xy = [(0.0, 0.0), (hx, 0.0), (hx, hy), (0.0, hy)];
        // Translation, and the two rigid rotations w = a x + b y with psi = -grad w.
        let modes: [&dyn Fn(f64, f64) -> [f64; 3]; 3] =
            [&|_, _| [1.0, 0.0, 0.0], &|x, _| [x, -1.0, 0.0], &|_, y| {
                [y, 0.0, -1.0]
            }];
        for (mi, mode) in modes.iter().enumerate() {
            let mut u = [0.0; NDOF_E];
            for a in 0..4 {
                let v = mode(xy[a].0, xy[a].1);
                u[3 * a..3 * a + 3].copy_from_slice(&v);
            }
            let f = matvec(&k, &u);
            let fmax = f.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
            assert!(
                fmax < 1e-12 * scale,
                "rigid mode {mi}: max force {fmax:e}, expected ~0 (stiffness scale {scale:e})"
            );
        }
    }

    #[test]
    fn exactly_three_zero_energy_modes() {
        // A spurious zero-energy (hourglass) mode would show up as a fourth zero eigenvalue.
        let k = stiffness(0.3, 0.3, 0.05, 2e11, 0.3);
        let s = nalgebra::SMatrix::<f64, NDOF_E, NDOF_E>::from_fn(|p, q| k[p][q]);
        let mut ev: Vec<f64> = nalgebra::SymmetricEigen::new(s)
            .eigenvalues
            .iter()
            .copied()
            .collect();
        ev.sort_by(|a, b| a.total_cmp(b));
        let top = ev[NDOF_E - 1];
        let zeros = ev.iter().filter(|&&v| v.abs() < 1e-9 * top).count();
        assert_eq!(
            zeros, 3,
            "zero eigenvalues {zeros}, expected 3; spectrum {ev:?}"
        );
    }

    #[test]
    fn constant_curvature_gives_exact_moment_energy() {
        // psi_x = kappa x, w = -kappa x^2/2: pure bending k_xx = kappa, no shear at the tying
        // points; energy 1/2 D kappa^2 A.
        let (hx, hy, t, e, nu) = (0.5, 0.2, 0.02, 7e10, 0.25);
        let k = stiffness(hx, hy, t, e, nu);
        let kap = 0.01;
        let xy = [(0.0, 0.0), (hx, 0.0), (hx, hy), (0.0, hy)];
        let mut u = [0.0; NDOF_E];
        for a in 0..4 {
            let x = xy[a].0;
            u[3 * a] = -0.5 * kap * x * x;
            u[3 * a + 1] = kap * x;
        }
        let f = matvec(&k, &u);
        let energy: f64 = 0.5 * (0..NDOF_E).map(|p| u[p] * f[p]).sum::<f64>();
        let d = e * t.powi(3) / (12.0 * (1.0 - nu * nu));
        let expected = 0.5 * d * kap * kap * hx * hy;
        assert!(
            (energy - expected).abs() < 1e-10 * expected,
            "bending energy {energy:e} J, expected {expected:e} J"
        );
    }
}
