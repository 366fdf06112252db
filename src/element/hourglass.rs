//! Flanagan-Belytschko viscous hourglass control for the one-point hexahedron
//! (LS-DYNA hourglass type 2/3 family, viscous form).

use super::Hex8;

/// Default hourglass coefficient QH (values above 0.15 can go unstable).
pub const QH_DEFAULT: f64 = 0.1;

/// Hourglass base vectors G1..G4 in the documented node order (nodal values of
/// `eta zeta`, `zeta xi`, `xi eta`, `xi eta zeta`). They are orthogonal to the constant
/// field and to the linear fields xi, eta, zeta, and mutually orthogonal (`G_a . G_b =
/// 8 delta_ab`).
pub const HOURGLASS_BASE: [[f64; 8]; 4] = [
    [1.0, 1.0, -1.0, -1.0, -1.0, -1.0, 1.0, 1.0],
    [1.0, -1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0],
    [1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0, -1.0],
];

/// Flanagan-Belytschko hourglass shape vectors
/// `g_aI = G_aI - (1/V) b_jI sum_J x_jJ G_aJ` (dimensionless), written into `g`. They are
/// orthogonal to every linear velocity field of the current element, so the patch test
/// passes on distorted elements.
#[inline]
pub fn hourglass_shape_into(x: &Hex8, b: &Hex8, vol: f64, g: &mut [[f64; 8]; 4]) {
    let inv = 1.0 / vol;
    for (ga, base) in g.iter_mut().zip(&HOURGLASS_BASE) {
        let mut h = [0.0; 3];
        for (hc, xc) in h.iter_mut().zip(x) {
            let mut sum = 0.0;
            for (xi, gi) in xc.iter().zip(base) {
                sum += xi * gi;
            }
            *hc = sum * inv;
        }
        for i in 0..8 {
            ga[i] = base[i] - (b[0][i] * h[0] + b[1][i] * h[1] + b[2][i] * h[2]);
        }
    }
}

/// Viscous hourglass coefficient `c_h = QH rho c V^(2/3) / 4` (kg/s) for density `rho`
/// (kg/m^3), wave speed `c` (m/s) and volume `V` (m^3).
#[inline]
pub fn hourglass_coefficient(qh: f64, density: f64, wave_speed: f64, vol: f64) -> f64 {
    let cbrt = vol.cbrt();
    0.25 * qh * density * wave_speed * cbrt * cbrt
}

/// Viscous hourglass forces ON the nodes, `f_iI = -c_h sum_a q_ia g_aI` with the modal
/// rates `q_ia = sum_I v_iI g_aI` (m/s); overwrites `f` (N). Add `f` to the nodal forces
/// (it already has the sign of a force on the node; with the internal-force convention of
/// [`super::internal_force_into`] it is *subtracted* from `f_int`). Returns the dissipated
/// power `-sum f . v = c_h sum q^2` (W, >= 0 for `c_h >= 0`).
#[inline]
pub fn hourglass_force_into(v: &Hex8, g: &[[f64; 8]; 4], c_h: f64, f: &mut Hex8) -> f64 {
    let mut q = [[0.0; 4]; 3];
    let mut q_sq = 0.0;
    for (qi, vi) in q.iter_mut().zip(v) {
        for (qia, ga) in qi.iter_mut().zip(g) {
            let mut sum = 0.0;
            for (vv, gg) in vi.iter().zip(ga) {
                sum += vv * gg;
            }
            *qia = sum;
            q_sq += sum * sum;
        }
    }
    for (fi, qi) in f.iter_mut().zip(&q) {
        for (n, fin) in fi.iter_mut().enumerate() {
            *fin = -c_h * (qi[0] * g[0][n] + qi[1] * g[1][n] + qi[2] * g[2][n] + qi[3] * g[3][n]);
        }
    }
    c_h * q_sq
}

