//! Two lane vectors side by side as one: [`Pair`], twice the lanes of `V`, each operation
//! done on both halves with the operation of `V` (so the same bits per lane).
//!
//! The two sets of a stack walk their whole chunks as one pair (set 0 in the lower vector,
//! set 1 in the upper one: the convention of [`Lanes::splat2_s`]), so that the footprint
//! constants and the chunk's integer work serve two chunks at once.

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::Lanes;

/// Two vectors of lanes `V`: lanes `0..V::N` are `.0`, lanes `V::N..2 V::N` are `.1`.
#[derive(Clone, Copy, Debug)]
pub struct Pair<V>(pub V, pub V);

macro_rules! op {
    ($tr:ident, $f:ident) => {
        impl<V: Lanes> $tr for Pair<V> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Pair(self.0.$f(o.0), self.1.$f(o.1))
            }
        }
    };
}
op!(Add, add);
op!(Sub, sub);
op!(Mul, mul);
op!(Div, div);

impl<V: Lanes> Neg for Pair<V> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Pair(-self.0, -self.1)
    }
}

/// The lane comparisons of a pair: each half compared with `V`'s comparison.
macro_rules! compare {
    ($($f:ident),+) => {
        $(
            #[inline(always)]
            fn $f(self, o: Self) -> Self::Mask {
                (self.0.$f(o.0), self.1.$f(o.1))
            }
        )+
    };
}

impl<V: Lanes> Lanes for Pair<V> {
    type Mask = (V::Mask, V::Mask);
    type Ctx = V::Ctx;
    type Scalar = V::Scalar;
    const N: usize = 2 * V::N;

