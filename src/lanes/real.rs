//! The [`Lanes`] trait: what the column kernel needs of a number type, and its plain
//! one-lane forms `f64` (double precision, the reference) and `f32` (single precision).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Most lanes of any lane type (16 `f32` in a 512-bit register).
pub const MAX_LANES: usize = 16;

/// First guess of `x^(-1/3)` from the bits of an `f64` `x`: `CBRT_MAGIC_F64 - bits(x) / 3`
/// (3.5 % off).
pub const CBRT_MAGIC_F64: u64 = 0x553e_f0ff_289d_d796;
/// The same for `f32` (the `f64` constant's offset carried over to the `f32` exponent
/// bias; 3.4 % off).
pub const CBRT_MAGIC_F32: u32 = 0x54a2_32a4;

/// A plain number of one of the two precisions: the scalar type of a [`Lanes`] type, in
/// which the constants of the kernel are kept (converted from `f64` once, at setup or once
/// per pass, not at every use).
pub trait Real: Copy + Default + Send + Sync + std::fmt::Debug + PartialEq + 'static {
    /// Newton steps of [`cbrt_newton`] on `x^(-1/3)` from the 3.5 % first guess before the
    /// correction of the root: 3 in double precision (errors 2e-3, 1e-5, 2e-10, then
    /// about 1e-19), 2 in single (1e-5, then about 1e-9, below the `f32` rounding).
    const CBRT_STEPS: usize;
    /// `x` rounded to this precision.
    fn of(x: f64) -> Self;
    /// The one of two stored forms that has this precision.
    fn pick<'a>(double: &'a [[f64; 4]], single: &'a [[f32; 4]]) -> &'a [[Self; 4]];
    /// The same for plain arrays.
    fn pick_slice<'a>(double: &'a [f64], single: &'a [f32]) -> &'a [Self];
}

impl Real for f64 {
    const CBRT_STEPS: usize = 3;
    #[inline(always)]
    fn of(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn pick<'a>(double: &'a [[f64; 4]], _: &'a [[f32; 4]]) -> &'a [[f64; 4]] {
        double
    }
    #[inline(always)]
    fn pick_slice<'a>(double: &'a [f64], _: &'a [f32]) -> &'a [f64] {
        double
    }
}

impl Real for f32 {
    const CBRT_STEPS: usize = 2;
    #[inline(always)]
    fn of(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn pick<'a>(_: &'a [[f64; 4]], single: &'a [[f32; 4]]) -> &'a [[f32; 4]] {
        single
    }
    #[inline(always)]
    fn pick_slice<'a>(_: &'a [f64], single: &'a [f32]) -> &'a [f32] {
        single
    }
}

/// `N` numbers of one precision operated on together (SIMD lanes, or one plain number).
///
/// Every lane performs the IEEE operation of the plain type, so a kernel written once over
/// `Lanes` gives the same bits for each lane whatever the lane count: the double-precision
/// types ([`f64`], [`crate::lanes::F64s`]) are the reference path. The single-precision
/// types compute in `f32` and fuse [`Lanes::mul_add`]; memory is always `f64` (node state,
/// element state and energies stay in double precision).
///
/// Branches become masks and selects. Constructors take the lane type's context
/// [`Lanes::Ctx`] (the proof that the CPU has the instructions; `()` for plain numbers).
pub trait Lanes:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Per-lane truth values.
    type Mask: Copy;
    /// What constructing a value needs (the SIMD token, or `()`).
    type Ctx: Copy;
    /// The plain number of the lanes' precision.
    type Scalar: Real;
    /// Lanes.
    const N: usize;

