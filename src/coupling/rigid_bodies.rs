//! The ship and the ice mass as two rapier3d-f64 rigid bodies driven by the patch load.
//!
//! # Model
//! - Two dynamic rapier bodies without colliders: the bodies never collide with each other
//!   in rapier; the process-surface patch (FEM) supplies the contact force. Mass and
//!   principal inertia are set directly (`MassProperties`), the centre of mass is the body
//!   origin.
//! - No gravity: over the short impact (well under a second) gravity and buoyancy balance
//!   for a floating body, and the heave / pitch restoring forces of the waterplane are
//!   negligible next to the ice load. Hydrodynamic damping is left out as well (no
//!   `linear_damping` / `angular_damping`).
//! - Bodies never sleep, CCD is off (`max_ccd_substeps = 0`, no colliders), the angular
//!   speed cap is lifted, gyroscopic torques are on (Euler's equations), and the solver
//!   runs one substep per step (`num_solver_iterations = 1`): with no constraints rapier
//!   only integrates the user forces, which is then plain symplectic Euler,
//!   `v += dt M^-1 F`, `x += dt v`.
//! - The patch frame is attached to the ice: the site, the normal `n` and the tangent axes
//!   `t1, t2` ([`super::tangent_axes`]) are stored in ice body coordinates and move with
//!   the ice. The hull point is the ship material point that coincides with the site at
//!   the start; [`RigidBodyPair::approach_m`] is its approach towards the site along `-n`.
//!
//! # Hull friction
//! With a Coulomb coefficient `mu` ([`RigidBodyPair::set_friction`]) the contact also
//! carries a tangential force against the relative sliding of hull and ice at the contact
//! point. Each step it is the impulse that stops the sliding within the step, at most
//! `mu F dt` (stick or slip, never a reversal): `J = min(mu F dt, |v_t| / w_t)` along
//! `-v_t / |v_t|` on the ship and the opposite on the ice, `w_t` the pair's compliance
//! along that direction at the point (both bodies' translation, with the added mass, and
//! rotation). The energy it takes out, `J (v_t + v_t') / 2` per step with the sliding
//! speeds before and after, is kept as [`RigidBodyPair::friction_work_j`].
//!
//! # Added mass
//! The hydrodynamic added mass `a_n M` acts on translation along the impact normal only,
//! so a body's translational inertia is anisotropic: `M_t = M (I + a_n e e^T)` with `e`
//! the initial impact normal (fixed in the world over the short impact; the bodies turn
//! by a fraction of a degree). Rapier has isotropic mass, so the rapier body keeps its dry
//! mass `M` and receives the *equivalent* force `M M_t^-1 F = F - a_n/(1+a_n) (F.e) e`
//! at the centre of mass: the normal acceleration is `F.e / (M (1 + a_n))`, the tangential
//! one `F_t / M`, exactly as with the anisotropic mass. The moment `r x F` of the *full*
//! load is applied separately as a torque (the added mass does not change the rotational
//! inertia; added moments of inertia are not modelled). The momentum and kinetic energy
//! reported include the added mass ("virtual" momentum `M v + a_n M (v.e) e`), so with
//! equal and opposite loads the total momentum is conserved to rounding. Not modelled:
//! the Munk moment of the added mass (a body with added mass moving obliquely to `e`
//! feels a small torque) and the frequency dependence of the added mass.

use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::prelude::{
    MassProperties, PhysicsWorld, Pose, RigidBodyBuilder, RigidBodyHandle,
};

use super::body::{rpy_deg_from_rotation, tangent_axes_v, v3, world_inertia, world_inv_inertia};
use super::{BodySpec, CouplingError, ImpactGeometry};

/// What the process-surface patch gives back each step (from the FEM, in the patch frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PatchLoad {
    /// Compressive contact force along the normal (N), >= 0. It pushes the ice along `-n`
    /// and the ship along `+n`.
    pub force_n: f64,
    /// Contact centroid in the patch tangent plane `(t1, t2)` relative to the site (m).
    pub centroid_offset_m: [f64; 2],
}

