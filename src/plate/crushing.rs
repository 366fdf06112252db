//! One interface for the two kinds of crushing plate, so contact and the patch do not care
//! which one they drive.

use super::error::PlateError;
use super::mindlin::{MindlinPlate, StepInfo};
use super::rigid::RigidPlate;

/// A point of the plate's lower surface found by [`CrushingPlate::locate`]: the nodes that
/// carry it and their bilinear weights (a rigid plate uses node 0 with weight 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Node ids (element order).
    pub nodes: [usize; 4],
    /// Bilinear weights, non-negative, sum 1.
    pub weights: [f64; 4],
}

/// What the contact and the driver need from a crushing plate.
pub trait CrushingPlate {
    /// The lower-surface point above (x, y) (m), or `None` off the plate.
    fn locate(&self, x: f64, y: f64) -> Option<SurfacePoint>;
    /// z of the lower surface at a located point, m.
    fn lower_surface_z_at(&self, p: &SurfacePoint) -> f64;
    /// z-velocity of the lower surface at a located point, m/s.
    fn velocity_z_at(&self, p: &SurfacePoint) -> f64;
    /// Adds a z-force (N) at a located point for the coming step.
    fn add_force_at(&mut self, p: &SurfacePoint, fz_n: f64);
    /// Zeroes the external forces.
    fn begin_step(&mut self);
    /// Advances one step of `dt_s` (s).
    fn step(&mut self, dt_s: f64) -> Result<StepInfo, PlateError>;
    /// The first half of [`CrushingPlate::step`]: the internal forces of the coming step
    /// from the current displacements into `f` (resized; empty for a rigid plate). It only
    /// reads the plate, so it can run beside the contact pass.
    fn internal_forces_of_step(&self, f: &mut Vec<f64>);
    /// The second half of [`CrushingPlate::step`], with the internal forces `f` of
    /// [`CrushingPlate::internal_forces_of_step`] (their buffer is swapped with the plate's).
    fn step_with_internal(&mut self, dt_s: f64, f: &mut Vec<f64>) -> Result<StepInfo, PlateError>;
    /// Sets the driven z-velocity (m/s) for the coming steps.
    fn set_prescribed_velocity_all(&mut self, vz_m_s: f64);
    /// Critical step with safety factor 1 (s); infinite for a rigid plate.
    fn stable_time_step(&self) -> f64;
    /// Kinetic energy, J.
    fn kinetic_energy(&self) -> f64;
    /// Strain energy, J (0 for a rigid plate).
    fn strain_energy(&self) -> f64;
    /// Travel of the driven points (corners of an elastic plate), m along +z.
    fn driven_displacement(&self) -> f64;
    /// Deflection at the plate centre, m along +z.
    fn centre_displacement(&self) -> f64;
    /// Mass, kg.
    fn total_mass(&self) -> f64;
    /// Cumulative work of the driver, J.
    fn prescribed_work(&self) -> f64;
    /// Cumulative work of the external (contact) forces, J.
    fn external_work(&self) -> f64;
}

impl CrushingPlate for MindlinPlate {
    fn locate(&self, x: f64, y: f64) -> Option<SurfacePoint> {
        self.mesh()
            .locate(x, y)
            .map(|(nodes, weights)| SurfacePoint { nodes, weights })
    }
    fn lower_surface_z_at(&self, p: &SurfacePoint) -> f64 {
        MindlinPlate::lower_surface_z_at(self, &p.nodes, &p.weights)
    }
    fn velocity_z_at(&self, p: &SurfacePoint) -> f64 {
        MindlinPlate::velocity_z_at(self, &p.nodes, &p.weights)
    }
    fn add_force_at(&mut self, p: &SurfacePoint, fz_n: f64) {
        MindlinPlate::add_force_at(self, &p.nodes, &p.weights, fz_n)
    }
    fn begin_step(&mut self) {
        MindlinPlate::begin_step(self)
    }
    fn step(&mut self, dt_s: f64) -> Result<StepInfo, PlateError> {
        MindlinPlate::step(self, dt_s)
    }
    fn internal_forces_of_step(&self, f: &mut Vec<f64>) {
        MindlinPlate::internal_forces_of_step(self, f)
    }
    fn step_with_internal(&mut self, dt_s: f64, f: &mut Vec<f64>) -> Result<StepInfo, PlateError> {
        MindlinPlate::step_with_internal(self, dt_s, f)
    }
    fn set_prescribed_velocity_all(&mut self, vz_m_s: f64) {
        MindlinPlate::set_prescribed_velocity_all(self, vz_m_s)
    }
    fn stable_time_step(&self) -> f64 {
        MindlinPlate::stable_time_step(self)
    }
    fn kinetic_energy(&self) -> f64 {
        MindlinPlate::kinetic_energy(self)
    }
    fn strain_energy(&self) -> f64 {
        MindlinPlate::strain_energy(self)
    }
    fn driven_displacement(&self) -> f64 {
        self.corner_displacement()
    }
    fn centre_displacement(&self) -> f64 {
        MindlinPlate::centre_displacement(self)
    }
    fn total_mass(&self) -> f64 {
        MindlinPlate::total_mass(self)
    }
    fn prescribed_work(&self) -> f64 {
        MindlinPlate::prescribed_work(self)
    }
    fn external_work(&self) -> f64 {
        MindlinPlate::external_work(self)
    }
}

