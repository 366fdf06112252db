//! The column-element kernel in the compact form the element loops use.
//!
//! Same element as [`crate::element::column_kinematics`], [`crate::element::column_force_into`],
//! [`crate::element::column_hourglass_add`] and [`crate::element::column_characteristic_length`]
//! (the reference forms, tested against the general hexahedron), rewritten per footprint
//! corner `c` with bottom node `c` and top node `c + 4`:
//! - every constant depends on the plan footprint only (x, y never change), so one
//!   [`ColumnFootprint`] serves a whole column of elements and both facet sets;
//! - `dV/dz` is `-a_c` at the bottom and `+a_c` at the top;
//! - of the four Flanagan-Belytschko base vectors, three are antisymmetric through the
//!   height (top = -bottom) and have no in-plane moment, only the third (`P2 = (1,-1,1,-1)`
//!   on both faces) has one, so the hourglass operator needs two moments instead of eight;
//! - one division (`1/V`) and one square root (the cap area) per element; the cube root
//!   for the bulk-viscosity and hourglass lengths is [`fast_cbrt`].
//!
//! Results agree with the reference forms to round-off (tests below).

use crate::element::ColumnConstants;

/// Footprint patterns of the base vectors: `P0 = (1, 1, -1, -1)`, `P1 = (1, -1, -1, 1)`,
/// `P2 = (1, -1, 1, -1)` (the first two only appear through [`patterns`]).
const P2: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// First guess of `x^(-1/3)` from the bits of `x`: `CBRT_MAGIC - bits(x) / 3`.
pub(super) const CBRT_MAGIC: u64 = 0x553e_f0ff_289d_d796;

/// Constants of a column footprint (plan-view quadrilateral).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ColumnFootprint {
    /// Integral of each corner's bilinear shape function over the footprint, m2
    /// (`dV/dz` of the top node, minus that of the bottom node).
    pub a: [f64; 4],
    /// Mean footprint gradient coefficients, 1/m.
    pub gx: [f64; 4],
    pub gy: [f64; 4],
    /// Half of them (for the sums `z_top + z_bottom`; exact scaling), 1/m.
    pub gx_half: [f64; 4],
    pub gy_half: [f64; 4],
    /// In-plane moments of the symmetric base vector, `2 sum_c P2_c x_c` and `... y_c`, m.
    pub hx: f64,
    pub hy: f64,
    /// Hourglass shape of the symmetric mode at each corner,
    /// `P2_c - (gx_c hx + gy_c hy) / 2`.
    pub hc: [f64; 4],
    /// Squared footprint area, m4.
    pub area_sq: f64,
    /// Footprint edge lengths c -> c+1, m.
    pub edge_m: [f64; 4],
}

impl ColumnFootprint {
    pub fn new(c: &ColumnConstants) -> Self {
        let mut a = [0.0; 4];
        a.copy_from_slice(&c.bz[4..]);
        let (hx, hy) = (c.hx[2], c.hy[2]);
        ColumnFootprint {
            a,
            gx: c.gx,
            gy: c.gy,
            gx_half: c.gx.map(|g| 0.5 * g),
            gy_half: c.gy.map(|g| 0.5 * g),
            hx,
            hy,
            hc: std::array::from_fn(|k| P2[k] - 0.5 * (c.gx[k] * hx + c.gy[k] * hy)),
            area_sq: c.footprint_area_m2 * c.footprint_area_m2,
            edge_m: c.edge_m,
        }
    }
}

/// Kinematics of one column element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Kin {
    pub volume_m3: f64,
    pub inv_volume: f64,
    /// `[D_zz, D_xz, D_yz]`, 1/s.
    pub rate: [f64; 3],
    /// Mid-surface slope `[dz/dx, dz/dy]`.
    pub slope: [f64; 2],
    /// `[dvz/dx, dvz/dy]`, 1/s.
    pub grad: [f64; 2],
    /// Corner heights `z_top - z_bottom`, m.
    pub dz: [f64; 4],
    /// Patterns `P . x` of the heights, of the mid-surface z (`P2` only), of the velocity
    /// differences and of the mid-surface velocities (`P2` only).
    pub p0dz: f64,
    pub p1dz: f64,
    pub p2dz: f64,
    pub p2zm: f64,
    pub p0dv: f64,
    pub p1dv: f64,
    pub p2dv: f64,
    pub p2vm: f64,
}

