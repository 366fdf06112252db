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
/// a spall).
#[test]
fn every_simd_level_gives_the_same_bits() {
    for precision in [Precision::Double, Precision::Single] {
        let mut s = scenario::parse(&scenario_text(precision.name(), 1), "coarse.toml")
            .expect("the golden scenario parses");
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
            let step =
                HexBlock::compute_pair_forces(&mut blocks, &mut nodes, 3.0e-6, &params, 0.0, 0)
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
        let (name0, step0, f0, s0) = &results[0];
        for (name, step, f, st) in &results[1..] {
            assert!(
                step == step0 && f == f0 && st == s0,
                "{}: {name} differs from {name0} (energies {step:?} vs {step0:?})",
                precision.name()
            );
        }
        eprintln!(
            "{}: levels {:?} agree",
            precision.name(),
            results.iter().map(|r| r.0).collect::<Vec<_>>()
        );
    }
}