    #[inline(always)]
    fn splat(cx: Self::Ctx, x: f64) -> Self {
        let v = V::splat(cx, x);
        Pair(v, v)
    }
    #[inline(always)]
    fn splat_s(cx: Self::Ctx, x: Self::Scalar) -> Self {
        let v = V::splat_s(cx, x);
        Pair(v, v)
    }
    #[inline(always)]
    fn splat2_s(cx: Self::Ctx, a: Self::Scalar, b: Self::Scalar) -> Self {
        Pair(V::splat_s(cx, a), V::splat_s(cx, b))
    }
    #[inline(always)]
    fn splat2(cx: Self::Ctx, a: f64, b: f64) -> Self {
        Pair(V::splat(cx, a), V::splat(cx, b))
    }
    #[inline(always)]
    fn load(cx: Self::Ctx, src: &[f64]) -> Self {
        Pair(V::load(cx, src), V::load(cx, &src[V::N..]))
    }
    #[inline(always)]
    fn load_s(cx: Self::Ctx, src: &[Self::Scalar]) -> Self {
        Pair(V::load_s(cx, src), V::load_s(cx, &src[V::N..]))
    }
    #[inline(always)]
    fn load_diff(cx: Self::Ctx, a: &[f64], b: &[f64]) -> Self {
        let n = V::N;
        Pair(V::load_diff(cx, a, b), V::load_diff(cx, &a[n..], &b[n..]))
    }
    #[inline(always)]
    fn load_sum(cx: Self::Ctx, a: &[f64], b: &[f64]) -> Self {
        let n = V::N;
        Pair(V::load_sum(cx, a, b), V::load_sum(cx, &a[n..], &b[n..]))
    }
    #[inline(always)]
    fn load2(cx: Self::Ctx, a: &[f64], b: &[f64]) -> Self {
        Pair(V::load(cx, a), V::load(cx, b))
    }
    #[inline(always)]
    fn load2_s(cx: Self::Ctx, a: &[Self::Scalar], b: &[Self::Scalar]) -> Self {
        Pair(V::load_s(cx, a), V::load_s(cx, b))
    }
    #[inline(always)]
    fn load_diff2(cx: Self::Ctx, a1: &[f64], a0: &[f64], b1: &[f64], b0: &[f64]) -> Self {
        Pair(V::load_diff(cx, a1, a0), V::load_diff(cx, b1, b0))
    }
    #[inline(always)]
    fn load_sum2(cx: Self::Ctx, a1: &[f64], a0: &[f64], b1: &[f64], b0: &[f64]) -> Self {
        Pair(V::load_sum(cx, a1, a0), V::load_sum(cx, b1, b0))
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64]) {
        self.0.store(dst);
        self.1.store(&mut dst[V::N..]);
    }
    #[inline(always)]
    fn store2(self, a: &mut [f64], b: &mut [f64]) {
        self.0.store(a);
        self.1.store(b);
    }
    #[inline(always)]
    fn add_to(self, dst: &mut [f64]) {
        self.0.add_to(dst);
        self.1.add_to(&mut dst[V::N..]);
    }
    #[inline(always)]
    fn add_to_first(self, dst: &mut [f64], m: usize) {
        let n = V::N;
        self.0.add_to_first(dst, m.min(n));
        if m > n {
            self.1.add_to_first(&mut dst[n..], m - n);
        }
    }
    #[inline(always)]
    fn add_to_first2(self, a: &mut [f64], b: &mut [f64], m: usize) {
        self.0.add_to_first(a, m);
        self.1.add_to_first(b, m);
    }
    #[inline(always)]
    fn shift_in(self, cx: Self::Ctx, first: f64) -> Self {
        Pair(
            self.0.shift_in(cx, first),
            self.1.shift_in(cx, self.0.last()),
        )
    }
    #[inline(always)]
    fn shift_in2(self, cx: Self::Ctx, first0: f64, first1: f64) -> Self {
        Pair(self.0.shift_in(cx, first0), self.1.shift_in(cx, first1))
    }
    #[inline(always)]
    fn last(self) -> f64 {
        self.1.last()
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        if i < V::N {
            self.0.lane(i)
        } else {
            self.1.lane(i - V::N)
        }
    }
    #[inline(always)]
    fn lanes_below(cx: Self::Ctx, m: usize) -> Self::Mask {
        let n = V::N;
        (
            V::lanes_below(cx, m.min(n)),
            V::lanes_below(cx, m.saturating_sub(n)),
        )
    }
    #[inline(always)]
    fn reduce_max(self) -> f64 {
        let (a, b) = (self.0.reduce_max(), self.1.reduce_max());
        if b > a {
            b
        } else {
            a
        }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Pair(self.0.sqrt(), self.1.sqrt())
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Pair(self.0.max(o.0), self.1.max(o.1))
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        Pair(self.0.mul_add(b.0, c.0), self.1.mul_add(b.1, c.1))
    }
    #[inline(always)]
    fn cbrt_guess(self) -> Self {
        Pair(self.0.cbrt_guess(), self.1.cbrt_guess())
    }
    compare!(lt, gt, le, ge, eq);
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Pair(V::select(m.0, a.0, b.0), V::select(m.1, a.1, b.1))
    }
    #[inline(always)]
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        (V::and(a.0, b.0), V::and(a.1, b.1))
    }
    #[inline(always)]
    fn first_false(m: Self::Mask) -> usize {
        let lo = V::first_false(m.0);
        if lo < V::N {
            lo
        } else {
            V::N + V::first_false(m.1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pair of plain numbers is a two-lane vector: lane 0 the first, lane 1 the second.
    #[test]
    fn a_pair_of_plain_numbers_is_a_two_lane_vector() {
        type P = Pair<f64>;
        assert_eq!(P::N, 2);
        let v = P::load((), &[1.5, -2.0, 9.0]);
        assert_eq!((v.lane(0), v.lane(1), v.last()), (1.5, -2.0, -2.0));
        let s = v.shift_in((), 7.0);
        assert_eq!(
            (s.lane(0), s.lane(1)),
            (7.0, 1.5),
            "shift_in moves lane 0 up"
        );
        let s2 = v.shift_in2((), 7.0, 8.0);
        assert_eq!(
            (s2.lane(0), s2.lane(1)),
            (7.0, 8.0),
            "shift_in2 fills both halves"
        );
        assert_eq!(v.reduce_max(), 1.5);
        for m in 0..=2 {
            let below = P::lanes_below((), m);
            assert_eq!((below.0, below.1), (m > 0, m > 1), "lanes_below({m})");
            assert_eq!(P::first_false(below), m, "first_false(lanes_below({m}))");
        }
        let mut out = [10.0, 20.0, 30.0];
        v.add_to_first(&mut out, 1);
        assert_eq!(out, [11.5, 20.0, 30.0], "add_to_first leaves lanes past m");
        v.add_to(&mut out);
        assert_eq!(out, [13.0, 18.0, 30.0]);
        let d = P::load_diff((), &[5.0, 4.0], &[1.0, 1.0]);
        let t = P::load_sum((), &[5.0, 4.0], &[1.0, 1.0]);
        assert_eq!(
            (d.lane(0), d.lane(1), t.lane(0), t.lane(1)),
            (4.0, 3.0, 6.0, 5.0)
        );
        let h = P::splat2((), 1.0, 2.0);
        assert_eq!(
            (h.lane(0), h.lane(1)),
            (1.0, 2.0),
            "splat2: lower half a, upper b"
        );
        let m = v.gt(P::splat((), 0.0));
        let sel = P::select(m, v, P::splat((), 0.0));
        assert_eq!((sel.lane(0), sel.lane(1)), (1.5, 0.0));
        assert_eq!(P::first_false(m), 1);
    }
}
