//! Rigid crushing plate: a flat rectangle that moves along z at its prescribed velocity.
//! The driver's reaction is the force that keeps it on that motion.

use super::error::PlateError;
use super::mindlin::StepInfo;

/// A rigid plate, lower surface horizontal, moving along z only.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidPlate {
    size_m: [f64; 2],
    centre_xy: [f64; 2],
    z_lower_m: f64,
    z_lower0_m: f64,
    mass_kg: f64,
    vz_m_s: f64,
    presc_vz_m_s: f64,
    force_z_n: f64,
    time_s: f64,
    prescribed_work_j: f64,
    external_work_j: f64,
}

impl RigidPlate {
    /// A plate of `size_m` (x, y; m) centred at `centre_xy` (m) with its lower surface at
    /// `z_lower_m` (m), mass `mass_kg` (kg, for the inertial part of the reaction), at rest.
    pub fn new(
        size_m: [f64; 2],
        centre_xy: [f64; 2],
        z_lower_m: f64,
        mass_kg: f64,
    ) -> Result<Self, PlateError> {
        for s in size_m {
            if !(s.is_finite() && s > 0.0) {
                return Err(PlateError::InvalidMesh(format!(
                    "rigid plate size must be positive and finite in m, got {size_m:?}"
                )));
            }
        }
        for (what, v) in [
            ("rigid plate centre", centre_xy[0]),
            ("rigid plate centre", centre_xy[1]),
            ("rigid plate lower surface z", z_lower_m),
        ] {
            if !v.is_finite() {
                return Err(PlateError::NonFiniteInput { what, value: v });
            }
        }
        if !(mass_kg.is_finite() && mass_kg >= 0.0) {
            return Err(PlateError::InvalidMaterial(format!(
                "rigid plate mass must be finite and >= 0 kg, got {mass_kg}"
            )));
        }
        Ok(Self {
            size_m,
            centre_xy,
            z_lower_m,
            z_lower0_m: z_lower_m,
            mass_kg,
            vz_m_s: 0.0,
            presc_vz_m_s: 0.0,
            force_z_n: 0.0,
            time_s: 0.0,
            prescribed_work_j: 0.0,
            external_work_j: 0.0,
        })
    }

