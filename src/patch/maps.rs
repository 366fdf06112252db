/// A top-view raster of the contact pressure on the process surface.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureGrid {
    pub time_s: f64,
    /// Lower-left corner of the raster, m (patch frame).
    pub x0_m: f64,
    pub y0_m: f64,
    /// Cell size, m.
    pub dx_m: f64,
    pub dy_m: f64,
    pub nx: usize,
    pub ny: usize,
    /// Mean contact pressure of each cell (row-major, `ny` rows of `nx`), Pa; NaN where there
    /// is no contact.
    pub pressure_pa: Vec<f64>,
    /// True where hard ice (M1) is in contact.
    pub hard: Vec<bool>,
}
