//! Physics tests of the Mindlin plate: static deflections against Kirchhoff/Mindlin and
//! Timoshenko solutions, shear locking, natural frequency, energy conservation, the stable
//! step, and the paper's crushing plate.
// Index loops mirror the element and stencil formulas (DOFs p, q; nodes a, b).
#![allow(clippy::needless_range_loop)]

use super::*;
use std::f64::consts::PI;

fn steel(t: f64) -> PlateMaterial {
    PlateMaterial {
        density_kg_m3: 7800.0,
        youngs_modulus_pa: 200e9,
        poisson_ratio: 0.3,
        thickness_m: t,
    }
}

fn square(n: usize, a: f64) -> PlateMesh {
    PlateMesh {
        nx: n,
        ny: n,
        size_m: [a, a],
        centre_xy: [0.5 * a, 0.5 * a],
    }
}

/// Hard simple support on all four edges: w = 0 and the rotation along the edge = 0.
fn hard_simple_support(p: &mut MindlinPlate) {
    let mesh = *p.mesh();
    for n in 0..mesh.node_count() {
        let (i, j) = mesh.node_ij(n);
        if mesh.is_edge_node(n) {
            p.fix(n, Dof::W).unwrap();
        }
        if i == 0 || i == mesh.nx {
            p.fix(n, Dof::PsiY).unwrap();
        }
        if j == 0 || j == mesh.ny {
            p.fix(n, Dof::PsiX).unwrap();
        }
    }
}

/// Centre deflection of a simply supported square plate (side `a`) under uniform `q`:
/// (Kirchhoff, Mindlin) by the Navier series; Mindlin adds the Marcus moment over
/// `kappa G t` (exact for hard simple support).
fn navier_centre(a: f64, q: f64, mat: &PlateMaterial) -> (f64, f64) {
    let d = mat.bending_stiffness();
    let kgt = mat.shear_stiffness();
    let mut sb = 0.0;
    let mut ss = 0.0;
    for m in (1..2000).step_by(2) {
        for n in (1..2000).step_by(2) {
            let sign = if ((m - 1) / 2 + (n - 1) / 2) % 2 == 0 {
                1.0
            } else {
                -1.0
            };
            let (mf, nf) = (m as f64, n as f64);
            let s2 = mf * mf + nf * nf;
            sb += sign / (mf * nf * s2 * s2);
            ss += sign / (mf * nf * s2);
        }
    }
    let wk = 16.0 * q * a.powi(4) / (PI.powi(6) * d) * sb;
    let ws = 16.0 * q * a * a / (PI.powi(4) * kgt) * ss;
    (wk, wk + ws)
}

fn static_ss_centre(n: usize, a: f64, mat: PlateMaterial, q: f64) -> f64 {
    let mut p = MindlinPlate::new(square(n, a), mat, 0.0).unwrap();
    hard_simple_support(&mut p);
    p.add_uniform_pressure(q);
    p.solve_static(1e-11, 50_000).unwrap();
    p.centre_displacement()
}

#[test]
fn thin_simply_supported_plate_matches_kirchhoff() {
    let (a, t, q) = (1.0, 0.01, 1.0e3);
    let mat = steel(t);
    let (wk, wm) = navier_centre(a, q, &mat);
    let w = static_ss_centre(16, a, mat, q);
    let err = (w - wk) / wk;
    println!(
        "thin SS 16x16: w {w:.6e} m, Kirchhoff {wk:.6e} m, error {:.3} %",
        100.0 * err
    );
    assert!(
        err.abs() < 0.03,
        "a/t = 100, 16 x 16: centre deflection {w:.6e} m, Kirchhoff {wk:.6e} m \
         (Mindlin {wm:.6e} m), error {:.2} % (limit 3 %)",
        100.0 * err
    );
}

#[test]
fn thin_plate_on_coarse_mesh_does_not_lock() {
    // A locking element would be orders of magnitude too stiff at these ratios.
    for &t in &[0.01, 0.001] {
        let (a, q) = (1.0, 1.0);
        let mat = steel(t);
        let (wk, _) = navier_centre(a, q, &mat);
        let w = static_ss_centre(4, a, mat, q);
        let err = (w - wk) / wk;
        println!(
            "a/t {:.0} 4x4: error vs Kirchhoff {:.3} %",
            a / t,
            100.0 * err
        );
        assert!(
            err.abs() < 0.05,
            "a/t = {:.0}, 4 x 4: centre deflection {w:.6e} m, Kirchhoff {wk:.6e} m, \
             error {:.2} % (limit 5 %)",
            a / t,
            100.0 * err
        );
    }
}

