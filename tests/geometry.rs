//! Tests of the pyramid process-surface generator (src/geometry).

use icecrush::geometry::{
    element_size_for_hex_count, hex_count_per_set, pyramid_set_mesh, quadrant_of, top_surface_z,
    FacetShape, GeometryError, PyramidParams, SetMesh, PAPER_HEX_COUNT_TOTAL,
};
use std::collections::{HashMap, HashSet};

const NAT: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

fn hex_xyz(m: &SetMesh, h: usize) -> [[f64; 3]; 8] {
    let mut p = [[0.0; 3]; 8];
    for (a, &n) in m.hexes[h].iter().enumerate() {
        let n = n as usize;
        p[a] = [m.x[n], m.y[n], m.z[n]];
    }
    p
}

/// det of the trilinear map's Jacobian at natural point `xi`.
fn det_j(p: &[[f64; 3]; 8], xi: [f64; 3]) -> f64 {
    let mut j = [[0.0; 3]; 3]; // j[r][c] = d x_r / d xi_c
    for a in 0..8 {
        let s = NAT[a];
        let f = [1.0 + s[0] * xi[0], 1.0 + s[1] * xi[1], 1.0 + s[2] * xi[2]];
        let dn = [
            0.125 * s[0] * f[1] * f[2],
            0.125 * s[1] * f[0] * f[2],
            0.125 * s[2] * f[0] * f[1],
        ];
        for r in 0..3 {
            for c in 0..3 {
                j[r][c] += p[a][r] * dn[c];
            }
        }
    }
    j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
        - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
        + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0])
}

/// Exact volume of a trilinear hexahedron: det J has degree <= 2 in each natural
/// coordinate, so 2 x 2 x 2 Gauss quadrature integrates it exactly.
fn hex_volume(p: &[[f64; 3]; 8]) -> f64 {
    let g = 1.0 / 3f64.sqrt();
    let mut v = 0.0;
    for &a in &[-g, g] {
        for &b in &[-g, g] {
            for &c in &[-g, g] {
                v += det_j(p, [a, b, c]);
            }
        }
    }
    v
}

fn plan_area(p: &[[f64; 3]; 8]) -> f64 {
    let mut a2 = 0.0;
    for k in 0..4 {
        let (i, j) = (k, (k + 1) % 4);
        a2 += p[i][0] * p[j][1] - p[j][0] * p[i][1];
    }
    0.5 * a2
}

fn curved(depth: f64) -> PyramidParams {
    PyramidParams {
        facet: FacetShape::Curved {
            valley_depth_m: depth,
        },
        ..PyramidParams::paper()
    }
}

/// A coarser mesh with other counts, so the properties are not tied to one resolution.
fn coarse() -> PyramidParams {
    PyramidParams {
        base_m: 1.0,
        slope_deg: 10.0,
        layers: 3,
        layer_thickness_m: 0.05,
        element_size_m: 0.09,
        elements_per_layer: 3,
        facet: FacetShape::Flat,
    }
}

fn meshes() -> Vec<(PyramidParams, SetMesh)> {
    [PyramidParams::paper(), curved(0.03), coarse()]
        .into_iter()
        .map(|p| (p, pyramid_set_mesh(&p).expect("valid parameters")))
        .collect()
}

#[test]
fn plan_area_is_base_squared() {
    for (p, m) in meshes() {
        let expect = p.base_m * p.base_m;
        let top = |h: usize| m.hexes[h][4] as usize % m.levels == m.levels - 1;
        let mut from_nodes = 0.0;
        let mut stored = 0.0;
        let mut count = 0;
        for h in (0..m.hexes.len()).filter(|&h| top(h)) {
            let a = plan_area(&hex_xyz(&m, h));
            assert!(
                (a - m.footprint_area[h]).abs() <= 1e-14,
                "hex {h}: footprint_area {} vs {a}",
                m.footprint_area[h]
            );
            from_nodes += a;
            stored += m.footprint_area[h];
            count += 1;
        }
        assert_eq!(count * m.levels.saturating_sub(1), m.hexes.len());
        let rel = (from_nodes - expect).abs() / expect;
        assert!(
            rel < 1e-12,
            "plan area {from_nodes} vs base^2 {expect} (rel {rel:e})"
        );
        let rel = (stored - expect).abs() / expect;
        assert!(
            rel < 1e-12,
            "stored area {stored} vs {expect} (rel {rel:e})"
        );
    }
}

