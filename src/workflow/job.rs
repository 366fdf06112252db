//! One job (a run or a plan) of a scenario: what its stages share (the options, the impact
//! set-up made once, the folder of the field output), how a stage is built and run (with
//! its CSV sink and observers), and the [`Outcome`] at the end.

use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};

use crate::coupling::{PlateDriver, PrescribedMotion};
use crate::geometry::ProcessSurface;
use crate::report::PopovReport;
use crate::scenario::{RunKind, Scenario};
use crate::spall::SpallEvent;
use crate::Error;

use super::build::{process_surface, stage_spec_on};
use super::csv_sink::CsvSink;
use super::impact_setup::ImpactSetup;
use super::observer::{field_output, NoObserver, StageObserver};
use super::options::RunOptions;
use super::outcome::Outcome;
use super::schedule::PlanBounds;
use super::stage::{build_patch, run_stage_observed, NoSink, SampleSink, StageResult};
use super::summary;

/// What moves the plate in every stage of the job.
// One per job: the size difference of the variants costs nothing.
#[allow(clippy::large_enum_variant)]
enum Motion {
    /// Prescribed rate of an indentation test, m/s, for a duration, s.
    Prescribed { rate_m_s: f64, duration_s: f64 },
    /// The two rigid bodies of an impact.
    Bodies(ImpactSetup),
}

/// The stages of one scenario, run with the same options and set-up.
pub(crate) struct Job<'a> {
    pub scenario: &'a Scenario,
    pub options: RunOptions<'a>,
    motion: Motion,
    /// The process surface every stage runs on (made once: for `from_ice` from the
    /// impact set-up).
    surface: ProcessSurface,
    /// Where the ParaView field output of each stage goes, if anywhere.
    vtk_dir: Option<PathBuf>,
}

/// The folder of the field output: [`RunOptions::vtk_into`], else `<CSV folder>/vtk` when
/// the scenario asks for it (`output.vtk = true`); a scenario that asks for it with no
/// folder to write into is refused rather than run without it.
fn vtk_dir(scenario: &Scenario, options: &RunOptions<'_>) -> Result<Option<PathBuf>, Error> {
    if let Some(dir) = options.vtk_dir() {
        return Ok(Some(dir.to_path_buf()));
    }
    if !scenario.output.vtk {
        return Ok(None);
    }
    match options.stream_dir() {
        Some(dir) => Ok(Some(dir.join("vtk"))),
        None => Err(Error::Unsuitable(
            "output.vtk = true: the ParaView field output needs a folder; give              RunOptions::vtk_into(dir) or RunOptions::stream_csv_into(dir) (it then goes to              dir/vtk/), or set output.vtk = false to run without it"
                .to_string(),
        )),
    }
}

impl<'a> Job<'a> {
    /// Sets the job up: the impact's bodies and site (once), the folder the CSVs stream
    /// into, where the field output goes (its folders are made as each stage starts, so
    /// that one that cannot be made fails the stage and keeps what was computed).
    pub fn new(scenario: &'a Scenario, options: RunOptions<'a>) -> Result<Self, Error> {
        let vtk_dir = vtk_dir(scenario, &options)?;
        if let Some(dir) = options.stream_dir() {
            std::fs::create_dir_all(dir).map_err(|error| Error::Folder {
                path: dir.to_path_buf(),
                error,
            })?;
        }
        let motion = match &scenario.kind {
            RunKind::Indentation(i) => Motion::Prescribed {
                rate_m_s: i.rate_m_s,
                duration_s: i.duration_s,
            },
            RunKind::Impact(i) => Motion::Bodies(ImpactSetup::new(i)?),
        };
        let surface = process_surface(
            scenario,
            match &motion {
                Motion::Bodies(b) => Some(b),
                Motion::Prescribed { .. } => None,
            },
        )?;
        Ok(Job {
            scenario,
            options,
            motion,
            surface,
            vtk_dir,
        })
    }

    /// The process surface the stages run on.
    pub fn surface(&self) -> &ProcessSurface {
        &self.surface
    }

    /// The impact set-up (impacts only).
    pub fn impact(&self) -> Option<&ImpactSetup> {
        match &self.motion {
            Motion::Bodies(b) => Some(b),
            Motion::Prescribed { .. } => None,
        }
    }

