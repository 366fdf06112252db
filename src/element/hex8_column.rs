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
//!
//! [`column_element`] is the one kernel of the column element (kinematics, stress update,
//! viscous stresses, nodal forces, hourglass, stable step), written over [`Lanes`]: the
//! element-by-element path runs it on plain numbers, the stack walks on SIMD lanes, with
//! the same IEEE operations per element in double precision. It is written per footprint
//! corner `c` with bottom node `c` and top node `c + 4`:
//! - every constant depends on the plan footprint only (x, y never change), so one
//!   [`ColumnFootprint`] serves a whole stack of elements and both facet sets;
//! - `dV/dz` is `-a_c` at the bottom and `+a_c` at the top;
//! - of the four Flanagan-Belytschko base vectors, three are antisymmetric through the
//!   height (top = -bottom) and have no in-plane moment, only the third (`P2 = (1,-1,1,-1)`
//!   on both faces) has one, so the hourglass operator needs two moments instead of eight;
//! - one division (`1/V`) and one square root (the cap area) per element for the
//!   kinematics and lengths; the cube root for the bulk-viscosity and hourglass lengths is
//!   [`Lanes::cbrt`] (no library call).

use super::{Hex8, HOURGLASS_BASE};
use crate::lanes::{Lanes, Pair, Real};
use crate::material::LawLanes;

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

/// Footprint patterns of the base vectors: `P0 = (1, 1, -1, -1)`, `P1 = (1, -1, -1, 1)`,
/// `P2 = (1, -1, 1, -1)` (the first two only appear through [`patterns`]).
const P2: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// Constants of a column footprint (plan-view quadrilateral), in the precision `T` of the
/// kernel that reads them (`f64`, or an `f32` copy made once for single precision).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnFootprint<T: Real = f64> {
    /// Integral of each corner's bilinear shape function over the footprint, m2
    /// (`dV/dz` of the top node, minus that of the bottom node).
    pub a: [T; 4],
    /// Mean footprint gradient coefficients, 1/m.
    pub gx: [T; 4],
    pub gy: [T; 4],
    /// Half of them (for the sums `z_top + z_bottom`; exact scaling), 1/m.
    pub gx_half: [T; 4],
    pub gy_half: [T; 4],
    /// In-plane moments of the symmetric base vector, `2 sum_c P2_c x_c` and `... y_c`, m.
    pub hx: T,
    pub hy: T,
    /// Hourglass shape of the symmetric mode at each corner,
    /// `P2_c - (gx_c hx + gy_c hy) / 2`.
    pub hc: [T; 4],
    /// Squared footprint area, m4.
    pub area_sq: T,
    /// Footprint edge lengths c -> c+1, m.
    pub edge_m: [T; 4],
    /// For the hourglass bound of the stable step: `max(4, sum_c hc_c^2)` (dimensionless),
    /// the largest squared row norm of the shape vectors' footprint part; `sum_c a_c^2`
    /// (m4), the squared norm of the direction `dV/dz` their height part follows; and the
    /// footprint part applied to that direction, `beta = (-P0 . a, -P1 . a, P2 . a)` (m2,
    /// the modes 0, 1 and 3; the symmetric mode 2 acts on the velocity sums and gives 0),
    /// with `|beta|^2` (m4).
    pub hg_shape_sq: T,
    pub a_sq_m4: T,
    pub hg_beta_m2: [T; 3],
    pub hg_beta_sq_m4: T,
}

impl ColumnFootprint {
    pub fn new(c: &ColumnConstants) -> Self {
        let mut a = [0.0; 4];
        a.copy_from_slice(&c.bz[4..]);
        let (hx, hy) = (c.hx[2], c.hy[2]);
        let hc: [f64; 4] = std::array::from_fn(|k| P2[k] - 0.5 * (c.gx[k] * hx + c.gy[k] * hy));
        let pattern = |p: [f64; 4]| (0..4).map(|k| p[k] * a[k]).sum::<f64>();
        let beta = [
            -pattern([1.0, 1.0, -1.0, -1.0]),
            -pattern([1.0, -1.0, -1.0, 1.0]),
            pattern(P2),
        ];
        ColumnFootprint {
            a,
            gx: c.gx,
            gy: c.gy,
            gx_half: c.gx.map(|g| 0.5 * g),
            gy_half: c.gy.map(|g| 0.5 * g),
            hx,
            hy,
            hc,
            area_sq: c.footprint_area_m2 * c.footprint_area_m2,
            edge_m: c.edge_m,
            hg_shape_sq: hc.iter().map(|h| h * h).sum::<f64>().max(4.0),
            a_sq_m4: a.iter().map(|x| x * x).sum::<f64>(),
            hg_beta_m2: beta,
            hg_beta_sq_m4: beta.iter().map(|b| b * b).sum::<f64>(),
        }
    }

