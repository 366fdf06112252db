//! Uniform rectangular grid of the crushing plate, in the x-y plane of the patch frame.
//!
//! Nodes are numbered row-major: node id `j * (nx + 1) + i` sits at column `i`
//! (along x) and row `j` (along y). Element `(i, j)` has id `j * nx + i` and its four
//! nodes in counter-clockwise order seen from +z:
//! `[(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]`.

use super::error::PlateError;

/// A uniform rectangular plate mesh (`nx` by `ny` elements).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlateMesh {
    /// Elements along x.
    pub nx: usize,
    /// Elements along y.
    pub ny: usize,
    /// Plate size along x and y, m.
    pub size_m: [f64; 2],
    /// Centre of the plate in the patch frame (x, y), m.
    pub centre_xy: [f64; 2],
}

impl PlateMesh {
    /// Checks that the grid has at least one element each way and a positive finite size.
    pub fn validate(&self) -> Result<(), PlateError> {
        if self.nx == 0 || self.ny == 0 {
            return Err(PlateError::InvalidMesh(format!(
                "the plate needs at least 1 x 1 elements, got {} x {}; set nx, ny >= 1",
                self.nx, self.ny
            )));
        }
        // Node ids must fit comfortably in usize arithmetic (3 DOFs per node).
        if (self.nx + 1)
            .checked_mul(self.ny + 1)
            .and_then(|n| n.checked_mul(3))
            .is_none()
        {
            return Err(PlateError::InvalidMesh(format!(
                "{} x {} elements overflow the node numbering; use a coarser mesh",
                self.nx, self.ny
            )));
        }
        for (k, s) in self.size_m.iter().enumerate() {
            if !(s.is_finite() && *s > 0.0) {
                return Err(PlateError::InvalidMesh(format!(
                    "plate size along {} must be a positive finite length in m, got {s}",
                    ["x", "y"][k]
                )));
            }
        }
        if !(self.centre_xy[0].is_finite() && self.centre_xy[1].is_finite()) {
            return Err(PlateError::InvalidMesh(format!(
                "plate centre must be finite, got {:?}",
                self.centre_xy
            )));
        }
        Ok(())
    }

    /// Number of nodes, `(nx + 1) * (ny + 1)`.
    pub fn node_count(&self) -> usize {
        (self.nx + 1) * (self.ny + 1)
    }

    /// Number of elements, `nx * ny`.
    pub fn element_count(&self) -> usize {
        self.nx * self.ny
    }

    /// Element edge lengths `[hx, hy]`, m.
    pub fn element_size(&self) -> [f64; 2] {
        [
            self.size_m[0] / self.nx as f64,
            self.size_m[1] / self.ny as f64,
        ]
    }

    /// Area of one element, m^2.
    pub fn element_area(&self) -> f64 {
        let [hx, hy] = self.element_size();
        hx * hy
    }

    /// Lower-left corner (minimum x, minimum y) of the plate, m.
    pub fn origin(&self) -> [f64; 2] {
        [
            self.centre_xy[0] - 0.5 * self.size_m[0],
            self.centre_xy[1] - 0.5 * self.size_m[1],
        ]
    }

    /// Node id of column `i`, row `j`.
    #[inline]
    pub fn node_id(&self, i: usize, j: usize) -> usize {
        j * (self.nx + 1) + i
    }

    /// Column and row `(i, j)` of node `n`.
    #[inline]
    pub fn node_ij(&self, n: usize) -> (usize, usize) {
        (n % (self.nx + 1), n / (self.nx + 1))
    }

    /// Position (x, y) of node `n`, m. Node ids beyond the grid extrapolate the grid.
    pub fn node_xy(&self, n: usize) -> [f64; 2] {
        let (i, j) = self.node_ij(n);
        let [hx, hy] = self.element_size();
        let [x0, y0] = self.origin();
        [x0 + i as f64 * hx, y0 + j as f64 * hy]
    }

    /// The four nodes of element `(i, j)`, counter-clockwise from the lower-left one.
    #[inline]
    pub fn element_nodes(&self, i: usize, j: usize) -> [usize; 4] {
        let n0 = self.node_id(i, j);
        let row = self.nx + 1;
        [n0, n0 + 1, n0 + row + 1, n0 + row]
    }

    /// Corner nodes: `[(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)]`.
    pub fn corner_nodes(&self) -> [usize; 4] {
        [
            self.node_id(0, 0),
            self.node_id(self.nx, 0),
            self.node_id(self.nx, self.ny),
            self.node_id(0, self.ny),
        ]
    }

