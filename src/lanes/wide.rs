//! SIMD lanes from `pulp`: [`F64s`] (double precision) and [`F32s`] (single precision) over
//! any `pulp::Simd` token (AVX-512, AVX2 + FMA at 256 or 128 bits).
//!
//! A value carries its token (a zero-sized proof that the CPU has the instructions), so it
//! can only be made where the token exists: inside code that `pulp` runs after detecting
//! the instruction set (see [`crate::lanes::SimdLevel`]).

use std::ops::{Add, Div, Mul, Neg, Sub};

use pulp::bytemuck;
use pulp::Simd;

use super::real::{Lanes, Real, CBRT_MAGIC_F32, CBRT_MAGIC_F64, MAX_LANES};

/// Double-precision lanes of the SIMD token `S` (the reference arithmetic, lane by lane).
#[derive(Clone, Copy, Debug)]
pub struct F64s<S: Simd>(S, S::f64s);

/// Single-precision lanes of the SIMD token `S`, twice as many per register.
#[derive(Clone, Copy, Debug)]
pub struct F32s<S: Simd>(S, S::f32s);

/// The mask of [`F64s`].
#[derive(Clone, Copy, Debug)]
pub struct M64s<S: Simd>(S, S::m64s);

/// The mask of [`F32s`].
#[derive(Clone, Copy, Debug)]
pub struct M32s<S: Simd>(S, S::m32s);

/// Reads a vector from the first lanes of a slice (unaligned).
#[inline(always)]
fn read<T: bytemuck::Pod, U: bytemuck::Pod>(src: &[U]) -> T {
    let n = std::mem::size_of::<T>() / std::mem::size_of::<U>();
    assert!(src.len() >= n, "a vector read past the end of a slice");
    // SAFETY: `src` holds at least `size_of::<T>()` bytes (checked above) and `T` is plain
    // data (every bit pattern valid); the read is unaligned.
    unsafe { (src.as_ptr() as *const T).read_unaligned() }
}

/// Writes a vector into the first lanes of a slice (unaligned).
#[inline(always)]
fn write<T: bytemuck::Pod, U: bytemuck::Pod>(v: &T, dst: &mut [U]) {
    let n = std::mem::size_of::<T>() / std::mem::size_of::<U>();
    assert!(dst.len() >= n, "a vector write past the end of a slice");
    // SAFETY: `dst` has room for `size_of::<T>()` bytes (checked above), both types are
    // plain data; the write is unaligned.
    unsafe { (dst.as_mut_ptr() as *mut T).write_unaligned(*v) }
}

/// The lanes of a vector as a slice (no copy beyond the vector's own spill).
#[inline(always)]
fn lanes_of<T: bytemuck::Pod, E: bytemuck::Pod>(v: &T) -> &[E] {
    bytemuck::cast_slice(std::slice::from_ref(v))
}

/// The lanes of a vector as a mutable slice.
#[inline(always)]
fn lanes_of_mut<T: bytemuck::Pod, E: bytemuck::Pod>(v: &mut T) -> &mut [E] {
    bytemuck::cast_slice_mut(std::slice::from_mut(v))
}

/// `0, 1, 2, ...` (lane indices).
const IOTA: [f64; MAX_LANES] = [
    0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0,
];
const IOTA32: [f32; MAX_LANES] = [
    0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0,
];

/// How [`from_halves`] forms a lane from two `f64` values `p` and `q`: `p`, `p - q`, `p + q`.
const FIRST: u8 = 0;
const DIFF: u8 = 1;
const SUM: u8 = 2;

/// A vector `T` of lanes `E`: lanes `0..N/2` from the first `N/2` values of `lo = [p, q]`,
/// the others from `hi` ([`FIRST`], [`DIFF`] or [`SUM`] of `p` and `q`, in `f64`, then
/// rounded to the lane type), lane by lane in registers (the two sets of a chunk side by
/// side).
#[inline(always)]
fn from_halves<T: bytemuck::Pod, E: Real + bytemuck::Pod, const PAIR: u8>(
    lo: [&[f64]; 2],
    hi: [&[f64]; 2],
) -> T {
    let mut v: T = bytemuck::Zeroable::zeroed();
    let x = lanes_of_mut::<_, E>(&mut v);
    let h = x.len() / 2;
    for (at, [p, q]) in [(0, lo), (h, hi)] {
        for ((x, p), q) in x[at..at + h].iter_mut().zip(&p[..h]).zip(&q[..h]) {
            *x = E::of(match PAIR {
                FIRST => *p,
                DIFF => p - q,
                _ => p + q,
            });
        }
    }
    v
}