#[test]
fn thick_simply_supported_plate_matches_mindlin() {
    let (a, t, q) = (1.0, 0.1, 1.0e5);
    let mat = steel(t);
    let (wk, wm) = navier_centre(a, q, &mat);
    let w = static_ss_centre(16, a, mat, q);
    let err = (w - wm) / wm;
    println!(
        "thick SS 16x16: w {w:.6e} m, Mindlin {wm:.6e} m, error {:.3} %",
        100.0 * err
    );
    assert!(
        err.abs() < 0.03,
        "a/t = 10, 16 x 16: centre deflection {w:.6e} m, Mindlin {wm:.6e} m \
         (Kirchhoff {wk:.6e} m), error {:.2} % (limit 3 %)",
        100.0 * err
    );
}

#[test]
fn thick_cantilever_strip_includes_shear_deflection() {
    // Clamped at x = 0, free elsewhere, psi_y held everywhere: cylindrical bending, so the
    // strip is a Timoshenko beam of bending stiffness D and shear stiffness kappa G t per
    // unit width. L / t = 3: shear adds ~13 % to the tip deflection.
    let (l, b, t, q) = (1.0, 0.25, 1.0 / 3.0, 1.0e5);
    let mat = steel(t);
    let mesh = PlateMesh {
        nx: 24,
        ny: 2,
        size_m: [l, b],
        centre_xy: [0.5 * l, 0.0],
    };
    let mut p = MindlinPlate::new(mesh, mat, 0.0).unwrap();
    for n in 0..mesh.node_count() {
        let (i, _) = mesh.node_ij(n);
        p.fix(n, Dof::PsiY).unwrap();
        if i == 0 {
            p.fix(n, Dof::W).unwrap();
            p.fix(n, Dof::PsiX).unwrap();
        }
    }
    p.add_uniform_pressure(q);
    p.solve_static(1e-12, 50_000).unwrap();
    let d = mat.bending_stiffness();
    let kgt = mat.shear_stiffness();
    let bending = q * l.powi(4) / (8.0 * d);
    let shear = q * l * l / (2.0 * kgt);
    let expected = bending + shear;
    for j in 0..=mesh.ny {
        let w = p.displacement(mesh.node_id(mesh.nx, j));
        let err = (w - expected) / expected;
        println!(
            "cantilever row {j}: tip {w:.6e} m, Timoshenko {expected:.6e} m, error {:.3} %",
            100.0 * err
        );
        assert!(
            err.abs() < 0.01,
            "tip deflection (row {j}) {w:.6e} m, Timoshenko {expected:.6e} m \
             (bending {bending:.4e} + shear {shear:.4e}), error {:.3} % (limit 1 %)",
            100.0 * err
        );
        let err_k = (w - bending) / bending;
        assert!(
            err_k > 0.10,
            "the shear term must show: tip {w:.6e} m vs bending alone {bending:.6e} m \
             ({:.2} % above, expected > 10 %)",
            100.0 * err_k
        );
    }
    // Whole deflection line: w(x) = q (x^4 - 4 L x^3 + 6 L^2 x^2) / (24 D)
    // + q (L x - x^2 / 2) / (kappa G t).
    let mut worst: f64 = 0.0;
    for i in 0..=mesh.nx {
        let x = i as f64 * l / mesh.nx as f64;
        let exact = q / (24.0 * d) * (x.powi(4) - 4.0 * l * x.powi(3) + 6.0 * l * l * x * x)
            + q / kgt * (l * x - 0.5 * x * x);
        worst = worst.max((p.displacement(mesh.node_id(i, 1)) - exact).abs() / expected);
    }
    println!(
        "cantilever profile: worst error {:.4} % of the tip deflection",
        100.0 * worst
    );
    assert!(
        worst < 0.005,
        "deflection line off by up to {:.3} % of the tip deflection (limit 0.5 %)",
        100.0 * worst
    );
}

