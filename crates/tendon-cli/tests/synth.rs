//! `tendon synth`, `merge` and `dexterity` end to end: the estimate before Step 5, refusals with
//! exit 2, a fresh report in a reused directory, and the flags every command accepts. (Plain
//! `std::process::Command`, as in `check.rs`: no extra dev-dependency needed.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tendon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tendon"))
        .args(args)
        .output()
        .expect("runs the binary")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tendon-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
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
    let o = tendon(&["synth", "--config", cfg, "--out", out_s]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("Step 5: 3 admissible structures") && err.contains("expected"),
        "{err}"
    );
    assert_eq!(svgs(&out).len(), 3);
    // The same directory with fewer designs drawn: no schematic of the earlier report stays.
    let o = tendon(&["synth", "--config", cfg, "--out", out_s, "--top", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let left = svgs(&out);
    assert_eq!(left.len(), 1, "{left:?}");
    assert!(left[0].starts_with("design-1-"), "{left:?}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["designs"][0]["svg"], left[0].as_str());
    assert_eq!(report["estimate"]["structures"], 3);
    // --quiet: nothing on stderr.
    let o = tendon(&["--quiet", "synth", "--config", cfg, "--out", out_s]);
    assert_eq!(o.status.code(), Some(0));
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
        last.starts_with("tendon: too large: synthesis estimated at") && last.contains("--force"),
        "{err}"
    );
    assert!(err.contains("Step 5: 11772 admissible structures"), "{err}");
    assert!(!out.join("report.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn zero_counts_are_refused_with_exit_2() {
    let o = tendon(&["synth", "--top", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--top"), "{}", stderr(&o));
    let o = tendon(&[
        "dexterity",
        "--spherical",
        "--lb",
        "1.1236",
        "--lp",
        "1.1439",
        "--global",
        "--samples",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--samples"), "{}", stderr(&o));
}

#[test]
fn merge_accepts_json() {
    let dir = temp_dir("merge");
    let mut files = Vec::new();
    for i in 0..3 {
        let o = tendon(&[
            "enumerate",
            "--dof",
            "3",
            "--tendons",
            "4",
            "--count",
            "--json",
            "--shard",
            &format!("{i}/3"),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let f = dir.join(format!("part{i}.json"));
        std::fs::write(&f, &o.stdout).unwrap();
        files.push(f.to_str().unwrap().to_string());
    }
    let mut args = vec!["merge", "--json"];
    args.extend(files.iter().map(String::as_str));
    let o = tendon(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["classes"], 2042);
    assert_eq!(v["feasible_classes"], 99);
    std::fs::remove_dir_all(&dir).unwrap();
}