/// Closed quadrant triangle test with tolerance `tol`.
fn in_closed_quadrant(q: usize, x: f64, y: f64, h: f64, tol: f64) -> bool {
    // Rotate the point so quadrant q maps to quadrant 0 (south), then test
    // -h <= y, and |x| <= -y.
    let (u, v) = match q {
        0 => (x, y),
        1 => (y, -x),
        2 => (-x, -y),
        _ => (-y, x),
    };
    v >= -h - tol && u.abs() <= -v + tol
}

#[test]
fn facet_nodes_in_their_quadrant_and_borders_on_diagonals() {
    for (p, m) in meshes() {
        let h = p.half_base_m();
        let mut quadrants_of_node: Vec<u8> = vec![0; m.node_count()]; // bit set
        for (e, hex) in m.hexes.iter().enumerate() {
            let q = m.hex_quadrant[e] as usize;
            let mut cx = 0.0;
            let mut cy = 0.0;
            for &n in hex {
                let n = n as usize;
                assert!(
                    in_closed_quadrant(q, m.x[n], m.y[n], h, 1e-12),
                    "node {n} ({}, {}) of hex {e} is outside quadrant {q}",
                    m.x[n],
                    m.y[n]
                );
                quadrants_of_node[n] |= 1 << q;
                cx += 0.125 * m.x[n];
                cy += 0.125 * m.y[n];
            }
            assert_eq!(quadrant_of(cx, cy), q, "hex {e} centroid ({cx}, {cy})");
        }
        let mut border = 0;
        for (n, &bits) in quadrants_of_node.iter().enumerate() {
            if bits.count_ones() >= 2 {
                border += 1;
                let d = (m.x[n].abs() - m.y[n].abs()).abs();
                assert!(
                    d <= 1e-12,
                    "border node {n} ({}, {}) off the diagonal by {d:e}",
                    m.x[n],
                    m.y[n]
                );
            }
        }
        // Both diagonals, each cut into 2 (p + q) divisions, have 4 (p + q) + 1 node
        // columns (the centre counted once), each with `levels` nodes.
        let d = m.divisions;
        let expect = (4 * (d.p + d.q) + 1) * m.levels;
        assert_eq!(border, expect, "border nodes {border} vs {expect}");
    }
}

#[test]
fn layer_volume_is_base_squared_times_thickness() {
    for (p, m) in meshes() {
        let expect = p.base_m * p.base_m * p.layer_thickness_m;
        let mut vol = vec![0.0; p.layers + 1];
        for e in 0..m.hexes.len() {
            vol[m.hex_layer[e] as usize] += hex_volume(&hex_xyz(&m, e));
        }
        for (k, &v) in vol.iter().enumerate().skip(1) {
            let rel = (v - expect).abs() / expect;
            assert!(
                rel < 1e-9,
                "layer {k} volume {v} m3 vs {expect} m3 (rel {rel:e}), {:?}",
                p.facet
            );
        }
    }
}

#[test]
fn no_duplicate_nodes() {
    for (_, m) in meshes() {
        let key = |n: usize| {
            let r = |v: f64| (v * 1e9).round() as i64;
            (r(m.x[n]), r(m.y[n]), r(m.z[n]))
        };
        let mut seen: HashMap<(i64, i64, i64), usize> = HashMap::with_capacity(m.node_count());
        for n in 0..m.node_count() {
            if let Some(o) = seen.insert(key(n), n) {
                panic!(
                    "nodes {o} and {n} coincide at ({}, {}, {})",
                    m.x[n], m.y[n], m.z[n]
                );
            }
        }
        // Every node is used by some hex.
        let used: HashSet<u32> = m.hexes.iter().flatten().copied().collect();
        assert_eq!(used.len(), m.node_count(), "unused nodes");
    }
}

#[test]
fn plan_mesh_is_conforming() {
    // Every plan edge inside the square is shared by exactly two quads; edges used once lie
    // on the square's boundary. A hanging node or a mismatched border would break this.
    for (p, m) in meshes() {
        let h = p.half_base_m();
        let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
        for hex in m
            .hexes
            .iter()
            .filter(|hex| hex[4] as usize % m.levels == m.levels - 1)
        {
            for k in 0..4 {
                let (a, b) = (hex[4 + k], hex[4 + (k + 1) % 4]);
                *edges.entry((a.min(b), a.max(b))).or_default() += 1;
            }
        }
        for (&(a, b), &c) in &edges {
            let on_boundary = |n: u32| {
                let n = n as usize;
                (m.x[n].abs() - h).abs() < 1e-12 || (m.y[n].abs() - h).abs() < 1e-12
            };
            match c {
                2 => {}
                1 => assert!(
                    on_boundary(a) && on_boundary(b),
                    "open edge {a}-{b} inside the square"
                ),
                _ => panic!("edge {a}-{b} used by {c} quads"),
            }
        }
    }
}