#[test]
fn support_reaction_balances_the_load() {
    // Corner-supported plate under uniform pressure in static equilibrium: the step
    // reports the supports' force on the plate, -q A.
    let (a, q) = (3.2, 2.0e5);
    let mesh = square(8, a);
    let mut p = MindlinPlate::new(mesh, PlateMaterial::paper(), 0.0).unwrap();
    for n in mesh.corner_nodes() {
        p.prescribe_velocity(n, 0.0).unwrap();
        p.fix(n, Dof::PsiX).unwrap();
        p.fix(n, Dof::PsiY).unwrap();
    }
    p.add_uniform_pressure(q);
    p.solve_static(1e-12, 50_000).unwrap();
    let info = p.step(1e-7).unwrap();
    let expected = -q * a * a;
    assert!(
        (info.reaction_z_n - expected).abs() < 1e-6 * expected.abs(),
        "reaction {} N, expected {expected} N",
        info.reaction_z_n
    );
}

/// Plate with the first-mode shape `w = A sin(pi x/a) sin(pi y/a)`, `psi = -grad w`.
fn first_mode_plate(n: usize, a: f64, mat: PlateMaterial, amp: f64) -> MindlinPlate {
    let mesh = square(n, a);
    let mut p = MindlinPlate::new(mesh, mat, 0.0).unwrap();
    hard_simple_support(&mut p);
    for k in 0..mesh.node_count() {
        let [x, y] = mesh.node_xy(k);
        let (sx, cx) = (PI * x / a).sin_cos();
        let (sy, cy) = (PI * y / a).sin_cos();
        let w = if mesh.is_edge_node(k) {
            0.0
        } else {
            amp * sx * sy
        };
        let (px, py) = (-amp * PI / a * cx * sy, -amp * PI / a * sx * cy);
        let (i, j) = mesh.node_ij(k);
        let px = if j == 0 || j == mesh.ny { 0.0 } else { px };
        let py = if i == 0 || i == mesh.nx { 0.0 } else { py };
        p.set_node_displacement(k, w, px, py).unwrap();
    }
    p
}

/// Times of the sign changes of `series` (linear interpolation).
fn zero_crossings(series: &[(f64, f64)]) -> Vec<f64> {
    series
        .windows(2)
        .filter(|s| s[0].1 * s[1].1 < 0.0)
        .map(|s| {
            let ((t0, w0), (t1, w1)) = (s[0], s[1]);
            t0 + (t1 - t0) * w0 / (w0 - w1)
        })
        .collect()
}

#[test]
fn first_natural_frequency_of_simply_supported_thin_plate() {
    let (a, t) = (1.0, 0.01);
    let mat = steel(t);
    let f_expected =
        PI / 2.0 * (2.0 / (a * a)) * (mat.bending_stiffness() / mat.areal_mass()).sqrt();
    let mut p = first_mode_plate(8, a, mat, 1e-3);
    let dt = 0.9 * p.stable_time_step();
    let steps = (3.6 / f_expected / dt) as usize;
    let mut series = Vec::with_capacity(steps);
    for _ in 0..steps {
        p.begin_step();
        p.step(dt).unwrap();
        series.push((p.time(), p.centre_displacement()));
    }
    let zc = zero_crossings(&series);
    assert!(zc.len() >= 6, "only {} zero crossings", zc.len());
    let period = 2.0 * (zc[zc.len() - 1] - zc[0]) / (zc.len() - 1) as f64;
    let f = 1.0 / period;
    let err = (f - f_expected) / f_expected;
    println!(
        "SS thin 8x8: f {f:.4} Hz, expected {f_expected:.4} Hz, error {:.3} %",
        100.0 * err
    );
    assert!(
        err.abs() < 0.03,
        "first frequency {f:.4} Hz, expected {f_expected:.4} Hz (Kirchhoff), error {:.2} % \
         (limit 3 %), {} crossings",
        100.0 * err,
        zc.len()
    );
}