#[cfg(test)]
// Index loops mirror the component/node formulas being checked.
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::super::hex8::tests::{box_hex, distorted_hex, Rng};
    use super::super::{b_vectors_into, strain_rate};
    use super::*;

    #[test]
    fn base_vectors_are_orthogonal_to_constant_linear_and_each_other() {
        let x = box_hex(1.0, 1.0, 1.0);
        for (a, ga) in HOURGLASS_BASE.iter().enumerate() {
            let s: f64 = ga.iter().sum();
            assert_eq!(s, 0.0, "G{} . 1 = {s}", a + 1);
            for (c, xc) in x.iter().enumerate() {
                let d: f64 = ga.iter().zip(xc).map(|(g, x)| g * x).sum();
                assert_eq!(d, 0.0, "G{} . x_{c} = {d} on the unit cube", a + 1);
            }
            for (bb, gb) in HOURGLASS_BASE.iter().enumerate() {
                let d: f64 = ga.iter().zip(gb).map(|(p, q)| p * q).sum();
                let expected = if a == bb { 8.0 } else { 0.0 };
                assert_eq!(d, expected, "G{} . G{} = {d}", a + 1, bb + 1);
            }
        }
        // They are the bilinear / trilinear monomials at the nodes: G3 = xi eta, i.e. the
        // product of the x and y sign patterns of the unit cube.
        for n in 0..8 {
            let (sx, sy, sz) = (
                2.0 * x[0][n] - 1.0,
                2.0 * x[1][n] - 1.0,
                2.0 * x[2][n] - 1.0,
            );
            let expected = [sy * sz, sz * sx, sx * sy, sx * sy * sz];
            for a in 0..4 {
                assert_eq!(HOURGLASS_BASE[a][n], expected[a], "G{} at node {n}", a + 1);
            }
        }
    }

    #[test]
    fn linear_field_gives_zero_hourglass_force() {
        let mut rng = Rng(31);
        for _ in 0..50 {
            let x = distorted_hex(&mut rng, 0.3);
            let mut b = [[0.0; 8]; 3];
            let vol = b_vectors_into(&x, &mut b);
            let mut g = [[0.0; 8]; 4];
            hourglass_shape_into(&x, &b, vol, &mut g);
            let l: [[f64; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| rng.next()));
            let t: [f64; 3] = std::array::from_fn(|_| rng.next());
            let mut v = [[0.0; 8]; 3];
            for i in 0..3 {
                for n in 0..8 {
                    v[i][n] = t[i] + (0..3).map(|j| l[i][j] * x[j][n]).sum::<f64>();
                }
            }
            let c_h = 1.0;
            let mut f = [[0.0; 8]; 3];
            let power = hourglass_force_into(&v, &g, c_h, &mut f);
            // Reference scale: the force a unit hourglass rate of the same size would give.
            let vmax = v.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
            let scale = c_h * vmax * 8.0 * 3.0;
            let fmax = f.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
            assert!(
                fmax <= 1e-10 * scale,
                "hourglass force {fmax} for a linear field"
            );
            assert!(
                power <= 1e-20 * scale * scale,
                "hourglass power {power} for a linear field"
            );
        }
    }

    #[test]
    fn hourglass_mode_has_zero_strain_rate_and_positive_dissipation() {
        // Box and sheared parallelepiped: the b vectors are linear in xi, eta, zeta there,
        // so a velocity G_a along any axis is a pure hourglass mode.
        let bx = box_hex(1.0, 2.0, 0.5);
        let mut par = bx;
        for n in 0..8 {
            par[0][n] += 0.3 * bx[2][n] + 0.1 * bx[1][n];
        }
        for x in [bx, par] {
            let mut b = [[0.0; 8]; 3];
            let vol = b_vectors_into(&x, &mut b);
            let mut g = [[0.0; 8]; 4];
            hourglass_shape_into(&x, &b, vol, &mut g);
            let c_h = hourglass_coefficient(0.1, 900.0, 3162.0, vol);
            for a in 0..4 {
                for c in 0..3 {
                    let mut v = [[0.0; 8]; 3];
                    v[c] = HOURGLASS_BASE[a].map(|s| 0.01 * s);
                    let d = strain_rate(&v, &b, vol);
                    for (k, dk) in d.iter().enumerate() {
                        assert!(dk.abs() <= 1e-15, "mode G{} dir {c}: D[{k}] = {dk}", a + 1);
                    }
                    let mut f = [[0.0; 8]; 3];
                    let power = hourglass_force_into(&v, &g, c_h, &mut f);
                    let work: f64 = (0..3)
                        .map(|i| (0..8).map(|n| f[i][n] * v[i][n]).sum::<f64>())
                        .sum();
                    // q = 8 * 0.01 for the excited mode, power = c_h q^2.
                    let expected = c_h * (8.0 * 0.01_f64).powi(2);
                    assert!(
                        (power - expected).abs() <= 1e-12 * expected,
                        "mode G{} dir {c}: power {power} W vs {expected} W",
                        a + 1
                    );
                    assert!(
                        (work + power).abs() <= 1e-12 * expected,
                        "returned power {power} vs -f.v {}",
                        -work
                    );
                    // The force opposes the mode.
                    let fa: f64 = (0..8).map(|n| f[c][n] * HOURGLASS_BASE[a][n]).sum();
                    assert!(fa < 0.0, "hourglass force does not resist mode G{}", a + 1);
                }
            }
        }
        // On a distorted element the dissipation of any G-shaped velocity is still > 0.
        let mut rng = Rng(8);
        let x = distorted_hex(&mut rng, 0.3);
        let mut b = [[0.0; 8]; 3];
        let vol = b_vectors_into(&x, &mut b);
        let mut g = [[0.0; 8]; 4];
        hourglass_shape_into(&x, &b, vol, &mut g);
        for a in 0..4 {
            let v = [HOURGLASS_BASE[a], [0.0; 8], [0.0; 8]];
            let mut f = [[0.0; 8]; 3];
            let p = hourglass_force_into(&v, &g, 2.0, &mut f);
            assert!(p > 1.0, "distorted element, mode G{}: power {p}", a + 1);
        }
    }

    #[test]
    fn coefficient_value() {
        let c_h = hourglass_coefficient(0.1, 900.0, 3000.0, 8.0e-6);
        let expected = 0.1 * 900.0 * 3000.0 * 4.0e-4 / 4.0;
        assert!(
            (c_h - expected).abs() <= 1e-12 * expected,
            "c_h {c_h} vs {expected}"
        );
    }
}