    /// Every lane `x` (rounded to the lane precision).
    fn splat(cx: Self::Ctx, x: f64) -> Self;
    /// Every lane `x` (already of the lane precision: no conversion).
    fn splat_s(cx: Self::Ctx, x: Self::Scalar) -> Self;
    /// Lanes `0..N/2` `a`, the others `b` ([`Lanes::splat2`] without conversion).
    fn splat2_s(cx: Self::Ctx, a: Self::Scalar, b: Self::Scalar) -> Self;
    /// Lanes `0..N/2` `a`, the others `b` (one lane: `a`): two sets side by side, the lower
    /// half of the lanes set 0, the upper half set 1.
    fn splat2(cx: Self::Ctx, a: f64, b: f64) -> Self;
    /// The first `N` values of `src`.
    fn load(cx: Self::Ctx, src: &[f64]) -> Self;
    /// The first `N` values of `src`, already of the lane precision (no conversion).
    fn load_s(cx: Self::Ctx, src: &[Self::Scalar]) -> Self;
    /// Lanes `0..N/2` from `a`, the others from `b` ([`Lanes::load_s`] by halves).
    #[inline(always)]
    fn load2_s(cx: Self::Ctx, a: &[Self::Scalar], b: &[Self::Scalar]) -> Self {
        let h = Self::N / 2;
        let mut t = [<Self::Scalar as Default>::default(); MAX_LANES];
        t[..h].copy_from_slice(&a[..h]);
        t[h..2 * h].copy_from_slice(&b[..h]);
        Self::load_s(cx, &t)
    }
    /// `a[i] - b[i]` for the first `N` values, computed in `f64` then rounded.
    fn load_diff(cx: Self::Ctx, a: &[f64], b: &[f64]) -> Self;
    /// `a[i] + b[i]` for the first `N` values, computed in `f64` then rounded.
    fn load_sum(cx: Self::Ctx, a: &[f64], b: &[f64]) -> Self;
    /// Writes the lanes into the first `N` places of `dst`.
    fn store(self, dst: &mut [f64]);
    /// Adds the lanes to the first `N` values of `dst` (in `f64`).
    fn add_to(self, dst: &mut [f64]);
    /// Adds lanes `0..m` (`m <= N`) to the first `m` values of `dst` (in `f64`, the same
    /// sums as [`Lanes::add_to`]); `dst` past `m` is not touched.
    #[inline(always)]
    fn add_to_first(self, dst: &mut [f64], m: usize) {
        if m == Self::N {
            self.add_to(dst);
        } else {
            let mut t = [0.0; MAX_LANES];
            self.store(&mut t);
            for (d, x) in dst[..m].iter_mut().zip(&t) {
                *d += *x;
            }
        }
    }
    /// The lanes moved up by one: lane 0 is `first`, lane `i` is lane `i - 1` of `self`.
    fn shift_in(self, cx: Self::Ctx, first: f64) -> Self;

    // Two halves: lanes `0..N/2` one stack run, lanes `N/2..N` another (two sets of a
    // stack in one chunk). The default forms go through arrays.

    /// Lanes `0..N/2` from the first `N/2` values of `a`, lanes `N/2..N` from `b`.
    #[inline(always)]
    fn load2(cx: Self::Ctx, a: &[f64], b: &[f64]) -> Self {
        let h = Self::N / 2;
        let mut t = [0.0; MAX_LANES];
        t[..h].copy_from_slice(&a[..h]);
        t[h..2 * h].copy_from_slice(&b[..h]);
        Self::load(cx, &t)
    }
    /// [`Lanes::load_diff`] by halves: `a1[i] - a0[i]` in the lower half, `b1 - b0` above.
    #[inline(always)]
    fn load_diff2(cx: Self::Ctx, a1: &[f64], a0: &[f64], b1: &[f64], b0: &[f64]) -> Self {
        let h = Self::N / 2;
        let mut t = [0.0; MAX_LANES];
        for i in 0..h {
            t[i] = a1[i] - a0[i];
            t[h + i] = b1[i] - b0[i];
        }
        Self::load(cx, &t)
    }
    /// [`Lanes::load_sum`] by halves.
    #[inline(always)]
    fn load_sum2(cx: Self::Ctx, a1: &[f64], a0: &[f64], b1: &[f64], b0: &[f64]) -> Self {
        let h = Self::N / 2;
        let mut t = [0.0; MAX_LANES];
        for i in 0..h {
            t[i] = a1[i] + a0[i];
            t[h + i] = b1[i] + b0[i];
        }
        Self::load(cx, &t)
    }
    /// Writes lanes `0..N/2` into the first `N/2` places of `a`, the others into `b`.
    #[inline(always)]
    fn store2(self, a: &mut [f64], b: &mut [f64]) {
        let h = Self::N / 2;
        let mut t = [0.0; MAX_LANES];
        self.store(&mut t);
        a[..h].copy_from_slice(&t[..h]);
        b[..h].copy_from_slice(&t[h..2 * h]);
    }
    /// Adds lanes `0..m` to `a[..m]` and lanes `N/2..N/2 + m` to `b[..m]` (`m <= N/2`; in
    /// `f64`, the sums of [`Lanes::add_to_first`]).
    #[inline(always)]
    fn add_to_first2(self, a: &mut [f64], b: &mut [f64], m: usize) {
        let h = Self::N / 2;
        let mut t = [0.0; MAX_LANES];
        self.store(&mut t);
        for i in 0..m {
            a[i] += t[i];
            b[i] += t[h + i];
        }
    }
    /// [`Lanes::shift_in`] by halves: lane 0 is `first0`, lane `N/2` is `first1`.
    #[inline(always)]
    fn shift_in2(self, cx: Self::Ctx, first0: f64, first1: f64) -> Self {
        let h = Self::N / 2;
        let rot = self.shift_in(cx, first0);
        let upper = Self::select(Self::lanes_below(cx, h + 1), Self::splat(cx, first1), rot);
        Self::select(Self::lanes_below(cx, h), rot, upper)
    }
    /// The last lane.
    fn last(self) -> f64;
    /// Lane `i` (< `N`).
    fn lane(self, i: usize) -> f64;
    /// True for the lanes below `m`.
    fn lanes_below(cx: Self::Ctx, m: usize) -> Self::Mask;
    /// The largest lane (of non-NaN lanes).
    fn reduce_max(self) -> f64;

