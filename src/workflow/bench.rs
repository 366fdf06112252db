//! The speed benchmark: the paper's pyramid indentation model at paper resolution, timed
//! through the production stage loop ([`run_stage`]: elements, plate, contact, spall
//! schedule and output sampling, everything a run does per step). [`BenchShape`] puts
//! another process-surface shape on the same base, layers, mesh size and plate, so the
//! cost per element-step of the shapes can be compared.
//!
//! The model is `scenarios/pyramid_indentation.toml` (embedded) with the facet element size
//! set to [`crate::geometry::PAPER_ELEMENT_SIZE_M`] (about 45,700 hexahedra in both sets) and
//! the elastic plate meshed at the same size (80 x 80 = 6,400 shells). So that the timed
//! steps have contact (crushing foam, capped stresses, penalty springs) the plate first
//! crushes into the apex quickly ([`BenchOptions::warmup_rate_m_s`]) to
//! [`BenchOptions::warmup_penetration_m`]; the timed steps then run at the paper's rate.

use std::num::NonZeroUsize;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use crate::coupling::{EndReason, PlateDriver};
use crate::geometry::mesh_file::parse_obj;
use crate::geometry::{
    Cone, EllipsoidCap, FacetShape, IceBody, IceBodyCap, Pyramid, ScannedSurface, SiteFrame,
    SurfaceShape, Wedge, PAPER_ELEMENT_SIZE_M,
};
use crate::lanes::{Precision, SimdLevel};
use crate::scenario::{self, PlateSpec, RunKind, Scenario};

use super::build::stage_spec;
use super::core_latency::thread_round_trip_ns;
use super::job::{on_current_pool_worker, on_new_pool_worker};
use super::options::NoProgress;
use super::stage::{build_patch, run_stage, NoSink, StageEnd, StageSpec};

/// The scenario the benchmark runs (the paper's pyramid indentation test).
const PYRAMID_SCENARIO: &str = include_str!("../../scenarios/pyramid_indentation.toml");

/// The bundled growler mesh (`bench --shape mesh`).
const GROWLER_OBJ: &str = include_str!("../../scenarios/growler.obj");

/// The process-surface shape the benchmark puts on the paper's 1.47 m base (same layers,
/// mesh size, plate, spalls and run).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BenchShape {
    /// The paper's 8 degree pyramid.
    #[default]
    Pyramid,
    /// An 8 degree wedge (ice edge).
    Wedge,
    /// An 8 degree cone in 6 sectors (the grid layout).
    Cone,
    /// The cap of a 2.5 m sphere.
    Sphere,
    /// The cap of an ellipsoid of semi-axes 2.5, 2.0, 1.5 m.
    Ellipsoid,
    /// The cap of a 300 t bergy bit (the `[ice]` sphere of 4.3 m radius) seen along -x.
    FromIce,
    /// The bundled growler mesh (`scenarios/growler.obj`).
    Mesh,
}

impl BenchShape {
    /// Every shape, the pyramid first.
    pub const ALL: [BenchShape; 7] = [
        BenchShape::Pyramid,
        BenchShape::Wedge,
        BenchShape::Cone,
        BenchShape::Sphere,
        BenchShape::Ellipsoid,
        BenchShape::FromIce,
        BenchShape::Mesh,
    ];