    /// The node nearest to the plate centre (the exact centre for even `nx`, `ny`).
    pub fn centre_node(&self) -> usize {
        self.node_id(self.nx.div_ceil(2), self.ny.div_ceil(2))
    }

    /// True when node `n` lies on the outer boundary of the plate.
    pub fn is_edge_node(&self, n: usize) -> bool {
        let (i, j) = self.node_ij(n);
        i == 0 || j == 0 || i == self.nx || j == self.ny
    }

    /// Element containing `(x, y)` (m) and the bilinear weights of its four nodes
    /// (node ids in element order), or `None` outside the plate. Points on the outer
    /// boundary belong to the plate. The weights are non-negative and sum to 1.
    pub fn locate(&self, x: f64, y: f64) -> Option<([usize; 4], [f64; 4])> {
        let [x0, y0] = self.origin();
        let [hx, hy] = self.element_size();
        let sx = (x - x0) / hx;
        let sy = (y - y0) / hy;
        // Also rejects NaN.
        if !(sx >= 0.0 && sx <= self.nx as f64 && sy >= 0.0 && sy <= self.ny as f64) {
            return None;
        }
        let i = (sx.floor() as usize).min(self.nx - 1);
        let j = (sy.floor() as usize).min(self.ny - 1);
        let r = (sx - i as f64).clamp(0.0, 1.0);
        let s = (sy - j as f64).clamp(0.0, 1.0);
        let weights = [(1.0 - r) * (1.0 - s), r * (1.0 - s), r * s, (1.0 - r) * s];
        Some((self.element_nodes(i, j), weights))
    }

    /// Tributary area of node `n` (a quarter of each adjacent element), m^2.
    pub fn tributary_area(&self, n: usize) -> f64 {
        let (i, j) = self.node_ij(n);
        let cols = usize::from(i > 0) + usize::from(i < self.nx);
        let rows = usize::from(j > 0) + usize::from(j < self.ny);
        0.25 * (cols * rows) as f64 * self.element_area()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mesh() -> PlateMesh {
        PlateMesh {
            nx: 4,
            ny: 2,
            size_m: [2.0, 1.0],
            centre_xy: [1.0, -0.5],
        }
    }

    #[test]
    fn numbering_corners_and_centre() {
        let m = mesh();
        assert_eq!(m.node_count(), 15);
        assert_eq!(m.element_count(), 8);
        assert_eq!(m.corner_nodes(), [0, 4, 14, 10]);
        assert_eq!(m.node_xy(0), [0.0, -1.0]);
        assert_eq!(m.node_xy(14), [2.0, 0.0]);
        let c = m.centre_node();
        assert_eq!(m.node_xy(c), [1.0, -0.5], "centre node {c}");
        assert_eq!(m.element_nodes(1, 1), [6, 7, 12, 11]);
    }

    #[test]
    fn tributary_areas_sum_to_plate_area() {
        let m = mesh();
        let total: f64 = (0..m.node_count()).map(|n| m.tributary_area(n)).sum();
        assert!(
            (total - 2.0).abs() < 1e-12,
            "sum of tributary areas {total} m^2, expected 2 m^2"
        );
    }

    #[test]
    fn locate_reproduces_the_point_and_rejects_outside() {
        let m = mesh();
        for &(x, y) in &[
            (0.3, -0.8),
            (1.0, -0.5),
            (2.0, 0.0),
            (0.0, -1.0),
            (1.77, -0.01),
        ] {
            let (nodes, w) = m.locate(x, y).expect("inside");
            let sum: f64 = w.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "weights sum {sum}, expected 1");
            assert!(w.iter().all(|&v| v >= 0.0), "negative weight {w:?}");
            let mut px = 0.0;
            let mut py = 0.0;
            for k in 0..4 {
                let [nx, ny] = m.node_xy(nodes[k]);
                px += w[k] * nx;
                py += w[k] * ny;
            }
            assert!(
                (px - x).abs() < 1e-12 && (py - y).abs() < 1e-12,
                "interpolated ({px}, {py}), expected ({x}, {y})"
            );
        }
        assert!(m.locate(-0.01, -0.5).is_none());
        assert!(m.locate(1.0, 0.001).is_none());
        assert!(m.locate(f64::NAN, 0.0).is_none());
    }

    #[test]
    fn validation_names_the_problem() {
        let mut m = mesh();
        m.nx = 0;
        assert!(m
            .validate()
            .unwrap_err()
            .to_string()
            .contains("nx, ny >= 1"));
        let mut m = mesh();
        m.size_m[1] = -1.0;
        assert!(m.validate().unwrap_err().to_string().contains("along y"));
    }
}
