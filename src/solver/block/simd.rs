//! Two column elements at once: lane 0 is an element of the M1 set, lane 1 the element of
//! the M2 set on the same footprint and level. They share every geometric constant and
//! differ only in their nodes, materials and state, so one pass of 2-wide arithmetic (SSE2,
//! part of every x86_64) does both.
//!
//! Every lane performs exactly the IEEE operations of the scalar path ([`super::column_element`]
//! and [`CrushableFoam::update_stress_column`]) in the same order; branches become
//! selects. The results are therefore bit-for-bit those of the scalar path (tested).

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::kernel::{self, ColumnFootprint};
use super::{ColumnState, Partial};
use crate::material::CrushableFoam;

#[cfg(target_arch = "x86_64")]
mod lanes {
    use std::arch::x86_64::*;

    /// Calls an SSE2 intrinsic. SAFETY: SSE2 is part of every x86_64 target (the baseline
    /// feature set), so the intrinsics are always available.
    macro_rules! sse {
        ($e:expr) => {
            unsafe { $e }
        };
    }

    /// Two f64 lanes.
    #[derive(Clone, Copy, Debug)]
    pub struct F2(pub __m128d);
    /// A lane mask (all ones or all zeros per lane).
    #[derive(Clone, Copy, Debug)]
    pub struct M2(pub __m128d);

    impl F2 {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> Self {
            F2(sse!(_mm_set_pd(b, a)))
        }
        #[inline(always)]
        pub fn splat(a: f64) -> Self {
            F2(sse!(_mm_set1_pd(a)))
        }
        #[inline(always)]
        pub fn lanes(self) -> [f64; 2] {
            let mut out = [0.0; 2];
            // SAFETY: `out` has room for two f64; unaligned store.
            unsafe { _mm_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        pub fn store(self, out: &mut [f64]) {
            assert!(out.len() >= 2);
            // SAFETY: checked length; unaligned store.
            unsafe { _mm_storeu_pd(out.as_mut_ptr(), self.0) };
        }
        #[inline(always)]
        pub fn add_(self, o: Self) -> Self {
            F2(sse!(_mm_add_pd(self.0, o.0)))
        }
        #[inline(always)]
        pub fn sub_(self, o: Self) -> Self {
            F2(sse!(_mm_sub_pd(self.0, o.0)))
        }
        #[inline(always)]
        pub fn mul_(self, o: Self) -> Self {
            F2(sse!(_mm_mul_pd(self.0, o.0)))
        }
        #[inline(always)]
        pub fn div_(self, o: Self) -> Self {
            F2(sse!(_mm_div_pd(self.0, o.0)))
        }
        #[inline(always)]
        pub fn neg_(self) -> Self {
            F2(sse!(_mm_xor_pd(self.0, _mm_set1_pd(-0.0))))
        }
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            F2(sse!(_mm_sqrt_pd(self.0)))
        }
        /// `max` of non-NaN values (as `f64::max` for them).
        #[inline(always)]
        pub fn max(self, o: Self) -> Self {
            F2(sse!(_mm_max_pd(self.0, o.0)))
        }
        #[inline(always)]
        pub fn lt(self, o: Self) -> M2 {
            M2(sse!(_mm_cmplt_pd(self.0, o.0)))
        }
        #[inline(always)]
        pub fn gt(self, o: Self) -> M2 {
            M2(sse!(_mm_cmpgt_pd(self.0, o.0)))
        }
        #[inline(always)]
        pub fn ge(self, o: Self) -> M2 {
            M2(sse!(_mm_cmpge_pd(self.0, o.0)))
        }
        #[inline(always)]
        pub fn eq(self, o: Self) -> M2 {
            M2(sse!(_mm_cmpeq_pd(self.0, o.0)))
        }
        /// `m ? a : b` per lane.
        #[inline(always)]
        pub fn select(m: M2, a: Self, b: Self) -> Self {
            F2(sse!(_mm_or_pd(
                _mm_and_pd(m.0, a.0),
                _mm_andnot_pd(m.0, b.0)
            )))
        }
    }