    /// The scenario name of the shape.
    pub fn name(self) -> &'static str {
        match self {
            BenchShape::Pyramid => "pyramid",
            BenchShape::Wedge => "wedge",
            BenchShape::Cone => "cone",
            BenchShape::Sphere => "sphere",
            BenchShape::Ellipsoid => "ellipsoid",
            BenchShape::FromIce => "from_ice",
            BenchShape::Mesh => "mesh",
        }
    }

    /// The shape of this name, if any.
    pub fn from_name(name: &str) -> Option<BenchShape> {
        BenchShape::ALL.into_iter().find(|s| s.name() == name)
    }

    /// This shape on the base of side `base_m` (m).
    fn surface(self, base_m: f64) -> Result<std::sync::Arc<dyn SurfaceShape>, BenchError> {
        use std::sync::Arc;
        let e = |e: crate::geometry::GeometryError| BenchError::Setup(e.to_string());
        Ok(match self {
            BenchShape::Pyramid => {
                Arc::new(Pyramid::new(base_m, 8.0, FacetShape::Flat).map_err(e)?)
            }
            BenchShape::Wedge => Arc::new(Wedge::new(base_m, 8.0).map_err(e)?),
            BenchShape::Cone => Arc::new(Cone::new(base_m, 8.0, 6).map_err(e)?),
            BenchShape::Sphere => Arc::new(EllipsoidCap::sphere(base_m, 2.5, 4).map_err(e)?),
            BenchShape::Ellipsoid => {
                Arc::new(EllipsoidCap::ellipsoid(base_m, [2.5, 2.0, 1.5], 4).map_err(e)?)
            }
            BenchShape::FromIce => Arc::new(
                IceBodyCap::new(
                    base_m,
                    4,
                    IceBody::Ellipsoid {
                        semi_axes_m: [4.3; 3],
                    },
                    [0.0; 3],
                    SiteFrame {
                        site_m: [-4.3, 0.0, 0.0],
                        t1: [0.0, -1.0, 0.0],
                        t2: [0.0, 0.0, 1.0],
                        normal: [-1.0, 0.0, 0.0],
                    },
                )
                .map_err(e)?,
            ),
            BenchShape::Mesh => {
                let soup = parse_obj(GROWLER_OBJ).map_err(|x| BenchError::Setup(x.to_string()))?;
                Arc::new(ScannedSurface::new(base_m, 4, None, &soup).map_err(e)?)
            }
        })
    }
}

/// Why the benchmark could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BenchError {
    #[error("bench: {0}")]
    InvalidOption(String),
    #[error("bench: building the model: {0}")]
    Setup(String),
    #[error("bench: cannot start a pool of {threads} threads: {message}; give fewer --threads")]
    ThreadPool { threads: usize, message: String },
    #[error("bench: the run stopped after {steps} steps: {message}")]
    Run { steps: u64, message: String },
}

/// What the benchmark runs.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchOptions {
    /// Timed steps, >= 1.
    pub steps: usize,
    /// Rayon pool size (None: the global pool, all cores).
    pub threads: Option<usize>,
    /// Facet (and plate) element size, m (paper resolution: 0.04 m).
    pub element_size_m: f64,
    /// Plate travel into the ice before the timed steps, m.
    pub warmup_penetration_m: f64,
    /// Plate speed during the warm-up, m/s (> 0).
    pub warmup_rate_m_s: f64,
    /// The process-surface shape (default the paper's pyramid).
    pub shape: BenchShape,
    /// Arithmetic of the element kernel (`solver.precision`).
    pub precision: Precision,
}

impl Default for BenchOptions {
    fn default() -> Self {
        BenchOptions {
            steps: 2000,
            threads: None,
            element_size_m: PAPER_ELEMENT_SIZE_M,
            warmup_penetration_m: 0.02,
            warmup_rate_m_s: 4.0,
            shape: BenchShape::Pyramid,
            precision: Precision::default(),
        }
    }
}

/// The measured figures.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchResult {
    /// The process-surface shape.
    pub shape: BenchShape,
    pub element_size_m: f64,
    pub hexahedra: usize,
    pub shells: usize,
    /// Facet nodes plus plate nodes.
    pub nodes: usize,
    /// Warm-up steps (not timed).
    pub warmup_steps: u64,
    /// Timed steps.
    pub steps: u64,
    /// Wall time of the timed steps, s.
    pub wall_s: f64,
    /// CPU time of all threads of the process over the timed steps, s (0 where
    /// /proc is not available). Below `threads * wall_s` when other work shares the cores.
    pub cpu_s: f64,
    /// Mean time step over the timed steps, s.
    pub time_step_s: f64,
    /// Penetration (plate corner travel) at the end, m.
    pub penetration_m: f64,
    /// Contact force at the end, N.
    pub force_n: f64,
    /// Peak resident memory of the process (VmHWM), MiB; 0 where /proc is not available.
    pub peak_memory_mib: f64,
    /// Threads of the pool the run used.
    pub threads: usize,
    /// The paper's run length the projection is made for, s.
    pub full_run_s: f64,
    /// Arithmetic of the element kernel and the SIMD instructions its lanes used.
    pub precision: Precision,
    pub simd: &'static str,
    /// With more than one thread: the round trip of a cache line between two threads
    /// ([`thread_round_trip_ns`]), ns, measured before the warm-up and after the timed
    /// steps. Tens of ns where the cores share a cache, hundreds where they do not (a
    /// virtual machine's vCPUs may be placed either way and moved): two-thread timings
    /// are comparable only between runs with similar values.
    pub round_trip_ns: Option<[f64; 2]>,
}