    /// True when (x, y) (m) lies on the plate (boundary included).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        (x - self.centre_xy[0]).abs() <= 0.5 * self.size_m[0]
            && (y - self.centre_xy[1]).abs() <= 0.5 * self.size_m[1]
    }

    /// Plate size (x, y), m.
    pub fn size(&self) -> [f64; 2] {
        self.size_m
    }

    /// Plate centre (x, y), m.
    pub fn centre_xy(&self) -> [f64; 2] {
        self.centre_xy
    }

    /// z of the lower surface, m.
    pub fn lower_surface_z(&self) -> f64 {
        self.z_lower_m
    }

    /// Travel along z since the start (m, along +z).
    pub fn displacement(&self) -> f64 {
        self.z_lower_m - self.z_lower0_m
    }

    /// Velocity along z at the last half step, m/s.
    pub fn velocity_z(&self) -> f64 {
        self.vz_m_s
    }

    /// Mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.mass_kg
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.time_s
    }

    /// Sets the prescribed z-velocity (m/s) for the coming steps.
    pub fn set_prescribed_velocity_all(&mut self, vz_m_s: f64) {
        self.presc_vz_m_s = vz_m_s;
    }

    /// Initial condition: the plate already moves at `vz_m_s` (no start-up jerk).
    pub fn set_uniform_velocity(&mut self, vz_m_s: f64) -> Result<(), PlateError> {
        if !vz_m_s.is_finite() {
            return Err(PlateError::NonFiniteInput {
                what: "rigid plate velocity",
                value: vz_m_s,
            });
        }
        self.vz_m_s = vz_m_s;
        self.presc_vz_m_s = vz_m_s;
        Ok(())
    }

    /// Adds an external z-force (N) for the coming step.
    #[inline]
    pub fn add_force(&mut self, fz_n: f64) {
        self.force_z_n += fz_n;
    }

    /// External z-force accumulated for the coming step, N.
    pub fn external_force(&self) -> f64 {
        self.force_z_n
    }

    /// Zeroes the external force.
    pub fn begin_step(&mut self) {
        self.force_z_n = 0.0;
    }

    /// Moves the plate by one step at its prescribed velocity. The reaction is the force
    /// the driver applies: `m (v_new - v_old) / dt - F_ext`.
    pub fn step(&mut self, dt_s: f64) -> Result<StepInfo, PlateError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(PlateError::InvalidTimeStep(dt_s));
        }
        let v_old = self.vz_m_s;
        let v_new = self.presc_vz_m_s;
        let f = self.force_z_n;
        let reaction = self.mass_kg * (v_new - v_old) / dt_s - f;
        let v_mid = 0.5 * (v_old + v_new);
        self.vz_m_s = v_new;
        self.z_lower_m += v_new * dt_s;
        self.time_s += dt_s;
        if !(self.z_lower_m.is_finite() && reaction.is_finite()) {
            return Err(PlateError::NonFinite {
                node: 0,
                quantity: if f.is_finite() {
                    "rigid plate position"
                } else {
                    "external force"
                },
                time_s: self.time_s,
            });
        }
        let presc_work = reaction * v_mid * dt_s;
        let ext_work = f * v_mid * dt_s;
        self.prescribed_work_j += presc_work;
        self.external_work_j += ext_work;
        Ok(StepInfo {
            time_s: self.time_s,
            reaction_z_n: reaction,
            prescribed_work_j: presc_work,
            external_work_j: ext_work,
        })
    }

    /// Kinetic energy `1/2 m v^2`, J.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.mass_kg * self.vz_m_s * self.vz_m_s
    }

    /// Cumulative work of the driver, J.
    pub fn prescribed_work(&self) -> f64 {
        self.prescribed_work_j
    }

    /// Cumulative work of the external forces, J.
    pub fn external_work(&self) -> f64 {
        self.external_work_j
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_at_its_velocity_and_reacts_to_the_load() {
        let mut p = RigidPlate::new([1.0, 1.0], [0.0, 0.0], 0.5, 100.0).unwrap();
        p.set_prescribed_velocity_all(-0.1);
        let dt = 1e-3;
        let mut first = None;
        for k in 0..1000 {
            p.begin_step();
            p.add_force(2.0e3);
            p.add_force(1.0e3);
            let info = p.step(dt).unwrap();
            if k == 0 {
                first = Some(info);
            } else {
                assert!(
                    (info.reaction_z_n + 3.0e3).abs() < 1e-9,
                    "steady reaction {} N, expected -3000 N",
                    info.reaction_z_n
                );
            }
        }
        // First step: also the impulse that starts the 100 kg plate: 100 * -0.1 / 1e-3.
        let r0 = first.unwrap().reaction_z_n;
        assert!(
            (r0 - (-1.0e4 - 3.0e3)).abs() < 1e-6,
            "start-up reaction {r0} N, expected -13000 N"
        );
        assert!(
            (p.displacement() + 0.1).abs() < 1e-12,
            "travel {} m, expected -0.1 m",
            p.displacement()
        );
        // Work balance: driver + load = kinetic energy.
        let bal = p.prescribed_work() + p.external_work() - p.kinetic_energy();
        assert!(
            bal.abs() < 1e-9,
            "work balance residual {bal} J, expected 0"
        );
        assert!(p.contains(0.5, -0.5) && !p.contains(0.51, 0.0));
    }

    #[test]
    fn non_finite_force_is_reported() {
        let mut p = RigidPlate::new([1.0, 1.0], [0.0, 0.0], 0.5, 1.0).unwrap();
        p.add_force(f64::NAN);
        let e = p.step(1e-3).unwrap_err();
        assert!(e.to_string().contains("external force"), "{e}");
        assert!(RigidPlate::new([0.0, 1.0], [0.0, 0.0], 0.0, 1.0).is_err());
    }
}