    impl M2 {
        #[inline(always)]
        pub fn from_bools(a: bool, b: bool) -> Self {
            let f = |x: bool| if x { f64::from_bits(u64::MAX) } else { 0.0 };
            M2(sse!(_mm_set_pd(f(b), f(a))))
        }
        #[inline(always)]
        pub fn and(self, o: Self) -> Self {
            M2(sse!(_mm_and_pd(self.0, o.0)))
        }
        #[inline(always)]
        pub fn bits(self) -> u32 {
            sse!(_mm_movemask_pd(self.0)) as u32
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod lanes {
    /// Two f64 lanes (portable form).
    #[derive(Clone, Copy, Debug)]
    pub struct F2(pub [f64; 2]);
    #[derive(Clone, Copy, Debug)]
    pub struct M2(pub [bool; 2]);

    impl F2 {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> Self {
            F2([a, b])
        }
        #[inline(always)]
        pub fn splat(a: f64) -> Self {
            F2([a, a])
        }
        #[inline(always)]
        pub fn lanes(self) -> [f64; 2] {
            self.0
        }
        #[inline(always)]
        pub fn store(self, out: &mut [f64]) {
            out[..2].copy_from_slice(&self.0);
        }
        #[inline(always)]
        pub fn add_(self, o: Self) -> Self {
            F2([self.0[0] + o.0[0], self.0[1] + o.0[1]])
        }
        #[inline(always)]
        pub fn sub_(self, o: Self) -> Self {
            F2([self.0[0] - o.0[0], self.0[1] - o.0[1]])
        }
        #[inline(always)]
        pub fn mul_(self, o: Self) -> Self {
            F2([self.0[0] * o.0[0], self.0[1] * o.0[1]])
        }
        #[inline(always)]
        pub fn div_(self, o: Self) -> Self {
            F2([self.0[0] / o.0[0], self.0[1] / o.0[1]])
        }
        #[inline(always)]
        pub fn neg_(self) -> Self {
            F2([-self.0[0], -self.0[1]])
        }
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            F2([self.0[0].sqrt(), self.0[1].sqrt()])
        }
        #[inline(always)]
        pub fn max(self, o: Self) -> Self {
            let m = |a: f64, b: f64| if a > b { a } else { b };
            F2([m(self.0[0], o.0[0]), m(self.0[1], o.0[1])])
        }
        #[inline(always)]
        pub fn lt(self, o: Self) -> M2 {
            M2([self.0[0] < o.0[0], self.0[1] < o.0[1]])
        }
        #[inline(always)]
        pub fn gt(self, o: Self) -> M2 {
            M2([self.0[0] > o.0[0], self.0[1] > o.0[1]])
        }
        #[inline(always)]
        pub fn ge(self, o: Self) -> M2 {
            M2([self.0[0] >= o.0[0], self.0[1] >= o.0[1]])
        }
        #[inline(always)]
        pub fn eq(self, o: Self) -> M2 {
            M2([self.0[0] == o.0[0], self.0[1] == o.0[1]])
        }
        #[inline(always)]
        pub fn select(m: M2, a: Self, b: Self) -> Self {
            F2([
                if m.0[0] { a.0[0] } else { b.0[0] },
                if m.0[1] { a.0[1] } else { b.0[1] },
            ])
        }
    }

    impl M2 {
        #[inline(always)]
        pub fn from_bools(a: bool, b: bool) -> Self {
            M2([a, b])
        }
        #[inline(always)]
        pub fn and(self, o: Self) -> Self {
            M2([self.0[0] && o.0[0], self.0[1] && o.0[1]])
        }
        #[inline(always)]
        pub fn bits(self) -> u32 {
            self.0[0] as u32 | (self.0[1] as u32) << 1
        }
    }
}

pub(super) use lanes::{F2, M2};

impl Add for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, o: F2) -> F2 {
        self.add_(o)
    }
}
impl Sub for F2 {
    type Output = F2;
    #[inline(always)]
    fn sub(self, o: F2) -> F2 {
        self.sub_(o)
    }
}
impl Mul for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, o: F2) -> F2 {
        self.mul_(o)
    }
}
impl Div for F2 {
    type Output = F2;
    #[inline(always)]
    fn div(self, o: F2) -> F2 {
        self.div_(o)
    }
}
impl Neg for F2 {
    type Output = F2;
    #[inline(always)]
    fn neg(self) -> F2 {
        self.neg_()
    }
}

#[inline(always)]
fn s(x: f64) -> F2 {
    F2::splat(x)
}

