//! The Popov / IACS energy method and the pressure-area fit it needs.
//!
//! With contact area `A = k d^2` and pressure `p = p0 A^ex`, the force is
//! `F = p0 k^(1+ex) d^(2+2ex)`; equating the crushing work `int F dd` to the kinetic
//! energy `KE` gives `d_max = ((3+2ex) KE / (p0 k^(1+ex)))^(1/(3+2ex))` and
//! `F_max = p0 k^(1+ex) d_max^(2+2ex)`.

use super::types::PopovReport;

/// `k` in `A = k d^2` for a pyramid with face slope `slope_deg` (degrees from the
/// base plane): the cross-section at depth `d` below the apex is a square of side
/// `2 d / tan(theta)`, so `k = 4 / tan(theta)^2`.
pub fn pyramid_k_area(slope_deg: f64) -> f64 {
    let t = slope_deg.to_radians().tan();
    4.0 / (t * t)
}

/// A power-law fit `p = p0 A^ex` (p in Pa, A in m^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureAreaFit {
    /// Pressure at A = 1 m^2, Pa.
    pub p0_pa: f64,
    /// Exponent.
    pub ex: f64,
    /// Coefficient of determination of the log-log regression.
    pub r2: f64,
    /// Number of samples used.
    pub samples: usize,
}

/// Least-squares fit of `ln p = ln p0 + ex ln A` over the samples with finite,
/// positive area (above `min_area_m2`) and positive force; `p = F / A`.
/// Returns `None` with fewer than 3 usable samples or no spread in area.
pub fn fit_pressure_area(
    area_m2: &[f64],
    force_n: &[f64],
    min_area_m2: f64,
) -> Option<PressureAreaFit> {
    let (mut n, mut sx, mut sy, mut sxx, mut sxy, mut syy) = (0usize, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (&a, &f) in area_m2.iter().zip(force_n) {
        if a.is_finite() && f.is_finite() && a > min_area_m2.max(0.0) && f > 0.0 {
            let x = a.ln();
            let y = (f / a).ln();
            n += 1;
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            syy += y * y;
        }
    }
    if n < 3 {
        return None;
    }
    let nf = n as f64;
    let vxx = sxx - sx * sx / nf;
    let vxy = sxy - sx * sy / nf;
    let vyy = syy - sy * sy / nf;
    if vxx <= 1e-12 * sxx.abs().max(1.0) {
        return None;
    }
    let ex = vxy / vxx;
    let ln_p0 = (sy - ex * sx) / nf;
    let r2 = if vyy > 0.0 {
        (vxy * vxy / (vxx * vyy)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    Some(PressureAreaFit {
        p0_pa: ln_p0.exp(),
        ex,
        r2,
        samples: n,
    })
}

impl PopovReport {
    /// The Popov estimate for an impact absorbing `initial_kinetic_j` (J) by crushing,
    /// with the pressure-area law `p0_pa`, `ex` and the area law `A = k_area d^2`.
    /// Returns NaN force and penetration when the inputs admit no solution
    /// (`3 + 2 ex <= 0`, non-positive `p0`, `k` or energy).
    pub fn predict(
        effective_mass_kg: f64,
        initial_kinetic_j: f64,
        p0_pa: f64,
        ex: f64,
        k_area: f64,
        fit_r2: f64,
    ) -> Self {
        let q = 3.0 + 2.0 * ex;
        let c = p0_pa * k_area.powf(1.0 + ex);
        let (d, f) = if q > 0.0 && c > 0.0 && c.is_finite() && initial_kinetic_j >= 0.0 {
            let d = (q * initial_kinetic_j / c).powf(1.0 / q);
            (d, c * d.powf(2.0 + 2.0 * ex))
        } else {
            (f64::NAN, f64::NAN)
        };
        Self {
            effective_mass_kg,
            peak_force_n: f,
            max_penetration_m: d,
            p0_pa,
            ex,
            k_area,
            fit_r2,
            initial_kinetic_j,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pyramid_k_matches_cross_section() {
        // 45 deg: side 2d, area 4 d^2.
        assert!((pyramid_k_area(45.0) - 4.0).abs() < 1e-12);
        let k8 = pyramid_k_area(8.0);
        let expect = 4.0 / (8f64.to_radians().tan().powi(2));
        assert!((k8 - expect).abs() < 1e-9 * expect, "k(8 deg) = {k8}");
    }

    #[test]
    fn popov_energy_balance_holds() {
        // The crushing work up to d_max must equal KE, and F_max = c d_max^(2+2ex).
        let (p0, ex, k, ke) = (3.0e6, -0.1, pyramid_k_area(8.0), 1.2e6);
        let p = PopovReport::predict(2.0e5, ke, p0, ex, k, 0.9);
        let c = p0 * k.powf(1.0 + ex);
        let q = 3.0 + 2.0 * ex;
        let work = c * p.max_penetration_m.powf(q) / q;
        assert!((work - ke).abs() / ke < 1e-12, "work {work} vs KE {ke}");
        let f = c * p.max_penetration_m.powf(2.0 + 2.0 * ex);
        assert!((p.peak_force_n - f).abs() / f < 1e-12);
        // Numerical integral of F(d) as an independent check.
        let nseg = 20000;
        let h = p.max_penetration_m / nseg as f64;
        let w: f64 = (0..nseg)
            .map(|i| c * ((i as f64 + 0.5) * h).powf(2.0 + 2.0 * ex) * h)
            .sum();
        assert!((w - ke).abs() / ke < 1e-6, "midpoint work {w} vs KE {ke}");
        let bad = PopovReport::predict(1.0, 1.0, 1.0, -2.0, 1.0, 0.0);
        assert!(bad.peak_force_n.is_nan() && bad.max_penetration_m.is_nan());
    }

    #[test]
    fn fit_recovers_a_power_law() {
        let (p0, ex) = (4.0e6, -0.35);
        let a: Vec<f64> = (1..200).map(|i| 0.01 * i as f64).collect();
        let f: Vec<f64> = a.iter().map(|&a| p0 * a.powf(ex) * a).collect();
        let fit = fit_pressure_area(&a, &f, 0.0).unwrap();
        assert!((fit.p0_pa - p0).abs() / p0 < 1e-9, "p0 {}", fit.p0_pa);
        assert!((fit.ex - ex).abs() < 1e-9, "ex {}", fit.ex);
        assert!((fit.r2 - 1.0).abs() < 1e-9, "r2 {}", fit.r2);
        assert_eq!(fit.samples, 199);
        assert!(fit_pressure_area(&[0.0, 1.0], &[1.0, 1.0], 0.0).is_none());
    }
}
