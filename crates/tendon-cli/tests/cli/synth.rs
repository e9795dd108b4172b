//! `tendon synth` (and `merge`) end to end: the estimate before Step 5, refusals with exit 2, a
//! fresh report in a reused directory, the flags every command accepts; then a small two-joint
//! design (fast in the debug build): the report files, the JSON summary against report.json,
//! `--top`, `--print-default` and bad configurations.

use crate::common::{json, refusal, refused, run, scratch, succeeded, text};
use std::path::{Path, PathBuf};
use std::process::Output;

fn tendon(args: &[&str]) -> Output {
    run(args, None)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_dir(tag: &str) -> PathBuf {
    scratch(&format!("synth-{tag}"))
}

fn svgs(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".svg"))
        .collect();
    v.sort();
    v
}

/// A small fingertip task over explicit structures: quick in a debug build.
const SMALL: &str = r#"
[structures]
matrices = [[[1, 1], [-1, 1], [0, -1]], [[1, 1], [-1, 0], [0, -1]], [[1, 0], [-1, 1], [0, -1], [1, 1]]]
[mechanism]
link_lengths = [0.04, 0.03]
joint_ranges = [[0.0, 1.0], [0.0, 1.0]]
samples_per_joint = 2
[task]
kind = "fingertip_force"
force = 5.0
[rank]
top = 3
"#;