/// [`kernel::fast_cbrt`] of both lanes.
#[inline(always)]
fn cbrt2(x: F2) -> F2 {
    let [a, b] = x.lanes();
    let ok = |v: f64| (f64::MIN_POSITIVE..f64::MAX).contains(&v);
    if !(ok(a) && ok(b)) {
        return F2::new(kernel::fast_cbrt(a), kernel::fast_cbrt(b));
    }
    let guess = |v: f64| f64::from_bits(kernel::CBRT_MAGIC.wrapping_sub(v.to_bits() / 3));
    let mut r = F2::new(guess(a), guess(b));
    for _ in 0..3 {
        r = r * (s(4.0) - x * (r * r * r)) * s(1.0 / 3.0);
    }
    let r2 = r * r;
    let y = x * r2;
    y - (y * y * y - x) * r2 * s(1.0 / 3.0)
}

#[inline(always)]
fn dot4(a: &[f64; 4], b: &[F2; 4]) -> F2 {
    (s(a[0]) * b[0] + s(a[1]) * b[1]) + (s(a[2]) * b[2] + s(a[3]) * b[3])
}

/// `pattern(P, b)` of the scalar kernel with `P` entries +-1 (`p*b` is `b` or `-b` exactly).
#[inline(always)]
fn pattern(p: &[f64; 4], b: &[F2; 4]) -> F2 {
    let t = |k: usize| if p[k] > 0.0 { b[k] } else { -b[k] };
    (t(0) + t(1)) + (t(2) + t(3))
}

/// Per-set constants of a paired pass.
#[derive(Debug, Clone, Copy)]
pub(super) struct PairParams {
    pub rho: F2,
    pub c: F2,
    pub k_h: F2,
    pub q1: F2,
    pub q2: F2,
    pub inv_rho_c: F2,
    pub q1_over_c: F2,
    /// `E dt`, Pa, and the tension cutoffs, Pa.
    pub e_dt: F2,
    pub tsc: F2,
}

/// The foam column update of both lanes ([`CrushableFoam::update_stress_column`]).
#[inline(always)]
fn foam_column(stress: [F2; 3], rate: [F2; 3], e_dt: F2, sy: F2, tsc: F2) -> [F2; 3] {
    let c = stress[0] + e_dt * rate[0];
    let a = stress[1] + e_dt * rate[1];
    let b = stress[2] + e_dt * rate[2];
    let neg_sy = -sy;
    let cap = |v: F2| F2::select(v.lt(neg_sy), neg_sy, F2::select(v.gt(tsc), tsc, v));
    let r2 = a * a + b * b;
    let uniaxial = r2.eq(s(0.0));
    let half = s(0.5) * c;
    let radius = (half * half + r2).sqrt();
    let pos = c.ge(s(0.0));
    let big = F2::select(pos, half + radius, half - radius);
    let small = -r2 / big;
    let lp = F2::select(pos, big, small);
    let lm = F2::select(pos, small, big);
    let mp = cap(lp);
    let mm = cap(lm);
    let inside = mp.eq(lp).and(mm.eq(lm));
    let inv = s(1.0) / (lp - lm);
    let k = (mp - mm) * inv;
    let capped = [(mp * lp - mm * lm) * inv, k * a, k * b];
    let trial = [c, a, b];
    let general = [
        F2::select(inside, trial[0], capped[0]),
        F2::select(inside, trial[1], capped[1]),
        F2::select(inside, trial[2], capped[2]),
    ];
    [
        F2::select(uniaxial, cap(c), general[0]),
        F2::select(uniaxial, a, general[1]),
        F2::select(uniaxial, b, general[2]),
    ]
}

/// Sums of the two lanes of a paired walk.
#[derive(Clone, Copy)]
struct LaneSums {
    internal: F2,
    hourglass: F2,
    damping: F2,
    max_inv_dt: F2,
}

/// The state and constants of one set along a stack.
pub(super) struct PairSet<'a> {
    pub foam: &'a CrushableFoam,
    pub cstate: &'a mut [ColumnState],
    pub alive: &'a [bool],
    pub inv_v0: &'a [f64],
    pub damper: &'a [f64],
    /// Node index offset of the set.
    pub offset: usize,
}