/// The state of one body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Centre of mass, world (m).
    pub position_m: [f64; 3],
    /// Orientation `[roll, pitch, yaw]` (degrees), same convention as [`BodySpec`].
    pub orientation_deg: [f64; 3],
    /// Velocity of the centre of mass, world (m/s).
    pub velocity_m_s: [f64; 3],
    /// Angular velocity, world (rad/s).
    pub angular_velocity_rad_s: [f64; 3],
}

/// The current patch frame in world coordinates (it moves with the ice).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactFrame {
    /// The impact site on the ice (m).
    pub site_m: [f64; 3],
    /// Outward normal of the ice (patch `+z`).
    pub normal: [f64; 3],
    /// Patch `x` axis.
    pub t1: [f64; 3],
    /// Patch `y` axis.
    pub t2: [f64; 3],
}

/// Dry mass, added-mass fraction and principal inertia of one body.
#[derive(Debug, Clone, Copy)]
struct BodyAux {
    mass_kg: f64,
    added: f64,
    inertia: DVec3,
}

/// Ship and ice as two rapier rigid bodies coupled through the patch load.
///
/// Holds a rapier `PhysicsWorld` (rigid-body and collider sets, integration parameters,
/// physics pipeline, island manager, broad and narrow phase, joint sets, CCD solver) with
/// the two body handles, and the patch frame attached to the ice. See the module docs for
/// the model (no colliders, no gravity, added mass along the normal).
pub struct RigidBodyPair {
    world: PhysicsWorld,
    ship: RigidBodyHandle,
    ice: RigidBodyHandle,
    ship_aux: BodyAux,
    ice_aux: BodyAux,
    /// Direction of the added mass (initial impact normal, world, fixed).
    added_dir: DVec3,
    /// Site, normal, tangents in ice body coordinates.
    site_ice: DVec3,
    normal_ice: DVec3,
    t1_ice: DVec3,
    t2_ice: DVec3,
    /// Hull point (ship material point at the site at t = 0), ship body coordinates.
    hull_ship: DVec3,
    /// Initial relative rotation `R_ice^-1 R_ship`.
    rel_rot0: DQuat,
    dt_s: f64,
    /// Steps taken (the time is `steps * dt_s`, free of summation drift, while the step
    /// stays constant; `time_offset_s` holds the time reached before the last change).
    steps: u64,
    time_offset_s: f64,
    /// Coulomb friction coefficient hull-ice.
    friction: f64,
    /// Energy dissipated by friction so far, J.
    friction_j: f64,
    /// Tangential (friction) impulse on the ship so far, world (N s).
    friction_impulse: DVec3,
}

impl std::fmt::Debug for RigidBodyPair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RigidBodyPair")
            .field("time_s", &self.time_s())
            .field("dt_s", &self.dt_s)
            .field("ship", &self.ship_state())
            .field("ice", &self.ice_state())
            .finish()
    }
}

fn build_body(spec: &BodySpec) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .pose(Pose::from_parts(v3(spec.position_m), spec.rotation()))
        .linvel(v3(spec.velocity_m_s))
        .angvel(v3(spec.angular_velocity_rad_s))
        .additional_mass_properties(MassProperties::new(
            DVec3::ZERO,
            spec.mass_kg,
            v3(spec.inertia_kg_m2),
        ))
        .gravity_scale(0.0)
        .linear_damping(0.0)
        .angular_damping(0.0)
        .can_sleep(false)
        .ccd_enabled(false)
        .allow_fast_rotation(true)
        .gyroscopic_forces_enabled(true)
}

impl RigidBodyPair {
    /// Builds the rapier world with the two bodies at their initial states.
    ///
    /// `geom` is the impact site (world) with the ice's outward normal; it must lie in
    /// front of the ice's centre of mass (`(site - x_ice) . n > 0`, true for any convex
    /// ice body). `dt_s` is the rigid-body step (s), typically the FEM step.
    pub fn new(
        ship: &BodySpec,
        ice: &BodySpec,
        geom: &ImpactGeometry,
        dt_s: f64,
    ) -> Result<Self, CouplingError> {
        ship.validate("ship")?;
        ice.validate("ice")?;
        let (site, n) = geom.checked()?;
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(CouplingError::InvalidTimeStep(dt_s));
        }
        let ice_com = v3(ice.position_m);
        if (site - ice_com).dot(n) <= 0.0 {
            return Err(CouplingError::InvalidGeometry(format!(
                "the normal {:?} points into the ice (the site {:?} is not in front of the ice's \
                 centre of mass {:?} along it): give the ice's outward normal, towards the ship",
                geom.normal, geom.site_m, ice.position_m
            )));
        }

