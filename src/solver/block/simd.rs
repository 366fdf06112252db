//! Column elements several at a time. A pair of lanes holds the M1 and the M2 element on
//! the same footprint and level: they share every geometric constant and differ only in
//! their nodes, materials and state, so one 2-wide operation (SSE2, part of every x86_64)
//! does both. Two stacks are walked side by side (four lanes as two independent halves),
//! which gives the processor two independent dependency chains to overlap: the element
//! update is a long chain of divisions, square roots and caps.
//!
//! Every lane performs exactly the IEEE operations of the scalar path
//! ([`super::column_element`] and [`CrushableFoam::update_stress_column`]) in the same
//! order; branches become selects. The results are therefore bit-for-bit those of the
//! scalar path (tested), for any lane count and instruction encoding.

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::kernel::{self, ColumnFootprint};
use super::{ColumnState, Partial, SetParams};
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
        pub fn le(self, o: Self) -> M2 {
            M2(sse!(_mm_cmple_pd(self.0, o.0)))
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
        pub fn le(self, o: Self) -> M2 {
            M2([self.0[0] <= o.0[0], self.0[1] <= o.0[1]])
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

macro_rules! binop {
    ($t:ident, $tr:ident, $f:ident, $inner:ident) => {
        impl $tr for $t {
            type Output = $t;
            #[inline(always)]
            fn $f(self, o: $t) -> $t {
                self.$inner(o)
            }
        }
    };
}
binop!(F2, Add, add, add_);
binop!(F2, Sub, sub, sub_);
binop!(F2, Mul, mul, mul_);
binop!(F2, Div, div, div_);
impl Neg for F2 {
    type Output = F2;
    #[inline(always)]
    fn neg(self) -> F2 {
        self.neg_()
    }
}

/// Four lanes as two independent two-lane halves.
#[derive(Clone, Copy, Debug)]
pub(super) struct F4(F2, F2);
/// The mask of [`F4`].
#[derive(Clone, Copy, Debug)]
pub(super) struct M4(M2, M2);

macro_rules! binop4 {
    ($tr:ident, $f:ident) => {
        impl $tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                F4(self.0.$f(o.0), self.1.$f(o.1))
            }
        }
    };
}
binop4!(Add, add);
binop4!(Sub, sub);
binop4!(Mul, mul);
binop4!(Div, div);
impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        F4(-self.0, -self.1)
    }
}

/// Four lanes in one 256-bit AVX register (x86_64).
///
/// SAFETY of the whole type: its methods call AVX intrinsics. They are only ever executed
/// inside [`walk_lanes_avx`], a `#[target_feature(enable = "avx")]` function entered only
/// after [`avx_available`] said yes; every method is `#[inline(always)]`, so it is compiled
/// as part of that function. Nothing else creates an `F4x`.
#[cfg(target_arch = "x86_64")]
mod avx4 {
    use super::Lanes;
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    /// Calls an AVX intrinsic (see the SAFETY note on [`F4x`]).
    macro_rules! avx {
        ($e:expr) => {
            unsafe { $e }
        };
    }

    #[derive(Clone, Copy, Debug)]
    pub struct F4x(__m256d);
    #[derive(Clone, Copy, Debug)]
    pub struct M4x(__m256d);

    macro_rules! op {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for F4x {
                type Output = F4x;
                #[inline(always)]
                fn $f(self, o: F4x) -> F4x {
                    F4x(avx!($intr(self.0, o.0)))
                }
            }
        };
    }
    op!(Add, add, _mm256_add_pd);
    op!(Sub, sub, _mm256_sub_pd);
    op!(Mul, mul, _mm256_mul_pd);
    op!(Div, div, _mm256_div_pd);
    impl Neg for F4x {
        type Output = F4x;
        #[inline(always)]
        fn neg(self) -> F4x {
            F4x(avx!(_mm256_xor_pd(self.0, F4x::splat(-0.0).0)))
        }
    }

    impl Lanes for F4x {
        type Mask = M4x;
        const N: usize = 4;
        // Conversions by transmute (plain moves the compiler sees through, no call).
        #[inline(always)]
        fn splat(x: f64) -> Self {
            Self::from_array([x; 4])
        }
        #[inline(always)]
        fn from_array(v: [f64; 4]) -> Self {
            // SAFETY: `__m256d` is four f64 lanes, lane 0 first.
            F4x(unsafe { std::mem::transmute::<[f64; 4], __m256d>(v) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            // SAFETY: as in `from_array`.
            unsafe { std::mem::transmute::<__m256d, [f64; 4]>(self.0) }
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            F4x(avx!(_mm256_sqrt_pd(self.0)))
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            F4x(avx!(_mm256_max_pd(self.0, o.0)))
        }
        #[inline(always)]
        fn lt(self, o: Self) -> M4x {
            M4x(avx!(_mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0)))
        }
        #[inline(always)]
        fn gt(self, o: Self) -> M4x {
            M4x(avx!(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0)))
        }
        #[inline(always)]
        fn ge(self, o: Self) -> M4x {
            M4x(avx!(_mm256_cmp_pd::<_CMP_GE_OQ>(self.0, o.0)))
        }
        #[inline(always)]
        fn le(self, o: Self) -> M4x {
            M4x(avx!(_mm256_cmp_pd::<_CMP_LE_OQ>(self.0, o.0)))
        }
        #[inline(always)]
        fn eq(self, o: Self) -> M4x {
            M4x(avx!(_mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, o.0)))
        }
        #[inline(always)]
        fn select(m: M4x, a: Self, b: Self) -> Self {
            F4x(avx!(_mm256_blendv_pd(b.0, a.0, m.0)))
        }
        #[inline(always)]
        fn and(a: M4x, b: M4x) -> M4x {
            M4x(avx!(_mm256_and_pd(a.0, b.0)))
        }
        #[inline(always)]
        fn bits(m: M4x) -> u32 {
            avx!(_mm256_movemask_pd(m.0)) as u32
        }
        #[inline(always)]
        fn mask_from_bits(b: u32) -> M4x {
            let m = |k: u32| {
                if b >> k & 1 == 1 {
                    f64::from_bits(u64::MAX)
                } else {
                    0.0
                }
            };
            M4x(avx!(_mm256_set_pd(m(3), m(2), m(1), m(0))))
        }
    }
}
#[cfg(target_arch = "x86_64")]
pub(super) use avx4::F4x;