#[inline(always)]
fn dot4(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3])
}

/// `(P0 . x, P1 . x, P2 . x)` from the differences and sums of corner pairs.
#[inline(always)]
pub(super) fn patterns(x: &[f64; 4]) -> (f64, f64, f64) {
    let (u, w) = (x[0] - x[1], x[2] - x[3]);
    ((x[0] + x[1]) - (x[2] + x[3]), u - w, u + w)
}

/// Kinematics from the corner z (m) and z-velocities (m/s) of the bottom and top faces.
/// The volume may come out non-positive (inverted element): the caller checks it before
/// using `inv_volume`.
#[inline(always)]
pub(crate) fn kinematics(
    fp: &ColumnFootprint,
    zb: &[f64; 4],
    zt: &[f64; 4],
    vb: &[f64; 4],
    vt: &[f64; 4],
) -> Kin {
    let mut dz = [0.0; 4];
    let mut zs = [0.0; 4];
    let mut dv = [0.0; 4];
    let mut vs = [0.0; 4];
    for c in 0..4 {
        dz[c] = zt[c] - zb[c];
        zs[c] = zt[c] + zb[c];
        dv[c] = vt[c] - vb[c];
        vs[c] = vt[c] + vb[c];
    }
    let vol = dot4(&fp.a, &dz);
    let inv_v = 1.0 / vol;
    let dzz = dot4(&fp.a, &dv) * inv_v;
    let sx = dot4(&fp.gx_half, &zs);
    let sy = dot4(&fp.gy_half, &zs);
    let dvdx = dot4(&fp.gx_half, &vs) - dzz * sx;
    let dvdy = dot4(&fp.gy_half, &vs) - dzz * sy;
    let (p0dz, p1dz, p2dz) = patterns(&dz);
    let (p0dv, p1dv, p2dv) = patterns(&dv);
    Kin {
        volume_m3: vol,
        inv_volume: inv_v,
        rate: [dzz, 0.5 * dvdx, 0.5 * dvdy],
        slope: [sx, sy],
        grad: [dvdx, dvdy],
        dz,
        p0dz,
        p1dz,
        p2dz,
        p2zm: 0.5 * patterns(&zs).2,
        p0dv,
        p1dv,
        p2dv,
        p2vm: 0.5 * patterns(&vs).2,
    }
}

/// Forces ON the bottom (`fb`) and top (`ft`) corner nodes, N: the internal force of the
/// total stress `[s_zz, s_xz, s_yz]` (Pa) plus the viscous hourglass force with coefficient
/// `c_h` (kg/s). Returns the hourglass power, W (>= 0).
#[inline(always)]
pub(crate) fn forces(
    fp: &ColumnFootprint,
    k: &Kin,
    stress: &[f64; 3],
    c_h: f64,
    fb: &mut [f64; 4],
    ft: &mut [f64; 4],
) -> f64 {
    let [szz, sxz, syz] = *stress;
    let [sx, sy] = k.slope;
    let dzz = k.rate[0];
    // Hourglass modal rates (the three antisymmetric modes and the symmetric one).
    let q0 = dzz * k.p0dz - k.p0dv;
    let q1 = dzz * k.p1dz - k.p1dv;
    let q3 = k.p2dv - dzz * k.p2dz;
    let q2 = 2.0 * k.p2vm - fp.hx * k.grad[0] - fp.hy * k.grad[1] - 2.0 * dzz * k.p2zm;
    let qz = -q0 * k.p0dz - q1 * k.p1dz + 2.0 * q2 * k.p2zm + q3 * k.p2dz;
    let power = (q0 * q0 + q1 * q1) + (q2 * q2 + q3 * q3);
    let r = q2 * (sx * fp.hx + sy * fp.hy) - qz;
    let axial = szz - sxz * sx - syz * sy;
    let kk = axial + c_h * k.inv_volume * r;
    let (cq0, cq1, cq2, cq3) = (c_h * q0, c_h * q1, c_h * q2, c_h * q3);
    let (plus, minus) = (cq0 + cq1, cq0 - cq1);
    // c_h sum_a q_a G_a at the bottom corners, antisymmetric part.
    let anti = [plus - cq3, minus + cq3, -(plus + cq3), cq3 - minus];
    let half_v = 0.5 * k.volume_m3;
    let (hsxz, hsyz) = (half_v * sxz, half_v * syz);
    for c in 0..4 {
        let x = (hsxz * fp.gx[c] + hsyz * fp.gy[c]) + cq2 * fp.hc[c];
        let d = fp.a[c] * kk - anti[c];
        fb[c] = d - x;
        ft[c] = -(d + x);
    }
    c_h * power
}