#[test]
fn hexes_are_vertical_columns_with_positive_volume() {
    for (p, m) in meshes() {
        let dz = p.layer_thickness_m / p.elements_per_layer as f64;
        for e in 0..m.hexes.len() {
            let x = hex_xyz(&m, e);
            for i in 0..4 {
                assert!(
                    x[i + 4][0] == x[i][0] && x[i + 4][1] == x[i][1],
                    "hex {e}: node {} not above node {i}",
                    i + 4
                );
                let h = x[i + 4][2] - x[i][2];
                assert!((h - dz).abs() < 1e-12, "hex {e}: height {h} vs {dz}");
            }
            let v = hex_volume(&x);
            assert!(v > 0.0, "hex {e}: volume {v}");
            for xi in NAT {
                let d = det_j(&x, xi);
                assert!(d > 0.0, "hex {e}: det J {d} at corner {xi:?}");
            }
        }
    }
}

#[test]
fn element_shapes_are_reasonable() {
    // Measured on the plan quads: min interior angle and edge-length aspect ratio.
    let p = PyramidParams::paper();
    let m = pyramid_set_mesh(&p).unwrap();
    let mut min_angle: f64 = 180.0;
    let mut max_aspect: f64 = 1.0;
    for e in (0..m.hexes.len()).step_by(m.elements_per_layer) {
        let x = hex_xyz(&m, e);
        let mut len = [0.0; 4];
        for k in 0..4 {
            let a = x[k];
            let b = x[(k + 1) % 4];
            let c = x[(k + 3) % 4];
            let u = [b[0] - a[0], b[1] - a[1]];
            let w = [c[0] - a[0], c[1] - a[1]];
            len[k] = u[0].hypot(u[1]);
            let cos = (u[0] * w[0] + u[1] * w[1]) / (len[k] * w[0].hypot(w[1]));
            min_angle = min_angle.min(cos.clamp(-1.0, 1.0).acos().to_degrees());
        }
        let lmax = len.iter().cloned().fold(0.0, f64::max);
        let lmin = len.iter().cloned().fold(f64::INFINITY, f64::min);
        max_aspect = max_aspect.max(lmax / lmin);
    }
    assert!(min_angle > 38.0, "min angle {min_angle} deg, expected > 38");
    assert!(
        max_aspect < 2.5,
        "max aspect ratio {max_aspect}, expected < 2.5"
    );
}

#[test]
fn surfaces_heights_and_base_nodes() {
    for (p, m) in meshes() {
        let apex = p.slope_deg.to_radians().tan() * p.base_m / 2.0;
        assert!((p.apex_height_m() - apex).abs() < 1e-15);
        // The top of layer 1 is the analytic surface; the apex is the highest node.
        let top_level = m.layer_top_level(1).unwrap();
        let mut zmax = f64::NEG_INFINITY;
        for c in 0..m.columns {
            let n = m.node(c, top_level).unwrap() as usize;
            let zt = top_surface_z(&p, m.x[n], m.y[n]);
            assert!(
                (m.z[n] - zt).abs() < 1e-15,
                "top node {n}: z {} vs {zt}",
                m.z[n]
            );
            zmax = zmax.max(m.z[n]);
            // Layer k's top is z_top - (k-1) t, the base z_top - layers t.
            for k in 1..=p.layers {
                let nk = m.node(c, m.layer_top_level(k).unwrap()).unwrap() as usize;
                let expect = zt - (k - 1) as f64 * p.layer_thickness_m;
                assert!(
                    (m.z[nk] - expect).abs() < 1e-12,
                    "layer {k} top z {} vs {expect}",
                    m.z[nk]
                );
            }
            let nb = m.node(c, 0).unwrap() as usize;
            let expect = zt - p.layers as f64 * p.layer_thickness_m;
            assert!(
                (m.z[nb] - expect).abs() < 1e-12,
                "base z {} vs {expect}",
                m.z[nb]
            );
        }
        assert!(
            (zmax - apex).abs() < 1e-15,
            "highest node {zmax} vs apex {apex}"
        );
        let expect_base: Vec<u32> = (0..m.columns).map(|c| m.node(c, 0).unwrap()).collect();
        assert_eq!(m.base_nodes, expect_base);
        // Facet ranges agree with the per-hex labels.
        for layer in 1..=p.layers {
            for q in 0..4 {
                let r = m.facet_hexes(layer, q).unwrap();
                assert!(r
                    .clone()
                    .all(|e| m.hex_layer[e] as usize == layer && m.hex_quadrant[e] as usize == q));
            }
        }
        assert_eq!(m.facet_hexes(0, 0), None);
        assert_eq!(m.facet_hexes(p.layers + 1, 0), None);
        assert_eq!(m.facet_hexes(1, 4), None);
    }
    let paper = PyramidParams::paper();
    assert!(
        (paper.apex_height_m() - 0.1033).abs() < 5e-4,
        "paper apex {}",
        paper.apex_height_m()
    );
}

