//! The column hexahedron: the fast path for elements whose nodes move along z only.
//!
//! Every element of the process surface is a *column*: node `i + 4` stands exactly above node
//! `i`, and all nodes move along z (the crushing axis) only. Then x and y never change and
//! - the volume is linear in the nodal z: `V = sum_I bz_I z_I` with constant `bz_I = dV/dz_I`
//!   (for a column hex, `V = integral over the footprint of (z_top - z_bottom)`),
//! - the strain rate has three components: `D_zz = sum bz_I vz_I / V`, and the shears
//!   `2 D_xz = dvz/dx`, `2 D_yz = dvz/dy`. The mean in-plane gradient is taken on the
//!   mid-surface of the element and corrected for its slope,
//!   `dvz/dx = G_x(v_mid) - D_zz G_x(z_mid)`, which is exact for every linear velocity field
//!   (the patch test), with `G_x` the mean-quadrature gradient of the bilinear footprint.
//! - the nodal forces are the exact transpose of that operator, so the stress power equals
//!   the nodal force power and energy is conserved.
//!
//! Flanagan-Belytschko hourglass control acts on the z velocities with shape vectors built
//! from the same operator, so they are orthogonal to every linear field.

use super::{Hex8, HOURGLASS_BASE};

/// Constants of a column element that stay fixed while its nodes move along z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnConstants {
    /// `dV/dz_I`, m2 (negative for the bottom nodes).
    pub bz: [f64; 8],
    /// Mean-quadrature footprint gradient coefficients, 1/m: `dphi/dx = sum_c gx[c] phi_c`.
    pub gx: [f64; 4],
    pub gy: [f64; 4],
    /// Hourglass moments `sum_J x_J G_aJ`, `sum_J y_J G_aJ`, m.
    pub hx: [f64; 4],
    pub hy: [f64; 4],
    /// Plan-view (footprint) area, m2.
    pub footprint_area_m2: f64,
    /// Lengths of the footprint edges c -> c+1, m (for the side-face areas).
    pub edge_m: [f64; 4],
}

/// Why a hexahedron cannot be treated as a column element.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ColumnError {
    #[error("node {0} of the element is not exactly above node {1}: not a column element")]
    NotColumn(usize, usize),
    #[error("the element footprint is degenerate or clockwise (area {0:.3e} m2)")]
    BadFootprint(f64),
}

impl ColumnConstants {
    /// Computes the constants from the element's coordinates (node order of [`Hex8`]).
    pub fn new(x: &Hex8) -> Result<Self, ColumnError> {
        for i in 0..4 {
            let tol = 1e-9 * (1.0 + x[0][i].abs().max(x[1][i].abs()));
            if (x[0][i + 4] - x[0][i]).abs() > tol || (x[1][i + 4] - x[1][i]).abs() > tol {
                return Err(ColumnError::NotColumn(i + 4, i));
            }
        }
        let px = [x[0][0], x[0][1], x[0][2], x[0][3]];
        let py = [x[1][0], x[1][1], x[1][2], x[1][3]];
        let area = 0.5 * ((px[0] - px[2]) * (py[1] - py[3]) - (px[1] - px[3]) * (py[0] - py[2]));
        if !(area > 0.0) || !area.is_finite() {
            return Err(ColumnError::BadFootprint(area));
        }
        // Integral of each bilinear shape function over the footprint (2x2 Gauss, exact).
        let mut int_n = [0.0; 4];
        let gp = 1.0 / 3f64.sqrt();
        let xi_c = [-1.0, 1.0, 1.0, -1.0];
        let eta_c = [-1.0, -1.0, 1.0, 1.0];
        for &xi in &[-gp, gp] {
            for &eta in &[-gp, gp] {
                let mut dxdxi = 0.0;
                let mut dxdeta = 0.0;
                let mut dydxi = 0.0;
                let mut dydeta = 0.0;
                for c in 0..4 {
                    let dn_dxi = 0.25 * xi_c[c] * (1.0 + eta * eta_c[c]);
                    let dn_deta = 0.25 * eta_c[c] * (1.0 + xi * xi_c[c]);
                    dxdxi += dn_dxi * px[c];
                    dxdeta += dn_deta * px[c];
                    dydxi += dn_dxi * py[c];
                    dydeta += dn_deta * py[c];
                }
                let det = dxdxi * dydeta - dxdeta * dydxi;
                for c in 0..4 {
                    let n = 0.25 * (1.0 + xi * xi_c[c]) * (1.0 + eta * eta_c[c]);
                    int_n[c] += n * det;
                }
            }
        }
        let mut bz = [0.0; 8];
        let mut gx = [0.0; 4];
        let mut gy = [0.0; 4];
        for c in 0..4 {
            bz[c] = -int_n[c];
            bz[c + 4] = int_n[c];
            let next = (c + 1) % 4;
            let prev = (c + 3) % 4;
            gx[c] = 0.5 * (py[next] - py[prev]) / area;
            gy[c] = 0.5 * (px[prev] - px[next]) / area;
        }
        let mut hx = [0.0; 4];
        let mut hy = [0.0; 4];
        for a in 0..4 {
            for j in 0..8 {
                hx[a] += x[0][j] * HOURGLASS_BASE[a][j];
                hy[a] += x[1][j] * HOURGLASS_BASE[a][j];
            }
        }
        let mut edge_m = [0.0; 4];
        for c in 0..4 {
            let n = (c + 1) % 4;
            edge_m[c] = (px[n] - px[c]).hypot(py[n] - py[c]);
        }
        Ok(ColumnConstants {
            edge_m,
            bz,
            gx,
            gy,
            hx,
            hy,
            footprint_area_m2: area,
        })
    }