/// `1 / L` with the characteristic length `L = V / largest face area`, 1/m.
#[inline(always)]
pub(crate) fn inverse_length(fp: &ColumnFootprint, k: &Kin) -> f64 {
    let [sx, sy] = k.slope;
    let cap_sq = fp.area_sq * (1.0 + sx * sx + sy * sy);
    let mut side = 0.0f64;
    for e in 0..4 {
        let n = (e + 1) & 3;
        side = side.max(0.5 * (k.dz[e] + k.dz[n]) * fp.edge_m[e]);
    }
    let largest = if side * side >= cap_sq {
        side
    } else {
        cap_sq.sqrt()
    };
    largest * k.inv_volume
}

/// Cube root of a positive normal number, within 1 ulp of [`f64::cbrt`] (tested), without
/// the library call: a bit-level first guess of `x^(-1/3)` (3.5 % off), three
/// division-free Newton steps and one correction of the root itself. Other inputs (zero,
/// negative, subnormal, infinite, NaN) go to [`f64::cbrt`].
#[inline(always)]
pub(crate) fn fast_cbrt(x: f64) -> f64 {
    if !(f64::MIN_POSITIVE..f64::MAX).contains(&x) {
        return x.cbrt();
    }
    let mut r = f64::from_bits(CBRT_MAGIC.wrapping_sub(x.to_bits() / 3));
    for _ in 0..3 {
        r = r * (4.0 - x * (r * r * r)) * (1.0 / 3.0);
    }
    let r2 = r * r;
    let y = x * r2;
    y - (y * y * y - x) * r2 * (1.0 / 3.0)
}