#[test]
fn free_vibration_conserves_energy_over_twenty_periods() {
    let (a, t) = (1.0, 0.05);
    let mat = steel(t);
    let f1 = PI / (a * a) * (mat.bending_stiffness() / mat.areal_mass()).sqrt();
    let mut p = first_mode_plate(8, a, mat, 1e-3);
    let e0 = p.strain_energy();
    let dt = 0.9 * p.stable_time_step();
    let steps = (21.0 / f1 / dt) as usize;
    let mut worst: f64 = 0.0;
    let mut worst_integrator: f64 = 0.0;
    let mut series = Vec::with_capacity(steps);
    for _ in 0..steps {
        p.begin_step();
        p.step(dt).unwrap();
        let e = p.synchronized_energies();
        worst = worst.max((e.total_j() - e0).abs() / e0);
        worst_integrator = worst_integrator.max((p.integrator_energy() - e0).abs() / e0);
        series.push((p.time(), p.centre_displacement()));
    }
    println!(
        "energy: {steps} steps, kinetic + strain within {:.4} %, integrator energy within {:.2e}",
        100.0 * worst,
        worst_integrator
    );
    assert!(
        worst_integrator < 1e-9,
        "the integrator's conserved energy changed by {worst_integrator:.3e} (limit 1e-9)"
    );
    let periods = zero_crossings(&series).len() as f64 / 2.0;
    assert!(periods >= 20.0, "only {periods} periods simulated");
    assert!(
        worst < 0.005,
        "kinetic + strain energy drifted by {:.4} % of {e0:.4e} J over {periods} periods \
         (limit 0.5 %)",
        100.0 * worst
    );
}

/// Largest eigenvalue of `M^-1 K` on the free DOFs by power iteration (Rayleigh
/// quotient, a lower estimate).
fn power_max_eigenvalue(p: &MindlinPlate, iters: usize) -> f64 {
    let n = p.displacements().len();
    let m = p.lumped_masses();
    let mut x: Vec<f64> = (0..n)
        .map(|k| {
            if p.is_prescribed_dof(k) {
                0.0
            } else {
                (k * 7919 % 1000) as f64 / 1000.0 - 0.5
            }
        })
        .collect();
    let mut f = vec![0.0; n];
    let mut lam = 0.0;
    for _ in 0..iters {
        p.internal_forces_into(&x, &mut f).unwrap();
        let xkx: f64 = (0..n).map(|k| x[k] * f[k]).sum();
        let xmx: f64 = (0..n).map(|k| x[k] * m[k] * x[k]).sum();
        lam = xkx / xmx;
        let mut nrm = 0.0;
        for k in 0..n {
            x[k] = if p.is_prescribed_dof(k) {
                0.0
            } else {
                f[k] / m[k]
            };
            nrm += x[k] * x[k] * m[k];
        }
        let nrm = nrm.sqrt();
        x.iter_mut().for_each(|v| *v /= nrm);
    }
    lam
}

/// Free vibration from a small pseudo-random state at `factor` x the reported critical
/// step. Returns (largest |u| over the last third of the run / largest |u| over the first
/// third, relative change of the integrator's conserved energy); infinite growth when the
/// plate went non-finite or |u| grew 1e12 times.
fn run_at_step_factor(mut p: MindlinPlate, factor: f64, steps: usize) -> (f64, f64) {
    for n in 0..p.node_count() {
        let r = |s: usize| ((n * 7919 + s * 104_729) % 1000) as f64 / 1000.0 - 0.5;
        p.set_node_displacement(n, 1e-6 * r(1), 1e-6 * r(2), 1e-6 * r(3))
            .unwrap();
    }
    let amp = |p: &MindlinPlate| {
        p.displacements()
            .iter()
            .fold(0.0_f64, |a, &b| a.max(b.abs()))
    };
    let a0 = amp(&p);
    let dt = factor * p.stable_time_step();
    let mut h0 = None;
    let mut drift: f64 = 0.0;
    let (mut first, mut last): (f64, f64) = (0.0, 0.0);
    for k in 0..steps {
        p.begin_step();
        if p.step(dt).is_err() {
            return (f64::INFINITY, f64::INFINITY);
        }
        let h = p.integrator_energy();
        let h0 = *h0.get_or_insert(h);
        drift = drift.max((h - h0).abs() / h0.abs());
        let a = amp(&p);
        if a > 1e12 * a0 {
            return (f64::INFINITY, drift);
        }
        if k < steps / 3 {
            first = first.max(a);
        } else if k >= steps - steps / 3 {
            last = last.max(a);
        }
    }
    (last / first, drift)
}

