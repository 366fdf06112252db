//! Top-view contact-pressure maps (like the paper's Figures 8 and 15).

use super::error::ReportError;
use super::types::Report;

/// Contact pressure on a regular top-view grid of the patch at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureMap {
    /// Stage the map belongs to (`all_hard`, `m2_only`, `scheduled`, `run`).
    pub stage: String,
    /// Time of the snapshot, s.
    pub time_s: f64,
    /// x of the grid's lower-left corner, m.
    pub x0_m: f64,
    /// y of the grid's lower-left corner, m.
    pub y0_m: f64,
    /// Cell size along x, m.
    pub dx_m: f64,
    /// Cell size along y, m.
    pub dy_m: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Contact pressure, Pa, row-major (`j * nx + i`, `j` along y); NaN = no contact.
    pub pressure_pa: Vec<f64>,
    /// Where M1 (hard) facets are in contact, same layout.
    pub hard: Vec<bool>,
}

impl PressureMap {
    /// An all-no-contact map on the grid.
    #[allow(clippy::too_many_arguments)]
    pub fn empty(
        stage: impl Into<String>,
        time_s: f64,
        x0_m: f64,
        y0_m: f64,
        dx_m: f64,
        dy_m: f64,
        nx: usize,
        ny: usize,
    ) -> Self {
        Self {
            stage: stage.into(),
            time_s,
            x0_m,
            y0_m,
            dx_m,
            dy_m,
            nx,
            ny,
            pressure_pa: vec![f64::NAN; nx * ny],
            hard: vec![false; nx * ny],
        }
    }

    /// Bins point samples `(x_m, y_m, pressure_pa, hard)` into the grid: each cell gets
    /// the mean pressure of the samples that fall in it (NaN when none), and is hard
    /// when any hard sample falls in it. Samples outside the grid or with a
    /// non-finite pressure are ignored. Returns the number of samples used.
    pub fn bin_samples<I>(&mut self, samples: I) -> usize
    where
        I: IntoIterator<Item = (f64, f64, f64, bool)>,
    {
        let n = self.nx * self.ny;
        let mut sum = vec![0.0; n];
        let mut count = vec![0u32; n];
        let mut used = 0;
        for (x, y, p, hard) in samples {
            if let Some(k) = self.cell_of(x, y) {
                if p.is_finite() {
                    sum[k] += p;
                    count[k] += 1;
                    used += 1;
                    if hard {
                        self.hard[k] = true;
                    }
                }
            }
        }
        for k in 0..n {
            self.pressure_pa[k] = if count[k] > 0 {
                sum[k] / count[k] as f64
            } else {
                f64::NAN
            };
        }
        used
    }

    /// Index of the cell holding the point, if inside the grid.
    pub fn cell_of(&self, x_m: f64, y_m: f64) -> Option<usize> {
        let fi = (x_m - self.x0_m) / self.dx_m;
        let fj = (y_m - self.y0_m) / self.dy_m;
        if !(fi >= 0.0 && fj >= 0.0) {
            return None;
        }
        let (i, j) = (fi as usize, fj as usize);
        (i < self.nx && j < self.ny).then_some(j * self.nx + i)
    }

    /// Checks the array sizes and the grid spacing.
    pub fn validate(&self) -> Result<(), ReportError> {
        let bad = |message: String| ReportError::MapShape {
            stage: self.stage.clone(),
            time_s: self.time_s,
            message,
        };
        let n = self
            .nx
            .checked_mul(self.ny)
            .ok_or_else(|| bad("nx*ny overflows".into()))?;
        if n == 0 {
            return Err(bad(format!(
                "the grid is empty (nx = {}, ny = {})",
                self.nx, self.ny
            )));
        }
        if self.pressure_pa.len() != n {
            return Err(bad(format!(
                "{} pressures for a {}x{} grid",
                self.pressure_pa.len(),
                self.nx,
                self.ny
            )));
        }
        if self.hard.len() != n {
            return Err(bad(format!(
                "{} hard flags for a {}x{} grid",
                self.hard.len(),
                self.nx,
                self.ny
            )));
        }
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !ok(self.dx_m) || !ok(self.dy_m) || !self.x0_m.is_finite() || !self.y0_m.is_finite() {
            return Err(bad(format!(
                "bad grid origin or spacing (x0 {}, y0 {}, dx {}, dy {})",
                self.x0_m, self.y0_m, self.dx_m, self.dy_m
            )));
        }
        Ok(())
    }

