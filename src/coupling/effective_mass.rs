//! Effective mass of the ship / ice pair along the impact normal (`impact.md`).
//!
//! A normal impulse `J` at the site changes the relative normal velocity there by
//! `J / M_e` with
//!
//! `1 / M_e = sum over bodies of ( 1 / (M (1 + a_n)) + (r x n)^T I^-1 (r x n) )`,
//!
//! `r` the site relative to the body's centre of mass, `I^-1` the world inverse inertia
//! and `a_n` the added-mass fraction along `n` (translation only, the same model as
//! [`super::RigidBodyPair`]).

use rapier3d_f64::glamx::DVec3;

use super::body::v3;
use super::{BodySpec, CouplingError, ImpactGeometry};

/// One body's compliance along `n` at `site` (1/kg).
fn inverse_mass_along(body: &BodySpec, site: DVec3, n: DVec3) -> f64 {
    let r = site - v3(body.position_m);
    let rn = r.cross(n);
    1.0 / (body.mass_kg * (1.0 + body.added_mass)) + rn.dot(body.world_inv_inertia() * rn)
}

/// Effective mass of the pair along the impact normal at the site (kg).
pub fn effective_mass(
    ship: &BodySpec,
    ice: &BodySpec,
    geom: &ImpactGeometry,
) -> Result<f64, CouplingError> {
    ship.validate("ship")?;
    ice.validate("ice")?;
    let (site, n) = geom.checked()?;
    let inv = inverse_mass_along(ship, site, n) + inverse_mass_along(ice, site, n);
    Ok(1.0 / inv)
}
