//! Runtime failures keep what was computed: a run made to blow up leaves a readable report
//! marked incomplete, with the reason, and the CLI exits non-zero with one `error:` line.

mod common;

use std::path::PathBuf;
use std::process::Command;

use common::Pyramid;

/// `icecrush-impact run` of a small pyramid (1 m base, two 0.04 m layers, 0.25 m elements)
/// followed by `tail` (plate, run, options), in a fresh temporary folder. Returns the
/// folder, the report folder and the process output.
fn run_small(
    tag: &str,
    elements_per_layer: usize,
    tail: &str,
) -> (PathBuf, PathBuf, std::process::Output) {
    let dir = std::env::temp_dir().join(format!("icecrush-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let pyramid = Pyramid {
        base_m: 1.0,
        slope_deg: 8.0,
        layers: 2,
        layer_m: 0.04,
        element_m: 0.25,
        elements_per_layer,
    };
    let file = dir.join(format!("{tag}.toml"));
    std::fs::write(&file, pyramid.text(tag) + tail).unwrap();
    let out = dir.join("out");
    let res = Command::new(env!("CARGO_BIN_EXE_icecrush-impact"))
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    (dir, out, res)
}

#[test]
fn blown_up_run_leaves_a_readable_incomplete_report() {
    // The stable step of 0.02 m thick foam elements is about 5.7 us: force 20 us.
    let (dir, out, res) = run_small(
        "blowup",
        2,
        r#"
[plate]
kind = "rigid"
[indentation]
rate = 0.1
duration = 0.05
[solver]
time_step = 2.0e-5
"#,
    );
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert_eq!(
        res.status.code(),
        Some(1),
        "exit code {:?}, stderr: {stderr}",
        res.status.code()
    );
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "expected one error line, got: {stderr}");
    assert!(
        errors[0].contains("time step") || errors[0].contains("unstable"),
        "error does not say why: {}",
        errors[0]
    );
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("report.json")).expect("report.json written"),
    )
    .expect("report.json parses");
    assert_eq!(
        report["complete"],
        serde_json::Value::Bool(false),
        "report not marked incomplete"
    );
    assert!(
        report["stop_reason"]
            .as_str()
            .is_some_and(|r| !r.is_empty()),
        "no stop_reason"
    );
    let csv = std::fs::read_to_string(out.join("run.csv")).expect("run.csv written");
    assert!(
        csv.starts_with("time_s,force_n,penetration_m"),
        "CSV header: {}",
        csv.lines().next().unwrap_or("")
    );
    assert!(csv.lines().count() >= 2, "CSV holds no sample");
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md written");
    assert!(
        md.to_uppercase().contains("INCOMPLETE"),
        "report.md does not flag the run as incomplete"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `output.plots = false` is honoured (no PNG), and `solver.threads` runs the job on a pool
/// of that size: nothing a user asks for is dropped.
#[test]
fn plots_off_and_thread_count_are_honoured() {
    let (dir, out, res) = run_small(
        "noplots",
        1,
        r#"
[plate]
kind = "rigid"
[indentation]
rate = 0.5
duration = 0.02
[solver]
threads = 1
[output]
plots = false
"#,
    );
    assert!(
        res.status.success(),
        "run failed: {}",
        String::from_utf8_lossy(&res.stderr)
    );
    let pngs: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "png"))
        .collect();
    assert!(
        pngs.is_empty(),
        "plots = false still wrote {} PNGs",
        pngs.len()
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(
        report["model"]["threads"],
        serde_json::json!(1),
        "threads in the report: {}",
        report["model"]["threads"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Ctrl-C (SIGINT) during a plan writes what has been computed, marked incomplete, and exits
/// with 130.
#[test]
fn interrupt_writes_a_partial_report_and_exits_130() {
    let dir = std::env::temp_dir().join(format!("icecrush-sigint-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let child = Command::new(env!("CARGO_BIN_EXE_icecrush-impact"))
        .args([
            "plan",
            root.join("scenarios/ship.toml").to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Let the first stage get going, then interrupt it.
    let csv = dir.join("all_hard.csv");
    let partial = |d: &std::path::Path| {
        std::fs::read_dir(d)
            .map(|r| {
                r.filter_map(|e| e.ok())
                    .any(|e| e.file_name().to_string_lossy().contains("all_hard.csv"))
            })
            .unwrap_or(false)
    };
    let t0 = std::time::Instant::now();
    while !partial(&dir) && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    std::thread::sleep(std::time::Duration::from_millis(500));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success(), "could not send SIGINT");
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(130),
        "exit code {:?}, stderr: {stderr}",
        out.status.code()
    );
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("report.json")).expect("report.json after Ctrl-C"),
    )
    .unwrap();
    assert_eq!(report["complete"], serde_json::json!(false));
    assert!(
        report["stop_reason"]
            .as_str()
            .is_some_and(|r| r.contains("interrupted")),
        "stop_reason: {}",
        report["stop_reason"]
    );
    let rows = std::fs::read_to_string(&csv)
        .expect("all_hard.csv after Ctrl-C")
        .lines()
        .count();
    assert!(rows >= 2, "the interrupted stage's CSV holds {rows} lines");
    let _ = std::fs::remove_dir_all(&dir);
}