        let mut world = PhysicsWorld::new();
        world.gravity = DVec3::ZERO;
        let p = &mut world.integration_parameters;
        p.dt = dt_s;
        p.num_solver_iterations = 1;
        p.max_ccd_substeps = 0;
        // Lift the 400 m/s speed cap (a safety net for games) well out of the way.
        p.normalized_max_linear_velocity = 1e6;

        let ship_h = world.insert_body(build_body(ship));
        let ice_h = world.insert_body(build_body(ice));

        let q_ship = ship.rotation();
        let q_ice = ice.rotation();
        let (t1, t2) = tangent_axes_v(n);
        let inv_ice = q_ice.inverse();
        Ok(Self {
            world,
            ship: ship_h,
            ice: ice_h,
            ship_aux: BodyAux {
                mass_kg: ship.mass_kg,
                added: ship.added_mass,
                inertia: v3(ship.inertia_kg_m2),
            },
            ice_aux: BodyAux {
                mass_kg: ice.mass_kg,
                added: ice.added_mass,
                inertia: v3(ice.inertia_kg_m2),
            },
            added_dir: n,
            site_ice: inv_ice * (site - ice_com),
            normal_ice: inv_ice * n,
            t1_ice: inv_ice * t1,
            t2_ice: inv_ice * t2,
            hull_ship: q_ship.inverse() * (site - v3(ship.position_m)),
            rel_rot0: inv_ice * q_ship,
            dt_s,
            steps: 0,
            time_offset_s: 0.0,
            friction: 0.0,
            friction_j: 0.0,
            friction_impulse: DVec3::ZERO,
        })
    }

    /// Sets the Coulomb friction coefficient between hull and ice, in [0, 1] (default 0).
    pub fn set_friction(&mut self, mu: f64) -> Result<(), CouplingError> {
        if !(mu.is_finite() && (0.0..=1.0).contains(&mu)) {
            return Err(CouplingError::InvalidParameter(format!(
                "friction coefficient {mu} must be in [0, 1]"
            )));
        }
        self.friction = mu;
        Ok(())
    }

    /// Energy dissipated by hull friction so far, J (>= 0).
    pub fn friction_work_j(&self) -> f64 {
        self.friction_j
    }

    /// Relative sliding velocity of the hull over the ice at the site now, world (m/s).
    pub fn sliding_velocity_m_s(&self) -> [f64; 3] {
        let (site, n) = self.site_and_normal();
        self.sliding_velocity(site, n).to_array()
    }

    /// Friction impulse on the ship so far, world (N s); the ice received the opposite.
    pub fn friction_impulse_ns(&self) -> [f64; 3] {
        self.friction_impulse.to_array()
    }

    /// Relative sliding velocity of the hull over the ice at `point` (world), m/s: the
    /// part of `v_ship - v_ice` there that is tangent to `n`.
    fn sliding_velocity(&self, point: DVec3, n: DVec3) -> DVec3 {
        let v = self.velocity_at(self.ship, point) - self.velocity_at(self.ice, point);
        v - n * v.dot(n)
    }

    /// One body's compliance (1/kg) along the unit direction `d` at `point`: translation
    /// with the added mass along the normal, and rotation.
    fn compliance_along(&self, h: RigidBodyHandle, aux: &BodyAux, point: DVec3, d: DVec3) -> f64 {
        let rb = &self.world.bodies[h];
        let de = d.dot(self.added_dir);
        let translation = (1.0 - aux.added / (1.0 + aux.added) * de * de) / aux.mass_kg;
        let rd = (point - rb.position().translation).cross(d);
        translation + rd.dot(world_inv_inertia(rb.position().rotation, aux.inertia) * rd)
    }

    fn pose(&self, h: RigidBodyHandle) -> Pose {
        *self.world.bodies[h].position()
    }

    /// Current site (world) and unit normal.
    fn site_and_normal(&self) -> (DVec3, DVec3) {
        let ice = self.pose(self.ice);
        (
            ice.transform_point(self.site_ice),
            ice.rotation * self.normal_ice,
        )
    }

    /// The current patch frame (site, normal, tangents) in world coordinates.
    pub fn contact_frame(&self) -> ContactFrame {
        let ice = self.pose(self.ice);
        ContactFrame {
            site_m: ice.transform_point(self.site_ice).to_array(),
            normal: (ice.rotation * self.normal_ice).to_array(),
            t1: (ice.rotation * self.t1_ice).to_array(),
            t2: (ice.rotation * self.t2_ice).to_array(),
        }
    }

    fn velocity_at(&self, h: RigidBodyHandle, p: DVec3) -> DVec3 {
        let rb = &self.world.bodies[h];
        rb.linvel() + rb.angvel().cross(p - rb.position().translation)
    }

    /// Relative approach speed along the normal at the site (m/s), > 0 while the hull
    /// closes on the ice: `(v_ship(site) - v_ice(site)) . (-n)`.
    pub fn approach_speed(&self) -> f64 {
        let (site, n) = self.site_and_normal();
        (self.velocity_at(self.ship, site) - self.velocity_at(self.ice, site)).dot(-n)
    }

    /// Approach of the hull point towards the site along `-n` since the start (m): the
    /// rigid-body indentation that drives the plate (`> 0` when the hull has moved into
    /// the ice). The hull point is the ship material point at the site at `t = 0`.
    pub fn approach_m(&self) -> f64 {
        let (site, n) = self.site_and_normal();
        let hull = self.pose(self.ship).transform_point(self.hull_ship);
        (hull - site).dot(-n)
    }

    /// Equivalent force on a body's centre of mass that gives the acceleration of the
    /// anisotropic (added-mass) translational inertia with the dry rapier mass.
    fn equivalent_force(&self, aux: &BodyAux, f: DVec3) -> DVec3 {
        let e = self.added_dir;
        f - e * (f.dot(e) * aux.added / (1.0 + aux.added))
    }

    /// Applies the patch load for one step and advances the world by `dt_s`.
    ///
    /// The load acts at the contact point `site + c1 t1 + c2 t2` (ice-attached frame):
    /// `-F n` on the ice, `+F n` on the ship, each with its moment about the body's centre
    /// of mass. The load is held constant over the step.
    pub fn step(&mut self, load: &PatchLoad) -> Result<(), CouplingError> {
        let f = load.force_n;
        if !(f.is_finite() && f >= 0.0) {
            return Err(CouplingError::InvalidLoad(format!(
                "force_n = {f} must be finite and >= 0 (compressive contact force)"
            )));
        }
        let [c1, c2] = load.centroid_offset_m;
        if !(c1.is_finite() && c2.is_finite()) {
            return Err(CouplingError::InvalidLoad(format!(
                "centroid_offset_m = {:?} must be finite",
                load.centroid_offset_m
            )));
        }
        let ice_pose = self.pose(self.ice);
        let point = ice_pose.transform_point(self.site_ice + self.t1_ice * c1 + self.t2_ice * c2);
        let n = ice_pose.rotation * self.normal_ice;
        let mut f_ship = n * f;
        // Friction: the impulse that stops the sliding within the step, at most mu F dt.
        let mut slip = None;
        if self.friction > 0.0 && f > 0.0 {
            let vt = self.sliding_velocity(point, n);
            let speed = vt.length();
            if speed > 0.0 {
                let d = vt / speed;
                let w = self.compliance_along(self.ship, &self.ship_aux, point, d)
                    + self.compliance_along(self.ice, &self.ice_aux, point, d);
                let j = (self.friction * f * self.dt_s).min(speed / w);
                f_ship -= d * (j / self.dt_s);
                slip = Some((d, speed, j));
            }
        }
        let loads = [
            (self.ship, self.ship_aux, f_ship),
            (self.ice, self.ice_aux, -f_ship),
        ];
        for (h, aux, force) in loads {
            let eq = self.equivalent_force(&aux, force);
            let rb = &mut self.world.bodies[h];
            let torque = (point - rb.position().translation).cross(force);
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.add_force(eq, true);
            rb.add_torque(torque, true);
        }
        self.world.step();
        self.steps += 1;
        if let Some((d, speed, j)) = slip {
            let after = self.sliding_velocity(point, n).dot(d);
            self.friction_j += j * 0.5 * (speed + after);
            self.friction_impulse -= d * j;
        }
        for h in [self.ship, self.ice] {
            let rb = &self.world.bodies[h];
            let ok = rb.is_enabled()
                && rb.position().translation.is_finite()
                && rb.position().rotation.is_finite()
                && rb.linvel().is_finite()
                && rb.angvel().is_finite();
            if !ok {
                return Err(CouplingError::NonFiniteState {
                    time_s: self.time_s(),
                });
            }
        }
        Ok(())
    }

    /// Simulated time since the start (s).
    pub fn time_s(&self) -> f64 {
        self.time_offset_s + self.steps as f64 * self.dt_s
    }

    /// Changes the rigid-body step (s) for the following steps, so the bodies can follow
    /// an explicit FEM step that shrinks as the ice crushes.
    pub fn set_dt(&mut self, dt_s: f64) -> Result<(), CouplingError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(CouplingError::InvalidTimeStep(dt_s));
        }
        if dt_s != self.dt_s {
            self.time_offset_s = self.time_s();
            self.steps = 0;
            self.dt_s = dt_s;
            self.world.integration_parameters.dt = dt_s;
        }
        Ok(())
    }

    /// The rigid-body step (s).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    fn body_kinetic_energy(&self, h: RigidBodyHandle, aux: &BodyAux) -> f64 {
        let rb = &self.world.bodies[h];
        let v = rb.linvel();
        let w = rb.angvel();
        let vn = v.dot(self.added_dir);
        let i_world = world_inertia(rb.position().rotation, aux.inertia);
        0.5 * aux.mass_kg * (v.length_squared() + aux.added * vn * vn) + 0.5 * w.dot(i_world * w)
    }

    /// Total kinetic energy of both bodies (J), translational (with the added mass along
    /// the normal) and rotational.
    pub fn kinetic_energy(&self) -> f64 {
        self.body_kinetic_energy(self.ship, &self.ship_aux)
            + self.body_kinetic_energy(self.ice, &self.ice_aux)
    }

    fn body_momentum(&self, h: RigidBodyHandle, aux: &BodyAux) -> DVec3 {
        let v = self.world.bodies[h].linvel();
        let e = self.added_dir;
        (v + e * (aux.added * v.dot(e))) * aux.mass_kg
    }

    /// Total linear momentum including the added mass along the normal (kg m/s).
    pub fn momentum(&self) -> [f64; 3] {
        (self.body_momentum(self.ship, &self.ship_aux)
            + self.body_momentum(self.ice, &self.ice_aux))
        .to_array()
    }

    fn state(&self, h: RigidBodyHandle) -> BodyState {
        let rb = &self.world.bodies[h];
        BodyState {
            position_m: rb.position().translation.to_array(),
            orientation_deg: rpy_deg_from_rotation(rb.position().rotation),
            velocity_m_s: rb.linvel().to_array(),
            angular_velocity_rad_s: rb.angvel().to_array(),
        }
    }

    /// Ship state.
    pub fn ship_state(&self) -> BodyState {
        self.state(self.ship)
    }

    /// Ice state.
    pub fn ice_state(&self) -> BodyState {
        self.state(self.ice)
    }

    /// Rotation of the ship relative to the ice since the start, about the patch tangent
    /// axes `[t1, t2]` (rad): the rotation vector of `R_rel(t) R_rel(0)^-1`,
    /// `R_rel = R_ice^-1 R_ship`, in ice body coordinates, projected on `t1` and `t2`.
    pub fn relative_tilt_rad(&self) -> [f64; 2] {
        let q_ice = self.pose(self.ice).rotation;
        let q_ship = self.pose(self.ship).rotation;
        let rel = q_ice.inverse() * q_ship * self.rel_rot0.inverse();
        let axis = rel.to_scaled_axis();
        [axis.dot(self.t1_ice), axis.dot(self.t2_ice)]
    }
}
