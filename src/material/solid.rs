//! The [`SolidMaterial`] trait used by the hexahedron kernels, and the [`Material`] choice.

use super::{CrushableFoam, LinearElastic, MaterialError};

/// A rate-form constitutive model for the one-point hexahedron.
///
/// Stresses are Cauchy stresses in Pa, compression negative. Voigt order is
/// `[xx, yy, zz, xy, yz, zx]` with TENSOR shear components (`D_xy`, not `2 D_xy`) for both
/// stress and rate of deformation. No allocation; safe to call from many threads.
pub trait SolidMaterial: Send + Sync {
    /// Mass density, kg/m^3.
    fn density(&self) -> f64;
    /// Dilatational wave speed used for the stable step, m/s (foam:
    /// `sqrt(max(E, curve.max_slope()) / rho)`; elastic: P-wave `sqrt((lambda + 2 mu) / rho)`).
    fn wave_speed(&self) -> f64;
    /// Viscous damper coefficient `a = DAMP * rho * c * L0` (Pa s) for the element's initial
    /// characteristic length `l0_m` (m). The element adds the damping stress `a * D` to the
    /// stress it returns from [`SolidMaterial::update_stress`]; the update itself never
    /// applies it. Elastic: 0.
    fn damping_coefficient(&self, l0_m: f64) -> f64;
    /// Full-tensor update over a step `dt_s` (s) with the rate of deformation `rate` (1/s);
    /// `vol_strain = 1 - V/V0` at the end of the step. `stress` is updated in place.
    fn update_stress(&self, stress: &mut [f64; 6], rate: &[f64; 6], dt_s: f64, vol_strain: f64);
    /// Column kinematics (nodes move along z only, so only `D_zz, D_xz, D_yz` are non-zero):
    /// `stress = [s_zz, s_xz, s_yz]`, tensor rates `rate = [D_zz, D_xz, D_yz]`.
    fn update_stress_column(
        &self,
        stress: &mut [f64; 3],
        rate: &[f64; 3],
        dt_s: f64,
        vol_strain: f64,
    );
}

/// The material of an element block.
#[derive(Debug, Clone, PartialEq)]
pub enum Material {
    /// Crushable foam (MAT_063): the ice facets M1 and M2.
    Foam(CrushableFoam),
    /// Linear (hypo)elastic solid.
    Elastic(LinearElastic),
    /// Rigid, non-deforming body (the virgin bulk ice under the facets); no stress update.
    Rigid {
        /// Mass density, kg/m^3.
        density_kg_m3: f64,
    },
}

impl Material {
    /// Mass density, kg/m^3.
    pub fn density(&self) -> f64 {
        match self {
            Material::Foam(m) => m.density_kg_m3,
            Material::Elastic(m) => m.density_kg_m3,
            Material::Rigid { density_kg_m3 } => *density_kg_m3,
        }
    }

    /// The deformable material behind this choice, `None` for [`Material::Rigid`].
    pub fn as_solid(&self) -> Option<&dyn SolidMaterial> {
        match self {
            Material::Foam(m) => Some(m),
            Material::Elastic(m) => Some(m),
            Material::Rigid { .. } => None,
        }
    }

    /// True for a rigid body.
    pub fn is_rigid(&self) -> bool {
        matches!(self, Material::Rigid { .. })
    }

    /// Checks every parameter (the fields are public, so a value built by hand may be
    /// invalid).
    ///
    /// # Errors
    /// The first invalid parameter, with the admissible range.
    pub fn validate(&self) -> Result<(), MaterialError> {
        match self {
            Material::Foam(m) => m.validate(),
            Material::Elastic(m) => m.validate(),
            Material::Rigid { density_kg_m3 } => super::error::check(
                "rigid material",
                "density_kg_m3",
                *density_kg_m3,
                "a finite number > 0 (kg/m^3)",
                density_kg_m3.is_finite() && *density_kg_m3 > 0.0,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::YieldCurve;

    #[test]
    fn material_dispatch_and_validation() {
        let foam = Material::Foam(CrushableFoam::paper_m1(0.1));
        let steel = Material::Elastic(LinearElastic::new(7850.0, 210e9, 0.3).unwrap());
        let rigid = Material::Rigid {
            density_kg_m3: 900.0,
        };
        assert_eq!(foam.density(), 900.0);
        assert_eq!(steel.density(), 7850.0);
        assert_eq!(rigid.density(), 900.0);
        assert!(foam.as_solid().is_some() && steel.as_solid().is_some());
        assert!(rigid.as_solid().is_none() && rigid.is_rigid() && !foam.is_rigid());
        for m in [&foam, &steel, &rigid] {
            assert!(m.validate().is_ok(), "{m:?} should be valid");
        }
        let bad = Material::Rigid { density_kg_m3: 0.0 };
        let e = bad.validate().unwrap_err();
        assert!(e.to_string().contains("density_kg_m3"), "{e}");
        let bad_foam = Material::Foam(CrushableFoam {
            density_kg_m3: 900.0,
            youngs_modulus_pa: -1.0,
            curve: YieldCurve::paper_m2(),
            tension_cutoff_pa: 0.0,
            damping_ratio: 0.1,
        });
        assert!(bad_foam.validate().is_err(), "negative E must be rejected");
    }
}
