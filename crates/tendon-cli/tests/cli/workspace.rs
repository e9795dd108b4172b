//! `tendon check --batch` and `tendon workspace` end to end: agreement with the enumerator and
//! with one-at-a-time `check`, the summary and heat maps, the round trip of result lines, and
//! every bad input of issue 26 (exit 2, one line, nothing written).

use crate::common::{json, refused, run, scratch, succeeded, text};
use serde_json::{Value, json};

fn lines(out: &str) -> Vec<Value> {
    out.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

/// A planar two-joint batch: pose k has q = (θ1, θ2) on a 6 × 6 grid, and its third tendon's
/// moment arm on joint 2 changes sign with θ2 (infeasible where it does not oppose the others).
fn grid_batch(bounds: bool) -> String {
    let mut out = String::new();
    for i in 0..6 {
        for k in 0..6 {
            let (t1, t2) = (-1.0 + 0.4 * i as f64, -1.0 + 0.4 * k as f64);
            let mut line = json!({
                "matrix": [[0.01, 0.012], [-0.011, 0.0], [0.002 * t1, -0.01 * t2.sin()]],
                "q": [t1, t2],
                "joint_names": ["mcp", "pip"],
                "tendon_names": ["flex", "ext", "x"],
            });
            if bounds {
                line["f_max"] = json!([100.0, 80.0, 50.0]);
                line["required"] = json!([[0.1, 0.0], [0.0, -5.0]]);
            }
            out += &format!("{line}\n");
        }
    }
    out
}

#[test]
fn batch_agrees_with_the_enumerator_on_every_line() {
    let streamed = text(
        &["enumerate", "--dof", "3", "--tendons", "5", "--all"],
        None,
    );
    let input = lines(&streamed);
    assert!(input.len() > 50);
    assert!(input.iter().any(|v| v["feasible"] == false));
    let out = lines(&text(&["check", "--batch", "-"], Some(&streamed)));
    assert_eq!(out.len(), input.len() + 1);
    for (k, (i, o)) in input.iter().zip(&out).enumerate() {
        assert_eq!(i["feasible"], o["feasible"], "line {}", k + 1);
        assert_eq!(o["line"], k + 1);
    }
    let summary = &out.last().unwrap()["summary"];
    let feasible = input.iter().filter(|v| v["feasible"] == true).count();
    let fraction = summary["feasible_fraction"].as_f64().unwrap();
    assert!((fraction - feasible as f64 / input.len() as f64).abs() < 1e-12);
    assert_eq!(summary["poses"], input.len());
}

#[test]
fn batch_lines_equal_single_checks_and_threads_do_not_matter() {
    let input = grid_batch(true);
    let one = text(&["check", "--batch", "-", "--threads", "1"], Some(&input));
    let two = text(&["check", "--batch", "-", "--threads", "2"], Some(&input));
    let (one, two) = (lines(&one), lines(&two));
    assert_eq!(one[..one.len() - 1], two[..two.len() - 1]);
    for (line, result) in input.lines().zip(&one) {
        let single = json(&["check", "-", "--json"], Some(line));
        assert_eq!(single["feasible"], result["feasible"]);
        assert_eq!(single["rank"], result["rank"]);
        assert_eq!(single["margin"], result["margin"]);
        assert_eq!(
            single["reason"]["kind"], result["reason"],
            "reason kinds agree"
        );
        let cap = result["capacity"].as_array().unwrap();
        assert_eq!(cap.len(), 2);
    }
    let s = &one.last().unwrap()["summary"];
    assert!(s["feasible_fraction"].as_f64().unwrap() > 0.0);
    assert!(s["feasible_fraction"].as_f64().unwrap() < 1.0);
    assert_eq!(s["capacity_quantiles"]["q50"].as_array().unwrap().len(), 2);
    assert_eq!(s["reachable_fraction"].as_array().unwrap().len(), 2);
}

#[test]
fn workspace_writes_summary_and_heat_maps_and_round_trips_result_lines() {
    let input = grid_batch(true);
    let dir = scratch("workspace_maps");
    let d = dir.to_str().unwrap();
    let printed = json(
        &[
            "workspace",
            "-",
            "--plot",
            "mcp,pip",
            "--metric",
            "feasible",
            "--metric",
            "capacity:-pip",
            "--bins",
            "3",
            "--out",
            d,
        ],
        Some(&input),
    );
    let written: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(printed, written);
    for name in [
        "heatmap_feasible_mcp_pip.svg",
        "heatmap_capacity-pip_mcp_pip.svg",
    ] {
        let svg = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        // Background, 3 × 3 cells, the 50-step colour bar.
        assert_eq!(svg.matches("<rect").count(), 1 + 9 + 50, "{name}");
    }
    // Result lines (the batch output merged into the input, as Python's write_jsonl writes
    // them) give the same summary.
    let results = lines(&text(&["check", "--batch", "-"], Some(&input)));
    let mut merged = String::new();
    for (line, r) in input.lines().zip(&results) {
        let mut v: Value = serde_json::from_str(line).unwrap();
        for (k, x) in r.as_object().unwrap() {
            v[k] = x.clone();
        }
        merged += &format!("{v}\n");
    }
    let again = json(&["workspace", "-"], Some(&merged));
    assert_eq!(again, written);
    assert_eq!(&results.last().unwrap()["summary"], &written);
}

#[test]
fn bad_batches_are_refused_by_line() {
    let ok = "{\"matrix\": [[1, 0], [0, 1], [-1, -1]]}\n";
    let second = |bad: &str| format!("{ok}{bad}\n");
    let cases: Vec<(String, &str)> = vec![
        ("[[1, 0]]\n".into(), "<stdin>:1: not a JSON object"),
        (
            "{\"matrix\": 3}\n".into(),
            "<stdin>:1: \"matrix\" is not a matrix",
        ),
        (
            "{\"codes\": [1]}\n".into(),
            "<stdin>:1: missing key \"matrix\"",
        ),
        (
            second("{\"matrix\": [[1, 0], [0]]}"),
            "<stdin>:2: \"matrix\" row 2 has 1 entries but row 1 has 2",
        ),
        (
            second("{\"matrix\": [[1, 0, 1], [0, 1, 1]]}"),
            "<stdin>:2: matrix is 2 × 3",
        ),
        (
            second("{\"matrix\": [[1, NaN], [0, 1], [0, 1]]}"),
            "<stdin>:2: \"matrix\" row 1, column 2: value NaN is not finite",
        ),
        (
            second("{\"matrix\": [[1, 0], [-Infinity, 1], [0, 1]]}"),
            "<stdin>:2: \"matrix\" row 2, column 1: value -Infinity is not finite",
        ),
        (
            second(
                "{\"matrix\": [[1, 0], [0, 1], [-1, -1]], \"f_min\": [0, 5, 0], \"f_max\": [1, 2, 3]}",
            ),
            "<stdin>:2: tendon 2: f_min = 5 > f_max = 2",
        ),
        (
            second("{\"matrix\": [[1, 0], [0, 1], [-1, -1]], \"f_max\": [1, 2]}"),
            "<stdin>:2: dimension mismatch: f_max (one bound per tendon): expected 3, found 2",
        ),
        (
            second("{\"matrix\": [[1, 0], [0, 1], [-1, -1]], \"f_min\": [0, 0, 0]}"),
            "<stdin>:2: \"f_min\" without \"f_max\"",
        ),
        ("".into(), "no JSON lines"),
    ];
    for (input, needle) in &cases {
        refused(&["check", "--batch", "-"], Some(input), needle);
        refused(&["workspace", "-"], Some(input), needle);
    }
}

#[test]
fn bad_plots_are_refused_before_anything_is_written() {
    let input = grid_batch(false);
    let dir = scratch("workspace_bad");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    refused(
        &["workspace", "-", "--plot", "mcp,dip", "--out", o],
        Some(&input),
        "no joint named 'dip' (there are joints mcp, pip)",
    );
    refused(
        &["workspace", "-", "--plot", "0,7", "--out", o],
        Some(&input),
        "no joint named '7'",
    );
    refused(
        &[
            "workspace",
            "-",
            "--plot",
            "mcp,pip",
            "--metric",
            "capacity:+pip",
            "--out",
            o,
        ],
        Some(&input),
        "needs force bounds",
    );
    refused(
        &[
            "workspace",
            "-",
            "--plot",
            "mcp,pip",
            "--metric",
            "speed",
            "--out",
            o,
        ],
        Some(&input),
        "unknown metric \"speed\": one of",
    );
    refused(
        &["workspace", "-", "--plot", "mcp,pip"],
        Some(&input),
        "give --out DIR",
    );
    let no_q = "{\"matrix\": [[1, 0], [0, 1], [-1, -1]]}\n";
    refused(
        &["workspace", "-", "--plot", "0,1", "--out", o],
        Some(no_q),
        "no \"q\"",
    );
    assert!(!out.exists(), "nothing is written on refusal");
    let ok = run(&["workspace", "-"], Some(&input));
    assert_eq!(ok.status.code(), Some(0));
    succeeded(
        &["workspace", "-", "--plot", "1,0", "--out", o],
        Some(&input),
    );
    assert!(out.join("heatmap_feasible_pip_mcp.svg").exists());
}