#[test]
fn curved_ridges_stand_higher_than_valleys() {
    let depth = 0.03;
    let pc = curved(depth);
    let pf = PyramidParams::paper();
    let h = pc.half_base_m();
    for i in 1..=20 {
        let r = h * i as f64 / 20.0; // distance from the centre (Euclidean)
        for q in 0..4 {
            let rot = |u: f64, v: f64| match q {
                0 => (u, v),
                1 => (-v, u),
                2 => (-u, -v),
                _ => (v, -u),
            };
            // Ridge: on a diagonal of quadrant q; valley: on its centre line.
            let (rx, ry) = rot(r / 2f64.sqrt(), -r / 2f64.sqrt());
            let (vx, vy) = rot(0.0, -r);
            let ridge = top_surface_z(&pc, rx, ry);
            let valley = top_surface_z(&pc, vx, vy);
            let gap_curved = ridge - valley;
            let gap_flat = top_surface_z(&pf, rx, ry) - top_surface_z(&pf, vx, vy);
            assert!(ridge > valley, "r {r}: ridge {ridge} vs valley {valley}");
            // Curvature adds exactly the valley depth at the valley's contour d = r.
            let extra = gap_curved - gap_flat;
            let expect = depth * r / h;
            assert!(
                (extra - expect).abs() < 1e-14,
                "r {r} q {q}: extra ridge height {extra} vs {expect}"
            );
            // Along one contour of the flat pyramid (same distance d from the centre
            // perpendicular to the base edge), ridge above valley by depth * d / h; flat: equal.
            let (cx, cy) = rot(r, -r);
            let (ox, oy) = rot(0.0, -r);
            let contour_gap = top_surface_z(&pc, cx.clamp(-h, h), cy) - top_surface_z(&pc, ox, oy);
            let flat_gap = top_surface_z(&pf, cx, cy) - top_surface_z(&pf, ox, oy);
            assert!(flat_gap.abs() < 1e-15, "flat contour gap {flat_gap}");
            assert!(
                (contour_gap - expect).abs() < 1e-14,
                "contour gap {contour_gap} vs {expect}"
            );
        }
    }
    // Deepest point: the middle of the base edge, by the full valley depth.
    let drop = top_surface_z(&pf, 0.0, -h) - top_surface_z(&pc, 0.0, -h);
    assert!(
        (drop - depth).abs() < 1e-15,
        "edge-midpoint drop {drop} vs {depth}"
    );
    // The apex is not moved (continuous surface at the centre).
    assert_eq!(top_surface_z(&pc, 0.0, 0.0), pc.apex_height_m());
    // Concave across the facet: the surface curves up towards both ridges.
    let d = 0.5 * h;
    let zc = |w: f64| top_surface_z(&pc, w, -d);
    for k in 1..9 {
        let w = d * k as f64 / 10.0;
        let second = zc(w + 0.01) - 2.0 * zc(w) + zc(w - 0.01);
        assert!(
            second > 0.0,
            "not concave at w {w}: second difference {second}"
        );
    }
}

