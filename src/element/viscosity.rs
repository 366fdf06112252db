//! Artificial bulk viscosity (von Neumann-Richtmyer quadratic + linear term) that smears
//! shocks, e.g. at first contact.

/// Default quadratic bulk-viscosity coefficient Q1 (LS-DYNA default 1.5).
pub const Q1_DEFAULT: f64 = 1.5;
/// Default linear bulk-viscosity coefficient Q2 (LS-DYNA default 0.06).
pub const Q2_DEFAULT: f64 = 0.06;

/// Bulk-viscosity length `l = V^(1/3)` (m) of an element of volume `vol` (m^3).
#[inline]
pub fn bulk_viscosity_length(vol: f64) -> f64 {
    vol.cbrt()
}

/// Bulk-viscosity pressure `q = rho l (q1 l e^2 - q2 c e)` (Pa) for a compressing element
/// (`e = tr D < 0`, 1/s), else 0. `density` in kg/m^3, `length` in m, `wave_speed` in m/s.
/// `q >= 0` for non-negative coefficients; it is added to the pressure, i.e. subtracted
/// from each normal stress (`s_ii - q`).
#[inline]
pub fn bulk_viscosity(
    density: f64,
    length: f64,
    wave_speed: f64,
    trace_rate: f64,
    q1: f64,
    q2: f64,
) -> f64 {
    if trace_rate < 0.0 {
        density * length * (q1 * length * trace_rate * trace_rate - q2 * wave_speed * trace_rate)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bulk_viscosity_values() {
        let (rho, l, c) = (900.0, 0.02, 3162.0);
        let e = -50.0;
        let q = bulk_viscosity(rho, l, c, e, Q1_DEFAULT, Q2_DEFAULT);
        let expected = rho * l * (1.5 * l * 2500.0 + 0.06 * c * 50.0);
        assert!(
            (q - expected).abs() <= 1e-12 * expected,
            "q {q} Pa vs {expected} Pa"
        );
        assert!(q > 0.0, "compression must give a positive q");
        assert_eq!(
            bulk_viscosity(rho, l, c, 0.0, 1.5, 0.06),
            0.0,
            "no q at zero rate"
        );
        assert_eq!(
            bulk_viscosity(rho, l, c, 10.0, 1.5, 0.06),
            0.0,
            "no q in expansion"
        );
        // Only the linear term: q = rho l q2 c |e|.
        let q_lin = bulk_viscosity(rho, l, c, -1.0, 0.0, 0.06);
        let expected = rho * l * 0.06 * c;
        assert!(
            (q_lin - expected).abs() <= 1e-12 * expected,
            "linear q {q_lin}"
        );
        let l8 = bulk_viscosity_length(8.0e-6);
        assert!((l8 - 0.02).abs() <= 1e-15, "V^(1/3) of 8e-6 m^3: {l8}");
    }
}