impl BenchResult {
    pub fn steps_per_s(&self) -> f64 {
        self.steps as f64 / self.wall_s
    }

    /// All-in wall time per element and step (hexahedra + shells), ns.
    pub fn ns_per_element_step(&self) -> f64 {
        1e9 * self.wall_s / (self.steps as f64 * (self.hexahedra + self.shells) as f64)
    }

    /// Steps of a [`BenchResult::full_run_s`] run at the measured step, times the measured
    /// cost of a step, s.
    pub fn projected_full_run_s(&self) -> f64 {
        self.full_run_s / self.time_step_s * self.wall_s / self.steps as f64
    }

    /// The `key: value` lines the CLI prints.
    pub fn lines(&self) -> Vec<(String, String)> {
        let kv = |k: &str, v: String| (k.to_string(), v);
        let mut lines = vec![
            kv("shape", self.shape.name().to_string()),
            kv("element_size_m", format!("{}", self.element_size_m)),
            kv("hexahedra", self.hexahedra.to_string()),
            kv("shells", self.shells.to_string()),
            kv("nodes", self.nodes.to_string()),
            kv("warmup_steps", self.warmup_steps.to_string()),
            kv("steps", self.steps.to_string()),
            kv("wall_s", format!("{:.3}", self.wall_s)),
            kv("cpu_s", format!("{:.3}", self.cpu_s)),
            kv("steps_per_s", format!("{:.1}", self.steps_per_s())),
            kv(
                "ns_per_element_step",
                format!("{:.1}", self.ns_per_element_step()),
            ),
            kv("time_step_s", format!("{:.4e}", self.time_step_s)),
            kv(
                "projected_full_run_s",
                format!("{:.0}", self.projected_full_run_s()),
            ),
            kv("penetration_m", format!("{:.4}", self.penetration_m)),
            kv("force_n", format!("{:.4e}", self.force_n)),
            kv("peak_memory_mib", format!("{:.1}", self.peak_memory_mib)),
            kv("threads", self.threads.to_string()),
            kv("precision", self.precision.name().to_string()),
            kv("simd", self.simd.to_string()),
        ];
        if let Some([before, after]) = self.round_trip_ns {
            lines.push(kv(
                "thread_round_trip_ns",
                format!("{before:.0} {after:.0}"),
            ));
        }
        lines
    }
}

/// The benchmark's scenario: the paper's pyramid indentation test with facet and plate
/// elements of `element_size_m` (m).
///
/// # Errors
/// [`BenchError::InvalidOption`] for a size that is not finite and > 0;
/// [`BenchError::Setup`] if the embedded scenario does not validate.
pub fn bench_scenario(element_size_m: f64) -> Result<Scenario, BenchError> {
    if !(element_size_m.is_finite() && element_size_m > 0.0) {
        return Err(BenchError::InvalidOption(format!(
            "element size {element_size_m} m must be a finite number > 0"
        )));
    }
    let mut s = scenario::parse(PYRAMID_SCENARIO, "pyramid_indentation.toml")
        .map_err(|e| BenchError::Setup(e.to_string()))?;
    s.process_surface.element_size_m = element_size_m;
    if let PlateSpec::Elastic(p) = &mut s.plate {
        // The scenario's default plate mesh: about one shell per facet element size.
        let n = |len: f64| (len / element_size_m).round().clamp(4.0, 2000.0) as usize;
        p.elements = [n(p.size_m[0]), n(p.size_m[1])];
    }
    Ok(s)
}

/// The stage the benchmark runs for `element_size_m` (m) on the paper's pyramid, with the
/// element kernel in `precision`.
///
/// # Errors
/// As [`bench_scenario`].
pub fn bench_stage(
    element_size_m: f64,
    precision: Precision,
) -> Result<(Scenario, StageSpec), BenchError> {
    bench_stage_of(element_size_m, BenchShape::Pyramid, precision)
}