    /// Largest finite pressure, Pa (NaN when nothing is in contact).
    pub fn max_pressure_pa(&self) -> f64 {
        self.pressure_pa
            .iter()
            .copied()
            .filter(|p| p.is_finite())
            .fold(f64::NAN, |m, p| if m.is_nan() || p > m { p } else { m })
    }

    /// Area of the cells in contact, m^2.
    pub fn contact_area_m2(&self) -> f64 {
        self.pressure_pa.iter().filter(|p| p.is_finite()).count() as f64 * self.dx_m * self.dy_m
    }

    /// Area of the hard cells, m^2.
    pub fn hard_area_m2(&self) -> f64 {
        self.hard.iter().filter(|h| **h).count() as f64 * self.dx_m * self.dy_m
    }
}

/// Replaces characters that do not belong in a file name.
pub(crate) fn file_safe(s: &str) -> String {
    let t: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if t.is_empty() {
        "stage".into()
    } else {
        t
    }
}

/// Milliseconds as short text: `0.15 s` -> `150`, `0.1505 s` -> `150.5`.
pub(crate) fn ms_text(time_s: f64) -> String {
    if !time_s.is_finite() {
        return "nan".into();
    }
    let s = format!("{:.3}", time_s * 1e3);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// The PNG file names of the maps, in order: `map_<stage>_<t in ms>.png`, with a
/// `_2`, `_3`, ... suffix when two maps of a stage share the same time.
pub fn map_file_names(maps: &[PressureMap]) -> Vec<String> {
    let mut names: Vec<String> = Vec::with_capacity(maps.len());
    for m in maps {
        let base = format!("map_{}_{}", file_safe(&m.stage), ms_text(m.time_s));
        let mut name = format!("{base}.png");
        let mut k = 2;
        while names.contains(&name) {
            name = format!("{base}_{k}.png");
            k += 1;
        }
        names.push(name);
    }
    names
}

/// Sets each stage's `pressure_maps` to the file names the plot exporter will write
/// for the maps of that stage.
pub fn fill_pressure_map_names(report: &mut Report, maps: &[PressureMap]) {
    let names = map_file_names(maps);
    for st in &mut report.stages {
        st.pressure_maps = maps
            .iter()
            .zip(&names)
            .filter(|(m, _)| m.stage == st.name)
            .map(|(_, n)| n.clone())
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binning_averages_and_flags_hard_cells() {
        let mut m = PressureMap::empty("run", 0.15, -1.0, -1.0, 0.5, 0.5, 4, 4);
        let used = m.bin_samples([
            (-0.9, -0.9, 10e6, false),
            (-0.8, -0.6, 20e6, true),
            (0.1, 0.2, 5e6, false),
            (5.0, 0.0, 1e6, false),     // outside
            (0.1, 0.1, f64::NAN, true), // ignored
        ]);
        assert_eq!(used, 3);
        assert!(
            (m.pressure_pa[0] - 15e6).abs() < 1e-6,
            "{}",
            m.pressure_pa[0]
        );
        assert!(m.hard[0]);
        let k = m.cell_of(0.1, 0.2).unwrap();
        assert_eq!(k, 2 * 4 + 2);
        assert!((m.pressure_pa[k] - 5e6).abs() < 1e-6 && !m.hard[k]);
        assert_eq!(m.pressure_pa.iter().filter(|p| p.is_finite()).count(), 2);
        assert!((m.contact_area_m2() - 0.5).abs() < 1e-12);
        assert!(m.validate().is_ok());
        m.hard.pop();
        assert!(m.validate().unwrap_err().to_string().contains("hard flags"));
    }

    #[test]
    fn file_names_are_unique_and_in_ms() {
        let a = PressureMap::empty("all hard", 0.15, 0.0, 0.0, 1.0, 1.0, 1, 1);
        let mut b = a.clone();
        b.time_s = 0.1505;
        let names = map_file_names(&[a.clone(), b, a]);
        assert_eq!(
            names,
            vec![
                "map_all_hard_150.png",
                "map_all_hard_150.5.png",
                "map_all_hard_150_2.png"
            ]
        );
        assert_eq!(ms_text(0.0), "0");
    }
}
