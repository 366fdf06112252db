//! Symmetric 3x3 eigen-decomposition by cyclic Jacobi rotations (robust for repeated
//! eigenvalues, exact for an already diagonal matrix, no allocation).

/// Eigenvalues `lambda[k]` and eigenvectors (columns `v[.][k]`, orthonormal) of the
/// symmetric matrix given in Voigt order `[xx, yy, zz, xy, yz, zx]`.
#[inline]
pub(crate) fn sym_eigen3(s: &[f64; 6]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut a = [[s[0], s[3], s[5]], [s[3], s[1], s[4]], [s[5], s[4], s[2]]];
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    // The Frobenius norm is invariant under the rotations.
    let frob_sq: f64 = a.iter().flatten().map(|x| x * x).sum();
    const PAIRS: [(usize, usize, usize); 3] = [(0, 1, 2), (0, 2, 1), (1, 2, 0)];
    for _sweep in 0..24 {
        let off_sq = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        if off_sq <= 1e-34 * frob_sq {
            break;
        }
        for &(p, q, r) in &PAIRS {
            let apq = a[p][q];
            if apq == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
            // Smaller root of t^2 + 2 theta t - 1 = 0 (rotation angle <= pi/4).
            let t = if theta.abs() > 1e150 {
                // theta^2 would overflow; t -> 1/(2 theta) (0 for an infinite theta).
                0.5 / theta
            } else {
                theta.signum() / (theta.abs() + theta.mul_add(theta, 1.0).sqrt())
            };
            let c = 1.0 / t.mul_add(t, 1.0).sqrt();
            let sn = t * c;
            a[p][p] -= t * apq;
            a[q][q] += t * apq;
            a[p][q] = 0.0;
            a[q][p] = 0.0;
            let arp = a[r][p];
            let arq = a[r][q];
            a[r][p] = c * arp - sn * arq;
            a[p][r] = a[r][p];
            a[r][q] = sn * arp + c * arq;
            a[q][r] = a[r][q];
            for row in &mut v {
                let vp = row[p];
                let vq = row[q];
                row[p] = c * vp - sn * vq;
                row[q] = sn * vp + c * vq;
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}

/// `sum_k mu[k] v_k v_k^T` in Voigt order.
#[inline]
pub(crate) fn rebuild(mu: &[f64; 3], v: &[[f64; 3]; 3]) -> [f64; 6] {
    let mut s = [0.0; 6];
    for (k, &m) in mu.iter().enumerate() {
        let (x, y, z) = (v[0][k], v[1][k], v[2][k]);
        s[0] += m * x * x;
        s[1] += m * y * y;
        s[2] += m * z * z;
        s[3] += m * x * y;
        s[4] += m * y * z;
        s[5] += m * z * x;
    }
    s
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Deterministic xorshift generator for tests, uniform in [-1, 1).
    pub(crate) struct Rng(pub u64);
    impl Rng {
        pub(crate) fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    #[test]
    fn jacobi_reconstructs_random_and_degenerate_matrices() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut cases: Vec<[f64; 6]> = (0..500)
            .map(|_| std::array::from_fn(|_| 5.0e7 * rng.next()))
            .collect();
        // Repeated eigenvalues, diagonal, tiny off-diagonal, zero.
        cases.push([1.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
        cases.push([2.0, 2.0, -1.0, 1e-300, 0.0, 0.0]);
        cases.push([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        cases.push([0.0; 6]);
        cases.push([-4.0e7, 1.0, 3.0, 1e-9, -1e-9, 2e-9]);
        for s in &cases {
            let (lam, v) = sym_eigen3(s);
            let back = rebuild(&lam, &v);
            let norm = s.iter().map(|x| x.abs()).fold(0.0, f64::max).max(1e-300);
            for k in 0..6 {
                assert!(
                    (back[k] - s[k]).abs() <= 1e-13 * norm,
                    "component {k}: rebuilt {} vs {} for {s:?}",
                    back[k],
                    s[k]
                );
            }
            for i in 0..3 {
                for j in 0..3 {
                    let dot: f64 = (0..3).map(|r| v[r][i] * v[r][j]).sum();
                    let expected = if i == j { 1.0 } else { 0.0 };
                    assert!(
                        (dot - expected).abs() <= 1e-13,
                        "eigenvectors {i},{j}: dot {dot} vs {expected}"
                    );
                }
            }
        }
    }

    #[test]
    fn jacobi_is_exact_for_diagonal_input() {
        let s = [-3.25e7, 0.0, 1.5e6, 0.0, 0.0, 0.0];
        let (lam, v) = sym_eigen3(&s);
        assert_eq!(lam, [-3.25e7, 0.0, 1.5e6]);
        assert_eq!(v, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    }
}