/// The stage the benchmark runs for `element_size_m` (m) with `shape` on the paper's base
/// and the element kernel in `precision`.
///
/// # Errors
/// As [`bench_scenario`], and a shape that cannot be built.
pub fn bench_stage_of(
    element_size_m: f64,
    shape: BenchShape,
    precision: Precision,
) -> Result<(Scenario, StageSpec), BenchError> {
    let mut s = bench_scenario(element_size_m)?;
    s.solver.precision = precision;
    let mut spec =
        stage_spec(&s, "bench", s.spalls.clone()).map_err(|e| BenchError::Setup(e.to_string()))?;
    if shape != BenchShape::Pyramid {
        spec.patch.geometry.shape = shape.surface(s.process_surface.base_m)?;
    }
    Ok((s, spec))
}

/// Drives the plate fast to the warm-up penetration, then at the paper's rate; times the
/// `steps` loop iterations that follow.
struct BenchDriver {
    fast_m_s: f64,
    slow_m_s: f64,
    warmup_m: f64,
    steps: u64,
    travel_m: f64,
    warmup_steps: u64,
    timed: u64,
    timed_dt_s: f64,
    start: Option<Instant>,
    cpu_start_s: f64,
    wall_s: f64,
    cpu_s: f64,
    done: bool,
}

impl PlateDriver for BenchDriver {
    fn plate_velocity(&self) -> f64 {
        if self.start.is_none() {
            -self.fast_m_s
        } else {
            -self.slow_m_s
        }
    }

    fn penetration_m(&self) -> f64 {
        self.travel_m
    }

    fn advance(&mut self, dt_s: f64, _force_n: f64, _centroid_m: [f64; 2]) -> Result<(), String> {
        self.travel_m += -self.plate_velocity() * dt_s;
        match self.start {
            None => {
                self.warmup_steps += 1;
                if self.travel_m >= self.warmup_m {
                    // One loop iteration lies between two `advance` calls: time from here.
                    self.cpu_start_s = process_cpu_s();
                    self.start = Some(Instant::now());
                }
            }
            Some(start) => {
                self.timed += 1;
                self.timed_dt_s += dt_s;
                if self.timed >= self.steps && !self.done {
                    self.wall_s = start.elapsed().as_secs_f64();
                    self.cpu_s = (process_cpu_s() - self.cpu_start_s).max(0.0);
                    self.done = true;
                }
            }
        }
        Ok(())
    }

    fn finished(&self, _time_s: f64, _force_n: f64) -> Option<EndReason> {
        self.done.then_some(EndReason::DurationReached)
    }

    fn end_time_s(&self) -> f64 {
        1.0
    }
}

/// CPU time of all threads of this process so far (sum of the on-CPU times in
/// /proc/self/task/*/schedstat), s; 0 if unknown.
pub fn process_cpu_s() -> f64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return 0.0;
    };
    let mut ns = 0u64;
    for t in tasks.flatten() {
        if let Ok(text) = std::fs::read_to_string(t.path().join("schedstat")) {
            ns += text
                .split_whitespace()
                .next()
                .and_then(|v| v.parse::<u64>().ok())
                .unwrap_or(0);
        }
    }
    ns as f64 * 1e-9
}

/// Peak resident memory of this process (VmHWM of /proc/self/status), MiB; 0 if unknown.
pub fn peak_memory_mib() -> f64 {
    let Ok(status) = std::fs::read_to_string("/proc/self/status") else {
        return 0.0;
    };
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(0.0, |kib| kib / 1024.0)
}