#[test]
fn paper_hex_count_within_five_percent() {
    let target = PAPER_HEX_COUNT_TOTAL / 2;
    let p = PyramidParams::paper();
    let m = pyramid_set_mesh(&p).unwrap();
    let n = m.hexes.len();
    assert_eq!(n, hex_count_per_set(&p).unwrap());
    let rel = (n as f64 - target as f64) / target as f64;
    assert!(
        rel.abs() < 0.05,
        "paper mesh: {n} hexes per set vs {target} ({:+.1} %)",
        100.0 * rel
    );
    assert_eq!(m.hexes_per_facet * 4 * p.layers, n);
    // sqrt of the mean plan area of an element, for the record: about 0.034 m.
    let mean_area = p.base_m * p.base_m / (n / (p.layers * p.elements_per_layer)) as f64;
    assert!(
        (mean_area.sqrt() - 0.034).abs() < 0.002,
        "sqrt mean area {}",
        mean_area.sqrt()
    );
}

#[test]
fn element_size_for_hex_count_hits_targets() {
    let p = PyramidParams::paper();
    for (target, tol) in [(22_100usize, 0.05), (5_000, 0.10), (60_000, 0.05)] {
        let e = element_size_for_hex_count(&p, target).unwrap();
        let q = PyramidParams {
            element_size_m: e,
            ..p
        };
        let n = hex_count_per_set(&q).unwrap();
        let rel = (n as f64 - target as f64) / target as f64;
        assert!(
            rel.abs() < tol,
            "size {e}: {n} hexes vs target {target} ({:+.1} %)",
            100.0 * rel
        );
    }
    let e = element_size_for_hex_count(&p, 22_100).unwrap();
    let n = hex_count_per_set(&PyramidParams {
        element_size_m: e,
        ..p
    })
    .unwrap();
    assert_eq!(
        n,
        hex_count_per_set(&p).unwrap(),
        "paper() size {} vs best size {e}",
        p.element_size_m
    );
    assert!(matches!(
        element_size_for_hex_count(&p, 0),
        Err(GeometryError::InvalidParameter {
            name: "hexes_per_set",
            ..
        })
    ));
}

#[test]
fn quadrant_of_sectors() {
    assert_eq!(quadrant_of(0.0, -1.0), 0);
    assert_eq!(quadrant_of(1.0, 0.0), 1);
    assert_eq!(quadrant_of(0.0, 1.0), 2);
    assert_eq!(quadrant_of(-1.0, 0.0), 3);
    // Diagonals belong to the quadrant counter-clockwise after them.
    assert_eq!(quadrant_of(1.0, -1.0), 1);
    assert_eq!(quadrant_of(1.0, 1.0), 2);
    assert_eq!(quadrant_of(-1.0, 1.0), 3);
    assert_eq!(quadrant_of(-1.0, -1.0), 0);
    assert_eq!(quadrant_of(0.0, 0.0), 0);
}

#[test]
fn invalid_parameters_name_the_field() {
    let ok = PyramidParams::paper();
    assert_eq!(ok.validate(), Ok(()));
    let cases: Vec<(&str, PyramidParams)> = vec![
        ("base_m", PyramidParams { base_m: 0.0, ..ok }),
        (
            "base_m",
            PyramidParams {
                base_m: f64::NAN,
                ..ok
            },
        ),
        (
            "slope_deg",
            PyramidParams {
                slope_deg: -1.0,
                ..ok
            },
        ),
        (
            "slope_deg",
            PyramidParams {
                slope_deg: 60.0,
                ..ok
            },
        ),
        ("layers", PyramidParams { layers: 0, ..ok }),
        (
            "layer_thickness_m",
            PyramidParams {
                layer_thickness_m: -0.04,
                ..ok
            },
        ),
        (
            "element_size_m",
            PyramidParams {
                element_size_m: 0.0,
                ..ok
            },
        ),
        (
            "element_size_m",
            PyramidParams {
                element_size_m: f64::INFINITY,
                ..ok
            },
        ),
        (
            "elements_per_layer",
            PyramidParams {
                elements_per_layer: 0,
                ..ok
            },
        ),
        ("facet.valley_depth_m", curved(-0.01)),
        ("facet.valley_depth_m", curved(f64::NAN)),
    ];
    for (name, p) in cases {
        let err = pyramid_set_mesh(&p).expect_err(name);
        match &err {
            GeometryError::InvalidParameter { name: n, .. } => assert_eq!(n, &name),
            other => panic!("{name}: unexpected error {other:?}"),
        }
        assert!(
            err.to_string().contains(name),
            "message {err} does not name {name}"
        );
    }
    let huge = PyramidParams {
        element_size_m: 1e-4,
        ..ok
    };
    let err = pyramid_set_mesh(&huge).expect_err("too many elements");
    assert!(
        matches!(err, GeometryError::TooManyElements { .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("element_size_m"), "{err}");
}
