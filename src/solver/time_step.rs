/// Critical time step of a 1-D element of length `length_m` with wave speed `c_m_s` and a
/// viscous damping ratio `xi` in its highest mode: `(L / c) (sqrt(1 + xi^2) - xi)`.
///
/// The element's foam damper (`a = DAMP rho c L0`) gives `xi = a / (rho c L)`, the bulk
/// viscosity `xi = Q2 l / L + Q1 l^2 |e_kk| / (c L)` (Belytschko, Liu & Moran, Nonlinear
/// Finite Elements, section 6.5; LS-DYNA theory manual, time step with bulk viscosity).
#[inline]
pub fn critical_step(length_m: f64, c_m_s: f64, xi: f64) -> f64 {
    (length_m / c_m_s) * ((1.0 + xi * xi).sqrt() - xi)
}

/// Damping ratio of the highest element mode for a damper `a` (Pa s) plus bulk viscosity.
#[inline]
pub fn element_damping_ratio(
    damper_pa_s: f64,
    density: f64,
    c: f64,
    length_m: f64,
    trace_rate: f64,
    q1: f64,
    q2: f64,
) -> f64 {
    let l = length_m;
    let mut xi = damper_pa_s / (density * c * l) + q2;
    if trace_rate < 0.0 {
        xi += q1 * l * (-trace_rate) / c;
    }
    xi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undamped_step_is_l_over_c() {
        let dt = critical_step(0.02, 3162.0, 0.0);
        assert!((dt - 0.02 / 3162.0).abs() < 1e-15, "dt = {dt}");
    }

    #[test]
    fn damping_shortens_the_step() {
        let d0 = critical_step(0.02, 3162.0, 0.0);
        let d1 = critical_step(0.02, 3162.0, 0.2);
        // (sqrt(1.04) - 0.2) = 0.8198
        assert!(
            (d1 / d0 - 0.819_803_902_718_557).abs() < 1e-9,
            "ratio {}",
            d1 / d0
        );
    }
}
