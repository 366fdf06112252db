use super::NodeSet;

/// A structured box of `n[0] x n[1] x n[2]` hexahedra spanning `[0, size]` with the corner at
/// `origin`, m. Node `(i, j, k)` has index `(k * (n1 + 1) + j) * (n0 + 1) + i`; element node
/// order as [`crate::element::Hex8`].
pub fn box_mesh(n: [usize; 3], size_m: [f64; 3], origin_m: [f64; 3]) -> (NodeSet, Vec<[u32; 8]>) {
    let (nx, ny, nz) = (n[0].max(1), n[1].max(1), n[2].max(1));
    let id = |i: usize, j: usize, k: usize| ((k * (ny + 1) + j) * (nx + 1) + i) as u32;
    let mut x = Vec::new();
    let mut y = Vec::new();
    let mut z = Vec::new();
    for k in 0..=nz {
        for j in 0..=ny {
            for i in 0..=nx {
                x.push(origin_m[0] + size_m[0] * i as f64 / nx as f64);
                y.push(origin_m[1] + size_m[1] * j as f64 / ny as f64);
                z.push(origin_m[2] + size_m[2] * k as f64 / nz as f64);
            }
        }
    }
    let mut hexes = Vec::with_capacity(nx * ny * nz);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                hexes.push([
                    id(i, j, k),
                    id(i + 1, j, k),
                    id(i + 1, j + 1, k),
                    id(i, j + 1, k),
                    id(i, j, k + 1),
                    id(i + 1, j, k + 1),
                    id(i + 1, j + 1, k + 1),
                    id(i, j + 1, k + 1),
                ]);
            }
        }
    }
    (NodeSet::new(x, y, z), hexes)
}