#[test]
fn reported_critical_step_is_sharp() {
    // Thick paper plate material on 8 x 8 (solved exactly by construction) and 24 x 24
    // (patch bound), thin steel plate on 8 x 8.
    let cases = [
        (square(8, 3.2), PlateMaterial::paper()),
        (square(24, 3.2), PlateMaterial::paper()),
        (square(8, 1.0), steel(0.01)),
    ];
    for (mesh, mat) in cases {
        let p = MindlinPlate::new(mesh, mat, 0.0).unwrap();
        let lam_bound = p.max_frequency_bound().powi(2);
        let lam_power = power_max_eigenvalue(&p, 4000);
        let lam_element = p.max_element_frequency().powi(2);
        println!(
            "{}x{} t = {} m: dt_crit {:.4e} s, lambda power/bound {:.5}, element/bound {:.4}",
            mesh.nx,
            mesh.ny,
            mat.thickness_m,
            p.stable_time_step(),
            lam_power / lam_bound,
            lam_element / lam_bound
        );
        assert!(
            lam_power <= lam_bound * (1.0 + 1e-9) && lam_power >= 0.98 * lam_bound,
            "{}x{} t = {} m: power-iteration lambda_max {lam_power:.6e} must lie within 2 % \
             below the bound {lam_bound:.6e}",
            mesh.nx,
            mesh.ny,
            mat.thickness_m
        );
        let (growth, _) = run_at_step_factor(p.clone(), 1.05, 3000);
        assert!(
            growth > 1e6,
            "{}x{}: at 1.05 x dt_crit the amplitude grew only {growth:.3e} times from the first \
             to the last third of the run (expected > 1e6)",
            mesh.nx,
            mesh.ny
        );
        let (growth, drift) = run_at_step_factor(p, 0.9, 3000);
        assert!(
            growth < 2.0 && drift < 1e-8,
            "{}x{}: at 0.9 x dt_crit the amplitude grew {growth:.3} times (limit 2) and the \
             conserved energy changed by {drift:.3e} (limit 1e-8)",
            mesh.nx,
            mesh.ny
        );
    }
}

fn paper_plate() -> MindlinPlate {
    let mesh = PlateMesh {
        nx: 80,
        ny: 80,
        size_m: [3.2, 3.2],
        centre_xy: [0.0, 0.0],
    };
    let mut p = MindlinPlate::new(mesh, PlateMaterial::paper(), 0.3 + 0.01).unwrap();
    for n in mesh.corner_nodes() {
        p.prescribe_velocity(n, -0.1).unwrap();
    }
    p
}

#[test]
fn paper_plate_stable_step_and_rigid_motion() {
    let mut p = paper_plate();
    assert_eq!(p.element_count(), 6400);
    assert_eq!(p.node_count(), 81 * 81);
    let mass = p.total_mass();
    assert!(
        (mass - 2000.0 * 0.6 * 3.2 * 3.2).abs() < 1e-6,
        "mass {mass} kg, expected 12288 kg"
    );
    let dt_crit = p.stable_time_step();
    // Plate wave speed sqrt(E / (rho (1 - nu^2))) across one 0.04 m element.
    let c = (100e9_f64 / (2000.0 * (1.0 - 0.09))).sqrt();
    let h_over_c = 0.04 / c;
    println!("paper plate: dt_crit = {dt_crit:.4e} s (h/c = {h_over_c:.4e} s)");
    assert!(
        dt_crit > 0.5 * h_over_c && dt_crit < 1.5 * h_over_c,
        "dt_crit {dt_crit:.4e} s, expected of the order of h/c = {h_over_c:.4e} s"
    );
    let dt = 0.9 * dt_crit;
    let steps = 1500;
    let mut worst_lag: f64 = 0.0;
    for _ in 0..steps {
        p.begin_step();
        p.set_prescribed_velocity_all(-0.1);
        p.step(dt).unwrap();
        worst_lag = worst_lag.max((p.centre_displacement() - p.corner_displacement()).abs());
    }
    let travel = p.corner_displacement();
    let expected = -0.1 * steps as f64 * dt;
    assert!(
        (travel - expected).abs() < 1e-12,
        "corner travel {travel:.6e} m, expected {expected:.6e} m"
    );
    // Started from rest, the corners jerk the plate into motion: the centre oscillates
    // about the corners in the first corner-supported mode with an amplitude of about
    // Gamma v / omega_1 (Gamma ~ 1.5 participation at the centre). Thin-plate omega_1 for
    // corner supports: 7.12 / a^2 sqrt(D / rho t) (Leissa), a little lower when thick.
    let d = PlateMaterial::paper().bending_stiffness();
    let omega1 = 7.12 / (3.2 * 3.2) * (d / (2000.0 * 0.6)).sqrt();
    let bound = 2.0 * 0.1 / omega1;
    println!("paper plate: lag {worst_lag:.3e} m, bound 2 v / omega_1 = {bound:.3e} m");
    assert!(
        worst_lag < bound && worst_lag > 0.25 * bound,
        "centre-corner lag up to {worst_lag:.3e} m, expected a transient of order v / omega_1 \
         (between {:.3e} and {bound:.3e} m) after {travel:.3e} m of travel",
        0.25 * bound
    );
    // Energy account: the driver's work is the plate's kinetic + strain energy (exactly
    // for the integrator's energy; to order omega dt for kinetic + strain).
    let e = p.kinetic_energy() + p.strain_energy();
    let h = p.integrator_energy();
    let w = p.prescribed_work();
    assert!(
        (h - w).abs() < 1e-9 * w && (e - w).abs() < 0.02 * w,
        "driver work {w:.6} J vs integrator energy {h:.6} J (limit 1e-9) and kinetic + \
         strain {e:.4} J (limit 2 %)"
    );
    // A plate that already moves with its corners moves rigidly.
    let mut q = paper_plate();
    q.set_uniform_velocity(-0.1).unwrap();
    for _ in 0..200 {
        q.begin_step();
        q.step(dt).unwrap();
    }
    let lag = (q.centre_displacement() - q.corner_displacement()).abs();
    assert!(
        lag < 1e-12,
        "rigid motion: centre-corner difference {lag:.3e} m, expected < 1e-12 m"
    );
    let z = q.lower_surface_z(q.mesh().centre_node());
    let z_expected = 0.31 - 0.3 - 0.1 * 200.0 * dt;
    assert!(
        (z - z_expected).abs() < 1e-12,
        "lower surface at {z:.9} m, expected {z_expected:.9} m"
    );
}