#[test]
fn synth_estimates_step_5_and_writes_a_fresh_report() {
    let dir = temp_dir("fresh");
    let cfg = dir.join("small.toml");
    std::fs::write(&cfg, SMALL).unwrap();
    let out = dir.join("report");
    let (cfg, out_s) = (cfg.to_str().unwrap(), out.to_str().unwrap());
    let o = succeeded(&["synth", "--config", cfg, "--out", out_s], None);
    let err = stderr(&o);
    assert!(
        err.contains("Step 5: 3 admissible structures") && err.contains("; estimated "),
        "{err}"
    );
    assert_eq!(svgs(&out).len(), 3);
    // The same directory with fewer designs drawn: no schematic of the earlier report stays.
    succeeded(
        &["synth", "--config", cfg, "--out", out_s, "--top", "1"],
        None,
    );
    let left = svgs(&out);
    assert_eq!(left.len(), 1, "{left:?}");
    assert!(left[0].starts_with("design-1-"), "{left:?}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["designs"][0]["svg"], left[0].as_str());
    assert_eq!(report["estimate"]["structures"], 3);
    // --quiet: nothing on stderr.
    let o = succeeded(&["--quiet", "synth", "--config", cfg, "--out", out_s], None);
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn synth_refuses_a_long_job_without_force() {
    let dir = temp_dir("long");
    // 3^9 configurations per evaluation over every enumerated 3x6 structure: hours.
    let text = "[structures]\ntendons = [6]\n[mechanism]\nlink_lengths = [0.045, 0.030, 0.025]\njoint_ranges = [[0.0, 1.5708], [0.0, 1.5708], [0.0, 1.5708]]\nsamples_per_joint = 60\n[task]\nkind = \"fingertip_force\"\nforce = 10.0\n";
    let cfg = dir.join("long.toml");
    std::fs::write(&cfg, text).unwrap();
    let out = dir.join("report");
    let o = tendon(&[
        "synth",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    let last = err.lines().last().unwrap_or("");
    assert!(
        last.starts_with("tendon: too large: synthesis of n = 3, tendons [6]")
            && last.contains("over the limit of 1.0 h")
            && last.contains("--force"),
        "{err}"
    );
    assert!(err.contains("Step 5: 11772 admissible structures"), "{err}");
    assert!(!out.join("report.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn zero_counts_are_refused_with_exit_2() {
    // The job's own message (the same as Python's for top=0), before any work.
    refused(
        &["synth", "--top", "0"],
        None,
        "top must be at least 1, got 0",
    );
    refused(&["synth", "--top", "x"], None, "not a whole number");
    // Any usage error is one line, not clap's block with the usage.
    refused(&["check", "--no-such-flag"], None, "--no-such-flag");
    refused(&["enumerate", "--dof", "3"], None, "--tendons");
    refused(
        &[
            "dexterity",
            "--spherical",
            "--lb",
            "1.1236",
            "--lp",
            "1.1439",
            "--global",
            "--samples",
            "0",
        ],
        None,
        "--samples",
    );
}

#[test]
fn merge_accepts_json() {
    let dir = temp_dir("merge");
    let mut files = Vec::new();
    for i in 0..3 {
        let o = succeeded(
            &[
                "enumerate",
                "--dof",
                "3",
                "--tendons",
                "4",
                "--count",
                "--json",
                "--shard",
                &format!("{i}/3"),
            ],
            None,
        );
        let f = dir.join(format!("part{i}.json"));
        std::fs::write(&f, &o.stdout).unwrap();
        files.push(f.to_str().unwrap().to_string());
    }
    let mut args = vec!["merge", "--json"];
    args.extend(files.iter().map(String::as_str));
    let v = json(&args, None);
    assert_eq!(v["classes"], 2042);
    assert_eq!(v["feasible_classes"], 99);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A two-joint planar finger with 3 or 4 tendons: a few dozen candidates.
const TORQUE_BOX: &str = r#"
[structures]
tendons = [3, 4]

[mechanism]
link_lengths = [0.04, 0.03]
joint_ranges = [[0.0, 1.5], [0.0, 1.5]]
samples_per_joint = 2
max_radius = [0.010, 0.008]

[task]
kind = "torque_box"
torque_min = [-0.3, -0.2]
torque_max = [0.3, 0.2]

[tendons]
max_force = 400.0

[pulleys]
radii = [0.005, 0.008, 0.010]
sharing = "joint"

[rank]
top = 2
"#;

fn config(dir: &Path, body: &str) -> String {
    let path = dir.join("design.toml");
    std::fs::write(&path, body).unwrap();
    path.display().to_string()
}

#[test]
fn small_design_report() {
    let dir = temp_dir("small");
    let cfg = config(&dir, TORQUE_BOX);
    let out = dir.join("report");
    let out_s = out.display().to_string();
    let v = json(
        &[
            "synth", "--config", &cfg, "--out", &out_s, "--json", "--quiet",
        ],
        None,
    );
    assert_eq!(v["out"], out_s.as_str());
    // n = 2: 3 feasible classes of 2x3 and 13 of 2x4 (Ludvig's counts).
    assert_eq!(v["candidates"], 16, "{v}");
    let designs = v["designs"].as_array().unwrap();
    assert!(!designs.is_empty() && designs.len() <= 2, "{v}");
    for (k, d) in designs.iter().enumerate() {
        assert_eq!(d["rank"], k + 1, "{d}");
        assert!(d["peak_force"].as_f64().unwrap() > 0.0, "{d}");
    }
    let files: Vec<&str> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    for f in &files {
        assert!(Path::new(f).is_file(), "{f} was written");
    }
    assert!(
        files.iter().any(|f| f.ends_with("report.json")),
        "{files:?}"
    );
    assert!(files.iter().any(|f| f.ends_with("report.md")), "{files:?}");
    assert_eq!(
        files.iter().filter(|f| f.ends_with(".svg")).count(),
        designs.len()
    );
    // report.json holds the same ranked designs.
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let all = report["designs"].as_array().unwrap();
    assert!(all.len() >= designs.len());
    for (a, b) in designs.iter().zip(all) {
        assert_eq!(a["id"], b["id"]);
        assert_eq!(a["peak_force"], b["peak_force"]);
    }

    // `--top 1` draws one design; the readable summary names the report.
    let out1 = dir.join("top1").display().to_string();
    let t = text(
        &[
            "synth", "--config", &cfg, "--out", &out1, "--top", "1", "--quiet",
        ],
        None,
    );
    assert!(
        t.starts_with("Algorithm 4, n = 2: 16 candidate structures"),
        "{t}"
    );
    assert!(t.contains("report: "), "{t}");
    assert_eq!(svgs(Path::new(&out1)).len(), 1);
}

#[test]
fn print_default_is_the_bundled_configuration() {
    let t = text(&["synth", "--print-default"], None);
    assert!(
        t.contains("[structures]") && t.contains("[mechanism]"),
        "{t}"
    );
    // It is a valid configuration of its own: rejecting one of its keys' values is an error.
    let dir = temp_dir("default");
    let broken = t.replacen("[mechanism]", "[mechanism]\nsamples_per_joint = -3\n#", 1);
    let cfg = config(&dir, &broken);
    let out = dir.join("r").display().to_string();
    refused(
        &["synth", "--config", &cfg, "--out", &out],
        None,
        "design.toml",
    );
}

#[test]
fn bad_configurations_exit_2_with_one_line() {
    let dir = temp_dir("bad");
    let out = dir.join("r").display().to_string();
    for (body, needle) in [
        (
            "[structures]\ntendons = [3]\n[mechanism]\nlink_lengths = [0.04]\n",
            "design.toml",
        ),
        (
            &TORQUE_BOX.replace("tendons = [3, 4]", "tendons = [2]") as &str,
            "design.toml",
        ),
        (
            &TORQUE_BOX.replace("[rank]", "[rank]\nunknown_key = 1"),
            "unknown_key",
        ),
        ("not toml [", "design.toml"),
    ] {
        let cfg = config(&dir, body);
        refused(&["synth", "--config", &cfg, "--out", &out], None, needle);
        assert!(
            !Path::new(&out).join("report.json").exists(),
            "nothing written for {body}"
        );
    }
    refused(
        &["synth", "--config", "/nonexistent/design.toml"],
        None,
        "/nonexistent/design.toml",
    );
}

#[test]
fn outputs_are_checked_before_any_work() {
    // The bundled synthesis takes seconds; a refusal of one line (no estimate before it) shows
    // that nothing ran.
    refused(
        &["synth", "--out", "/proc/x"],
        None,
        "/proc/x: cannot write in /proc",
    );
    let dir = temp_dir("outfile");
    let file = dir.join("taken");
    std::fs::write(&file, "keep").unwrap();
    let line = refusal(&["synth", "--out", file.to_str().unwrap()], None);
    assert!(
        line.contains("taken: exists and is not a directory") && !line.contains("os error"),
        "{line}"
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep");
    // A part needs a file to go to, and a part file cannot be a directory.
    refused(&["synth", "--shard", "0/2"], None, "needs an output file");
    refused(
        &["synth", "--shard", "0/2", "--out", dir.to_str().unwrap()],
        None,
        "is a directory",
    );
    refused(
        &["synth", "--shard", "2/2", "--out", "p"],
        None,
        "shard 2/2",
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every file of the report in `dir` but the measured `timing.json` (whose time must be
/// positive), by name, with its bytes.
fn report_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let timing: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("timing.json")).unwrap()).unwrap();
    assert!(
        timing["elapsed_seconds"].as_f64().unwrap() > 0.0,
        "{timing}"
    );
    crate::common::report_files(dir)
}

#[test]
fn shards_merged_give_the_local_report() {
    let dir = temp_dir("shards");
    let cfg = config(&dir, TORQUE_BOX);
    let local = dir.join("local");
    succeeded(
        &[
            "synth",
            "--quiet",
            "--config",
            &cfg,
            "--out",
            local.to_str().unwrap(),
        ],
        None,
    );
    for k in [1usize, 3, 40] {
        let mut parts = Vec::new();
        for i in 0..k {
            let part = dir.join(format!("part-{i}-of-{k}"));
            let v = json(
                &[
                    "synth",
                    "--quiet",
                    "--json",
                    "--config",
                    &cfg,
                    "--shard",
                    &format!("{i}/{k}"),
                    "--out",
                    part.to_str().unwrap(),
                ],
                None,
            );
            assert_eq!(v["part"], format!("{i}/{k}"));
            parts.push(part.display().to_string());
        }
        // In any order.
        parts.reverse();
        let merged = dir.join(format!("merged-{k}"));
        let mut args = vec![
            "synth",
            "--quiet",
            "--out",
            merged.to_str().unwrap(),
            "--merge",
        ];
        args.extend(parts.iter().map(String::as_str));
        succeeded(&args, None);
        assert_eq!(report_files(&merged), report_files(&local), "K = {k}");
        if k == 3 {
            // A missing part (parts are reversed: 2 and 1 given) and a part of another split are
            // refused, naming the part.
            let mut args = vec!["synth", "--out", "x", "--merge"];
            args.extend(parts[..2].iter().map(String::as_str));
            refused(&args, None, "part 0/3 missing");
            let other = dir.join("part-0-of-1").display().to_string();
            let mut args = vec!["synth", "--out", "x", "--merge", &other];
            args.extend(parts[..2].iter().map(String::as_str));
            refused(&args, None, "split the job differently");
            refused(
                &["synth", "--out", "x", "--merge", &cfg],
                None,
                "not a synthesis part file",
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