/// What the walk needs of a lane vector: IEEE arithmetic per lane, comparisons to masks
/// and selects.
pub(super) trait Lanes:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    type Mask: Copy;
    /// Lanes (2 or 4); lane `i` is set `i % 2` of stack `i / 2`.
    const N: usize;
    fn splat(x: f64) -> Self;
    /// Lanes from the first `N` values.
    fn from_array(v: [f64; 4]) -> Self;
    /// The `N` lanes (then zeros).
    fn to_array(self) -> [f64; 4];
    fn sqrt(self) -> Self;
    /// `max` of non-NaN values.
    fn max(self, o: Self) -> Self;
    fn lt(self, o: Self) -> Self::Mask;
    fn gt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    fn le(self, o: Self) -> Self::Mask;
    fn eq(self, o: Self) -> Self::Mask;
    /// `m ? a : b` per lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Bit `i` set for lane `i`.
    fn bits(m: Self::Mask) -> u32;
    fn mask_from_bits(b: u32) -> Self::Mask;
}

impl Lanes for F2 {
    type Mask = M2;
    const N: usize = 2;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F2::splat(x)
    }
    #[inline(always)]
    fn from_array(v: [f64; 4]) -> Self {
        F2::new(v[0], v[1])
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        let [a, b] = self.lanes();
        [a, b, 0.0, 0.0]
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F2::sqrt(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        F2::max(self, o)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M2 {
        F2::lt(self, o)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M2 {
        F2::gt(self, o)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M2 {
        F2::ge(self, o)
    }
    #[inline(always)]
    fn le(self, o: Self) -> M2 {
        F2::le(self, o)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M2 {
        F2::eq(self, o)
    }
    #[inline(always)]
    fn select(m: M2, a: Self, b: Self) -> Self {
        F2::select(m, a, b)
    }
    #[inline(always)]
    fn and(a: M2, b: M2) -> M2 {
        a.and(b)
    }
    #[inline(always)]
    fn bits(m: M2) -> u32 {
        m.bits()
    }
    #[inline(always)]
    fn mask_from_bits(b: u32) -> M2 {
        M2::from_bools(b & 1 != 0, b & 2 != 0)
    }
}

impl Lanes for F4 {
    type Mask = M4;
    const N: usize = 4;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F4(F2::splat(x), F2::splat(x))
    }
    #[inline(always)]
    fn from_array(v: [f64; 4]) -> Self {
        F4(F2::new(v[0], v[1]), F2::new(v[2], v[3]))
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        let ([a, b], [c, d]) = (self.0.lanes(), self.1.lanes());
        [a, b, c, d]
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F4(self.0.sqrt(), self.1.sqrt())
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        F4(self.0.max(o.0), self.1.max(o.1))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M4 {
        M4(self.0.lt(o.0), self.1.lt(o.1))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M4 {
        M4(self.0.gt(o.0), self.1.gt(o.1))
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M4 {
        M4(self.0.ge(o.0), self.1.ge(o.1))
    }
    #[inline(always)]
    fn le(self, o: Self) -> M4 {
        M4(self.0.le(o.0), self.1.le(o.1))
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M4 {
        M4(self.0.eq(o.0), self.1.eq(o.1))
    }
    #[inline(always)]
    fn select(m: M4, a: Self, b: Self) -> Self {
        F4(F2::select(m.0, a.0, b.0), F2::select(m.1, a.1, b.1))
    }
    #[inline(always)]
    fn and(a: M4, b: M4) -> M4 {
        M4(a.0.and(b.0), a.1.and(b.1))
    }
    #[inline(always)]
    fn bits(m: M4) -> u32 {
        m.0.bits() | m.1.bits() << 2
    }
    #[inline(always)]
    fn mask_from_bits(b: u32) -> M4 {
        M4(
            M2::from_bools(b & 1 != 0, b & 2 != 0),
            M2::from_bools(b & 4 != 0, b & 8 != 0),
        )
    }
}

/// Lanes from a function of the lane index.
#[inline(always)]
fn lanes<V: Lanes>(f: impl Fn(usize) -> f64) -> V {
    let mut v = [0.0; 4];
    for (i, x) in v.iter_mut().enumerate().take(V::N) {
        *x = f(i);
    }
    V::from_array(v)
}

/// [`kernel::fast_cbrt`] of every lane.
#[inline(always)]
fn cbrt<V: Lanes>(x: V) -> V {
    let xs = x.to_array();
    let ok = |v: f64| (f64::MIN_POSITIVE..f64::MAX).contains(&v);
    if !xs[..V::N].iter().all(|&v| ok(v)) {
        return lanes(|i| kernel::fast_cbrt(xs[i]));
    }
    let third = V::splat(1.0 / 3.0);
    let mut r: V = lanes(|i| f64::from_bits(kernel::CBRT_MAGIC.wrapping_sub(xs[i].to_bits() / 3)));
    for _ in 0..3 {
        r = r * (V::splat(4.0) - x * (r * r * r)) * third;
    }
    let r2 = r * r;
    let y = x * r2;
    y - (y * y * y - x) * r2 * third
}

#[inline(always)]
fn dot4<V: Lanes>(a: &[V; 4], b: &[V; 4]) -> V {
    (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3])
}

/// [`kernel::patterns`] of every lane.
#[inline(always)]
fn patterns<V: Lanes>(x: &[V; 4]) -> (V, V, V) {
    let (u, w) = (x[0] - x[1], x[2] - x[3]);
    ((x[0] + x[1]) - (x[2] + x[3]), u - w, u + w)
}

/// Per-lane material constants of a pass (lane `i` has those of set `i % 2`).
#[derive(Debug, Clone, Copy)]
pub(super) struct LaneParams<V> {
    rho: V,
    c: V,
    k_h: V,
    q1: V,
    q2: V,
    inv_rho_c: V,
    q1_over_c: V,
    /// `E dt`, Pa, and the tension cutoffs, Pa.
    e_dt: V,
    tsc: V,
    curve: LaneCurve<V>,
}

impl<V: Lanes> LaneParams<V> {
    /// The constants of two foam sets, if their yield curves have at most
    /// [`MAX_SEGMENTS`] segments.
    pub(super) fn new(sets: [&SetParams; 2], foams: [&CrushableFoam; 2], dt: f64) -> Option<Self> {
        let per = |f: &dyn Fn(usize) -> f64| lanes::<V>(|i| f(i % 2));
        Some(LaneParams {
            rho: per(&|k| sets[k].rho),
            c: per(&|k| sets[k].c),
            k_h: per(&|k| sets[k].k_h),
            q1: per(&|k| sets[k].q1),
            q2: per(&|k| sets[k].q2),
            inv_rho_c: per(&|k| sets[k].inv_rho_c),
            q1_over_c: per(&|k| sets[k].q1_over_c),
            e_dt: per(&|k| foams[k].youngs_modulus_pa * dt),
            tsc: per(&|k| foams[k].tension_cutoff_pa),
            curve: LaneCurve::new(foams)?,
        })
    }
}

#[cfg(target_arch = "x86_64")]
impl LaneParams<F4> {
    /// The same constants in [`F4x`] lanes (AVX walk only).
    #[target_feature(enable = "avx")]
    fn avx_lanes_inner(&self) -> LaneParams<F4x> {
        let c = |v: F4| F4x::from_array(v.to_array());
        let cv = &self.curve;
        LaneParams {
            rho: c(self.rho),
            c: c(self.c),
            k_h: c(self.k_h),
            q1: c(self.q1),
            q2: c(self.q2),
            inv_rho_c: c(self.inv_rho_c),
            q1_over_c: c(self.q1_over_c),
            e_dt: c(self.e_dt),
            tsc: c(self.tsc),
            curve: LaneCurve {
                segments: cv.segments,
                x0: cv.x0.map(c),
                y0: cv.y0.map(c),
                slope: cv.slope.map(c),
                x1: cv.x1.map(c),
                first: c(cv.first),
                last: c(cv.last),
            },
        }
    }
}

/// The four-lane constants of a pass, with their AVX form when the CPU has AVX.
pub(super) struct FourParams {
    sse: LaneParams<F4>,
    #[cfg(target_arch = "x86_64")]
    avx: Option<LaneParams<F4x>>,
}

impl FourParams {
    pub(super) fn new(sse: LaneParams<F4>) -> Self {
        FourParams {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: converted only when the CPU has AVX.
            avx: avx_available().then(|| unsafe { sse.avx_lanes_inner() }),
            sse,
        }
    }
}

/// Largest number of yield-curve segments evaluated lane-wise.
pub(super) const MAX_SEGMENTS: usize = 8;

/// The yield curves of the lanes, padded to the same number of segments.
#[derive(Debug, Clone, Copy)]
pub(super) struct LaneCurve<V> {
    segments: usize,
    /// Per segment: start strain, start stress, slope, end strain (-inf for padding).
    x0: [V; MAX_SEGMENTS],
    y0: [V; MAX_SEGMENTS],
    slope: [V; MAX_SEGMENTS],
    x1: [V; MAX_SEGMENTS],
    first: V,
    last: V,
}

impl<V: Lanes> LaneCurve<V> {
    /// Both foams' curves (lane `i` has set `i % 2`'s), if neither has more than
    /// [`MAX_SEGMENTS`] segments.
    pub(super) fn new(foams: [&CrushableFoam; 2]) -> Option<Self> {
        let pts = foams.map(|f| f.curve.points());
        let segments = pts[0].len().max(pts[1].len()) - 1;
        if segments > MAX_SEGMENTS {
            return None;
        }
        let zero = V::splat(0.0);
        let mut c = LaneCurve {
            segments,
            x0: [zero; MAX_SEGMENTS],
            y0: [zero; MAX_SEGMENTS],
            slope: [zero; MAX_SEGMENTS],
            x1: [V::splat(f64::NEG_INFINITY); MAX_SEGMENTS],
            first: lanes(|i| pts[i % 2][0][1]),
            last: lanes(|i| pts[i % 2][pts[i % 2].len() - 1][1]),
        };
        for k in 0..segments {
            let seg = |p: &[[f64; 2]]| {
                if k + 1 < p.len() {
                    let (w0, w1) = (p[k], p[k + 1]);
                    // As `YieldCurve::new` computes it.
                    let slope = (w1[1] - w0[1]) / (w1[0] - w0[0]);
                    [w0[0], w0[1], slope, w1[0]]
                } else {
                    [0.0, 0.0, 0.0, f64::NEG_INFINITY]
                }
            };
            let s = [seg(pts[0]), seg(pts[1])];
            c.x0[k] = lanes(|i| s[i % 2][0]);
            c.y0[k] = lanes(|i| s[i % 2][1]);
            c.slope[k] = lanes(|i| s[i % 2][2]);
            c.x1[k] = lanes(|i| s[i % 2][3]);
        }
        Some(c)
    }

    /// [`CrushableFoam::yield_stress`] of every lane: the first segment whose end is at or
    /// beyond the strain, the last stress beyond the curve, the first at strains <= 0 or NaN.
    #[inline(always)]
    fn yield_stress(&self, eps: V) -> V {
        let mut r = self.last;
        for k in (0..self.segments).rev() {
            let v = self.y0[k] + (eps - self.x0[k]) * self.slope[k];
            r = V::select(eps.le(self.x1[k]), v, r);
        }
        V::select(eps.gt(V::splat(0.0)), r, self.first)
    }
}

/// The foam column update of every lane ([`CrushableFoam::update_stress_column`]). The
/// positive root `lp` is never below `-sy` and the negative one `lm` never above the
/// tension cutoff, so each needs one cap only (same values).
#[inline(always)]
fn foam_column<V: Lanes>(stress: [V; 3], rate: [V; 3], e_dt: V, sy: V, tsc: V) -> [V; 3] {
    let zero = V::splat(0.0);
    let c = stress[0] + e_dt * rate[0];
    let a = stress[1] + e_dt * rate[1];
    let b = stress[2] + e_dt * rate[2];
    let neg_sy = -sy;
    let cap = |v: V| V::select(v.lt(neg_sy), neg_sy, V::select(v.gt(tsc), tsc, v));
    let r2 = a * a + b * b;
    let uniaxial = r2.eq(zero);
    let half = V::splat(0.5) * c;
    let radius = (half * half + r2).sqrt();
    let pos = c.ge(zero);
    let big = V::select(pos, half + radius, half - radius);
    let small = -r2 / big;
    let lp = V::select(pos, big, small);
    let lm = V::select(pos, small, big);
    let lp_over = lp.gt(tsc);
    let lm_under = lm.lt(neg_sy);
    let mp = V::select(lp_over, tsc, lp);
    let mm = V::select(lm_under, neg_sy, lm);
    let inv = V::splat(1.0) / (lp - lm);
    let k = (mp - mm) * inv;
    let capped = [(mp * lp - mm * lm) * inv, k * a, k * b];
    // Inside both caps: the trial stands. `mp == lp && mm == lm` of the scalar update.
    let inside = V::and(mp.eq(lp), mm.eq(lm));
    let trial = [c, a, b];
    let general = [
        V::select(inside, trial[0], capped[0]),
        V::select(inside, trial[1], capped[1]),
        V::select(inside, trial[2], capped[2]),
    ];
    [
        V::select(uniaxial, cap(c), general[0]),
        V::select(uniaxial, a, general[1]),
        V::select(uniaxial, b, general[2]),
    ]
}

/// One stack of a lane walk: its footprint, node columns, first element, the states of its
/// elements in both sets and its forces `f[(corner * levels + level) * 2 + set]`.
pub(super) struct LaneStack<'a> {
    pub fp: &'a ColumnFootprint,
    pub base: &'a [u32; 4],
    pub j0: usize,
    pub cstate: [&'a mut [ColumnState]; 2],
    pub f: &'a mut [f64],
}

/// The per-element arrays of one set.
#[derive(Clone, Copy)]
pub(super) struct SetArrays<'a> {
    pub alive: &'a [bool],
    pub inv_v0: &'a [f64],
    pub damper: &'a [f64],
}

/// What a lane walk returns: the sums and the first inverted element `(element, volume)`
/// of each lane.
pub(super) type LaneOut = ([Partial; 4], [Option<(usize, f64)>; 4]);

/// Walks `V::N / 2` stacks of both sets bottom-up, `V::N` elements per level.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn walk_lanes<V: Lanes>(
    p: &LaneParams<V>,
    stacks: &mut [LaneStack<'_>],
    sets: &[SetArrays<'_>; 2],
    levels: usize,
    set_nodes: usize,
    z: &[f64],
    vz: &[f64],
    dt: f64,
) -> LaneOut {
    assert_eq!(stacks.len(), V::N / 2, "one stack per lane pair");
    let cells = levels - 1;
    let zero = V::splat(0.0);
    let s = |x: f64| V::splat(x);
    // Per lane: first node of each corner column, first element.
    let mut node0 = [[0usize; 4]; 4];
    let mut j0 = [0usize; 4];
    for i in 0..V::N {
        let st = &stacks[i / 2];
        for c in 0..4 {
            node0[i][c] = (i % 2) * set_nodes + st.base[c] as usize;
        }
        j0[i] = st.j0;
    }
    // Footprint constants per lane.
    macro_rules! corner {
        ($field:ident) => {{
            let mut out = [zero; 4];
            for (c, o) in out.iter_mut().enumerate() {
                let mut v = [0.0; 4];
                for (i, x) in v.iter_mut().enumerate().take(V::N) {
                    *x = stacks[i / 2].fp.$field[c];
                }
                *o = V::from_array(v);
            }
            out
        }};
    }
    macro_rules! whole {
        ($field:ident) => {{
            let mut v = [0.0; 4];
            for (i, x) in v.iter_mut().enumerate().take(V::N) {
                *x = stacks[i / 2].fp.$field;
            }
            V::from_array(v)
        }};
    }
    let fa = corner!(a);
    let gxh = corner!(gx_half);
    let gyh = corner!(gy_half);
    let gx = corner!(gx);
    let gy = corner!(gy);
    let hc = corner!(hc);
    let edge = corner!(edge_m);
    let hx = whole!(hx);
    let hy = whole!(hy);
    let area_sq = whole!(area_sq);
    // Every index the loop uses is checked here, once, so that the loop reads and writes
    // without checks: nodes `node0[i][c] + 0..levels`, elements `j0[i] + 0..cells`, states
    // `0..cells` and forces `0..8 * levels` of each stack.
    for i in 0..V::N {
        let set = &sets[i % 2];
        for c in 0..4 {
            assert!(
                node0[i][c] + cells < z.len().min(vz.len()),
                "stack nodes out of range"
            );
        }
        assert!(
            j0[i] + cells <= set.alive.len().min(set.inv_v0.len()).min(set.damper.len()),
            "stack elements out of range"
        );
        assert!(stacks[i / 2].cstate[i % 2].len() >= cells, "stack states");
        assert!(stacks[i / 2].f.len() >= 8 * levels, "stack forces");
    }
    // SAFETY (all `get_unchecked` below): the indices are within the ranges checked above.
    let load = |arr: &[f64], c: usize, l: usize| {
        lanes::<V>(|i| unsafe { *arr.get_unchecked(node0[i][c] + l) })
    };
    let elem = |arr: &[f64], i: usize, k: usize| unsafe { *arr.get_unchecked(j0[i] + k) };
    let mut zb = [zero; 4];
    let mut vb = [zero; 4];
    for c in 0..4 {
        zb[c] = load(z, c, 0);
        vb[c] = load(vz, c, 0);
    }
    let mut carry = [zero; 4];
    let (mut internal, mut hourglass, mut damping, mut max_inv_dt) = (zero, zero, zero, zero);
    let mut errs: [Option<(usize, f64)>; 4] = [None; 4];
    let dtv = s(dt);
    let all_lanes = (1u32 << V::N) - 1;
    for k in 0..cells {
        let mut zt = [zero; 4];
        let mut vt = [zero; 4];
        for c in 0..4 {
            zt[c] = load(z, c, k + 1);
            vt[c] = load(vz, c, k + 1);
        }
        let mut alive_bits = 0u32;
        for i in 0..V::N {
            let alive = unsafe { *sets[i % 2].alive.get_unchecked(j0[i] + k) };
            alive_bits |= (alive as u32) << i;
        }
        let mut fb = [zero; 4];
        let mut ft = [zero; 4];
        if alive_bits != 0 {
            // Kinematics (kernel::kinematics).
            let mut dz = [zero; 4];
            let mut zs = [zero; 4];
            let mut dv = [zero; 4];
            let mut vs = [zero; 4];
            for c in 0..4 {
                dz[c] = zt[c] - zb[c];
                zs[c] = zt[c] + zb[c];
                dv[c] = vt[c] - vb[c];
                vs[c] = vt[c] + vb[c];
            }
            let vol = dot4(&fa, &dz);
            let okb = alive_bits & V::bits(vol.gt(zero));
            if okb != alive_bits {
                let v = vol.to_array();
                for (i, e) in errs.iter_mut().enumerate().take(V::N) {
                    if alive_bits >> i & 1 == 1 && okb >> i & 1 == 0 && e.is_none() {
                        *e = Some((j0[i] + k, v[i]));
                    }
                }
            }
            if okb != 0 {
                // Every output of a lane that did not run is masked to zero (skipped when
                // all ran).
                let ok = V::mask_from_bits(okb);
                let all = okb == all_lanes;
                let keep = |v: V| if all { v } else { V::select(ok, v, zero) };
                let inv_v = s(1.0) / vol;
                let dzz = dot4(&fa, &dv) * inv_v;
                let sx = dot4(&gxh, &zs);
                let sy = dot4(&gyh, &zs);
                let dvdx = dot4(&gxh, &vs) - dzz * sx;
                let dvdy = dot4(&gyh, &vs) - dzz * sy;
                let d = [dzz, s(0.5) * dvdx, s(0.5) * dvdy];
                let (p0dz, p1dz, p2dz) = patterns(&dz);
                let (p0dv, p1dv, p2dv) = patterns(&dv);
                let p2zm = s(0.5) * patterns(&zs).2;
                let p2vm = s(0.5) * patterns(&vs).2;
                // Material update.
                let state = |i: usize| unsafe { stacks[i / 2].cstate[i % 2].get_unchecked(k) };
                let old: [V; 3] = [
                    lanes(|i| state(i).stress[0]),
                    lanes(|i| state(i).stress[1]),
                    lanes(|i| state(i).stress[2]),
                ];
                let inv_v0: V = lanes(|i| elem(sets[i % 2].inv_v0, i, k));
                let sy_curve = p.curve.yield_stress(s(1.0) - vol * inv_v0);
                let snew = foam_column(old, d, p.e_dt, sy_curve, p.tsc);
                let work = s(0.5)
                    * ((old[0] + snew[0]) * d[0]
                        + s(2.0) * (old[1] + snew[1]) * d[1]
                        + s(2.0) * (old[2] + snew[2]) * d[2])
                    * vol
                    * dtv;
                // Store the state of the lanes that ran.
                let sa = [snew[0].to_array(), snew[1].to_array(), snew[2].to_array()];
                let (vl, wl) = (vol.to_array(), work.to_array());
                for i in 0..V::N {
                    if okb >> i & 1 == 1 {
                        let st = unsafe { stacks[i / 2].cstate[i % 2].get_unchecked_mut(k) };
                        st.stress = [sa[0][i], sa[1][i], sa[2][i]];
                        st.volume_m3 = vl[i];
                        st.work_j += wl[i];
                    }
                }
                internal = internal + keep(work);
                // Viscous stresses.
                let a: V = lanes(|i| elem(sets[i % 2].damper, i, k));
                let l = cbrt(vol);
                let compress = d[0].lt(zero);
                let q = V::select(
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
                    * dtv;
                damping = damping + keep(damp);
                let c_h = p.k_h * l * l;
                // Forces (kernel::forces).
                let (szz, sxz, syz) = (total[0], total[1], total[2]);
                let q0 = dzz * p0dz - p0dv;
                let q1 = dzz * p1dz - p1dv;
                let q3 = p2dv - dzz * p2dz;
                let q2 = s(2.0) * p2vm - hx * dvdx - hy * dvdy - s(2.0) * dzz * p2zm;
                let qz = -q0 * p0dz - q1 * p1dz + s(2.0) * q2 * p2zm + q3 * p2dz;
                let power = (q0 * q0 + q1 * q1) + (q2 * q2 + q3 * q3);
                let r = q2 * (sx * hx + sy * hy) - qz;
                let axial = szz - sxz * sx - syz * sy;
                let kk = axial + c_h * inv_v * r;
                let (cq0, cq1, cq2, cq3) = (c_h * q0, c_h * q1, c_h * q2, c_h * q3);
                let (plus, minus) = (cq0 + cq1, cq0 - cq1);
                let anti = [plus - cq3, minus + cq3, -(plus + cq3), cq3 - minus];
                let half_v = s(0.5) * vol;
                let (hsxz, hsyz) = (half_v * sxz, half_v * syz);
                for c in 0..4 {
                    let x = (hsxz * gx[c] + hsyz * gy[c]) + cq2 * hc[c];
                    let dd = fa[c] * kk - anti[c];
                    fb[c] = keep(dd - x);
                    ft[c] = keep(-(dd + x));
                }
                hourglass = hourglass + keep(c_h * power * dtv);
                // Stable step (kernel::inverse_length, kernel::inverse_critical_step).
                let cap_sq = area_sq * (s(1.0) + sx * sx + sy * sy);
                let mut side = zero;
                for e in 0..4 {
                    let n = (e + 1) & 3;
                    side = side.max(s(0.5) * (dz[e] + dz[n]) * edge[e]);
                }
                let largest = V::select((side * side).ge(cap_sq), side, cap_sq.sqrt());
                let inv_l = largest * inv_v;
                let xi0 = a * p.inv_rho_c * inv_l + p.q2;
                let root_ratio = (vol * inv_v0).sqrt();
                let xi = V::select(compress, xi0 + p.q1_over_c * (-d[0]) / inv_l, xi0) * root_ratio;
                let w = root_ratio * p.c * inv_l * (xi + (s(1.0) + xi * xi).sqrt());
                max_inv_dt = max_inv_dt.max(keep(w));
            }
        }
        for c in 0..4 {
            let v = (carry[c] + fb[c]).to_array();
            for (t, st) in stacks.iter_mut().enumerate() {
                let at = (c * levels + k) * 2;
                unsafe {
                    *st.f.get_unchecked_mut(at) = v[2 * t];
                    *st.f.get_unchecked_mut(at + 1) = v[2 * t + 1];
                }
            }
            carry[c] = ft[c];
        }
        zb = zt;
        vb = vt;
    }
    for c in 0..4 {
        let v = carry[c].to_array();
        for (t, st) in stacks.iter_mut().enumerate() {
            let at = (c * levels + cells) * 2;
            st.f[at] = v[2 * t];
            st.f[at + 1] = v[2 * t + 1];
        }
    }
    let (ia, ha, da, wa) = (
        internal.to_array(),
        hourglass.to_array(),
        damping.to_array(),
        max_inv_dt.to_array(),
    );
    let part = |i: usize| Partial {
        internal_j: ia[i],
        hourglass_j: ha[i],
        damping_j: da[i],
        max_inv_dt: wa[i],
    };
    ([part(0), part(1), part(2), part(3)], errs)
}

/// [`walk_lanes`] compiled with the AVX encoding (three-operand instructions, fewer
/// register copies): the same operations, so the same results.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[allow(clippy::too_many_arguments)]
fn walk_lanes_avx<V: Lanes>(
    p: &LaneParams<V>,
    stacks: &mut [LaneStack<'_>],
    sets: &[SetArrays<'_>; 2],
    levels: usize,
    set_nodes: usize,
    z: &[f64],
    vz: &[f64],
    dt: f64,
) -> LaneOut {
    walk_lanes(p, stacks, sets, levels, set_nodes, z, vz, dt)
}

/// Four lanes: [`F4x`] (256-bit vectors) in the AVX encoding when the CPU has AVX, else
/// [`F4`] (two SSE2 halves). Both perform the same operations per lane.
#[inline]
#[allow(clippy::too_many_arguments)]
pub(super) fn walk_four(
    p: &FourParams,
    stacks: &mut [LaneStack<'_>],
    sets: &[SetArrays<'_>; 2],
    levels: usize,
    set_nodes: usize,
    z: &[f64],
    vz: &[f64],
    dt: f64,
) -> LaneOut {
    #[cfg(target_arch = "x86_64")]
    if let Some(pa) = &p.avx {
        // SAFETY: `p.avx` exists only when `avx_available` said the CPU has AVX.
        return unsafe { walk_lanes_avx(pa, stacks, sets, levels, set_nodes, z, vz, dt) };
    }
    walk_lanes(&p.sse, stacks, sets, levels, set_nodes, z, vz, dt)
}

/// Whether this CPU runs the AVX-encoded walk.
pub(super) fn avx_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// [`walk_lanes`], AVX-encoded when `avx` (from [`avx_available`]).
#[inline]
#[allow(clippy::too_many_arguments)]
pub(super) fn walk_best<V: Lanes>(
    avx: bool,
    p: &LaneParams<V>,
    stacks: &mut [LaneStack<'_>],
    sets: &[SetArrays<'_>; 2],
    levels: usize,
    set_nodes: usize,
    z: &[f64],
    vz: &[f64],
    dt: f64,
) -> LaneOut {
    #[cfg(target_arch = "x86_64")]
    if avx {
        // SAFETY: `avx` comes from `avx_available`, so the CPU has AVX.
        return unsafe { walk_lanes_avx(p, stacks, sets, levels, set_nodes, z, vz, dt) };
    }
    let _ = avx;
    walk_lanes(p, stacks, sets, levels, set_nodes, z, vz, dt)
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
            let out = foam_column::<F2>(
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
    fn two_lane_yield_curves_equal_scalar_curves_bitwise() {
        use crate::material::YieldCurve;
        let short = CrushableFoam {
            curve: YieldCurve::new(&[[0.0, 1.0e6], [0.2, 3.0e6]]).unwrap(),
            ..CrushableFoam::paper_m2(0.1)
        };
        let pairs = [
            [CrushableFoam::paper_m1(0.1), CrushableFoam::paper_m2(0.1)],
            [short.clone(), CrushableFoam::paper_m1(0.1)],
            [CrushableFoam::paper_m2(0.1), short],
        ];
        let mut rng = Lcg(5);
        for foams in &pairs {
            let curve = LaneCurve::<F4>::new([&foams[0], &foams[1]]).expect("few segments");
            let mut strains: Vec<f64> = (0..4000).map(|_| 0.7 * rng.next() + 0.3).collect();
            strains.extend([0.0, -0.0, -1.0, 0.015, 0.2, 0.5, 1.0, 1.5, f64::NAN]);
            for quad in strains.chunks(4) {
                let e = |k: usize| *quad.get(k).unwrap_or(&0.3);
                let eps = [e(0), e(1), e(2), e(3)];
                let got = curve.yield_stress(F4::from_array(eps)).to_array();
                for (l, e) in eps.into_iter().enumerate() {
                    let want = foams[l % 2].yield_stress(e);
                    assert_eq!(
                        got[l].to_bits(),
                        want.to_bits(),
                        "lane {l} strain {e}: two-lane {} vs scalar {want}",
                        got[l]
                    );
                }
            }
        }
    }

    /// Two stacks of `cells` elements over distinct footprints, both sets, with random
    /// motion, stresses and a few dead elements: every lane walk (two lanes per stack, four
    /// lanes as SSE2 halves, four lanes in AVX registers) gives the same bits.
    #[test]
    fn lane_walks_agree_bitwise() {
        use crate::element::ColumnConstants;
        let levels = 7;
        let cells = levels - 1;
        let columns = 6; // 0-3 under stack 0, 2-5 under stack 1
        let set_nodes = columns * levels;
        let plan = [
            (0.0, 0.0),
            (0.04, 0.002),
            (0.043, 0.037),
            (-0.002, 0.041),
            (0.085, 0.004),
            (0.09, 0.043),
        ];
        let corners = [[0usize, 1, 2, 3], [1, 4, 5, 2]];
        let mut rng = Lcg(17);
        let mut z = vec![0.0; 2 * set_nodes];
        let mut vz = vec![0.0; 2 * set_nodes];
        for set in 0..2 {
            for col in 0..columns {
                for l in 0..levels {
                    let n = set * set_nodes + col * levels + l;
                    z[n] = 0.02 * l as f64 + 0.1 * plan[col].0 + 0.002 * rng.next();
                    vz[n] = 0.5 * rng.next() - 0.2 * l as f64;
                }
            }
        }
        let fps: Vec<ColumnFootprint> = corners
            .iter()
            .map(|cs| {
                let mut x = [[0.0; 8]; 3];
                for (c, &col) in cs.iter().enumerate() {
                    for t in [0, 4] {
                        x[0][c + t] = plan[col].0;
                        x[1][c + t] = plan[col].1;
                        x[2][c + t] = if t == 0 { 0.0 } else { 0.02 };
                    }
                }
                ColumnFootprint::new(&ColumnConstants::new(&x).unwrap())
            })
            .collect();
        let base: Vec<[u32; 4]> = corners
            .iter()
            .map(|cs| cs.map(|c| (c * levels) as u32))
            .collect();
        let n_el = 2 * cells;
        let mut alive = [vec![true; n_el], vec![true; n_el]];
        alive[0][3] = false;
        alive[1][cells + 1] = false;
        let inv_v0 = [vec![1.0 / 3.2e-5; n_el], vec![1.0 / 3.3e-5; n_el]];
        let damper = [vec![40.0; n_el], vec![55.0; n_el]];
        let mut state0 = [
            vec![ColumnState::default(); n_el],
            vec![ColumnState::default(); n_el],
        ];
        for st in state0.iter_mut().flatten() {
            st.stress = [
                3.0e7 * rng.next() - 1.0e7,
                4.0e6 * rng.next(),
                4.0e6 * rng.next(),
            ];
            st.work_j = rng.next();
        }
        let foams = [CrushableFoam::paper_m1(0.1), CrushableFoam::paper_m2(0.1)];
        let ep = super::super::ElementParams::default();
        let sp = [
            SetParams::new(&foams[0], &ep),
            SetParams::new(&foams[1], &ep),
        ];
        let dt = 3.0e-6;
        let sets = [
            SetArrays {
                alive: &alive[0],
                inv_v0: &inv_v0[0],
                damper: &damper[0],
            },
            SetArrays {
                alive: &alive[1],
                inv_v0: &inv_v0[1],
                damper: &damper[1],
            },
        ];
        type Run = (Vec<f64>, [Vec<ColumnState>; 2], Vec<Partial>);
        let run = |lanes4: Option<bool>| -> Run {
            let mut state = state0.clone();
            let mut f = vec![0.0; 2 * 8 * levels];
            let (f0, f1) = f.split_at_mut(8 * levels);
            let [sa, sb] = &mut state;
            let (a0, a1) = sa.split_at_mut(cells);
            let (b0, b1) = sb.split_at_mut(cells);
            let mut st = [
                LaneStack {
                    fp: &fps[0],
                    base: &base[0],
                    j0: 0,
                    cstate: [a0, b0],
                    f: f0,
                },
                LaneStack {
                    fp: &fps[1],
                    base: &base[1],
                    j0: cells,
                    cstate: [a1, b1],
                    f: f1,
                },
            ];
            let mut sums = Vec::new();
            match lanes4 {
                None => {
                    let p = LaneParams::<F2>::new([&sp[0], &sp[1]], [&foams[0], &foams[1]], dt)
                        .unwrap();
                    for one in st.chunks_mut(1) {
                        let out = walk_lanes(&p, one, &sets, levels, set_nodes, &z, &vz, dt);
                        sums.extend_from_slice(&out.0[..2]);
                    }
                }
                Some(avx) => {
                    let p = LaneParams::<F4>::new([&sp[0], &sp[1]], [&foams[0], &foams[1]], dt)
                        .unwrap();
                    let mut fp4 = FourParams::new(p);
                    if !avx {
                        #[cfg(target_arch = "x86_64")]
                        {
                            fp4.avx = None;
                        }
                    }
                    let out = walk_four(&fp4, &mut st, &sets, levels, set_nodes, &z, &vz, dt);
                    sums.extend_from_slice(&out.0);
                }
            }
            (f, state, sums)
        };
        let reference = run(None);
        let bits = |r: &Run| {
            let mut v: Vec<u64> = r.0.iter().map(|x| x.to_bits()).collect();
            for set in &r.1 {
                for st in set {
                    v.extend(st.stress.iter().map(|x| x.to_bits()));
                    v.push(st.volume_m3.to_bits());
                    v.push(st.work_j.to_bits());
                }
            }
            for p in &r.2 {
                v.extend(
                    [p.internal_j, p.hourglass_j, p.damping_j, p.max_inv_dt].map(f64::to_bits),
                );
            }
            v
        };
        assert!(
            reference
                .2
                .iter()
                .all(|p| p.max_inv_dt > 0.0 && p.hourglass_j > 0.0),
            "every lane must have worked: {:?}",
            reference.2
        );
        assert_eq!(
            bits(&run(Some(false))),
            bits(&reference),
            "four SSE2 lanes vs two lanes"
        );
        if avx_available() {
            assert_eq!(
                bits(&run(Some(true))),
                bits(&reference),
                "four AVX lanes vs two lanes"
            );
        }
    }

    #[test]
    fn two_lane_cube_root_equals_scalar() {
        for v in [1.0e-5, 3.3e-4, 0.7, 12.0, 1.0e-300, 0.0, -1.0] {
            let x = F2::new(v, 2.5 * v);
            let [a, b] = cbrt(x).lanes();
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