    /// The same constants rounded to the precision `T` (each the rounded `f64` value).
    pub fn cast<T: Real>(&self) -> ColumnFootprint<T> {
        let v = |x: [f64; 4]| x.map(T::of);
        let v3 = |x: [f64; 3]| x.map(T::of);
        ColumnFootprint {
            a: v(self.a),
            gx: v(self.gx),
            gy: v(self.gy),
            gx_half: v(self.gx_half),
            gy_half: v(self.gy_half),
            hx: T::of(self.hx),
            hy: T::of(self.hy),
            hc: v(self.hc),
            area_sq: T::of(self.area_sq),
            edge_m: v(self.edge_m),
            hg_shape_sq: T::of(self.hg_shape_sq),
            a_sq_m4: T::of(self.a_sq_m4),
            hg_beta_m2: v3(self.hg_beta_m2),
            hg_beta_sq_m4: T::of(self.hg_beta_sq_m4),
        }
    }
}

/// Per-set constants of the column kernel, in the precision `T` of the kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnParams<T: Real = f64> {
    /// Density, kg/m3, and wave speed, m/s.
    pub rho: T,
    pub c: T,
    /// Hourglass coefficient over `V^(2/3)`: `0.25 QH rho c`, kg/(m2 s).
    pub k_h: T,
    /// Quadratic and linear bulk-viscosity coefficients.
    pub q1: T,
    pub q2: T,
    /// `1 / (rho c)` and `q1 / c`.
    pub inv_rho_c: T,
    pub q1_over_c: T,
    /// `8 / rho`, m3/kg: the inverse of an element's lumped nodal mass `rho V0 / 8` times
    /// `V0` (for the hourglass bound of the stable step).
    pub eight_over_rho: T,
}

impl ColumnParams {
    /// The constants of a material of density `rho` (kg/m3) and wave speed `c` (m/s) with
    /// the hourglass coefficient `qh` and the bulk-viscosity coefficients `q1`, `q2`.
    pub fn new(rho: f64, c: f64, qh: f64, q1: f64, q2: f64) -> Self {
        ColumnParams {
            rho,
            c,
            k_h: 0.25 * qh * rho * c,
            q1,
            q2,
            inv_rho_c: 1.0 / (rho * c),
            q1_over_c: q1 / c,
            eight_over_rho: 8.0 / rho,
        }
    }

    /// The same constants rounded to the precision `T`.
    pub fn cast<T: Real>(&self) -> ColumnParams<T> {
        ColumnParams {
            rho: T::of(self.rho),
            c: T::of(self.c),
            k_h: T::of(self.k_h),
            q1: T::of(self.q1),
            q2: T::of(self.q2),
            inv_rho_c: T::of(self.inv_rho_c),
            q1_over_c: T::of(self.q1_over_c),
            eight_over_rho: T::of(self.eight_over_rho),
        }
    }
}

/// What the kernel reads of an element (each a lane vector of elements).
#[derive(Debug, Clone, Copy)]
pub struct ColumnInput<V> {
    /// Per footprint corner: height `z_top - z_bottom` (m), sum `z_top + z_bottom` (m),
    /// velocity difference and velocity sum (m/s), each formed in `f64` from the nodes.
    pub dz: [V; 4],
    pub zs: [V; 4],
    pub dv: [V; 4],
    pub vs: [V; 4],
    /// Stress `[s_zz, s_xz, s_yz]` at the start of the step, Pa.
    pub stress: [V; 3],
    /// `1 / V0`, 1/m3, and the foam damper `a = DAMP rho c L0`, Pa s.
    pub inv_v0: V,
    pub damper: V,
}

/// What the kernel computes for an element over a step.
#[derive(Debug, Clone, Copy)]
pub struct ColumnOutput<V> {
    /// Volume, m3 (non-positive: inverted element; then the rest is meaningless).
    pub volume: V,
    /// Stress after the step, Pa.
    pub stress: [V; 3],
    /// Stress work, damping (foam damper and bulk viscosity) and hourglass work, J.
    pub work_j: V,
    pub damping_j: V,
    pub hourglass_j: V,
    /// Forces ON the bottom and top corner nodes, N.
    pub fb: [V; 4],
    pub ft: [V; 4],
    /// Inverse of the critical step at the current density, 1/s.
    pub inv_dt: V,
}

impl<V: Lanes> ColumnOutput<V> {
    /// What the walks use for lanes whose elements are all dead (spalled): zeros and a
    /// zero volume. A dead lane keeps its state and exerts no force whatever the kernel
    /// gives, so a chunk of dead elements only need not run the kernel at all.
    #[inline(always)]
    pub fn dead(cx: V::Ctx) -> Self {
        let zero = V::splat(cx, 0.0);
        ColumnOutput {
            volume: zero,
            stress: [zero; 3],
            work_j: zero,
            damping_j: zero,
            hourglass_j: zero,
            fb: [zero; 4],
            ft: [zero; 4],
            inv_dt: zero,
        }
    }
}

