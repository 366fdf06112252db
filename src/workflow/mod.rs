//! Runs of a scenario: one run as written ([`run()`]) and the three-stage plan
//! ([`plan()`]), returning an [`Outcome`] in memory; [`Outcome::write_report`] writes the
//! report folder.
//!
//! Files, in the order they depend on each other: `options` (progress, cancel, threads,
//! CSV streaming), `build` (scenario -> patch and stage spec), `impact_setup` (the rigid
//! bodies, made once per job), `observer` (what sees the patch as a stage runs: the
//! ParaView field output), `stage` (one stage's time loop), `csv_sink` (the streamed CSV),
//! `rules` (the UR I2 design load, the load patch at the peak), `summary` (stage results ->
//! report figures, the Popov estimate), `schedule` (the plan's bounds and stage-3 schedule),
//! `outcome`, `job` (what the stages of one job share), `run`, `plan`, `write` (the report
//! folder), `bench` (with `core_latency`, the threads' round trip it reports);
//! `dyna_export` (the LS-DYNA deck of a scenario's patch) needs only `build`.

mod bench;
mod build;
mod core_latency;
mod csv_sink;
mod dyna_export;
mod impact_setup;
mod job;
mod observer;
mod options;
mod outcome;
mod plan;
mod rules;
mod run;
mod schedule;
mod stage;
mod summary;
mod write;

pub use bench::{
    bench, bench_scenario, bench_stage, bench_stage_of, peak_memory_mib, process_cpu_s, BenchError,
    BenchOptions, BenchResult, BenchShape,
};
pub use build::{patch_config, process_surface, stage_spec};
pub use core_latency::thread_round_trip_ns;
pub use csv_sink::CsvSink;
pub use dyna_export::{dyna_model, export_dyna, DeckSummary};
pub use impact_setup::ImpactSetup;
pub use observer::{NoObserver, StageObserver};
pub use options::{NoProgress, Progress, RunOptions};
pub use outcome::Outcome;
pub use plan::plan;
pub use rules::{hull_plate_frame, load_patch_report, rules_report};
pub use run::run;
pub use schedule::PlanBounds;
pub use stage::{
    build_patch, run_stage, run_stage_observed, NoSink, RimContact, SampleSink, StageEnd,
    StageResult, StageSpec, ADAPTIVE_MAPS, BASE_COLUMNS, NOMINAL_AREA_COLUMN,
};
pub use summary::{model_report, popov_report, stage_report};
pub use write::WriteOptions;