macro_rules! ops {
    ($t:ident, $add:ident, $sub:ident, $mul:ident, $div:ident, $neg:ident, $splat:ident) => {
        impl<S: Simd> Add for $t<S> {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                $t(self.0, self.0.$add(self.1, o.1))
            }
        }
        impl<S: Simd> Sub for $t<S> {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                $t(self.0, self.0.$sub(self.1, o.1))
            }
        }
        impl<S: Simd> Mul for $t<S> {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                $t(self.0, self.0.$mul(self.1, o.1))
            }
        }
        impl<S: Simd> Div for $t<S> {
            type Output = Self;
            #[inline(always)]
            fn div(self, o: Self) -> Self {
                $t(self.0, self.0.$div(self.1, o.1))
            }
        }
        impl<S: Simd> Neg for $t<S> {
            type Output = Self;
            /// `-0 - x`: the IEEE negation for every non-NaN `x` (the compiler's own
            /// negation idiom, which it folds into fused multiply-adds; `pulp`'s `neg` is
            /// only `#[inline]` and, in large kernels, became an out-of-line call).
            #[inline(always)]
            fn neg(self) -> Self {
                $t(self.0, self.0.$neg(self.0.$splat(-0.0), self.1))
            }
        }
    };
}
ops!(F64s, add_f64s, sub_f64s, mul_f64s, div_f64s, sub_f64s, splat_f64s);
ops!(F32s, add_f32s, sub_f32s, mul_f32s, div_f32s, sub_f32s, splat_f32s);

