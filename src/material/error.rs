//! Errors raised when a material or a yield curve is built from user input.

use thiserror::Error;

/// Why a material definition was rejected. Point numbers are 1-based, as a user counts
/// them in a scenario file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MaterialError {
    /// Fewer than two points in a yield curve.
    #[error(
        "yield curve has {count} point(s); give at least 2 points [volumetric strain, stress Pa], \
         the first at strain 0"
    )]
    CurveTooFewPoints { count: usize },
    /// A strain or stress value is NaN or infinite.
    #[error(
        "yield curve point {point}: strain {strain} / stress {stress} Pa is not a finite number; \
         give finite values"
    )]
    CurveNotFinite {
        point: usize,
        strain: f64,
        stress: f64,
    },
    /// The first point is not at volumetric strain 0.
    #[error(
        "yield curve point 1: strain is {strain}, it must be exactly 0; start the curve at \
         [0.0, stress]"
    )]
    CurveFirstStrainNotZero { strain: f64 },
    /// Strain does not increase strictly from one point to the next.
    #[error(
        "yield curve point {point}: strain {strain} is not greater than the previous point's \
         strain {previous}; list the points in strictly increasing strain order"
    )]
    CurveStrainNotIncreasing {
        point: usize,
        strain: f64,
        previous: f64,
    },
    /// A negative yield stress (stresses in a yield curve are magnitudes).
    #[error(
        "yield curve point {point}: stress {stress} Pa is negative; yield stresses are \
         magnitudes, give them as values >= 0"
    )]
    CurveNegativeStress { point: usize, stress: f64 },
    /// A scalar material parameter is out of its admissible range.
    #[error("{material}: {name} = {value} is invalid; it must be {requirement}")]
    InvalidParameter {
        material: &'static str,
        name: &'static str,
        value: f64,
        requirement: &'static str,
    },
}

/// Checks `value` with `ok`, or returns an [`MaterialError::InvalidParameter`].
pub(crate) fn check(
    material: &'static str,
    name: &'static str,
    value: f64,
    requirement: &'static str,
    ok: bool,
) -> Result<(), MaterialError> {
    if ok {
        Ok(())
    } else {
        Err(MaterialError::InvalidParameter {
            material,
            name,
            value,
            requirement,
        })
    }
}

/// Checks the density (kg/m^3) and Young's modulus (Pa) every solid material has: finite
/// and > 0.
pub(crate) fn check_density_and_modulus(
    material: &'static str,
    density_kg_m3: f64,
    youngs_modulus_pa: f64,
) -> Result<(), MaterialError> {
    let positive = |v: f64| v.is_finite() && v > 0.0;
    check(
        material,
        "density_kg_m3",
        density_kg_m3,
        "a finite number > 0 (kg/m^3)",
        positive(density_kg_m3),
    )?;
    check(
        material,
        "youngs_modulus_pa",
        youngs_modulus_pa,
        "a finite number > 0 (Pa)",
        positive(youngs_modulus_pa),
    )
}