    /// Builds and runs the stage `name` with these spall events, streaming its CSV and
    /// writing its field output where the options say. A stage that stops early (also for
    /// a field-output frame that cannot be written) is returned marked so; errors here
    /// mean the stage could not start, or its streamed CSV could not be written.
    pub fn run_stage(&self, name: &str, spalls: Vec<SpallEvent>) -> Result<StageResult, Error> {
        let spec = stage_spec_on(self.scenario, name, spalls, self.surface.clone())?;
        let model = |error| Error::Model {
            stage: name.to_string(),
            error,
        };
        let mut patch = build_patch(&spec).map_err(model)?;
        let mut driver: Box<dyn PlateDriver> = match &self.motion {
            Motion::Prescribed {
                rate_m_s,
                duration_s,
            } => Box::new(PrescribedMotion::new(*rate_m_s, *duration_s)),
            Motion::Bodies(b) => Box::new(b.driver(patch.next_dt())?),
        };
        patch.start_plate(driver.plate_velocity()).map_err(model)?;
        let (progress, cancel) = (self.options.progress_sink(), self.options.cancel_flag());
        let mut csv = self.options.stream_path(name).map(CsvSink::new);
        let mut no_sink = NoSink;
        let sink: &mut dyn SampleSink = match csv.as_mut() {
            Some(c) => c,
            None => &mut no_sink,
        };
        let end_time_s = driver.end_time_s();
        let mut vtk = self
            .vtk_dir
            .as_deref()
            .map(|dir| field_output(self.scenario, dir, name, end_time_s));
        let mut no_observer = NoObserver;
        let observer: &mut dyn StageObserver = match vtk.as_mut() {
            Some(v) => v,
            None => &mut no_observer,
        };
        let result = run_stage_observed(
            &spec,
            patch,
            driver.as_mut(),
            sink,
            observer,
            progress,
            cancel,
        );
        if let Some(c) = csv {
            c.finish().map_err(|error| Error::Report {
                context: format!("stage {name}: writing its CSV"),
                error,
            })?;
        }
        Ok(result)
    }

    /// The `.pvd` files of the field output of `stages` that were written, with a note for
    /// the report naming each (relative to the CSV folder when it lies inside it, as the
    /// command line's `vtk/<stage>.pvd`).
    fn field_output_files(&self, stages: &[StageResult]) -> (Vec<PathBuf>, Vec<String>) {
        let Some(dir) = self.vtk_dir.as_deref() else {
            return (Vec::new(), Vec::new());
        };
        let shown: &Path = self
            .options
            .stream_dir()
            .and_then(|csv| dir.strip_prefix(csv).ok())
            .unwrap_or(dir);
        stages
            .iter()
            .filter(|r| dir.join(format!("{}.pvd", r.name)).is_file())
            .map(|r| {
                let file = format!("{}.pvd", r.name);
                (
                    dir.join(&file),
                    format!(
                        "ParaView field output of stage {}: {} (open it in ParaView; see                          docs/interop.md)",
                        r.name,
                        shown.join(&file).display()
                    ),
                )
            })
            .unzip()
    }

    /// The outcome of the stages run, with the plan's bounds, the Popov estimate and notes.
    /// Called on the job's thread pool (the report records its size).
    pub fn outcome(
        self,
        stages: Vec<StageResult>,
        bounds: Option<PlanBounds>,
        popov: Option<PopovReport>,
        notes: Vec<String>,
    ) -> Outcome {
        let s = self.scenario;
        let (field_output, vtk_notes) = self.field_output_files(&stages);
        let mut notes = notes;
        notes.extend(vtk_notes);
        let report = summary::report(
            s,
            self.impact(),
            &stages,
            popov,
            notes,
            rayon::current_num_threads(),
        );
        Outcome {
            report,
            cancelled: summary::cancelled(&stages),
            stages,
            bounds,
            impact: match self.motion {
                Motion::Bodies(b) => Some(b),
                Motion::Prescribed { .. } => None,
            },
            scenario_text: s.report_text(),
            plots: s.output.plots,
            streamed_into: self.options.stream_dir().map(|d| d.to_path_buf()),
            field_output,
        }
    }
}