impl<V: Lanes> ColumnInput<Pair<V>> {
    /// The inputs of two chunks side by side: `a` in the lower vector, `b` in the upper.
    #[inline(always)]
    pub fn pair(a: &ColumnInput<V>, b: &ColumnInput<V>) -> Self {
        // (Macros, not closures: a closure may be compiled out of line, outside the SIMD
        // context.)
        macro_rules! p {
            ($f:ident, $($i:literal),+) => {
                [$(Pair(a.$f[$i], b.$f[$i])),+]
            };
        }
        ColumnInput {
            dz: p!(dz, 0, 1, 2, 3),
            zs: p!(zs, 0, 1, 2, 3),
            dv: p!(dv, 0, 1, 2, 3),
            vs: p!(vs, 0, 1, 2, 3),
            stress: p!(stress, 0, 1, 2),
            inv_v0: Pair(a.inv_v0, b.inv_v0),
            damper: Pair(a.damper, b.damper),
        }
    }
}

impl<V: Lanes> ColumnOutput<Pair<V>> {
    /// The outputs of the lower and of the upper vector.
    #[inline(always)]
    pub fn halves(self) -> (ColumnOutput<V>, ColumnOutput<V>) {
        macro_rules! half {
            ($h:tt) => {
                ColumnOutput {
                    volume: self.volume.$h,
                    stress: [self.stress[0].$h, self.stress[1].$h, self.stress[2].$h],
                    work_j: self.work_j.$h,
                    damping_j: self.damping_j.$h,
                    hourglass_j: self.hourglass_j.$h,
                    fb: [self.fb[0].$h, self.fb[1].$h, self.fb[2].$h, self.fb[3].$h],
                    ft: [self.ft[0].$h, self.ft[1].$h, self.ft[2].$h, self.ft[3].$h],
                    inv_dt: self.inv_dt.$h,
                }
            };
        }
        (half!(0), half!(1))
    }
}

#[inline(always)]
fn dot4<V: Lanes>(cx: V::Ctx, a: &[V::Scalar; 4], b: &[V; 4]) -> V {
    // `(a0 b0 + a1 b1) + (a2 b2 + a3 b3)`: fused in single precision.
    let s = [
        V::splat_s(cx, a[0]),
        V::splat_s(cx, a[1]),
        V::splat_s(cx, a[2]),
        V::splat_s(cx, a[3]),
    ];
    s[1].mul_add(b[1], s[0] * b[0]) + s[3].mul_add(b[3], s[2] * b[2])
}

/// `(P0 . x, P1 . x, P2 . x)` from the differences and sums of corner pairs.
#[inline(always)]
fn patterns<V: Lanes>(x: &[V; 4]) -> (V, V, V) {
    let (u, w) = (x[0] - x[1], x[2] - x[3]);
    ((x[0] + x[1]) - (x[2] + x[3]), u - w, u + w)
}