#[test]
fn driven_plate_energy_balance_under_load() {
    // Corners driven at -0.1 m/s against a uniform upward pressure: driver + load work is
    // kinetic + strain energy of the plate.
    let mesh = square(8, 3.2);
    let mut p = MindlinPlate::new(mesh, PlateMaterial::paper(), 0.0).unwrap();
    for n in mesh.corner_nodes() {
        p.prescribe_velocity(n, -0.1).unwrap();
    }
    p.set_uniform_velocity(-0.1).unwrap();
    let dt = 0.9 * p.stable_time_step();
    let mut reaction_sum = 0.0;
    let steps = 4000;
    for _ in 0..steps {
        p.begin_step();
        p.add_uniform_pressure(1.0e5);
        reaction_sum += p.step(dt).unwrap().reaction_z_n;
    }
    let e0 = 0.5 * p.total_mass() * 0.01;
    let e = p.integrator_energy();
    let w = p.prescribed_work() + p.external_work();
    assert!(
        (e - e0 - w).abs() < 1e-9 * e0,
        "work {w:.6e} J vs change of the integrator energy {:.6e} J (limit 1e-9 of {e0:.3e} J)",
        e - e0
    );
    let mean_reaction = reaction_sum / steps as f64;
    let load = 1.0e5 * 3.2 * 3.2;
    assert!(
        (mean_reaction + load).abs() < 0.05 * load,
        "mean reaction {mean_reaction:.4e} N, expected about {:.4e} N",
        -load
    );
}

#[test]
fn non_finite_force_is_reported_with_node_and_time() {
    let mut p = MindlinPlate::new(square(4, 1.0), steel(0.05), 0.0).unwrap();
    let dt = 0.5 * p.stable_time_step();
    p.step(dt).unwrap();
    p.begin_step();
    p.add_force(7, f64::NAN);
    match p.step(dt) {
        Err(PlateError::NonFinite {
            node,
            quantity,
            time_s,
        }) => {
            assert_eq!(node, 7, "reported node {node}, expected 7");
            assert_eq!(quantity, "external force");
            assert!((time_s - 2.0 * dt).abs() < 1e-18, "time {time_s} s");
        }
        other => panic!("expected a NonFinite error, got {other:?}"),
    }
    let msg = p.step(-1.0).unwrap_err().to_string();
    assert!(msg.contains("positive"), "{msg}");
    assert!(p.prescribe_velocity(10_000, 0.0).is_err());
}

#[test]
fn invalid_material_is_rejected_with_a_fix() {
    let mut m = steel(0.1);
    m.poisson_ratio = 0.5;
    let e = MindlinPlate::new(square(2, 1.0), m, 0.0).unwrap_err();
    assert!(e.to_string().contains("(-1, 0.5)"), "{e}");
    let mut m = steel(0.1);
    m.thickness_m = 0.0;
    assert!(MindlinPlate::new(square(2, 1.0), m, 0.0).is_err());
}