/// Walks one stack of both sets bottom-up, two elements per level; writes the corner
/// forces `f[(corner * levels + level) * 2 + set]` and returns the per-set sums and the
/// first inverted element of each set `(element, volume)`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn walk_pair(
    p: &PairParams,
    sets: [PairSet<'_>; 2],
    fp: &ColumnFootprint,
    base: &[u32; 4],
    j0: usize,
    levels: usize,
    z: &[f64],
    vz: &[f64],
    dt: f64,
    f: &mut [f64],
) -> ([Partial; 2], [Option<(usize, f64)>; 2]) {
    let cells = levels - 1;
    let [s0, s1] = sets;
    let node = |off: usize, c: usize, l: usize| off + base[c] as usize + l;
    let load = |arr: &[f64], c: usize, l: usize| {
        F2::new(arr[node(s0.offset, c, l)], arr[node(s1.offset, c, l)])
    };
    let mut zb = [F2::splat(0.0); 4];
    let mut vb = [F2::splat(0.0); 4];
    for c in 0..4 {
        zb[c] = load(z, c, 0);
        vb[c] = load(vz, c, 0);
    }
    let zero = F2::splat(0.0);
    let mut carry = [zero; 4];
    let mut sums = LaneSums {
        internal: zero,
        hourglass: zero,
        damping: zero,
        max_inv_dt: zero,
    };
    let mut errs: [Option<(usize, f64)>; 2] = [None, None];
    let (fa, fgx, fgy) = (&fp.a, &fp.gx, &fp.gy);
    let dt2 = s(dt);
    for k in 0..cells {
        let mut zt = [zero; 4];
        let mut vt = [zero; 4];
        for c in 0..4 {
            zt[c] = load(z, c, k + 1);
            vt[c] = load(vz, c, k + 1);
        }
        let j = j0 + k;
        let alive = M2::from_bools(s0.alive[j], s1.alive[j]);
        let mut fb = [zero; 4];
        let mut ft = [zero; 4];
        if alive.bits() != 0 {
            // Kinematics (kernel::kinematics).
            let mut dz = [zero; 4];
            let mut zm = [zero; 4];
            let mut dv = [zero; 4];
            let mut vm = [zero; 4];
            for c in 0..4 {
                dz[c] = zt[c] - zb[c];
                zm[c] = s(0.5) * (zt[c] + zb[c]);
                dv[c] = vt[c] - vb[c];
                vm[c] = s(0.5) * (vt[c] + vb[c]);
            }
            let vol = dot4(fa, &dz);
            let ok = alive.and(vol.gt(zero));
            let okb = ok.bits();
            if okb != alive.bits() {
                let v = vol.lanes();
                for (lane, e) in errs.iter_mut().enumerate() {
                    let lane_alive = alive.bits() >> lane & 1 == 1;
                    if lane_alive && okb >> lane & 1 == 0 && e.is_none() {
                        *e = Some((j, v[lane]));
                    }
                }
            }
            if okb != 0 {
                let inv_v = s(1.0) / vol;
                let dzz = dot4(fa, &dv) * inv_v;
                let sx = dot4(fgx, &zm);
                let sy = dot4(fgy, &zm);
                let dvdx = dot4(fgx, &vm) - dzz * sx;
                let dvdy = dot4(fgy, &vm) - dzz * sy;
                let d = [dzz, s(0.5) * dvdx, s(0.5) * dvdy];
                use kernel::{P0, P1, P2};
                let p0dz = pattern(&P0, &dz);
                let p1dz = pattern(&P1, &dz);
                let p2dz = pattern(&P2, &dz);
                let p2zm = pattern(&P2, &zm);
                let p0dv = pattern(&P0, &dv);
                let p1dv = pattern(&P1, &dv);
                let p2dv = pattern(&P2, &dv);
                let p2vm = pattern(&P2, &vm);
                // Material update.
                let st0 = &s0.cstate[k];
                let st1 = &s1.cstate[k];
                let old = [
                    F2::new(st0.stress[0], st1.stress[0]),
                    F2::new(st0.stress[1], st1.stress[1]),
                    F2::new(st0.stress[2], st1.stress[2]),
                ];
                let inv_v0 = F2::new(s0.inv_v0[j], s1.inv_v0[j]);
                let eps = (s(1.0) - vol * inv_v0).lanes();
                let sy_curve = F2::new(s0.foam.yield_stress(eps[0]), s1.foam.yield_stress(eps[1]));
                let snew = foam_column(old, d, p.e_dt, sy_curve, p.tsc);
                let work = s(0.5)
                    * ((old[0] + snew[0]) * d[0]
                        + s(2.0) * (old[1] + snew[1]) * d[1]
                        + s(2.0) * (old[2] + snew[2]) * d[2])
                    * vol
                    * dt2;
                // Store the state of the lanes that ran.
                let (sa, sb) = (
                    [snew[0].lanes(), snew[1].lanes(), snew[2].lanes()],
                    vol.lanes(),
                );
                let wl = work.lanes();
                let cst = [&mut *s0.cstate, &mut *s1.cstate];
                for (lane, st) in cst.into_iter().enumerate() {
                    if okb >> lane & 1 == 1 {
                        let st = &mut st[k];
                        st.stress = [sa[0][lane], sa[1][lane], sa[2][lane]];
                        st.volume_m3 = sb[lane];
                        st.work_j += wl[lane];
                    }
                }
                sums.internal = sums.internal + F2::select(ok, work, zero);
                // Viscous stresses.
                let a = F2::new(s0.damper[j], s1.damper[j]);
                let l = cbrt2(vol);
                let compress = d[0].lt(zero);
                let q = F2::select(
                    compress,
                    p.rho * l * (p.q1 * l * d[0] * d[0] - p.q2 * p.c * d[0]),
                    zero,
                );
                let total = [
                    snew[0] + a * d[0] - q,
                    snew[1] + a * d[1],
                    snew[2] + a * d[2],
                ];
                let damp = (a * (d[0] * d[0] + s(2.0) * d[1] * d[1] + s(2.0) * d[2] * d[2])
                    - q * d[0])
                    * vol
                    * dt2;
                sums.damping = sums.damping + F2::select(ok, damp, zero);
                let c_h = p.k_h * l * l;
                // Forces (kernel::forces).
                let (szz, sxz, syz) = (total[0], total[1], total[2]);
                let q0 = dzz * p0dz - p0dv;
                let q1 = dzz * p1dz - p1dv;
                let q3 = p2dv - dzz * p2dz;
                let q2 = s(2.0) * p2vm - s(fp.hx) * dvdx - s(fp.hy) * dvdy - s(2.0) * dzz * p2zm;
                let qx = q2 * s(fp.hx);
                let qy = q2 * s(fp.hy);
                let qz = -q0 * p0dz - q1 * p1dz + s(2.0) * q2 * p2zm + q3 * p2dz;
                let power = (q0 * q0 + q1 * q1) + (q2 * q2 + q3 * q3);
                let r = sx * qx + sy * qy - qz;
                let axial = szz - sxz * sx - syz * sy;
                let kk = axial + c_h * inv_v * r;
                let half_v = s(0.5) * vol;
                for c in 0..4 {
                    let anti = q0 * s(P0[c]) + q1 * s(P1[c]) - q3 * s(P2[c]);
                    let sym = q2 * s(P2[c]);
                    let common = s(0.5) * (s(fgx[c]) * qx + s(fgy[c]) * qy);
                    let shear = half_v * (sxz * s(fgx[c]) + syz * s(fgy[c]));
                    let dd = s(fa[c]) * kk - c_h * anti;
                    let ss = -shear - c_h * (sym - common);
                    fb[c] = F2::select(ok, ss + dd, zero);
                    ft[c] = F2::select(ok, ss - dd, zero);
                }
                sums.hourglass = sums.hourglass + F2::select(ok, c_h * power * dt2, zero);
                // Stable step (kernel::inverse_length, kernel::inverse_critical_step).
                let cap_sq = s(fp.area_sq) * (s(1.0) + sx * sx + sy * sy);
                let mut side = zero;
                for e in 0..4 {
                    let n = (e + 1) & 3;
                    side = side.max(s(0.5) * (dz[e] + dz[n]) * s(fp.edge_m[e]));
                }
                let largest = F2::select((side * side).ge(cap_sq), side, cap_sq.sqrt());
                let inv_l = largest * inv_v;
                let xi0 = a * p.inv_rho_c * inv_l + p.q2;
                let xi = F2::select(compress, xi0 + p.q1_over_c * (-d[0]) / inv_l, xi0);
                let w = p.c * inv_l * (xi + (s(1.0) + xi * xi).sqrt());
                sums.max_inv_dt = sums.max_inv_dt.max(F2::select(ok, w, zero));
            }
        }
        for c in 0..4 {
            (carry[c] + fb[c]).store(&mut f[(c * levels + k) * 2..]);
            carry[c] = ft[c];
        }
        zb = zt;
        vb = vt;
    }
    for c in 0..4 {
        carry[c].store(&mut f[(c * levels + cells) * 2..]);
    }
    let part = |lane: usize| Partial {
        internal_j: sums.internal.lanes()[lane],
        hourglass_j: sums.hourglass.lanes()[lane],
        damping_j: sums.damping.lanes()[lane],
        max_inv_dt: sums.max_inv_dt.lanes()[lane],
    };
    ([part(0), part(1)], errs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::SolidMaterial;

    /// Deterministic uniform numbers in [-1, 1).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    #[test]
    fn two_lane_foam_update_equals_scalar_update_bitwise() {
        let mut rng = Lcg(99);
        let foams = [
            CrushableFoam::paper_m1(0.1),
            CrushableFoam {
                tension_cutoff_pa: 1.0e6,
                ..CrushableFoam::paper_m2(0.1)
            },
        ];
        let dt = 1.0e-4;
        let mut kinds = [0usize; 3];
        for n in 0..20_000 {
            let mut state = [[0.0; 3]; 2];
            let mut rate = [[0.0; 3]; 2];
            let mut eps = [0.0; 2];
            for l in 0..2 {
                state[l] = [4.0e7 * rng.next(), 2.0e7 * rng.next(), 2.0e7 * rng.next()];
                // Pure uniaxial states, tiny shears and zero stress too.
                match n % 5 {
                    0 => state[l][1..].fill(0.0),
                    1 => state[l][2] = 0.0,
                    2 => state[l][1] = 1e-9 * state[l][0],
                    _ => {}
                }
                rate[l] = [rng.next(), 0.5 * rng.next(), 0.5 * rng.next()];
                if n % 5 == 0 {
                    rate[l][1..].fill(0.0);
                }
                eps[l] = 0.6 * (rng.next() + 1.0);
            }
            let lane = |v: [[f64; 3]; 2], i: usize| F2::new(v[0][i], v[1][i]);
            let sy = F2::new(foams[0].yield_stress(eps[0]), foams[1].yield_stress(eps[1]));
            let e_dt = F2::new(
                foams[0].youngs_modulus_pa * dt,
                foams[1].youngs_modulus_pa * dt,
            );
            let tsc = F2::new(foams[0].tension_cutoff_pa, foams[1].tension_cutoff_pa);
            let out = foam_column(
                [lane(state, 0), lane(state, 1), lane(state, 2)],
                [lane(rate, 0), lane(rate, 1), lane(rate, 2)],
                e_dt,
                sy,
                tsc,
            );
            for l in 0..2 {
                let mut s = state[l];
                foams[l].update_stress_column(&mut s, &rate[l], dt, eps[l]);
                let got = [out[0].lanes()[l], out[1].lanes()[l], out[2].lanes()[l]];
                assert!(
                    got.iter().zip(&s).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "lane {l}, case {n}: two-lane {got:?} vs scalar {s:?}"
                );
                let trial0 = state[l][0] + foams[l].youngs_modulus_pa * dt * rate[l][0];
                kinds[if s[1] == 0.0 && s[2] == 0.0 {
                    0
                } else if s[0] == trial0 {
                    1
                } else {
                    2
                }] += 1;
            }
        }
        assert!(
            kinds[0] > 1000 && kinds[1] > 50 && kinds[2] > 1000,
            "uniaxial / elastic / capped cases must all occur: {kinds:?}"
        );
    }

    #[test]
    fn two_lane_cube_root_equals_scalar() {
        for v in [1.0e-5, 3.3e-4, 0.7, 12.0, 1.0e-300, 0.0, -1.0] {
            let x = F2::new(v, 2.5 * v);
            let [a, b] = cbrt2(x).lanes();
            assert_eq!(a.to_bits(), kernel::fast_cbrt(v).to_bits(), "cbrt {v}");
            assert_eq!(
                b.to_bits(),
                kernel::fast_cbrt(2.5 * v).to_bits(),
                "cbrt {}",
                2.5 * v
            );
        }
    }
}