    fn sqrt(self) -> Self;
    /// `self > o ? self : o` per lane (as the SIMD max instructions; `f64::max` for
    /// non-NaN values).
    fn max(self, o: Self) -> Self;
    /// `self * b + c`: fused (one rounding) in single precision, two roundings in double
    /// precision (the reference path is bitwise that of plain `f64` arithmetic).
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// Bit-level first guess of `self^(-1/3)` for positive normal lanes (see
    /// [`CBRT_MAGIC_F64`]); anything for other lanes.
    fn cbrt_guess(self) -> Self;
    /// Cube root of positive normal lanes, within 1 ulp of the library cube root: the
    /// first guess, division-free Newton steps ([`Real::CBRT_STEPS`]: three in double, two in single precision) on `x^(-1/3)` and one correction of
    /// the root itself. Other lanes: anything (the plain types fall back to the library).
    #[inline(always)]
    fn cbrt(self, cx: Self::Ctx) -> Self {
        cbrt_newton(cx, self, self.cbrt_guess())
    }

    fn lt(self, o: Self) -> Self::Mask;
    fn gt(self, o: Self) -> Self::Mask;
    fn le(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    fn eq(self, o: Self) -> Self::Mask;
    /// `m ? a : b` per lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Index of the first false lane, `N` if every lane is true.
    fn first_false(m: Self::Mask) -> usize;
}

/// The Newton part of [`Lanes::cbrt`] from the first guess `r` of `x^(-1/3)`.
#[inline(always)]
pub fn cbrt_newton<V: Lanes>(cx: V::Ctx, x: V, mut r: V) -> V {
    let third = V::splat(cx, 1.0 / 3.0);
    let four = V::splat(cx, 4.0);
    for _ in 0..<V::Scalar as Real>::CBRT_STEPS {
        r = r * (-x).mul_add(r * r * r, four) * third;
    }
    let r2 = r * r;
    let y = x * r2;
    (-((y * y).mul_add(y, -x) * r2)).mul_add(third, y)
}

/// `max` as the SIMD instructions do it.
#[inline(always)]
fn simd_max<T: PartialOrd>(a: T, b: T) -> T {
    if a > b {
        a
    } else {
        b
    }
}

macro_rules! plain {
    ($t:ty, $bits:ty, $magic:expr, $fma:expr) => {
        impl Lanes for $t {
            type Mask = bool;
            type Ctx = ();
            type Scalar = $t;
            const N: usize = 1;

            #[inline(always)]
            fn splat(_: (), x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn splat_s(_: (), x: $t) -> Self {
                x
            }
            #[inline(always)]
            fn splat2_s(_: (), a: $t, _b: $t) -> Self {
                a
            }
            #[inline(always)]
            fn splat2(_: (), a: f64, _b: f64) -> Self {
                a as $t
            }
            #[inline(always)]
            fn load(_: (), src: &[f64]) -> Self {
                src[0] as $t
            }
            #[inline(always)]
            fn load_s(_: (), src: &[$t]) -> Self {
                src[0]
            }
            #[inline(always)]
            fn load_diff(_: (), a: &[f64], b: &[f64]) -> Self {
                (a[0] - b[0]) as $t
            }
            #[inline(always)]
            fn load_sum(_: (), a: &[f64], b: &[f64]) -> Self {
                (a[0] + b[0]) as $t
            }
            #[inline(always)]
            fn store(self, dst: &mut [f64]) {
                dst[0] = self as f64;
            }
            #[inline(always)]
            fn add_to(self, dst: &mut [f64]) {
                dst[0] += self as f64;
            }
            #[inline(always)]
            fn shift_in(self, _: (), first: f64) -> Self {
                first as $t
            }
            #[inline(always)]
            fn last(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn lane(self, _i: usize) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn lanes_below(_: (), m: usize) -> bool {
                m > 0
            }
            #[inline(always)]
            fn reduce_max(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn max(self, o: Self) -> Self {
                simd_max(self, o)
            }
            #[inline(always)]
            fn mul_add(self, b: Self, c: Self) -> Self {
                let fma: fn($t, $t, $t) -> $t = $fma;
                fma(self, b, c)
            }
            #[inline(always)]
            fn cbrt_guess(self) -> Self {
                <$t>::from_bits(($magic as $bits).wrapping_sub(self.to_bits() / 3))
            }
            #[inline(always)]
            fn cbrt(self, cx: ()) -> Self {
                if !(<$t>::MIN_POSITIVE..<$t>::MAX).contains(&self) {
                    return <$t>::cbrt(self);
                }
                cbrt_newton(cx, self, self.cbrt_guess())
            }
            #[inline(always)]
            fn lt(self, o: Self) -> bool {
                self < o
            }
            #[inline(always)]
            fn gt(self, o: Self) -> bool {
                self > o
            }
            #[inline(always)]
            fn le(self, o: Self) -> bool {
                self <= o
            }
            #[inline(always)]
            fn ge(self, o: Self) -> bool {
                self >= o
            }
            #[inline(always)]
            fn eq(self, o: Self) -> bool {
                self == o
            }
            #[inline(always)]
            fn select(m: bool, a: Self, b: Self) -> Self {
                if m {
                    a
                } else {
                    b
                }
            }
            #[inline(always)]
            fn and(a: bool, b: bool) -> bool {
                a & b
            }
            #[inline(always)]
            fn first_false(m: bool) -> usize {
                usize::from(m)
            }
        }
    };
}

plain!(f64, u64, CBRT_MAGIC_F64, |a, b, c| a * b + c);
plain!(f32, u32, CBRT_MAGIC_F32, f32::mul_add);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_cube_roots_are_within_one_ulp() {
        let mut worst = (0i64, 0i64);
        let mut x = 1.0e-15;
        while x < 1.0e9 {
            for k in 0..200 {
                let v = x * (1.0 + 0.005 * k as f64);
                let d = Lanes::cbrt(v, ()).to_bits() as i64 - v.cbrt().to_bits() as i64;
                let s = v as f32;
                let e = Lanes::cbrt(s, ()).to_bits() as i64 - s.cbrt().to_bits() as i64;
                worst = (worst.0.max(d.abs()), worst.1.max(e.abs()));
            }
            x *= 1.7;
        }
        assert!(
            worst.0 <= 1 && worst.1 <= 1,
            "cube root {} ulp (f64) and {} ulp (f32) from the library's",
            worst.0,
            worst.1
        );
        for v in [0.0, -8.0, f64::INFINITY, 1e-310] {
            let (a, b) = (Lanes::cbrt(v, ()), v.cbrt());
            assert!(a == b, "cbrt({v}) = {a}, f64::cbrt gives {b}");
        }
        assert!(
            Lanes::cbrt(f64::NAN, ()).is_nan(),
            "cbrt of NaN must be NaN"
        );
    }

    #[test]
    fn plain_fused_multiply_add_only_in_single_precision() {
        // 1 + 2^-30 squared: the fused result keeps the 2^-60 term that two roundings drop.
        let a = 1.0 + 2f64.powi(-30);
        let exact = a.mul_add(a, -1.0);
        assert_eq!(
            Lanes::mul_add(a, a, -1.0),
            a * a - 1.0,
            "double: two roundings"
        );
        assert_ne!(a * a - 1.0, exact, "the case must tell the two apart");
        let b = 1.0f32 + 2f32.powi(-13);
        assert_eq!(
            Lanes::mul_add(b, b, -1.0),
            b.mul_add(b, -1.0),
            "single: fused"
        );
        assert_ne!(b * b - 1.0, b.mul_add(b, -1.0));
    }
}