/// Reference `K u` assembled element by element from the 12 x 12 element stiffness.
fn element_by_element_forces(p: &MindlinPlate, u: &[f64]) -> Vec<f64> {
    let mesh = p.mesh();
    let ke = p.element_stiffness();
    let mut f = vec![0.0; u.len()];
    for j in 0..mesh.ny {
        for i in 0..mesh.nx {
            let nodes = mesh.element_nodes(i, j);
            for a in 0..12 {
                let ga = 3 * nodes[a / 3] + a % 3;
                for b in 0..12 {
                    f[ga] += ke[a][b] * u[3 * nodes[b / 3] + b % 3];
                }
            }
        }
    }
    f
}

#[test]
fn nodal_stencil_equals_element_assembly() {
    let shapes = [(1, 1), (1, 3), (3, 1), (2, 2), (5, 3), (64, 40)];
    for (nx, ny) in shapes {
        let mesh = PlateMesh {
            nx,
            ny,
            size_m: [1.3, 0.7],
            centre_xy: [0.0, 0.0],
        };
        let p = MindlinPlate::new(mesh, steel(0.05), 0.0).unwrap();
        let n = p.displacements().len();
        let u: Vec<f64> = (0..n)
            .map(|k| ((k * 7919) % 1013) as f64 / 1013.0 - 0.5)
            .collect();
        let mut f = vec![0.0; n];
        p.internal_forces_into(&u, &mut f).unwrap();
        let r = element_by_element_forces(&p, &u);
        let scale = r.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
        let diff = f
            .iter()
            .zip(&r)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            diff < 1e-12 * scale,
            "{nx}x{ny}: stencil and element assembly differ by {diff:.3e} (scale {scale:.3e})"
        );
    }
}

#[test]
#[ignore = "timing probe, run by hand"]
fn paper_plate_step_cost() {
    // Best of several short runs (the machine is shared).
    let mut p = paper_plate();
    let dt = 0.9 * p.stable_time_step();
    let n = p.displacements().len();
    let u: Vec<f64> = (0..n).map(|k| (k % 17) as f64 * 1e-6).collect();
    let mut f = vec![0.0; n];
    let (mut best_step, mut best_kernel) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..10 {
        let t = std::time::Instant::now();
        for _ in 0..200 {
            p.begin_step();
            p.step(dt).unwrap();
        }
        best_step = best_step.min(t.elapsed().as_secs_f64() / 200.0);
        let t = std::time::Instant::now();
        for _ in 0..200 {
            p.internal_forces_into(&u, &mut f).unwrap();
        }
        best_kernel = best_kernel.min(t.elapsed().as_secs_f64() / 200.0);
    }
    println!(
        "paper plate step: {:.1} us ({:.1} ns per element), of which K u {:.1} us",
        best_step * 1e6,
        best_step * 1e9 / 6400.0,
        best_kernel * 1e6
    );
}

/// The step in two halves (the internal forces formed first, as beside the contact pass)
/// is the one-piece step bit for bit, with a load and a driven corner, over many steps.
#[test]
fn step_in_two_halves_equals_the_one_piece_step() {
    let mut a = MindlinPlate::new(square(6, 1.0), steel(0.05), 0.0).unwrap();
    hard_simple_support(&mut a);
    a.prescribe_velocity(0, -0.2).unwrap();
    let mut b = a.clone();
    let dt = 0.5 * a.stable_time_step();
    let mut f = Vec::new();
    for k in 0..200 {
        let load = 1.0e4 * (1.0 + (k as f64 * 0.1).sin());
        for p in [&mut a, &mut b] {
            p.begin_step();
            p.add_force(17, load);
        }
        b.internal_forces_of_step(&mut f);
        let (sa, sb) = (
            a.step(dt).unwrap(),
            b.step_with_internal(dt, &mut f).unwrap(),
        );
        assert_eq!(sa, sb, "step {k}: reaction and work");
    }
    assert!(a.centre_displacement() != 0.0, "the plate moves");
    assert_eq!(a.centre_displacement(), b.centre_displacement());
    assert_eq!(a.integrator_energy(), b.integrator_energy());
    assert_eq!(a.external_work(), b.external_work());
    let mut short = vec![0.0; 3];
    let msg = b
        .step_with_internal(dt, &mut short)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("internal forces"), "{msg}");
}