/// Runs the benchmark.
///
/// # Errors
/// [`BenchError`] for invalid options, a model that does not build, a thread pool that
/// cannot start or a run that stops (instability) before the timed steps are done.
pub fn bench(options: &BenchOptions) -> Result<BenchResult, BenchError> {
    if options.steps == 0 {
        return Err(BenchError::InvalidOption(
            "steps must be >= 1 (give --steps N)".into(),
        ));
    }
    if !(options.warmup_rate_m_s.is_finite() && options.warmup_rate_m_s > 0.0) {
        return Err(BenchError::InvalidOption(format!(
            "warm-up rate {} m/s must be a finite number > 0",
            options.warmup_rate_m_s
        )));
    }
    if !(options.warmup_penetration_m.is_finite() && options.warmup_penetration_m >= 0.0) {
        return Err(BenchError::InvalidOption(format!(
            "warm-up penetration {} m must be a finite number >= 0",
            options.warmup_penetration_m
        )));
    }
    let threads = options
        .threads
        .map(|n| {
            NonZeroUsize::new(n).ok_or_else(|| {
                BenchError::InvalidOption("threads must be >= 1 (give --threads T)".into())
            })
        })
        .transpose()?;
    // On a worker of its pool, as `run` and `plan` work.
    match threads {
        None => on_current_pool_worker(|| run_bench(options)),
        Some(n) => {
            on_new_pool_worker(n, || run_bench(options)).map_err(|e| BenchError::ThreadPool {
                threads: n.get(),
                message: e.to_string(),
            })?
        }
    }
}

/// Wall time of one round-trip measurement.
const ROUND_TRIP_BUDGET: std::time::Duration = std::time::Duration::from_millis(20);

