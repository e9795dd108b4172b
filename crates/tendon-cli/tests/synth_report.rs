//! (Today's behaviour of every `synth` flag; `synth.rs` covers the estimate, refusals and fresh reports.)
//! `tendon synth` end to end on a small two-joint design (fast in the debug build): the report
//! files, the JSON summary against report.json, `--top`, `--print-default` and bad configurations.

mod common;

use common::{json, refused, scratch, text};
use std::path::Path;

/// A two-joint planar finger with 3 or 4 tendons: a few dozen candidates.
const SMALL: &str = r#"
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
    let dir = scratch("synth-small");
    let cfg = config(&dir, SMALL);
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
    let svgs = std::fs::read_dir(&out1)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "svg")
        })
        .count();
    assert_eq!(svgs, 1);
}

#[test]
fn print_default_is_the_bundled_configuration() {
    let t = text(&["synth", "--print-default"], None);
    assert!(
        t.contains("[structures]") && t.contains("[mechanism]"),
        "{t}"
    );
    // It is a valid configuration of its own: rejecting one of its keys' values is an error.
    let dir = scratch("synth-default");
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
    let dir = scratch("synth-bad");
    let out = dir.join("r").display().to_string();
    for (body, needle) in [
        (
            "[structures]\ntendons = [3]\n[mechanism]\nlink_lengths = [0.04]\n",
            "design.toml",
        ),
        (
            &SMALL.replace("tendons = [3, 4]", "tendons = [2]") as &str,
            "design.toml",
        ),
        (
            &SMALL.replace("[rank]", "[rank]\nunknown_key = 1"),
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
