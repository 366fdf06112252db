use super::{EndReason, PlateDriver};

/// Prescribed motion: the plate (or its corners) moves towards the ice at a fixed rate for a
/// fixed duration, as in the paper's indentation test.
#[derive(Debug, Clone, PartialEq)]
pub struct PrescribedMotion {
    /// Rate towards the ice, m/s (> 0).
    pub rate_m_s: f64,
    /// Test duration, s.
    pub duration_s: f64,
    time_s: f64,
}

impl PrescribedMotion {
    pub fn new(rate_m_s: f64, duration_s: f64) -> Self {
        PrescribedMotion {
            rate_m_s,
            duration_s,
            time_s: 0.0,
        }
    }
}

impl PlateDriver for PrescribedMotion {
    fn plate_velocity(&self) -> f64 {
        -self.rate_m_s
    }

    fn penetration_m(&self) -> f64 {
        self.rate_m_s * self.time_s
    }

    fn advance(&mut self, dt_s: f64, _force_n: f64, _centroid_m: [f64; 2]) -> Result<(), String> {
        self.time_s += dt_s;
        Ok(())
    }

    fn finished(&self, time_s: f64, _force_n: f64) -> Option<EndReason> {
        (time_s >= self.duration_s * (1.0 - 1e-12)).then_some(EndReason::DurationReached)
    }

    fn end_time_s(&self) -> f64 {
        self.duration_s
    }
}