/// Runs `f` on a pool of the threads [`RunOptions::threads`] or the scenario's
/// `solver.threads` ask for; on the global pool (all cores, or as the caller built it)
/// when neither does ([`on_current_pool_worker`]).
pub(crate) fn with_threads<T: Send>(
    s: &Scenario,
    options: &RunOptions<'_>,
    f: impl FnOnce() -> Result<T, Error> + Send,
) -> Result<T, Error> {
    let asked = match (options.thread_count(), s.solver.threads) {
        (Some(n), _) => Some(("RunOptions::threads", n)),
        (None, Some(n)) => Some(("solver.threads", n)),
        (None, None) => None,
    };
    let Some((setting, n)) = asked else {
        return on_current_pool_worker(f);
    };
    let Some(threads) = NonZeroUsize::new(n) else {
        return Err(Error::ThreadPool {
            setting,
            threads: 0,
            message: "give at least 1 thread".to_string(),
        });
    };
    on_new_pool_worker(threads, f).map_err(|e| Error::ThreadPool {
        setting,
        threads: n,
        message: e.to_string(),
    })?
}

/// Runs `f` on a worker thread of the current pool (the global pool's from outside any
/// pool, the caller's own inside one). Called from a thread outside any pool (the CLI's
/// main thread), every parallel section of every step would otherwise be handed to the
/// pool while the calling thread sleeps on a lock until it is done (rayon's "cold" path: a
/// lock and a wake-up per section, several per step): that cost 2 % of a
/// paper-resolution step and about a tenth of the bundled ship plan's model time.
pub(crate) fn on_current_pool_worker<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| f())
}

/// Runs `f` on a worker thread of a new pool of `threads` threads (a count of 0 cannot
/// reach rayon, where it would mean "all cores"); see [`on_current_pool_worker`] for why
/// on a worker.
///
/// # Errors
/// The new pool does not start.
pub(crate) fn on_new_pool_worker<R: Send>(
    threads: NonZeroUsize,
    f: impl FnOnce() -> R + Send,
) -> Result<R, rayon::ThreadPoolBuildError> {
    Ok(rayon::ThreadPoolBuilder::new()
        .num_threads(threads.get())
        .build()?
        .install(f))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The workflow runs on a worker of its pool whether or not a thread count is asked
    /// for (not on the caller's thread, which would hand each parallel section over).
    #[test]
    fn the_workflow_runs_on_a_pool_worker() {
        let s = Scenario::from_toml_str(include_str!("../../scenarios/ship.toml"), "ship.toml")
            .expect("the bundled scenario is valid");
        let on_worker = |options: RunOptions<'_>| {
            with_threads(&s, &options, || {
                Ok((
                    rayon::current_thread_index().is_some(),
                    rayon::current_num_threads(),
                ))
            })
            .expect("the pool starts")
        };
        let (worker, _) = on_worker(RunOptions::new());
        assert!(
            worker,
            "no thread count: ran on the caller's thread, not a pool worker"
        );
        assert_eq!(
            on_worker(RunOptions::new().threads(3)),
            (true, 3),
            "RunOptions::threads(3): (on a worker, pool size)"
        );
    }

    /// A thread count of 0 is refused with the setting that asked for it (rayon would read
    /// it as "all cores"); the job does not start.
    #[test]
    fn zero_threads_are_refused_with_their_setting() {
        let s = Scenario::from_toml_str(include_str!("../../scenarios/ship.toml"), "ship.toml")
            .expect("the bundled scenario is valid");
        let mut zero_in_scenario = s.clone();
        zero_in_scenario.solver.threads = Some(0);
        let started = std::sync::atomic::AtomicBool::new(false);
        let job = || {
            started.store(true, std::sync::atomic::Ordering::SeqCst);
            Ok(())
        };
        let cases = [
            (&s, RunOptions::new().threads(0), "RunOptions::threads"),
            (&zero_in_scenario, RunOptions::new(), "solver.threads"),
        ];
        for (scenario, options, expected) in cases {
            match with_threads(scenario, &options, job) {
                Err(Error::ThreadPool {
                    setting, threads, ..
                }) => assert_eq!(
                    (setting, threads),
                    (expected, 0),
                    "the error names where the 0 came from"
                ),
                other => panic!("{expected} = 0: expected a thread-pool error, got {other:?}"),
            }
        }
        assert!(
            !started.load(std::sync::atomic::Ordering::SeqCst),
            "the job ran although its thread count was refused"
        );
    }
}
