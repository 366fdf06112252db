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

/// Critical time step of an element at its current volume `V = volume_ratio * V0`, s.
///
/// The lumped nodal masses stay those of the reference volume, so the density is
/// `rho = rho0 V0 / V` and the wave speed `c = c0 sqrt(V / V0)`: `c0_m_s` and the damping
/// ratio `xi0` are those at the reference density (`xi0` from [`element_damping_ratio`]
/// with `rho0`, `c0`). A viscous damper `a` has the ratio `a / (rho c L)`, which at the
/// current density is `xi0 sqrt(V / V0)`. For a column element of height `h` crushed from
/// `h0` this is `sqrt(h h0) / c0`, the exact limit `2 / omega` of the element's two lumped
/// masses (`omega^2 = 4 E / (rho0 h h0)`), not the smaller `h / c0` of the reference density.
#[inline]
pub fn critical_step_at_volume(length_m: f64, c0_m_s: f64, xi0: f64, volume_ratio: f64) -> f64 {
    let s = volume_ratio.sqrt();
    critical_step(length_m, c0_m_s * s, xi0 * s)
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
    fn crushed_column_step_is_the_two_mass_limit() {
        // One column element, footprint A, height h crushed from h0, E and rho0: two lumped
        // masses rho0 A h0 / 2 on a spring E A / h, omega^2 = 2 k / m.
        let (e, rho0, area, h0, h): (f64, f64, f64, f64, f64) =
            (9.0e9, 900.0, 1.0e-3, 0.01, 0.0025);
        let (k, m) = (e * area / h, rho0 * area * h0 / 2.0);
        let exact = 2.0 / (2.0 * k / m).sqrt();
        let c0 = (e / rho0).sqrt();
        let dt = critical_step_at_volume(h, c0, 0.0, h / h0);
        assert!(
            (dt / exact - 1.0).abs() < 1e-12,
            "crushed step {dt:.6e} s vs two-mass limit {exact:.6e} s"
        );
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
