//! The column kernel (issue 16): the double-precision path gives bit for bit the series of
//! the kernel it replaced (the energy sums within 1e-12: they are summed in another order),
//! single precision stays within 0.5 % of it, both are the same
//! bits on 1 and 2 threads and on every SIMD instruction set.
//!
//! The golden series `tests/data/kernel_golden/run.csv` is the coarse paper run
//! `tests/data/kernel_golden/coarse_pyramid.toml` (pyramid indentation, 0.2 m elements,
//! 12 elements per stack, a coarse elastic plate, two spall events, 0.32 s) written by
//! the build before the rewrite (commit 50787e9); README.md there gives the command.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use icecrush::lanes::{Precision, SimdLevel};
use icecrush::scenario;
use icecrush::solver::HexBlock;
use icecrush::workflow::{build_patch, stage_spec};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/kernel_golden");

fn scenario_text(precision: &str, threads: usize) -> String {
    let text = std::fs::read_to_string(Path::new(DATA).join("coarse_pyramid.toml"))
        .expect("the golden scenario");
    text.replace(
        "[solver]\n",
        &format!("[solver]\nprecision = \"{precision}\"\nthreads = {threads}\n"),
    )
}

/// Runs `icecrush-impact run` on the golden scenario; returns the series CSV text.
fn run_cli(precision: &str, threads: usize) -> String {
    let dir: PathBuf = std::env::temp_dir().join(format!(
        "icecrush_kernel_{precision}_{threads}_{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("coarse_pyramid.toml");
    std::fs::write(&path, scenario_text(precision, threads)).unwrap();
    let out = dir.join("report");
    let status = Command::new(env!("CARGO_BIN_EXE_icecrush-impact"))
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("the CLI runs");
    assert!(
        status.status.success(),
        "run failed: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let csv = std::fs::read_to_string(out.join("run.csv")).expect("run.csv");
    let _ = std::fs::remove_dir_all(&dir);
    csv
}

/// The four runs, each made once: (double, 1 thread), (double, 2), (single, 1), (single, 2).
fn runs() -> &'static [String; 4] {
    static RUNS: OnceLock<[String; 4]> = OnceLock::new();
    RUNS.get_or_init(|| {
        [
            run_cli("double", 1),
            run_cli("double", 2),
            run_cli("single", 1),
            run_cli("single", 2),
        ]
    })
}

fn golden() -> String {
    std::fs::read_to_string(Path::new(DATA).join("run.csv")).expect("the golden series")
}

/// Columns of a series CSV.
fn columns(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let head: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols = vec![Vec::new(); head.len()];
    for line in lines {
        for (c, v) in cols.iter_mut().zip(line.split(',')) {
            c.push(v.parse::<f64>().expect("a number"));
        }
    }
    (head, cols)
}

/// Every column of the trajectory bit for bit. The energy sums go in other orders than in
/// the golden build (the per-node and per-element values are the same bits): the kinetic
/// energy over the nodes since the nodes are integrated within the element pass, the
/// internal, hourglass and damping energies over the elements since they are summed per
/// level of a tile's stacks. Each within 1e-12 of its largest value in the run, the
/// balance error made from them within 1e-12.
#[test]
fn double_precision_series_equal_the_golden_series_bitwise() {
    let g = golden();
    let (head, cols) = columns(&g);
    assert!(
        cols[0].len() > 700 && head.contains(&"force_n".to_string()),
        "the golden series has its samples"
    );
    assert_eq!(
        runs()[0],
        runs()[1],
        "double precision: the same series on 1 and 2 threads"
    );
    let col = |name: &str| head.iter().position(|h| h == name).expect(name);
    let largest = |c: usize| cols[c].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let balance = col("balance_error");
    // The energy sums, with the scale of their differences.
    let sums: Vec<(usize, f64)> = ["kinetic_j", "internal_j", "hourglass_j", "damping_j"]
        .iter()
        .map(|name| (col(name), largest(col(name))))
        .collect();
    assert!(
        sums.iter().all(|&(_, m)| m > 0.0),
        "the run moves, crushes and damps: largest energies {sums:?}"
    );
    let (_, got) = columns(&runs()[0]);
    assert_eq!(got[0].len(), cols[0].len(), "the same samples");
    for c in 0..cols.len() {
        for i in 0..cols[c].len() {
            let (want, have) = (cols[c][i], got[c][i]);
            let sum = sums.iter().find(|&&(s, _)| s == c);
            if sum.is_some() || c == balance {
                let (err, tol) = match sum {
                    Some(&(_, scale)) => ((have - want).abs() / scale, 1e-12),
                    None => ((have - want).abs(), 1e-12),
                };
                assert!(
                    err <= tol,
                    "{} at sample {i}: {have:e} against the golden {want:e} (difference \
                     {err:e}, allowed {tol:e})",
                    head[c]
                );
            } else {
                assert_eq!(
                    have.to_bits(),
                    want.to_bits(),
                    "{} at sample {i}: {have:e} against the golden {want:e}: not the same bits",
                    head[c]
                );
            }
        }
    }
}

#[test]
fn single_precision_is_the_same_bits_on_one_and_two_threads() {
    assert!(
        runs()[2] == runs()[3],
        "single-precision series differ between 1 and 2 threads"
    );
}

/// The load record in single precision against double: every sample of the force within
/// 0.5 % of the peak, the peak and the impulse within 0.5 %, the energy balance as good
/// (within 0.01 % of the external work of the double run's).
#[test]
fn single_precision_load_record_is_within_half_a_percent_of_double() {
    let (head, d) = columns(&runs()[1]);
    let (_, s) = columns(&runs()[3]);
    let col = |name: &str| head.iter().position(|h| h == name).expect(name);
    let (f, t, be) = (col("force_n"), col("time_s"), col("balance_error"));
    assert_eq!(d[f].len(), s[f].len(), "same samples");
    let peak = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
    let (pd, ps) = (peak(&d[f]), peak(&s[f]));
    assert!(pd > 2.0e6, "the run must load the ice: peak {pd} N");
    let worst = d[f]
        .iter()
        .zip(&s[f])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 0.005 * pd,
        "force samples differ by up to {worst:.4e} N = {:.4} % of the peak {pd:.4e} N",
        100.0 * worst / pd
    );
    assert!(
        (ps - pd).abs() <= 0.005 * pd,
        "peak force single {ps:.6e} N vs double {pd:.6e} N"
    );
    let impulse = |v: &[f64]| -> f64 {
        (1..v.len())
            .map(|i| 0.5 * (v[i] + v[i - 1]) * (d[t][i] - d[t][i - 1]))
            .sum()
    };
    let (id, is) = (impulse(&d[f]), impulse(&s[f]));
    assert!(
        (is - id).abs() <= 0.005 * id,
        "impulse single {is:.6e} N s vs double {id:.6e} N s"
    );
    let worst_balance = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (bd, bs) = (worst_balance(&d[be]), worst_balance(&s[be]));
    assert!(
        bs <= bd + 1.0e-4,
        "energy balance error: single at most {bs:.3e}, double {bd:.3e}"
    );
}

/// The stacked element pass on every SIMD instruction set this CPU has (AVX-512, AVX2,
/// plain numbers), both precisions: node forces, energies, stable step and element states
/// the same bits, on a crushing snapshot of the golden model (capped stresses with shear,
/// a spall), with the golden model's 12 elements per stack and with 10, 15 and 7: stacks
/// that split into whole chunks and remainders of each lane width in other ways (in 16
/// single-precision AVX-512 lanes: 8 + 8 and 4 + 4 per set pair for 12, 8 + 8 and a
/// shared chunk of 2 + 2 for 10, 8 + 8 and a masked 7 + 7 for 15, one shared chunk for 7).
#[test]
fn every_simd_level_gives_the_same_bits() {
    for (layers, per_layer) in [(6, 2), (5, 2), (5, 3), (7, 1)] {
        for precision in [Precision::Double, Precision::Single] {
            simd_levels_agree(precision, layers, per_layer);
        }
    }
}

/// [`every_simd_level_gives_the_same_bits`] for one precision and stack height
/// (`layers * per_layer` elements per stack).
fn simd_levels_agree(precision: Precision, layers: usize, per_layer: usize) {
    let text = scenario_text(precision.name(), 1)
        .replace("layers = 6\n", &format!("layers = {layers}\n"))
        .replace(
            "elements_per_layer = 2\n",
            &format!("elements_per_layer = {per_layer}\n"),
        );
    let mut s = scenario::parse(&text, "coarse.toml").expect("the golden scenario parses");
    let ps = &s.process_surface;
    assert_eq!(
        (ps.layers, ps.elements_per_layer),
        (layers, per_layer),
        "the scenario has the stack height asked for"
    );
    s.solver.precision = precision;
    let spec = stage_spec(&s, "run", s.spalls.clone()).expect("a stage");
    let mut patch = build_patch(&spec).expect("the patch builds");
    assert!(HexBlock::is_stacked(&patch.blocks), "the mesh is stacked");
    patch.start_plate(-3.0).unwrap();
    for _ in 0..1500 {
        patch.step(-3.0).unwrap();
    }
    let levels = SimdLevel::detect().and_lower();
    let mut results = Vec::new();
    for &level in &levels {
        let mut blocks = patch.blocks.clone();
        let mut nodes = patch.nodes.clone();
        nodes.clear_forces();
        HexBlock::use_simd(&mut blocks, level);
        let mut params = spec.patch.solver.element;
        params.precision = precision;
        let step = HexBlock::compute_pair_forces(&mut blocks, &mut nodes, 3.0e-6, &params, 0.0, 0)
            .expect("the pass runs");
        let states: Vec<u64> = (0..2)
            .flat_map(|b| {
                let blk = &blocks[b];
                (0..blk.len()).flat_map(move |e| {
                    let st = blk.stress(e);
                    [st[2], st[4], st[5], blk.volume(e), blk.work_j(e)].map(f64::to_bits)
                })
            })
            .collect();
        let f: Vec<u64> = nodes.fz.iter().map(|x| x.to_bits()).collect();
        results.push((level.name(), step, f, states));
    }
    let loaded = (0..patch.blocks[0].len())
        .filter(|&e| patch.blocks[0].stress(e)[2] < -1.0e6)
        .count();
    assert!(
        loaded > 20,
        "the snapshot must have loaded elements ({loaded})"
    );
    let cells = layers * per_layer;
    assert_eq!(
        patch.blocks[0].len() % cells,
        0,
        "stacks of {cells} elements"
    );
    let (name0, step0, f0, s0) = &results[0];
    for (name, step, f, st) in &results[1..] {
        assert!(
            step == step0 && f == f0 && st == s0,
            "{}, {cells} elements per stack: {name} differs from {name0} (energies \
             {step:?} vs {step0:?})",
            precision.name()
        );
    }
    eprintln!(
        "{}, {cells} elements per stack: levels {:?} agree",
        precision.name(),
        results.iter().map(|r| r.0).collect::<Vec<_>>()
    );
}

/// Dead elements (spalled facets, the M1 set of the M2-only stage) cost no kernel: a stack
/// whose elements of one set are all dead is not walked in that set, and a lane chunk of
/// dead elements skips the kernel. Neither may change the pass. On a crushing snapshot,
/// after passes have written every stack's forces, elements of the most loaded stacks die:
/// - "M2 only": the whole M1 set, and in the M2 set six whole stacks, the lowest 8 levels
///   of a seventh (whole chunks of 4 and of 8 lanes) and the lowest 2 of an eighth (a
///   chunk of dead and alive lanes);
/// - "spalls": two whole stacks of the M1 set, the top 4 levels of a third in both sets
///   (the remainders that share a chunk in single precision), the lowest 8 levels of a
///   fourth in the M2 set and levels 8 and 9 of a fifth in the M1 set (a shared chunk of
///   dead and alive lanes).
///
/// The stacked pass then gives the block-by-block pass's element states (which walk only
/// the alive elements) bit for bit, and its node forces, energies and stable step to
/// rounding (they are summed in another order); every dead element keeps its stress,
/// volume and work.
#[test]
fn dead_elements_are_skipped_without_changing_the_pass() {
    const CELLS: usize = 12;
    for precision in [Precision::Double, Precision::Single] {
        let mut s = scenario::parse(&scenario_text(precision.name(), 1), "coarse.toml")
            .expect("the golden scenario parses");
        s.solver.precision = precision;
        let spec = stage_spec(&s, "run", Vec::new()).expect("a stage");
        let mut patch = build_patch(&spec).expect("the patch builds");
        assert!(HexBlock::is_stacked(&patch.blocks), "the mesh is stacked");
        patch.start_plate(-3.0).unwrap();
        for _ in 0..1500 {
            patch.step(-3.0).unwrap();
        }
        let before = patch.blocks.clone();
        assert_eq!(before[1].len() % CELLS, 0, "stacks of {CELLS} elements");
        let stacks = before[1].len() / CELLS;
        let load = |k: usize| -> f64 {
            (0..CELLS)
                .map(|l| -before[0].stress(k * CELLS + l)[2] - before[1].stress(k * CELLS + l)[2])
                .sum()
        };
        let mut by_load: Vec<usize> = (0..stacks).collect();
        by_load.sort_by(|&a, &b| load(b).total_cmp(&load(a)));
        // Levels `levels` of the stacks `ks`.
        let levels = |ks: &[usize], levels: std::ops::Range<usize>| -> Vec<usize> {
            ks.iter()
                .flat_map(|&k| levels.clone().map(move |l| k * CELLS + l))
                .collect()
        };
        let b = &by_load;
        let cases: [(&str, Vec<usize>, Vec<usize>); 2] = [
            (
                "M2 only",
                (0..before[0].len()).collect(),
                [
                    levels(&b[..6], 0..CELLS),
                    levels(&b[6..7], 0..8),
                    levels(&b[7..8], 0..2),
                ]
                .concat(),
            ),
            (
                "spalls",
                [
                    levels(&b[..2], 0..CELLS),
                    levels(&b[2..3], 8..CELLS),
                    levels(&b[4..5], 8..10),
                ]
                .concat(),
                [levels(&b[2..3], 8..CELLS), levels(&b[3..4], 0..8)].concat(),
            ),
        ];
        let mut params = spec.patch.solver.element;
        params.precision = precision;
        for (case, kill0, kill1) in cases {
            let what = format!("{}, {case}", precision.name());
            let mut stacked = before.clone();
            stacked[0].kill_many(&kill0);
            stacked[1].kill_many(&kill1);
            let mut reference = stacked.clone();
            HexBlock::unstack(&mut reference);
            let pass = |blocks: &mut [HexBlock; 2]| {
                let mut nodes = patch.nodes.clone();
                nodes.clear_forces();
                let step =
                    HexBlock::compute_pair_forces(blocks, &mut nodes, 3.0e-6, &params, 0.0, 0)
                        .expect("the pass runs");
                (step, nodes.fz)
            };
            let (step_s, f_s) = pass(&mut stacked);
            let (step_r, f_r) = pass(&mut reference);
            let state = |b: &HexBlock, e: usize| {
                let st = b.stress(e);
                [st[2], st[4], st[5], b.volume(e), b.work_j(e)].map(f64::to_bits)
            };
            let mut loaded = 0;
            for set in 0..2 {
                for e in 0..stacked[set].len() {
                    let (a, r) = (state(&stacked[set], e), state(&reference[set], e));
                    assert_eq!(
                        a,
                        r,
                        "{what}: set {set} element {e} (alive {}): stacked state {:?} vs block \
                         by block {:?}",
                        stacked[set].is_alive(e),
                        a.map(f64::from_bits),
                        r.map(f64::from_bits)
                    );
                    if !stacked[set].is_alive(e) {
                        assert_eq!(
                            a,
                            state(&before[set], e),
                            "{what}: a dead element keeps its state"
                        );
                    } else if stacked[set].stress(e)[2] < -1.0e5 {
                        loaded += 1;
                    }
                }
            }
            assert!(
                loaded > 20,
                "{what}: the snapshot must have live elements under load ({loaded} below -0.1 MPa)"
            );
            let scale = f_r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(
                scale > 1.0e3,
                "{what}: the live elements must load the nodes ({scale} N)"
            );
            // (Single precision sums each level's two element forces in `f32` first.)
            let tol = match precision {
                Precision::Double => 1e-12,
                Precision::Single => 1e-6,
            };
            for (n, (a, r)) in f_s.iter().zip(&f_r).enumerate() {
                assert!(
                    (a - r).abs() <= tol * scale,
                    "{what}: node {n}: stacked force {a} N vs block by block {r} N"
                );
            }
            for (name, a, r) in [
                ("internal", step_s.internal_j, step_r.internal_j),
                ("hourglass", step_s.hourglass_j, step_r.hourglass_j),
                ("damping", step_s.damping_j, step_r.damping_j),
            ] {
                assert!(
                    (a - r).abs() <= tol * r.abs().max(1e-30),
                    "{what}: {name} energy of the pass: stacked {a} J vs block by block {r} J"
                );
            }
            assert_eq!(
                step_s.stable_dt_s.to_bits(),
                step_r.stable_dt_s.to_bits(),
                "{what}: stable step {} s vs {} s",
                step_s.stable_dt_s,
                step_r.stable_dt_s
            );
        }
    }
}