/// The methods of [`Lanes`] that read the same for both precisions (`$e` the element
/// type, `$mask` the mask type).
macro_rules! common {
    ($e:ty, $iota:ident, $mask:ident, $lanes:ident, $splat:ident, $sqrt:ident, $max:ident, $rot:ident, $rmax:ident,
     $lt:ident, $gt:ident, $le:ident, $ge:ident, $eq:ident, $sel:ident, $and:ident,
     $not:ident, $first:ident, $vt:ident) => {
        type Ctx = S;
        type Scalar = $e;
        const N: usize = S::$lanes;

        #[inline(always)]
        fn splat(cx: S, x: f64) -> Self {
            Self(cx, cx.$splat(x as $e))
        }
        #[inline(always)]
        fn splat_s(cx: S, x: $e) -> Self {
            Self(cx, cx.$splat(x))
        }
        #[inline(always)]
        fn load_s(cx: S, src: &[$e]) -> Self {
            Self(cx, read(src))
        }
        #[inline(always)]
        fn splat2_s(cx: S, a: $e, b: $e) -> Self {
            // A blend of two broadcasts under a constant mask (not lanes written one by one
            // into memory and read back as a vector, which stalls the load).
            let lower = cx.$lt(read(&$iota), cx.$splat((Self::N / 2) as $e));
            Self(cx, cx.$sel(lower, cx.$splat(a), cx.$splat(b)))
        }
        #[inline(always)]
        fn splat2(cx: S, a: f64, b: f64) -> Self {
            Self::splat2_s(cx, a as $e, b as $e)
        }
        // The two-halves forms lane by lane in registers (the trait's defaults go through
        // arrays in memory, and a vector load of values just stored one by one stalls).
        #[inline(always)]
        fn load2_s(cx: S, a: &[$e], b: &[$e]) -> Self {
            let h = Self::N / 2;
            let mut v: S::$vt = bytemuck::Zeroable::zeroed();
            let x = lanes_of_mut::<_, $e>(&mut v);
            x[..h].copy_from_slice(&a[..h]);
            x[h..2 * h].copy_from_slice(&b[..h]);
            Self(cx, v)
        }
        #[inline(always)]
        fn load2(cx: S, a: &[f64], b: &[f64]) -> Self {
            Self(cx, from_halves::<_, $e, FIRST>([a, a], [b, b]))
        }
        #[inline(always)]
        fn load_diff2(cx: S, a1: &[f64], a0: &[f64], b1: &[f64], b0: &[f64]) -> Self {
            Self(cx, from_halves::<_, $e, DIFF>([a1, a0], [b1, b0]))
        }
        #[inline(always)]
        fn load_sum2(cx: S, a1: &[f64], a0: &[f64], b1: &[f64], b0: &[f64]) -> Self {
            Self(cx, from_halves::<_, $e, SUM>([a1, a0], [b1, b0]))
        }
        #[inline(always)]
        fn store2(self, a: &mut [f64], b: &mut [f64]) {
            let h = Self::N / 2;
            let x = lanes_of::<_, $e>(&self.1);
            for (d, x) in a[..h].iter_mut().zip(&x[..h]) {
                *d = *x as f64;
            }
            for (d, x) in b[..h].iter_mut().zip(&x[h..2 * h]) {
                *d = *x as f64;
            }
        }
        #[inline(always)]
        fn add_to_first2(self, a: &mut [f64], b: &mut [f64], m: usize) {
            let h = Self::N / 2;
            let x = lanes_of::<_, $e>(&self.1);
            if m == h {
                for (d, x) in a[..h].iter_mut().zip(&x[..h]) {
                    *d += *x as f64;
                }
                for (d, x) in b[..h].iter_mut().zip(&x[h..2 * h]) {
                    *d += *x as f64;
                }
            } else {
                for i in 0..m {
                    a[i] += x[i] as f64;
                    b[i] += x[h + i] as f64;
                }
            }
        }
        #[inline(always)]
        fn lane(self, i: usize) -> f64 {
            lanes_of::<_, $e>(&self.1)[i] as f64
        }
        #[inline(always)]
        fn lanes_below(cx: S, m: usize) -> Self::Mask {
            $mask(cx, cx.$lt(read(&$iota), cx.$splat(m as $e)))
        }
        #[inline(always)]
        fn shift_in(self, cx: S, first: f64) -> Self {
            let s = self.0;
            let rotated = s.$rot(self.1, 1);
            let lane0 = s.$lt(read(&$iota), s.$splat(0.5));
            Self(s, s.$sel(lane0, cx.$splat(first as $e), rotated))
        }
        #[inline(always)]
        fn last(self) -> f64 {
            lanes_of::<_, $e>(&self.1)[Self::N - 1] as f64
        }
        #[inline(always)]
        fn reduce_max(self) -> f64 {
            self.0.$rmax(self.1) as f64
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            Self(self.0, self.0.$sqrt(self.1))
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            Self(self.0, self.0.$max(self.1, o.1))
        }
        #[inline(always)]
        fn lt(self, o: Self) -> Self::Mask {
            $mask(self.0, self.0.$lt(self.1, o.1))
        }
        #[inline(always)]
        fn gt(self, o: Self) -> Self::Mask {
            $mask(self.0, self.0.$gt(self.1, o.1))
        }
        #[inline(always)]
        fn le(self, o: Self) -> Self::Mask {
            $mask(self.0, self.0.$le(self.1, o.1))
        }
        #[inline(always)]
        fn ge(self, o: Self) -> Self::Mask {
            $mask(self.0, self.0.$ge(self.1, o.1))
        }
        #[inline(always)]
        fn eq(self, o: Self) -> Self::Mask {
            $mask(self.0, self.0.$eq(self.1, o.1))
        }
        #[inline(always)]
        fn select(m: Self::Mask, a: Self, b: Self) -> Self {
            Self(a.0, a.0.$sel(m.1, a.1, b.1))
        }
        #[inline(always)]
        fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask {
            $mask(a.0, a.0.$and(a.1, b.1))
        }
        #[inline(always)]
        fn first_false(m: Self::Mask) -> usize {
            m.0.$first(m.0.$not(m.1))
        }
    };
}

