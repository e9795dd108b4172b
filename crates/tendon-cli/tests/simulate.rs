//! `tendon simulate` end to end on 0.05 s of the default hand (fast in the debug build): the MCAP
//! file, the plots, the JSON summary, a hand file, and bad input.

mod common;

use common::{json, refused, scratch, text};

#[test]
fn short_run_writes_log_plots_and_summary() {
    let dir = scratch("simulate-short");
    let out = dir.join("run.mcap").display().to_string();
    let plots = dir.join("plots").display().to_string();
    let v = json(
        &[
            "simulate",
            "--duration",
            "0.05",
            "--out",
            &out,
            "--plots",
            &plots,
            "--json",
            "--quiet",
        ],
        None,
    );
    // The bundled hand runs its controller at 1 kHz: 50 control steps in 0.05 s.
    assert_eq!(v["control_steps"], 50, "{v}");
    assert!(
        (v["duration"].as_f64().unwrap() - 0.05).abs() < 1e-12,
        "{v}"
    );
    assert_eq!(
        v["converged_steps"].as_u64().unwrap()
            + v["iteration_cap_steps"].as_u64().unwrap()
            + v["infeasible_steps"].as_u64().unwrap(),
        50,
        "{v}"
    );
    assert!(v["min_tension"].as_f64().unwrap() > 0.0, "{v}");
    assert!(v["max_sigma"].as_f64().unwrap() < 0.0, "{v}");
    assert_eq!(v["out"], out.as_str());
    let bytes = std::fs::read(&out).unwrap();
    assert!(bytes.starts_with(b"\x89MCAP0\r\n"), "MCAP magic");
    assert!(bytes.ends_with(b"\x89MCAP0\r\n"), "a finished MCAP file");
    let written: Vec<&str> = v["plots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().unwrap())
        .collect();
    assert!(!written.is_empty());
    for p in &written {
        let svg = std::fs::read_to_string(p).unwrap();
        assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"), "{p}");
    }

    // The same run with the bundled hand given as a file: an identical log (byte for byte).
    let hand = dir.join("hand.toml");
    std::fs::write(&hand, include_str!("../../tendon-sim/src/hand.toml")).unwrap();
    let out2 = dir.join("run2.mcap").display().to_string();
    let t = text(
        &[
            "simulate",
            "--duration",
            "0.05",
            "--hand",
            &hand.display().to_string(),
            "--out",
            &out2,
            "--quiet",
        ],
        None,
    );
    assert!(t.starts_with("50 control steps, tracking RMS "), "{t}");
    assert!(t.trim_end().ends_with(&format!("wrote {out2}")), "{t}");
    assert_eq!(std::fs::read(&out2).unwrap(), bytes);
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let dir = scratch("simulate-bad");
    let out = dir.join("run.mcap").display().to_string();
    let d = ["simulate", "--duration", "0.01", "--out", &out];
    refused(
        &[&d[..], &["--trajectory", "circle"]].concat(),
        None,
        "unknown trajectory 'circle'",
    );
    refused(
        &[&d[..], &["--viz-every", "0"]].concat(),
        None,
        "--viz-every must be at least 1",
    );
    refused(
        &[&d[..], &["--hand", "/nonexistent/hand.toml"]].concat(),
        None,
        "/nonexistent/hand.toml",
    );
    let hand = dir.join("bad-hand.toml");
    let text =
        include_str!("../../tendon-sim/src/hand.toml").replacen("radius", "radius = -1.0\n#", 1);
    std::fs::write(&hand, text).unwrap();
    let hand = hand.display().to_string();
    refused(
        &[&d[..], &["--hand", &hand]].concat(),
        None,
        "bad-hand.toml",
    );
    std::fs::write(dir.join("junk.toml"), "finger = 3 [").unwrap();
    let junk = dir.join("junk.toml").display().to_string();
    refused(&[&d[..], &["--hand", &junk]].concat(), None, "junk.toml");
    assert!(
        !std::path::Path::new(&out).exists(),
        "no log for refused input"
    );
    let nowhere = "/nonexistent/dir/run.mcap";
    refused(
        &["simulate", "--duration", "0.01", "--out", nowhere],
        None,
        "/nonexistent/dir",
    );
}
