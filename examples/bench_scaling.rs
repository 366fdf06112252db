//! Cost per step against model size: the benchmark model at facet element sizes 0.08 m and
//! 0.04 m (about 4x the elements). A linear solver costs about 4x per step; the target is
//! at most 4.4x.
//!
//! `cargo run --release --example bench_scaling -- [STEPS] [THREADS]` (defaults 500, all
//! cores). Prints one line per size and the ratio.

use icecrush::workflow::{bench, BenchOptions, BenchResult};

fn run(size_m: f64, steps: usize, threads: Option<usize>) -> Result<BenchResult, String> {
    let options = BenchOptions {
        steps,
        threads,
        element_size_m: size_m,
        ..BenchOptions::default()
    };
    bench(&options).map_err(|e| e.to_string())
}

fn main() -> std::process::ExitCode {
    let mut args = std::env::args().skip(1);
    let steps = match args.next().map(|s| s.parse::<usize>()) {
        None => 500,
        Some(Ok(n)) if n >= 1 => n,
        Some(_) => {
            eprintln!("error: STEPS must be an integer >= 1");
            return std::process::ExitCode::from(2);
        }
    };
    let threads = match args.next().map(|s| s.parse::<usize>()) {
        None => None,
        Some(Ok(t)) if t >= 1 => Some(t),
        Some(_) => {
            eprintln!("error: THREADS must be an integer >= 1");
            return std::process::ExitCode::from(2);
        }
    };
    let mut results = Vec::new();
    for size in [0.08, 0.04] {
        match run(size, steps, threads) {
            Ok(r) => {
                println!(
                    "element_size {:.2} m: {} hexahedra + {} shells, {:.3} ms/step, {:.1} ns/element-step, {} threads",
                    size,
                    r.hexahedra,
                    r.shells,
                    1e3 * r.wall_s / r.steps as f64,
                    r.ns_per_element_step(),
                    r.threads
                );
                results.push(r);
            }
            Err(e) => {
                eprintln!("error: {e}");
                return std::process::ExitCode::FAILURE;
            }
        }
    }
    let (a, b) = (&results[0], &results[1]);
    let elements = |r: &BenchResult| (r.hexahedra + r.shells) as f64;
    let step_cost = |r: &BenchResult| r.wall_s / r.steps as f64;
    let size_ratio = elements(b) / elements(a);
    let cost_ratio = step_cost(b) / step_cost(a);
    println!("element ratio: {size_ratio:.2}");
    println!(
        "cost per step ratio: {cost_ratio:.2} (target <= {:.2})",
        1.1 * size_ratio
    );
    std::process::ExitCode::SUCCESS
}