impl CrushingPlate for RigidPlate {
    fn locate(&self, x: f64, y: f64) -> Option<SurfacePoint> {
        self.contains(x, y).then_some(SurfacePoint {
            nodes: [0; 4],
            weights: [1.0, 0.0, 0.0, 0.0],
        })
    }
    fn lower_surface_z_at(&self, _p: &SurfacePoint) -> f64 {
        self.lower_surface_z()
    }
    fn velocity_z_at(&self, _p: &SurfacePoint) -> f64 {
        self.velocity_z()
    }
    fn add_force_at(&mut self, _p: &SurfacePoint, fz_n: f64) {
        self.add_force(fz_n)
    }
    fn begin_step(&mut self) {
        RigidPlate::begin_step(self)
    }
    fn step(&mut self, dt_s: f64) -> Result<StepInfo, PlateError> {
        RigidPlate::step(self, dt_s)
    }
    fn internal_forces_of_step(&self, f: &mut Vec<f64>) {
        f.clear();
    }
    fn step_with_internal(&mut self, dt_s: f64, _f: &mut Vec<f64>) -> Result<StepInfo, PlateError> {
        RigidPlate::step(self, dt_s)
    }
    fn set_prescribed_velocity_all(&mut self, vz_m_s: f64) {
        RigidPlate::set_prescribed_velocity_all(self, vz_m_s)
    }
    fn stable_time_step(&self) -> f64 {
        f64::INFINITY
    }
    fn kinetic_energy(&self) -> f64 {
        RigidPlate::kinetic_energy(self)
    }
    fn strain_energy(&self) -> f64 {
        0.0
    }
    fn driven_displacement(&self) -> f64 {
        self.displacement()
    }
    fn centre_displacement(&self) -> f64 {
        self.displacement()
    }
    fn total_mass(&self) -> f64 {
        RigidPlate::total_mass(self)
    }
    fn prescribed_work(&self) -> f64 {
        RigidPlate::prescribed_work(self)
    }
    fn external_work(&self) -> f64 {
        RigidPlate::external_work(self)
    }
}

/// Either kind of crushing plate, chosen by the scenario (`kind = "elastic" | "rigid"`).
#[derive(Clone, Debug)]
pub enum Plate {
    /// Elastic Mindlin plate with corners driven.
    Elastic(Box<MindlinPlate>),
    /// Rigid plate driven as a whole.
    Rigid(RigidPlate),
}

macro_rules! delegate {
    ($self:ident, $p:ident => $e:expr) => {
        match $self {
            Plate::Elastic($p) => {
                let $p = &**$p;
                $e
            }
            Plate::Rigid($p) => $e,
        }
    };
    (mut $self:ident, $p:ident => $e:expr) => {
        match $self {
            Plate::Elastic($p) => {
                let $p = &mut **$p;
                $e
            }
            Plate::Rigid($p) => $e,
        }
    };
}

