//! `tendon synth --checkpoint`: a run killed with SIGKILL at random moments (several seeds) and
//! started again with the same arguments and checkpoint gives the report of an uninterrupted run
//! byte for byte; a checkpoint of another configuration or a file that is not a checkpoint is
//! refused with one line; a torn last record is cut off and its design redone.

use crate::common::{refused, report_files, scratch, succeeded};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The bundled finger's mechanism and task, m = 4 and 5, the pulley budget only: 44 admissible
/// structures, a few seconds of Step 5 in the debug build.
const CONFIG: &str = r#"
[structures]
tendons = [4, 5]
[filters]
max_pulleys = 13
max_degenerate_pulleys = 0
[mechanism]
link_lengths = [0.045, 0.030, 0.025]
joint_ranges = [[0.0, 1.5708], [0.0, 1.5708], [0.0, 1.5708]]
samples_per_joint = 3
max_radius = [0.010, 0.008, 0.006]
[task]
kind = "fingertip_force"
force = 10.0
[tendons]
max_force = 400.0
[rank]
top = 4
"#;

/// A small xorshift generator: the kill moments of a seed.
struct Moments(u64);

impl Moments {
    /// A moment in `[0, within)`.
    fn next(&mut self, within: Duration) -> Duration {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        within.mul_f64((self.0 % 10_000) as f64 / 10_000.0)
    }
}

fn args<'a>(cfg: &'a str, out: &'a Path, checkpoint: &'a Path) -> Vec<&'a str> {
    vec![
        "synth",
        "--quiet",
        "--config",
        cfg,
        "--out",
        out.to_str().unwrap(),
        "--checkpoint",
        checkpoint.to_str().unwrap(),
    ]
}

/// Runs `tendon args...` and kills it with SIGKILL after `after` (unless it ended before).
fn killed_after(args: &[&str], after: Duration) {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_tendon"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("runs the binary");
    std::thread::sleep(after);
    let _ = child.kill();
    child.wait().unwrap();
}

#[test]
fn killed_runs_resume_to_the_uninterrupted_report() {
    let dir = scratch("synth-checkpoint");
    let cfg_path = dir.join("design.toml");
    std::fs::write(&cfg_path, CONFIG).unwrap();
    let cfg = cfg_path.to_str().unwrap();
    let reference = dir.join("reference");
    let started = Instant::now();
    succeeded(
        &[
            "synth",
            "--quiet",
            "--config",
            cfg,
            "--out",
            reference.to_str().unwrap(),
        ],
        None,
    );
    let whole = started.elapsed();
    let expected = report_files(&reference);
    let mut resumed_some = false;
    // Three seeds always; more (up to ten) until a kill has landed in Step 5, which a loaded
    // machine's timing can make all three miss.
    for seed in [1u64, 7, 42, 3, 5, 9, 11, 13, 17, 19] {
        if seed == 3 && resumed_some {
            break;
        }
        let mut moments = Moments(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
        let out = dir.join(format!("out-{seed}"));
        let checkpoint = dir.join(format!("run-{seed}.checkpoint"));
        // Two kills at random moments of a run's length, then a run to the end.
        for _ in 0..2 {
            killed_after(&args(cfg, &out, &checkpoint), moments.next(whole));
        }
        let mut resume = args(cfg, &out, &checkpoint);
        resume.retain(|a| *a != "--quiet");
        let o = succeeded(&resume, None);
        let err = String::from_utf8_lossy(&o.stderr);
        resumed_some |= err.contains("of the designs in checkpoint") && !err.contains("; 0 of");
        assert_eq!(report_files(&out), expected, "seed {seed}: {err}");
        if seed == 1 {
            // Started again once more, everything is taken from the checkpoint.
            succeeded(&args(cfg, &out, &checkpoint), None);
            assert_eq!(report_files(&out), expected, "seed {seed}, rerun");
        }
    }
    assert!(resumed_some, "no kill landed in Step 5 (run of {whole:?})");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn foreign_and_broken_checkpoints() {
    let dir = scratch("synth-checkpoint-bad");
    let cfg_path = dir.join("design.toml");
    std::fs::write(&cfg_path, CONFIG).unwrap();
    let cfg = cfg_path.to_str().unwrap();
    let out = dir.join("out");
    let checkpoint: PathBuf = dir.join("run.checkpoint");
    succeeded(&args(cfg, &out, &checkpoint), None);
    let expected = report_files(&out);
    // Another configuration: refused, naming the checkpoint.
    let other_path = dir.join("other.toml");
    std::fs::write(&other_path, CONFIG.replace("top = 4", "top = 3")).unwrap();
    let other = other_path.to_str().unwrap();
    refused(
        &args(other, &dir.join("other-out"), &checkpoint),
        None,
        "belongs to another job",
    );
    assert!(!dir.join("other-out").exists());
    // A torn last record (the run died while appending): cut off, its design redone.
    let mut text = std::fs::read(&checkpoint).unwrap();
    text.extend_from_slice(b"3 120 00ab");
    std::fs::write(&checkpoint, &text).unwrap();
    succeeded(&args(cfg, &out, &checkpoint), None);
    assert_eq!(report_files(&out), expected);
    // A file that is not a checkpoint.
    let junk = dir.join("junk.checkpoint");
    std::fs::write(&junk, "hello\n").unwrap();
    refused(&args(cfg, &out, &junk), None, "not a tendon checkpoint");
    assert_eq!(std::fs::read_to_string(&junk).unwrap(), "hello\n");
    std::fs::remove_dir_all(&dir).unwrap();
}