/// One column element over a step `dt_s` (s), for every lane. The lower half of the lanes
/// has the material constants `sets[0]` and the stress update `laws[0]`, the upper half
/// `sets[1]` and `laws[1]` (the same set twice for plain numbers or lanes of one set); the
/// footprint is that of every lane.
///
/// - Kinematics: volume `V = sum a_c dz_c`, `D_zz = sum a_c dv_c / V`, the mid-surface
///   slopes `s = G (z_mid)` and the shears `2 D_xz = G_x(v_mid) - D_zz s_x` (exact for
///   linear fields).
/// - Stress: `law` at `eps_v = 1 - V / V0`; stress work `(s_old + s_new)/2 : D V dt`.
/// - Viscous stresses: the damper `a D` and the bulk viscosity `q` on the pressure, with
///   the length `l = V^(1/3)` that also scales the hourglass coefficient
///   `c_h = 0.25 QH rho c l^2`.
/// - Forces: the exact transpose of the rate operator for the total stress, plus the
///   Flanagan-Belytschko viscous hourglass force.
/// - Stable step: `L = V / largest face area`, `1/dt = (c/L)(xi + sqrt(1 + xi^2))` at the
///   current density (`c = c0 sqrt(V/V0)`, `xi = xi0 sqrt(V/V0)`; see
///   [`crate::solver::critical_step_at_volume`]), or, where larger, the inverse step
///   `lambda / 2` that keeps the explicit viscous hourglass damper stable (`lambda` bounded
///   from above: see the comment at the bound and docs/model.md, "Kinematics and elements").
#[inline(always)]
pub fn column_element<V: Lanes>(
    cx: V::Ctx,
    fp: &ColumnFootprint<V::Scalar>,
    sets: [&ColumnParams<V::Scalar>; 2],
    laws: [&LawLanes<'_, V::Scalar>; 2],
    inp: &ColumnInput<V>,
    dt_s: f64,
) -> ColumnOutput<V> {
    // (Macros, not closures: in a large kernel a closure may be compiled out of line,
    // outside the SIMD context.)
    macro_rules! s {
        ($x:expr) => {
            V::splat(cx, $x)
        };
    }
    macro_rules! c {
        ($x:expr) => {
            V::splat_s(cx, $x)
        };
    }
    let same = std::ptr::eq(sets[0], sets[1]);
    macro_rules! m {
        ($f:ident) => {
            if same {
                V::splat_s(cx, sets[0].$f)
            } else {
                V::splat2_s(cx, sets[0].$f, sets[1].$f)
            }
        };
    }
    let zero = s!(0.0);
    let (dz, zs, dv, vs) = (&inp.dz, &inp.zs, &inp.dv, &inp.vs);
    // Kinematics.
    let vol = dot4(cx, &fp.a, dz);
    let inv_v = s!(1.0) / vol;
    let dzz = dot4(cx, &fp.a, dv) * inv_v;
    let sx = dot4(cx, &fp.gx_half, zs);
    let sy = dot4(cx, &fp.gy_half, zs);
    let dvdx = (-dzz).mul_add(sx, dot4(cx, &fp.gx_half, vs));
    let dvdy = (-dzz).mul_add(sy, dot4(cx, &fp.gy_half, vs));
    let d = [dzz, s!(0.5) * dvdx, s!(0.5) * dvdy];
    let (p0dz, p1dz, p2dz) = patterns(dz);
    let (p0dv, p1dv, p2dv) = patterns(dv);
    let p2zm = s!(0.5) * patterns(zs).2;
    let p2vm = s!(0.5) * patterns(vs).2;
    // Stress update and its work.
    let old = inp.stress;
    let snew = LawLanes::update(laws, old, d, (-vol).mul_add(inp.inv_v0, s!(1.0)), cx);
    let dtv = s!(dt_s);
    let two = s!(2.0);
    let work = s!(0.5)
        * (two * (old[2] + snew[2])).mul_add(
            d[2],
            (two * (old[1] + snew[1])).mul_add(d[1], (old[0] + snew[0]) * d[0]),
        )
        * vol
        * dtv;
    // Viscous stresses.
    let a = inp.damper;
    let l = vol.cbrt(cx);
    let compress = d[0].lt(zero);
    let q = V::select(
        compress,
        m!(rho) * l * (m!(q1) * l * d[0]).mul_add(d[0], -(m!(q2) * m!(c) * d[0])),
        zero,
    );
    let total = [
        a.mul_add(d[0], snew[0]) - q,
        a.mul_add(d[1], snew[1]),
        a.mul_add(d[2], snew[2]),
    ];
    let rate_sq = (two * d[2]).mul_add(d[2], (two * d[1]).mul_add(d[1], d[0] * d[0]));
    let damping = a.mul_add(rate_sq, -(q * d[0])) * vol * dtv;
    let c_h = m!(k_h) * l * l;
    // Forces: internal force of the total stress and the hourglass force.
    let (hx, hy) = (c!(fp.hx), c!(fp.hy));
    let (szz, sxz, syz) = (total[0], total[1], total[2]);
    // (`x.mul_add(y, z)` is `x y + z`, fused in single precision only; `x - y z` is
    // written `(-y).mul_add(z, x)`: the same bits in double precision.)
    let q0 = dzz.mul_add(p0dz, -p0dv);
    let q1 = dzz.mul_add(p1dz, -p1dv);
    let q3 = (-dzz).mul_add(p2dz, p2dv);
    let q2 = (-(two * dzz)).mul_add(p2zm, (-hy).mul_add(dvdy, (-hx).mul_add(dvdx, two * p2vm)));
    let qz = q3.mul_add(
        p2dz,
        (two * q2).mul_add(p2zm, (-q1).mul_add(p1dz, -q0 * p0dz)),
    );
    let power = q1.mul_add(q1, q0 * q0) + q3.mul_add(q3, q2 * q2);
    let r = q2.mul_add(sy.mul_add(hy, sx * hx), -qz);
    let axial = (-syz).mul_add(sy, (-sxz).mul_add(sx, szz));
    let kk = (c_h * inv_v).mul_add(r, axial);
    let (cq0, cq1, cq2, cq3) = (c_h * q0, c_h * q1, c_h * q2, c_h * q3);
    let (plus, minus) = (cq0 + cq1, cq0 - cq1);
    // c_h sum_a q_a G_a at the bottom corners, antisymmetric part.
    let anti = [plus - cq3, minus + cq3, -(plus + cq3), cq3 - minus];
    let half_v = s!(0.5) * vol;
    let (hsxz, hsyz) = (half_v * sxz, half_v * syz);
    let mut fb = [zero; 4];
    let mut ft = [zero; 4];
    for k in 0..4 {
        let x = cq2.mul_add(
            c!(fp.hc[k]),
            hsyz.mul_add(c!(fp.gy[k]), hsxz * c!(fp.gx[k])),
        );
        let dd = c!(fp.a[k]).mul_add(kk, -anti[k]);
        fb[k] = dd - x;
        ft[k] = -(dd + x);
    }
    let hourglass = c_h * power * dtv;
    // Stable step: 1 / L with L = V / largest face area, then the damped critical step.
    let cap_sq = c!(fp.area_sq) * sy.mul_add(sy, sx.mul_add(sx, s!(1.0)));
    let mut side = zero;
    for e in 0..4 {
        let n = (e + 1) & 3;
        side = side.max(s!(0.5) * (dz[e] + dz[n]) * c!(fp.edge_m[e]));
    }
    let largest = V::select((side * side).ge(cap_sq), side, cap_sq.sqrt());
    let inv_l = largest * inv_v;
    let xi0 = (a * m!(inv_rho_c)).mul_add(inv_l, m!(q2));
    let root_ratio = (vol * inp.inv_v0).sqrt();
    let xi = V::select(compress, xi0 + m!(q1_over_c) * (-d[0]) / inv_l, xi0) * root_ratio;
    let inv_dt = root_ratio * m!(c) * inv_l * (xi + xi.mul_add(xi, s!(1.0)).sqrt());
    // Hourglass bound: the explicit viscous damper `M dv/dt = -c_h sum_a g_a (g_a . v)` is
    // stable while `lambda dt <= 2`, `lambda` the largest eigenvalue of the damping over the
    // lumped masses `rho V0 / 8`: `lambda = 2 c_h ||R||^2 / m` with the rows `R` of the
    // modal rates over (vs, dv) (q_a = R_a . (vs, dv), |v|^2 = (|vs|^2 + |dv|^2) / 2).
    // `R = R_p + t a'^T`: the footprint part (`-P_a` on dv for the three antisymmetric
    // modes, `hc` on vs for the symmetric one: orthogonal rows, so `R_p R_p^T` is the
    // diagonal `D` of squared row norms) plus a rank-one part along `a' = (0, a)` with the
    // height twists `t = (P0 . dz, P1 . dz, w, -P2 . dz) / V`. Then
    // `R R^T = D + beta t^T + t beta^T + |a|^2 t t^T` (`beta = R_p a'`), whose largest
    // eigenvalue is at most `max D` plus the largest eigenvalue of the rank-two rest
    // (Weyl): `T / 2 + sqrt(T^2 / 4 + |beta|^2 |t|^2 - (beta . t)^2)` with
    // `T = 2 beta . t + |a|^2 |t|^2`. Exact for an undistorted element (t = 0) and for a
    // thin warped one (large t), and never above `(max sqrt(D) + |a| |t|)^2`.
    let w = hx * sx + hy * sy - two * p2zm;
    let tau_sq = ((p0dz * p0dz + p1dz * p1dz) + (p2dz * p2dz + w * w)) * (inv_v * inv_v);
    let beta = &fp.hg_beta_m2;
    let bt = (c!(beta[0]) * p0dz + c!(beta[1]) * p1dz - c!(beta[2]) * p2dz) * inv_v;
    let t = two * bt + c!(fp.a_sq_m4) * tau_sq;
    let cross = (s!(0.25) * t * t + (c!(fp.hg_beta_sq_m4) * tau_sq - bt * bt)).max(zero);
    let norm_sq = c!(fp.hg_shape_sq) + (s!(0.5) * t + cross.sqrt());
    let inv_dt_h = c_h * m!(eight_over_rho) * inp.inv_v0 * norm_sq;
    let inv_dt = inv_dt.max(inv_dt_h);
    ColumnOutput {
        volume: vol,
        stress: snew,
        work_j: work,
        damping_j: damping,
        hourglass_j: hourglass,
        fb,
        ft,
        inv_dt,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::{
        b_vectors_into, bulk_viscosity, characteristic_length, hourglass_force_into,
        hourglass_shape_into, internal_force_into, strain_rate, volume,
    };
    use crate::material::{ColumnLaw, LinearElastic};
    use crate::solver::{critical_step_at_volume, element_damping_ratio};

    /// A distorted column element: skewed quad footprint, sloped bottom and top.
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

    fn input(x: &Hex8, vz: &[f64; 8], inv_v0: f64, damper: f64) -> ColumnInput<f64> {
        let mut inp = ColumnInput {
            dz: [0.0; 4],
            zs: [0.0; 4],
            dv: [0.0; 4],
            vs: [0.0; 4],
            stress: [0.0; 3],
            inv_v0,
            damper,
        };
        for c in 0..4 {
            let (zb, zt, vb, vt) = (x[2][c], x[2][c + 4], vz[c], vz[c + 4]);
            inp.dz[c] = zt - zb;
            inp.zs[c] = zt + zb;
            inp.dv[c] = vt - vb;
            inp.vs[c] = vt + vb;
        }
        inp
    }

    fn close(a: f64, b: f64, scale: f64, what: &str) {
        assert!(
            (a - b).abs() <= 1e-12 * scale,
            "{what}: column kernel {a} vs general hexahedron {b} (scale {scale})"
        );
    }

    /// The kernel on plain numbers against the general one-point hexahedron with z-only
    /// velocities: volume, strain rate (read back from an elastic update from zero
    /// stress), nodal z forces of the total stress (damper and bulk viscosity included)
    /// plus the hourglass force, the hourglass power and the stable step. On a skewed
    /// footprint with level faces the column's mid-surface gradient is the mean-quadrature
    /// one, so they agree for any velocities (with sloped faces they agree on linear fields:
    /// the patch test below).
    #[test]
    fn column_kernel_equals_general_hexahedron() {
        let steel = LinearElastic::new(7850.0, 210.0e9, 0.3).unwrap();
        let law = ColumnLaw::Elastic(&steel);
        let (rho, c) = (900.0, 3162.0);
        let (qh, q1, q2) = (0.1, 1.5, 0.06);
        let p = ColumnParams::new(rho, c, qh, q1, q2);
        let dt = 1.0e-6;
        let mut cases = 0;
        for (n, skew) in [0.0, 0.004, -0.006].into_iter().enumerate() {
            for sign in [1.0, -1.0] {
                let mut x = element(skew);
                for c in 0..4 {
                    x[2][c] = 0.1;
                    x[2][c + 4] = 0.1 + 0.02 + 0.001 * n as f64;
                }
                let cc = ColumnConstants::new(&x).unwrap();
                let fp = ColumnFootprint::new(&cc);
                let mut vz = [
                    0.1,
                    -0.3,
                    0.2 * n as f64,
                    0.05,
                    -0.7,
                    0.4,
                    0.0,
                    0.33 - 0.1 * n as f64,
                ];
                for v in &mut vz[4..] {
                    *v += 0.8 * sign;
                }
                let v0 = 0.8 * volume(&x);
                let damper = 350.0;
                let out = column_element(
                    (),
                    &fp,
                    [&p, &p],
                    [&law.lanes(dt), &law.lanes(dt)],
                    &input(&x, &vz, 1.0 / v0, damper),
                    dt,
                );
                let mut b = [[0.0; 8]; 3];
                let vol = b_vectors_into(&x, &mut b);
                close(out.volume, vol, vol, "volume");
                let v = [[0.0; 8], [0.0; 8], vz];
                let d6 = strain_rate(&v, &b, vol);
                let d = [
                    out.stress[0] / (steel.p_wave_modulus() * dt),
                    out.stress[1] / (2.0 * steel.shear_modulus() * dt),
                    out.stress[2] / (2.0 * steel.shear_modulus() * dt),
                ];
                let rate_scale = d6.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for (k, (got, want)) in d.iter().zip([d6[2], d6[5], d6[4]]).enumerate() {
                    assert!(
                        (got - want).abs() <= 1e-9 * rate_scale,
                        "rate {k}: column {got} vs general {want} 1/s"
                    );
                }
                // Total stress on the nodes: the update, the damper and the bulk viscosity.
                let l = vol.cbrt();
                let qv = bulk_viscosity(rho, l, c, d6[2], q1, q2);
                let st = out.stress;
                let total = [
                    -qv,
                    -qv,
                    st[0] + damper * d6[2] - qv,
                    0.0,
                    st[2] + damper * d6[4],
                    st[1] + damper * d6[5],
                ];
                let mut f = [[0.0; 8]; 3];
                internal_force_into(&total, &b, &mut f);
                let mut g = [[0.0; 8]; 4];
                hourglass_shape_into(&x, &b, vol, &mut g);
                let c_h = 0.25 * qh * rho * c * l * l;
                let mut fh = [[0.0; 8]; 3];
                let power = hourglass_force_into(&v, &g, c_h, &mut fh);
                let expected: Vec<f64> = (0..8).map(|i| fh[2][i] - f[2][i]).collect();
                let scale = expected.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for c in 0..4 {
                    close(out.fb[c], expected[c], scale, "bottom force");
                    close(out.ft[c], expected[c + 4], scale, "top force");
                }
                close(out.hourglass_j, power * dt, power * dt, "hourglass work");
                let length = characteristic_length(&x, vol);
                let xi = element_damping_ratio(damper, rho, c, length, d6[2], q1, q2);
                let dt_ref = critical_step_at_volume(length, c, xi, vol / v0);
                close(1.0 / out.inv_dt, dt_ref, dt_ref, "critical step");
                assert_eq!(
                    sign > 0.0,
                    d6[2] > 0.0,
                    "one case expands, the other compresses"
                );
                cases += 1;
            }
        }
        assert_eq!(cases, 6);
    }

    #[test]
    fn column_constants_volume_matches_general_hexahedron() {
        let x = element(0.0);
        let c = ColumnConstants::new(&x).unwrap();
        let v = c.volume(&x[2]);
        let v_ref = volume(&x);
        assert!(
            ((v - v_ref) / v_ref).abs() < 1e-12,
            "column V {v} vs hex8 V {v_ref}"
        );
    }

    /// A linear velocity field: the strain rate is exact and the hourglass force and power
    /// vanish (the patch test).
    #[test]
    fn patch_test_linear_field_is_exact_and_hourglass_free() {
        let steel = LinearElastic::new(7850.0, 210.0e9, 0.3).unwrap();
        let law = ColumnLaw::Elastic(&steel);
        let x = element(0.003);
        let fp = ColumnFootprint::new(&ColumnConstants::new(&x).unwrap());
        let (a, b, d, e) = (0.37, -1.3, 2.1, 0.05);
        let mut vz = [0.0; 8];
        for i in 0..8 {
            vz[i] = a * x[0][i] + b * x[1][i] + d * x[2][i] + e;
        }
        let p = ColumnParams::new(7850.0, 5000.0, 0.1, 0.0, 0.0);
        let dt = 1.0e-6;
        let out = column_element(
            (),
            &fp,
            [&p, &p],
            [&law.lanes(dt), &law.lanes(dt)],
            &input(&x, &vz, 1.0, 0.0),
            dt,
        );
        let rate = [
            out.stress[0] / (steel.p_wave_modulus() * dt),
            out.stress[1] / (2.0 * steel.shear_modulus() * dt),
            out.stress[2] / (2.0 * steel.shear_modulus() * dt),
        ];
        for (got, want) in rate.iter().zip([d, 0.5 * a, 0.5 * b]) {
            assert!((got - want).abs() < 1e-9, "rate {got} vs {want} 1/s");
        }
        let power = out.hourglass_j / dt;
        assert!(
            power.abs() < 1e-18,
            "linear field: hourglass power {power} W (must vanish)"
        );
    }

    /// The nodal forces are the transpose of the rate operator: their power on the nodal
    /// velocities is minus the stress power plus the hourglass power.
    #[test]
    fn force_power_is_stress_power_plus_hourglass_power() {
        let steel = LinearElastic::new(7850.0, 210.0e9, 0.3).unwrap();
        let law = ColumnLaw::Elastic(&steel);
        let x = element(-0.002);
        let fp = ColumnFootprint::new(&ColumnConstants::new(&x).unwrap());
        let vz = [0.1, -0.3, 0.2, 0.05, -0.7, 0.4, 0.0, 0.33];
        let p = ColumnParams::new(7850.0, 5000.0, 0.1, 0.0, 0.0);
        let dt = 1.0e-6;
        let mut inp = input(&x, &vz, 1.0, 0.0);
        inp.stress = [-3.0e6, 0.4e6, -0.2e6];
        let k = law.lanes(dt);
        let out = column_element((), &fp, [&p, &p], [&k, &k], &inp, dt);
        let nodal: f64 = (0..4)
            .map(|c| out.fb[c] * vz[c] + out.ft[c] * vz[c + 4])
            .sum();
        // Stress work over the step is (old + new)/2 : D V dt; the forces use the new stress.
        let rate = [
            (out.stress[0] - inp.stress[0]) / (steel.p_wave_modulus() * dt),
            (out.stress[1] - inp.stress[1]) / (2.0 * steel.shear_modulus() * dt),
            (out.stress[2] - inp.stress[2]) / (2.0 * steel.shear_modulus() * dt),
        ];
        let s = out.stress;
        let stress_power =
            out.volume * (s[0] * rate[0] + 2.0 * s[1] * rate[1] + 2.0 * s[2] * rate[2]);
        let expected = -(stress_power + out.hourglass_j / dt);
        assert!(
            ((nodal - expected) / expected).abs() < 1e-9,
            "nodal power {nodal} W vs -(stress + hourglass power) {expected} W"
        );
    }

    /// Largest eigenvalue of the hourglass damping matrix `C` (`v^T C v = c_h sum q^2`, read
    /// from the kernel's hourglass work) over the uniform lumped mass `m`, 1/s: `C` by
    /// polarization, then power iteration (C is symmetric positive semi-definite).
    fn hourglass_rate(fp: &ColumnFootprint, x: &Hex8, p: &ColumnParams, inv_v0: f64) -> f64 {
        let steel = LinearElastic::new(900.0, 9.0e9, 0.3).unwrap();
        let law = ColumnLaw::Elastic(&steel);
        let dt = 1.0e-6;
        let k = law.lanes(dt);
        let form = |vz: &[f64; 8]| {
            column_element((), fp, [p, p], [&k, &k], &input(x, vz, inv_v0, 0.0), dt).hourglass_j
                / dt
        };
        let unit = |i: usize| std::array::from_fn::<f64, 8, _>(|k| f64::from(u8::from(k == i)));
        let mut c = [[0.0; 8]; 8];
        for i in 0..8 {
            for j in 0..8 {
                let mut both = unit(i);
                both[j] += 1.0;
                c[i][j] = 0.5 * (form(&both) - form(&unit(i)) - form(&unit(j)));
            }
        }
        let mut v = [1.0, 0.3, -0.7, 0.2, -0.4, 0.9, 0.1, -0.5];
        let mut lambda = 0.0;
        for _ in 0..2000 {
            let w: [f64; 8] = std::array::from_fn(|i| (0..8).map(|j| c[i][j] * v[j]).sum());
            let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            lambda = norm / v.iter().map(|x| x * x).sum::<f64>().sqrt();
            v = w.map(|x| x / norm);
        }
        let mass = p.rho / (8.0 * inv_v0);
        lambda / mass
    }

    /// The stable step bounds the viscous hourglass damper: its largest rate `lambda` over
    /// the element's lumped masses keeps `lambda dt <= 2` at the element's step (the explicit
    /// damper is unstable beyond). On an undistorted cube and a flat crushed column the bound
    /// does not bind (the step is the element's wave-speed step); on a column straddling a
    /// pyramid ridge crushed thin (its mid-surface twisted, `|gamma|` growing like the twist
    /// over the height) it binds, the wave-speed step alone being unstable, and the bound
    /// is within 0.5 % of the exact rate (the triangle-inequality bound it replaced gave
    /// `lambda dt` = 1.884 and 1.952 on the two thinnest columns here, this one 2.000). Warped columns that are not thin (a twisted
    /// or sloped bottom under a flat top) stay stable either way.
    #[test]
    fn stable_step_bounds_the_hourglass_damper() {
        let (rho, c, h0) = (900.0, 3162.0, 0.04);
        let p = ColumnParams::new(rho, c, 0.1, 1.5, 0.06);
        let damper = 0.1 * rho * c * h0;
        let steel = LinearElastic::new(900.0, 9.0e9, 0.3).unwrap();
        let law = ColumnLaw::Elastic(&steel);
        let column = |zb: [f64; 4], zt: [f64; 4]| {
            let (px, py) = ([0.0, 0.1, 0.1, 0.0], [0.0, 0.0, 0.1, 0.1]);
            let mut x = [[0.0; 8]; 3];
            for k in 0..4 {
                for (i, z) in [zb[k], zt[k]].into_iter().enumerate() {
                    x[0][k + 4 * i] = px[k];
                    x[1][k + 4 * i] = py[k];
                    x[2][k + 4 * i] = z;
                }
            }
            x
        };
        // An element straddling a ridge of an 18 deg pyramid (0.1 m cell, corner 0 on the
        // ridge line): both faces twisted by tan(18 deg) 0.1 m, crushed thin.
        let ridge = 18f64.to_radians().tan() * 0.1;
        let twisted = [0.0, -ridge, -ridge, -ridge];
        let crushed = |h: f64| twisted.map(|z| z + h);
        // (name, element, reference height (m), does the hourglass bound bind?)
        let cases = [
            ("cube", column([0.0; 4], [0.1; 4]), 0.1, Some(false)),
            (
                "crushed flat",
                column([0.0; 4], [0.004; 4]),
                h0,
                Some(false),
            ),
            ("ridge", column(twisted, crushed(h0)), h0, None),
            (
                "ridge crushed to 2 mm",
                column(twisted, crushed(0.002)),
                h0,
                None,
            ),
            (
                "ridge crushed to 0.5 mm",
                column(twisted, crushed(5e-4)),
                h0,
                Some(true),
            ),
            (
                "ridge crushed to 0.2 mm",
                column(twisted, crushed(2e-4)),
                h0,
                Some(true),
            ),
            ("twisted under flat", column(twisted, [0.001; 4]), h0, None),
            (
                "sloped under flat",
                column([0.0, 0.02, 0.02, 0.0], [0.021; 4]),
                h0,
                None,
            ),
        ];
        for (name, x, height0, binds) in cases {
            let fp = ColumnFootprint::new(&ColumnConstants::new(&x).unwrap());
            let inv_v0 = 1.0 / (0.01 * height0);
            let inp = input(&x, &[0.0; 8], inv_v0, damper);
            let k = law.lanes(1.0e-6);
            let out = column_element((), &fp, [&p, &p], [&k, &k], &inp, 1.0e-6);
            let dt = 1.0 / out.inv_dt;
            let lambda = hourglass_rate(&fp, &x, &p, inv_v0);
            assert!(
                lambda * dt <= 2.0 * (1.0 + 1e-12),
                "{name}: hourglass rate {lambda:.4e} 1/s times the stable step {dt:.4e} s is \
                 {:.3} (must be <= 2)",
                lambda * dt
            );
            let mut b = [[0.0; 8]; 3];
            let vol = b_vectors_into(&x, &mut b);
            let length = characteristic_length(&x, vol);
            let xi = element_damping_ratio(damper, rho, c, length, 0.0, 1.5, 0.06);
            let wave_dt = critical_step_at_volume(length, c, xi, vol * inv_v0);
            if binds == Some(true) {
                assert!(
                    lambda * dt >= 1.99 && lambda * wave_dt > 2.0,
                    "{name}: the hourglass bound binds: lambda dt = {:.4} (expected 1.99 to 2: \
                     the bound within 0.5 % of the exact rate on a thin warped column), lambda \
                     times the wave-speed step {wave_dt:.4e} s = {:.3} (expected > 2: unstable \
                     without the bound)",
                    lambda * dt,
                    lambda * wave_dt
                );
            } else if binds == Some(false) {
                assert!(
                    ((dt - wave_dt) / wave_dt).abs() < 1e-12,
                    "{name}: undistorted, the step {dt:.6e} s is the wave-speed step \
                     {wave_dt:.6e} s (the hourglass bound must not bind; lambda dt = {:.3})",
                    lambda * dt
                );
            }
        }
    }
}