impl CrushingPlate for Plate {
    fn locate(&self, x: f64, y: f64) -> Option<SurfacePoint> {
        delegate!(self, p => CrushingPlate::locate(p, x, y))
    }
    fn lower_surface_z_at(&self, sp: &SurfacePoint) -> f64 {
        delegate!(self, p => CrushingPlate::lower_surface_z_at(p, sp))
    }
    fn velocity_z_at(&self, sp: &SurfacePoint) -> f64 {
        delegate!(self, p => CrushingPlate::velocity_z_at(p, sp))
    }
    fn add_force_at(&mut self, sp: &SurfacePoint, fz_n: f64) {
        delegate!(mut self, p => CrushingPlate::add_force_at(p, sp, fz_n))
    }
    fn begin_step(&mut self) {
        delegate!(mut self, p => CrushingPlate::begin_step(p))
    }
    fn step(&mut self, dt_s: f64) -> Result<StepInfo, PlateError> {
        delegate!(mut self, p => CrushingPlate::step(p, dt_s))
    }
    fn internal_forces_of_step(&self, f: &mut Vec<f64>) {
        delegate!(self, p => CrushingPlate::internal_forces_of_step(p, f))
    }
    fn step_with_internal(&mut self, dt_s: f64, f: &mut Vec<f64>) -> Result<StepInfo, PlateError> {
        delegate!(mut self, p => CrushingPlate::step_with_internal(p, dt_s, f))
    }
    fn set_prescribed_velocity_all(&mut self, vz_m_s: f64) {
        delegate!(mut self, p => CrushingPlate::set_prescribed_velocity_all(p, vz_m_s))
    }
    fn stable_time_step(&self) -> f64 {
        delegate!(self, p => CrushingPlate::stable_time_step(p))
    }
    fn kinetic_energy(&self) -> f64 {
        delegate!(self, p => CrushingPlate::kinetic_energy(p))
    }
    fn strain_energy(&self) -> f64 {
        delegate!(self, p => CrushingPlate::strain_energy(p))
    }
    fn driven_displacement(&self) -> f64 {
        delegate!(self, p => CrushingPlate::driven_displacement(p))
    }
    fn centre_displacement(&self) -> f64 {
        delegate!(self, p => CrushingPlate::centre_displacement(p))
    }
    fn total_mass(&self) -> f64 {
        delegate!(self, p => CrushingPlate::total_mass(p))
    }
    fn prescribed_work(&self) -> f64 {
        delegate!(self, p => CrushingPlate::prescribed_work(p))
    }
    fn external_work(&self) -> f64 {
        delegate!(self, p => CrushingPlate::external_work(p))
    }
}

#[cfg(test)]
mod tests {
    use super::super::{PlateMaterial, PlateMesh};
    use super::*;

    #[test]
    fn both_kinds_answer_through_the_trait() {
        let mesh = PlateMesh {
            nx: 4,
            ny: 4,
            size_m: [1.0, 1.0],
            centre_xy: [0.0, 0.0],
        };
        let mut elastic = MindlinPlate::new(mesh, PlateMaterial::paper(), 1.0).unwrap();
        for n in mesh.corner_nodes() {
            elastic.prescribe_velocity(n, -0.1).unwrap();
        }
        elastic.set_uniform_velocity(-0.1).unwrap();
        let plates = [
            Plate::Elastic(Box::new(elastic)),
            Plate::Rigid(RigidPlate::new([1.0, 1.0], [0.0, 0.0], 0.7, 1200.0).unwrap()),
        ];
        for mut p in plates {
            p.set_prescribed_velocity_all(-0.1);
            let sp = p.locate(0.1, 0.2).expect("on the plate");
            let z0 = p.lower_surface_z_at(&sp);
            assert!(
                (z0 - 0.7).abs() < 1e-12,
                "lower surface {z0} m, expected 0.7 m"
            );
            assert!(p.locate(0.6, 0.0).is_none());
            for _ in 0..10 {
                p.begin_step();
                p.step(1e-6).unwrap();
            }
            let travel = p.driven_displacement();
            assert!(
                (travel + 1e-6).abs() < 1e-15,
                "travel {travel} m, expected -1e-6 m"
            );
            assert!(
                (p.total_mass() - 1200.0).abs() < 1e-9,
                "mass {} kg, expected 1200 kg",
                p.total_mass()
            );
        }
    }
}