fn run_bench(options: &BenchOptions) -> Result<BenchResult, BenchError> {
    let (s, spec) = bench_stage_of(options.element_size_m, options.shape, options.precision)?;
    let slow = match &s.kind {
        RunKind::Indentation(i) => i.rate_m_s,
        RunKind::Impact(_) => 0.1,
    };
    let full_run_s = s.end_time_s();
    let mut patch = build_patch(&spec).map_err(|e| BenchError::Setup(e.to_string()))?;
    let mut driver = BenchDriver {
        fast_m_s: options.warmup_rate_m_s,
        slow_m_s: slow,
        warmup_m: options.warmup_penetration_m,
        steps: options.steps as u64,
        travel_m: 0.0,
        warmup_steps: 0,
        timed: 0,
        timed_dt_s: 0.0,
        start: None,
        cpu_start_s: 0.0,
        wall_s: 0.0,
        cpu_s: 0.0,
        done: false,
    };
    patch
        .start_plate(driver.plate_velocity())
        .map_err(|e| BenchError::Setup(e.to_string()))?;
    let (hexahedra, shells, nodes) = (patch.hexahedra(), patch.shells(), patch.node_count());
    let threads = rayon::current_num_threads();
    let round_trip = || {
        (threads > 1)
            .then(|| thread_round_trip_ns(ROUND_TRIP_BUDGET))
            .flatten()
    };
    let before = round_trip();
    let cancel = AtomicBool::new(false);
    let r = run_stage(&spec, patch, &mut driver, &mut NoSink, &NoProgress, &cancel);
    let after = round_trip();
    if !driver.done {
        let message = match &r.end {
            StageEnd::Failed { message, .. } => message.clone(),
            other => other.describe(),
        };
        return Err(BenchError::Run {
            steps: r.steps,
            message,
        });
    }
    let last = r.rows.last();
    let force_n = last
        .and_then(|row| r.column("force_n").map(|k| row[k]))
        .unwrap_or(0.0);
    Ok(BenchResult {
        shape: options.shape,
        element_size_m: options.element_size_m,
        hexahedra,
        shells,
        nodes,
        warmup_steps: driver.warmup_steps,
        steps: driver.timed,
        wall_s: driver.wall_s,
        cpu_s: driver.cpu_s,
        time_step_s: driver.timed_dt_s / driver.timed as f64,
        penetration_m: driver.travel_m,
        force_n,
        peak_memory_mib: peak_memory_mib(),
        threads,
        full_run_s,
        precision: options.precision,
        simd: SimdLevel::detect().name(),
        round_trip_ns: before.zip(after).map(|(b, a)| [b, a]),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_scenario_has_the_paper_resolution() {
        let s = bench_scenario(PAPER_ELEMENT_SIZE_M).expect("the embedded scenario is valid");
        assert_eq!(s.process_surface.element_size_m, PAPER_ELEMENT_SIZE_M);
        match &s.plate {
            PlateSpec::Elastic(p) => assert_eq!(
                p.elements,
                [80, 80],
                "plate mesh {:?}, expected 80 x 80 shells",
                p.elements
            ),
            PlateSpec::Rigid(_) => panic!("the paper's plate is elastic"),
        }
        assert_eq!(s.spalls.len(), 6, "the paper's six spall events");
        assert!(bench_scenario(0.0).is_err() && bench_scenario(f64::NAN).is_err());
    }

    /// `--threads 0` is refused before any work (rayon would read 0 as "all cores").
    #[test]
    fn zero_threads_are_refused() {
        let options = BenchOptions {
            threads: Some(0),
            steps: 1,
            element_size_m: 0.12,
            ..BenchOptions::default()
        };
        match bench(&options) {
            Err(BenchError::InvalidOption(m)) => assert!(
                m.contains("threads must be >= 1"),
                "the message names the option: {m}"
            ),
            other => panic!("threads 0: expected an invalid-option error, got {other:?}"),
        }
    }

    #[test]
    fn small_bench_runs_with_contact() {
        // A coarse model keeps the test fast; the figures must be finite and consistent.
        let options = BenchOptions {
            steps: 20,
            threads: Some(1),
            element_size_m: 0.12,
            warmup_penetration_m: 0.004,
            warmup_rate_m_s: 4.0,
            shape: BenchShape::Pyramid,
            precision: Precision::Single,
        };
        let r = bench(&options).expect("the bench runs");
        assert_eq!(r.steps, 20, "timed steps {}", r.steps);
        assert_eq!(r.threads, 1, "pool size {}", r.threads);
        assert_eq!(r.precision, Precision::Single, "the precision asked for");
        assert!(r.warmup_steps > 0, "warm-up steps {}", r.warmup_steps);
        assert!(
            r.penetration_m >= 0.004,
            "penetration {} m must reach the warm-up depth 0.004 m",
            r.penetration_m
        );
        assert!(
            r.force_n > 0.0,
            "contact must be active: force {} N",
            r.force_n
        );
        assert!(
            r.wall_s > 0.0 && r.ns_per_element_step().is_finite(),
            "wall {} s",
            r.wall_s
        );
        let expected = 1.0 / r.time_step_s * r.wall_s / 20.0;
        assert!(
            (r.projected_full_run_s() - expected).abs() <= 1e-9 * expected,
            "projection {} s vs {expected} s",
            r.projected_full_run_s()
        );
        let lines = r.lines();
        for key in [
            "hexahedra",
            "shells",
            "nodes",
            "steps",
            "wall_s",
            "steps_per_s",
            "ns_per_element_step",
            "time_step_s",
            "projected_full_run_s",
            "peak_memory_mib",
            "threads",
        ] {
            assert!(
                lines.iter().any(|(k, _)| k == key),
                "key {key} missing from {lines:?}"
            );
        }
        assert_eq!(
            r.round_trip_ns, None,
            "one thread: no round trip to measure"
        );
        assert!(bench(&BenchOptions {
            steps: 0,
            ..options.clone()
        })
        .is_err());
        // Two threads: the round trip between them, before and after the run.
        let two = bench(&BenchOptions {
            threads: Some(2),
            steps: 5,
            ..options.clone()
        })
        .expect("the bench runs on two threads");
        let rt = two.round_trip_ns.expect("two threads: a round trip");
        assert!(
            rt.iter().all(|ns| ns.is_finite() && *ns > 0.0),
            "round trips {rt:?} ns: expected finite times > 0"
        );
        assert!(
            two.lines().iter().any(|(k, _)| k == "thread_round_trip_ns"),
            "key thread_round_trip_ns missing from {:?}",
            two.lines()
        );
        // Every shape benches on the same base, with contact after the warm-up.
        for shape in BenchShape::ALL {
            let r = bench(&BenchOptions {
                shape,
                steps: 5,
                ..options.clone()
            })
            .unwrap_or_else(|e| panic!("{}: {e}", shape.name()));
            assert!(r.force_n > 0.0, "{}: force {} N", shape.name(), r.force_n);
            assert_eq!(BenchShape::from_name(shape.name()), Some(shape));
            assert_eq!(
                r.lines()[0],
                ("shape".to_string(), shape.name().to_string())
            );
        }
        assert_eq!(BenchShape::from_name("blob"), None);
    }
}