/// Inverse of the critical step of an element, `1/dt = (c/L) / (sqrt(1 + xi^2) - xi)
/// = (c/L) (xi + sqrt(1 + xi^2))`, 1/s, at the current density: the wave speed is
/// `c = c0 s` and the damping ratio `xi = s xi0`, with `s = sqrt(V / V0)` (`root_volume_ratio`)
/// and `xi0` the ratio of [`crate::solver::element_damping_ratio`] at the reference density
/// (the damper `a`, Pa s, plus the bulk viscosity `q1`, `q2` at the volume rate
/// `trace_rate`, 1/s). See [`crate::solver::critical_step_at_volume`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn inverse_critical_step(
    inv_l: f64,
    c: f64,
    damper_over_rho_c: f64,
    trace_rate: f64,
    q1_over_c: f64,
    q2: f64,
    root_volume_ratio: f64,
) -> f64 {
    let mut xi = damper_over_rho_c * inv_l + q2;
    if trace_rate < 0.0 {
        xi += q1_over_c * (-trace_rate) / inv_l;
    }
    let xi = xi * root_volume_ratio;
    root_volume_ratio * c * inv_l * (xi + (1.0 + xi * xi).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::{
        column_characteristic_length, column_force_into, column_hourglass_add, column_kinematics,
        Hex8,
    };
    use crate::solver::{critical_step_at_volume, element_damping_ratio};

    /// A distorted column element: skewed footprint, sloped bottom and top.
    fn element(skew: f64) -> Hex8 {
        let px = [0.0, 0.031, 0.036 + skew, -0.004];
        let py = [0.0, 0.003 - skew, 0.029, 0.027];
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

    fn split(v: &[f64; 8]) -> ([f64; 4], [f64; 4]) {
        ([v[0], v[1], v[2], v[3]], [v[4], v[5], v[6], v[7]])
    }

    fn close(a: f64, b: f64, scale: f64, what: &str) {
        assert!(
            (a - b).abs() <= 1e-12 * scale,
            "{what}: compact {a} vs reference {b} (scale {scale})"
        );
    }

    #[test]
    fn compact_kernel_equals_reference_forms() {
        for (n, skew) in [0.0, 0.004, -0.006].into_iter().enumerate() {
            let x = element(skew);
            let cc = ColumnConstants::new(&x).unwrap();
            let fp = ColumnFootprint::new(&cc);
            let vz = [
                0.1,
                -0.3,
                0.2 * n as f64,
                0.05,
                -0.7,
                0.4,
                0.0,
                0.33 - 0.1 * n as f64,
            ];
            let (zb, zt) = split(&x[2]);
            let (vb, vt) = split(&vz);
            let k = kinematics(&fp, &zb, &zt, &vb, &vt);
            let r = column_kinematics(&cc, &x[2], &vz);
            close(k.volume_m3, r.volume_m3, r.volume_m3, "volume");
            for i in 0..3 {
                close(k.rate[i], r.rate[i], 1.0, "rate");
            }
            for i in 0..2 {
                close(k.slope[i], r.slope[i], 1.0, "slope");
                close(k.grad[i], r.grad[i], 1.0, "grad");
            }
            let s = [-3.0e6, 0.4e6, -0.2e6];
            let c_h = 7.3e3;
            let mut fb = [0.0; 4];
            let mut ft = [0.0; 4];
            let p = forces(&fp, &k, &s, c_h, &mut fb, &mut ft);
            let mut f = [0.0; 8];
            column_force_into(&cc, &r, &s, &mut f);
            for fi in f.iter_mut() {
                *fi = -*fi;
            }
            let p_ref = column_hourglass_add(&cc, &r, &x[2], &vz, c_h, &mut f);
            let scale = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for c in 0..4 {
                close(fb[c], f[c], scale, "bottom force");
                close(ft[c], f[c + 4], scale, "top force");
            }
            close(p, p_ref, p_ref.abs().max(1e-300), "hourglass power");
            let l_ref = column_characteristic_length(&cc, &r, &x[2]);
            let inv_l = inverse_length(&fp, &k);
            close(1.0 / inv_l, l_ref, l_ref, "characteristic length");
            // Stable step of the reference formula.
            let (a, rho, c, q1, q2) = (350.0, 900.0, 3162.0, 1.5, 0.06);
            for trace in [-40.0, 0.0, 25.0] {
                for ratio in [1.0, 0.3, 1.2] {
                    let xi = element_damping_ratio(a, rho, c, l_ref, trace, q1, q2);
                    let dt_ref = critical_step_at_volume(l_ref, c, xi, ratio);
                    let s = ratio.sqrt();
                    let w = inverse_critical_step(inv_l, c, a / (rho * c), trace, q1 / c, q2, s);
                    close(1.0 / w, dt_ref, dt_ref, "critical step");
                }
            }
        }
    }

    #[test]
    fn compact_hourglass_is_orthogonal_to_linear_fields() {
        let x = element(0.003);
        let cc = ColumnConstants::new(&x).unwrap();
        let fp = ColumnFootprint::new(&cc);
        let (a, b, d, e) = (0.37, -1.3, -2.1, 0.05);
        let mut vz = [0.0; 8];
        for i in 0..8 {
            vz[i] = a * x[0][i] + b * x[1][i] + d * x[2][i] + e;
        }
        let (zb, zt) = split(&x[2]);
        let (vb, vt) = split(&vz);
        let k = kinematics(&fp, &zb, &zt, &vb, &vt);
        let mut fb = [0.0; 4];
        let mut ft = [0.0; 4];
        let p = forces(&fp, &k, &[0.0; 3], 1.0, &mut fb, &mut ft);
        let fmax = fb.iter().chain(&ft).fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            p < 1e-24 && fmax < 1e-12,
            "linear field: hourglass power {p} W, force {fmax} N (both must vanish)"
        );
        assert!((k.rate[0] - d).abs() < 1e-12, "D_zz {} vs {d}", k.rate[0]);
    }

    #[test]
    fn fast_cbrt_is_within_one_ulp() {
        let mut worst = 0i64;
        let mut x = 1.0e-15;
        while x < 1.0e9 {
            for k in 0..200 {
                let v = x * (1.0 + 0.005 * k as f64);
                let a = fast_cbrt(v);
                let b = v.cbrt();
                worst = worst.max((a.to_bits() as i64 - b.to_bits() as i64).abs());
            }
            x *= 1.7;
        }
        assert!(worst <= 1, "fast_cbrt is {worst} ulp from f64::cbrt");
        for v in [0.0, -8.0, f64::INFINITY, 1e-310] {
            let (a, b) = (fast_cbrt(v), v.cbrt());
            assert!(a == b, "fast_cbrt({v}) = {a}, f64::cbrt gives {b}");
        }
        assert!(fast_cbrt(f64::NAN).is_nan(), "cbrt of NaN must be NaN");
    }
}