    /// Element volume for nodal z, m3.
    #[inline(always)]
    pub fn volume(&self, z: &[f64; 8]) -> f64 {
        let mut v = 0.0;
        for i in 0..8 {
            v += self.bz[i] * z[i];
        }
        v
    }
}

/// Kinematics of a column element at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnKinematics {
    /// Volume, m3.
    pub volume_m3: f64,
    /// Tensor strain rate `[D_zz, D_xz, D_yz]`, 1/s.
    pub rate: [f64; 3],
    /// Mean slope of the element mid-surface `[dz/dx, dz/dy]`.
    pub slope: [f64; 2],
    /// `dvz/dz`, `dvz/dx`, `dvz/dy` are `rate[0]`, `grad[0]`, `grad[1]`, 1/s.
    pub grad: [f64; 2],
}

/// Characteristic length `V / largest face area`, m, of a column element.
#[inline(always)]
pub fn column_characteristic_length(
    c: &ColumnConstants,
    k: &ColumnKinematics,
    z: &[f64; 8],
) -> f64 {
    let cap =
        c.footprint_area_m2 * (1.0 + k.slope[0] * k.slope[0] + k.slope[1] * k.slope[1]).sqrt();
    let mut largest = cap;
    for e in 0..4 {
        let n = (e + 1) & 3;
        let side = 0.5 * ((z[e + 4] - z[e]) + (z[n + 4] - z[n])) * c.edge_m[e];
        largest = largest.max(side);
    }
    k.volume_m3 / largest
}

/// Volume, strain rate and mid-surface slope of a column element.
#[inline(always)]
pub fn column_kinematics(c: &ColumnConstants, z: &[f64; 8], vz: &[f64; 8]) -> ColumnKinematics {
    let mut vol = 0.0;
    let mut dv = 0.0;
    for i in 0..8 {
        vol += c.bz[i] * z[i];
        dv += c.bz[i] * vz[i];
    }
    let dzz = dv / vol;
    let mut sx = 0.0;
    let mut sy = 0.0;
    let mut gvx = 0.0;
    let mut gvy = 0.0;
    for k in 0..4 {
        let zm = 0.5 * (z[k] + z[k + 4]);
        let vm = 0.5 * (vz[k] + vz[k + 4]);
        sx += c.gx[k] * zm;
        sy += c.gy[k] * zm;
        gvx += c.gx[k] * vm;
        gvy += c.gy[k] * vm;
    }
    let dvdx = gvx - dzz * sx;
    let dvdy = gvy - dzz * sy;
    ColumnKinematics {
        volume_m3: vol,
        rate: [dzz, 0.5 * dvdx, 0.5 * dvdy],
        slope: [sx, sy],
        grad: [dvdx, dvdy],
    }
}

/// Nodal z forces of the element stress `[s_zz, s_xz, s_yz]` (Pa), written into `f`:
/// `f_I = V dP/dvz_I` with `P = s:D`. The force the element exerts ON node I is `-f[I]`.
#[inline(always)]
pub fn column_force_into(
    c: &ColumnConstants,
    k: &ColumnKinematics,
    stress: &[f64; 3],
    f: &mut [f64; 8],
) {
    let [szz, sxz, syz] = *stress;
    let axial = szz - sxz * k.slope[0] - syz * k.slope[1];
    let half_v = 0.5 * k.volume_m3;
    for i in 0..8 {
        let corner = i & 3;
        // d(dvz/dx)/dvz_I = 0.5 gx_c - bz_I sx / V ; times V and 2 D_xz = dvz/dx.
        f[i] = c.bz[i] * axial + half_v * (sxz * c.gx[corner] + syz * c.gy[corner]);
    }
}