impl<S: Simd> Lanes for F64s<S> {
    type Mask = M64s<S>;
    common!(
        f64,
        IOTA,
        M64s,
        F64_LANES,
        splat_f64s,
        sqrt_f64s,
        max_f64s,
        rotate_right_f64s,
        reduce_max_f64s,
        less_than_f64s,
        greater_than_f64s,
        less_than_or_equal_f64s,
        greater_than_or_equal_f64s,
        equal_f64s,
        select_f64s,
        and_m64s,
        not_m64s,
        first_true_m64s,
        f64s
    );

    #[inline(always)]
    fn load(cx: S, src: &[f64]) -> Self {
        F64s(cx, read(src))
    }
    #[inline(always)]
    fn load_diff(cx: S, a: &[f64], b: &[f64]) -> Self {
        F64s(cx, cx.sub_f64s(read(a), read(b)))
    }
    #[inline(always)]
    fn load_sum(cx: S, a: &[f64], b: &[f64]) -> Self {
        F64s(cx, cx.add_f64s(read(a), read(b)))
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64]) {
        write(&self.1, dst);
    }
    #[inline(always)]
    fn add_to(self, dst: &mut [f64]) {
        let s = self.0;
        write(&s.add_f64s(read(dst), self.1), dst);
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        // Two roundings: the reference arithmetic.
        self * b + c
    }
    #[inline(always)]
    fn cbrt_guess(self) -> Self {
        let mut v = self.1;
        for b in lanes_of_mut::<_, u64>(&mut v) {
            *b = CBRT_MAGIC_F64.wrapping_sub(*b / 3);
        }
        F64s(self.0, v)
    }
}

impl<S: Simd> Lanes for F32s<S> {
    type Mask = M32s<S>;
    common!(
        f32,
        IOTA32,
        M32s,
        F32_LANES,
        splat_f32s,
        sqrt_f32s,
        max_f32s,
        rotate_right_f32s,
        reduce_max_f32s,
        less_than_f32s,
        greater_than_f32s,
        less_than_or_equal_f32s,
        greater_than_or_equal_f32s,
        equal_f32s,
        select_f32s,
        and_m32s,
        not_m32s,
        first_true_m32s,
        f32s
    );

    #[inline(always)]
    fn load(cx: S, src: &[f64]) -> Self {
        let mut v: S::f32s = bytemuck::Zeroable::zeroed();
        for (x, s) in lanes_of_mut::<_, f32>(&mut v)
            .iter_mut()
            .zip(&src[..Self::N])
        {
            *x = *s as f32;
        }
        F32s(cx, v)
    }
    #[inline(always)]
    fn load_diff(cx: S, a: &[f64], b: &[f64]) -> Self {
        let mut v: S::f32s = bytemuck::Zeroable::zeroed();
        let (a, b) = (&a[..Self::N], &b[..Self::N]);
        for ((x, p), q) in lanes_of_mut::<_, f32>(&mut v).iter_mut().zip(a).zip(b) {
            *x = (p - q) as f32;
        }
        F32s(cx, v)
    }
    #[inline(always)]
    fn load_sum(cx: S, a: &[f64], b: &[f64]) -> Self {
        let mut v: S::f32s = bytemuck::Zeroable::zeroed();
        let (a, b) = (&a[..Self::N], &b[..Self::N]);
        for ((x, p), q) in lanes_of_mut::<_, f32>(&mut v).iter_mut().zip(a).zip(b) {
            *x = (p + q) as f32;
        }
        F32s(cx, v)
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64]) {
        for (d, x) in dst[..Self::N].iter_mut().zip(lanes_of::<_, f32>(&self.1)) {
            *d = *x as f64;
        }
    }
    #[inline(always)]
    fn add_to(self, dst: &mut [f64]) {
        for (d, x) in dst[..Self::N].iter_mut().zip(lanes_of::<_, f32>(&self.1)) {
            *d += *x as f64;
        }
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        F32s(self.0, self.0.mul_add_f32s(self.1, b.1, c.1))
    }
    #[inline(always)]
    fn cbrt_guess(self) -> Self {
        let mut v = self.1;
        for b in lanes_of_mut::<_, u32>(&mut v) {
            *b = CBRT_MAGIC_F32.wrapping_sub(*b / 3);
        }
        F32s(self.0, v)
    }
}