/// Flanagan-Belytschko viscous hourglass forces ON the nodes (added into `f`), N, for the
/// hourglass coefficient `c_h` (kg/s). Returns the dissipated power, W (>= 0).
#[inline(always)]
pub fn column_hourglass_add(
    c: &ColumnConstants,
    k: &ColumnKinematics,
    z: &[f64; 8],
    vz: &[f64; 8],
    c_h: f64,
    f: &mut [f64; 8],
) -> f64 {
    let inv_v = 1.0 / k.volume_m3;
    let mut q = [0.0; 4];
    let mut hz = [0.0; 4];
    for a in 0..4 {
        let g = &HOURGLASS_BASE[a];
        let mut gv = 0.0;
        let mut gz = 0.0;
        for i in 0..8 {
            gv += g[i] * vz[i];
            gz += g[i] * z[i];
        }
        hz[a] = gz;
        q[a] = gv - c.hx[a] * k.grad[0] - c.hy[a] * k.grad[1] - gz * k.rate[0];
    }
    let mut qx = 0.0;
    let mut qy = 0.0;
    let mut qz = 0.0;
    let mut power = 0.0;
    for a in 0..4 {
        qx += q[a] * c.hx[a];
        qy += q[a] * c.hy[a];
        qz += q[a] * hz[a];
        power += q[a] * q[a];
    }
    for i in 0..8 {
        let corner = i & 3;
        let bzv = c.bz[i] * inv_v;
        let cx = 0.5 * c.gx[corner] - bzv * k.slope[0];
        let cy = 0.5 * c.gy[corner] - bzv * k.slope[1];
        let mut gq = 0.0;
        for a in 0..4 {
            gq += q[a] * HOURGLASS_BASE[a][i];
        }
        f[i] -= c_h * (gq - cx * qx - cy * qy - bzv * qz);
    }
    c_h * power
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A distorted column element: skewed quad footprint, sloped bottom and top.
    fn element() -> Hex8 {
        let px = [0.0, 0.031, 0.036, -0.004];
        let py = [0.0, 0.003, 0.029, 0.027];
        let mut x = [[0.0; 8]; 3];
        for c in 0..4 {
            let zb = 0.1 + 0.14 * px[c] - 0.05 * py[c] + 0.002 * (c as f64);
            let zt = zb + 0.02 + 0.003 * ((c * 7 % 3) as f64);
            x[0][c] = px[c];
            x[1][c] = py[c];
            x[2][c] = zb;
            x[0][c + 4] = px[c];
            x[1][c + 4] = py[c];
            x[2][c + 4] = zt;
        }
        x
    }

    #[test]
    fn volume_matches_general_hexahedron() {
        let x = element();
        let c = ColumnConstants::new(&x).unwrap();
        let v = c.volume(&x[2]);
        let v_ref = super::super::volume(&x);
        assert!(
            ((v - v_ref) / v_ref).abs() < 1e-12,
            "column V {v} vs hex8 V {v_ref}"
        );
    }

    #[test]
    fn patch_test_linear_field_is_exact_and_hourglass_free() {
        let x = element();
        let c = ColumnConstants::new(&x).unwrap();
        let (a, b, d, e) = (0.37, -1.3, -2.1, 0.05);
        let mut vz = [0.0; 8];
        for i in 0..8 {
            vz[i] = a * x[0][i] + b * x[1][i] + d * x[2][i] + e;
        }
        let k = column_kinematics(&c, &x[2], &vz);
        assert!((k.rate[0] - d).abs() < 1e-12, "D_zz {} vs {d}", k.rate[0]);
        assert!(
            (k.rate[1] - 0.5 * a).abs() < 1e-12,
            "D_xz {} vs {}",
            k.rate[1],
            0.5 * a
        );
        assert!(
            (k.rate[2] - 0.5 * b).abs() < 1e-12,
            "D_yz {} vs {}",
            k.rate[2],
            0.5 * b
        );
        let mut f = [0.0; 8];
        let p = column_hourglass_add(&c, &k, &x[2], &vz, 1.0, &mut f);
        let fmax = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            p.abs() < 1e-20 && fmax < 1e-12,
            "hourglass power {p}, force {fmax}"
        );
    }

    #[test]
    fn force_is_transpose_of_rate_operator() {
        let x = element();
        let c = ColumnConstants::new(&x).unwrap();
        let vz = [0.1, -0.3, 0.2, 0.05, -0.7, 0.4, 0.0, 0.33];
        let k = column_kinematics(&c, &x[2], &vz);
        let s = [-3.0e6, 0.4e6, -0.2e6];
        let mut f = [0.0; 8];
        column_force_into(&c, &k, &s, &mut f);
        let nodal: f64 = (0..8).map(|i| f[i] * vz[i]).sum();
        let stress_power =
            k.volume_m3 * (s[0] * k.rate[0] + 2.0 * s[1] * k.rate[1] + 2.0 * s[2] * k.rate[2]);
        assert!(
            ((nodal - stress_power) / stress_power).abs() < 1e-12,
            "nodal power {nodal} vs stress power {stress_power}"
        );
    }

    #[test]
    fn hourglass_mode_is_resisted() {
        let x = element();
        let c = ColumnConstants::new(&x).unwrap();
        let vz = HOURGLASS_BASE[0];
        let k = column_kinematics(&c, &x[2], &vz);
        let mut f = [0.0; 8];
        let p = column_hourglass_add(&c, &k, &x[2], &vz, 2.0, &mut f);
        let nodal: f64 = -(0..8).map(|i| f[i] * vz[i]).sum::<f64>();
        assert!(p > 0.0, "hourglass power {p} must be positive");
        assert!(
            ((nodal - p) / p).abs() < 1e-12,
            "force power {nodal} vs {p}"
        );
    }
}
