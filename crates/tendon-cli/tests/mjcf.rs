//! The MuJoCo bridge end to end: `tendon synth --mjcf`, `tendon mjcf`, and `check` /
//! `distribute` reading the exported MJCF, plus every bad input of issue 11 (exit 2, one line
//! naming the file and the element, nothing written).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tendon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tendon"))
        .args(args)
        .output()
        .expect("runs the binary")
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tendon-mjcf-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A small two-joint design problem with one explicit feasible structure (fast to synthesize).
const CONFIG: &str = "[structures]\nmatrices = [[[1, 1], [-1, 1], [0, -1]]]\n[mechanism]\nlink_lengths = [0.04, 0.03]\njoint_ranges = [[0.0, 1.5], [-0.5, 1.2]]\nmax_radius = [0.008, 0.006]\n[task]\nkind = \"fingertip_force\"\nforce = 5.0\n[tendons]\nmax_force = 300.0\n";

fn synth(dir: &Path, extra: &[&str]) -> Output {
    let cfg = dir.join("design.toml");
    std::fs::write(&cfg, CONFIG).unwrap();
    let out = dir.join("report");
    let mut args = vec![
        "synth",
        "--quiet",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    tendon(&args)
}

fn stderr_line(out: &Output) -> String {
    let text = String::from_utf8(out.stderr.clone()).unwrap();
    assert_eq!(text.lines().count(), 1, "one line: {text}");
    text
}

fn report_matrix(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("report/report.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["designs"][0].clone()
}

#[test]
fn synth_mjcf_writes_a_model_beside_each_svg_and_check_reads_the_fixed_one() {
    let dir = scratch("synth");
    let out = synth(&dir, &["--mjcf", "--fixed"]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let design = report_matrix(&dir);
    let id = design["id"].as_str().unwrap();
    let svg = dir.join("report").join(design["svg"].as_str().unwrap());
    let xml = svg.with_extension("xml");
    assert!(svg.is_file() && xml.is_file(), "{}", xml.display());
    assert_eq!(
        xml.file_name().unwrap().to_str().unwrap(),
        format!("design-1-{id}.xml")
    );

    // check on the fixed export = check on the report's matrix (verdict, null vector, names).
    let json = dir.join("a.json");
    std::fs::write(
        &json,
        serde_json::json!({"matrix": design["matrix"]}).to_string(),
    )
    .unwrap();
    let from_xml = tendon(&["check", xml.to_str().unwrap(), "--json"]);
    let from_json = tendon(&["check", json.to_str().unwrap(), "--json"]);
    assert_eq!(from_xml.status.code(), Some(0), "{from_xml:?}");
    let (a, b): (serde_json::Value, serde_json::Value) = (
        serde_json::from_slice(&from_xml.stdout).unwrap(),
        serde_json::from_slice(&from_json.stdout).unwrap(),
    );
    assert_eq!(a["feasible"], true);
    for key in [
        "feasible",
        "rank",
        "null_vector",
        "passive_tendons",
        "margin",
    ] {
        assert_eq!(a[key], b[key], "{key}");
    }
    let text = tendon(&["check", xml.to_str().unwrap()]);
    let table = String::from_utf8(text.stdout).unwrap();
    assert!(table.contains("t1") && table.contains("q2"), "{table}");

    // distribute on the export = distribute on the matrix.
    for criterion in ["sum", "max", "norm"] {
        let args = |f: &Path| {
            tendon(&[
                "distribute",
                f.to_str().unwrap(),
                "--torque",
                "0.05,-0.02",
                "--criterion",
                criterion,
                "--fmin",
                "1",
                "--json",
            ])
        };
        let (x, y) = (args(&xml), args(&json));
        assert_eq!(x.status.code(), Some(0), "{x:?}");
        let (x, y): (serde_json::Value, serde_json::Value) = (
            serde_json::from_slice(&x.stdout).unwrap(),
            serde_json::from_slice(&y.stdout).unwrap(),
        );
        assert_eq!(x["forces"], y["forces"], "{criterion}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mjcf_command_exports_spatial_and_fixed_and_check_refuses_spatial() {
    let dir = scratch("command");
    assert_eq!(synth(&dir, &[]).status.code(), Some(0));
    let id = report_matrix(&dir)["id"].as_str().unwrap().to_string();
    let report = dir.join("report/report.json");
    let spatial = dir.join("spatial.xml");
    let out = tendon(&[
        "mjcf",
        report.to_str().unwrap(),
        "--design",
        &id,
        "--out",
        spatial.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let text = std::fs::read_to_string(&spatial).unwrap();
    assert!(text.contains("<spatial name=\"t1\">") && text.contains("sidesite="));
    assert!(text.contains("gear=\"-1\"") && text.contains("ctrlrange=\"0 300\""));
    // Deterministic: the same export gives the same bytes.
    let again = dir.join("again.xml");
    tendon(&[
        "mjcf",
        report.to_str().unwrap(),
        "--design",
        &id,
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(std::fs::read(&again).unwrap(), text.as_bytes());

    let out = tendon(&["check", spatial.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let line = stderr_line(&out);
    assert!(
        line.contains(spatial.to_str().unwrap())
            && line.contains("<spatial name=\"t1\">")
            && line.contains("from_mujoco"),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs `tendon check FILE` on MJCF text and returns its one error line (exit 2 asserted).
fn check_error(dir: &Path, name: &str, xml: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, xml).unwrap();
    let out = tendon(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(out.stdout.is_empty());
    let line = stderr_line(&out);
    assert!(line.contains(path.to_str().unwrap()), "{line}");
    line
}

#[test]
fn bad_mjcf_input_is_one_line_naming_file_and_element() {
    let dir = scratch("bad");
    let line = check_error(&dir, "malformed.xml", "<mujoco>\n<worldbody>\n</mujoco>\n");
    assert!(line.contains(":3: malformed XML"), "{line}");
    let line = check_error(
        &dir,
        "none.xml",
        "<mujoco>\n<worldbody><body><joint name=\"a\"/><geom size=\"1\"/></body></worldbody>\n</mujoco>\n",
    );
    assert!(line.contains("<mujoco>: no tendons"), "{line}");
    let line = check_error(
        &dir,
        "ball.xml",
        "<mujoco>\n<worldbody><body><joint name=\"a\"/><body><joint name=\"b\" type=\"ball\"/></body></body></worldbody>\n<tendon>\n<fixed name=\"t\">\n<joint joint=\"a\" coef=\"1\"/>\n<joint joint=\"b\" coef=\"1\"/>\n</fixed>\n</tendon>\n</mujoco>\n",
    );
    assert!(
        line.contains(":6: <joint>: joint \"b\" is a ball joint"),
        "{line}"
    );
    let line = check_error(
        &dir,
        "free.xml",
        "<mujoco>\n<worldbody><body><freejoint name=\"f\"/><body><joint name=\"a\"/></body></body></worldbody>\n<tendon><fixed name=\"t\"><joint joint=\"f\" coef=\"1\"/></fixed></tendon>\n</mujoco>\n",
    );
    assert!(line.contains("joint \"f\" is a free joint"), "{line}");
    // A text file that starts with `<` is read as MJCF too.
    let line = check_error(&dir, "matrix.txt", "<svg/>\n");
    assert!(
        line.contains("<svg>: the root element is not <mujoco>"),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_export_requests_exit_2_and_write_nothing() {
    let dir = scratch("export");
    assert_eq!(synth(&dir, &[]).status.code(), Some(0));
    let report = dir.join("report/report.json");
    let target = dir.join("x.xml");
    let out = tendon(&[
        "mjcf",
        report.to_str().unwrap(),
        "--design",
        "2x9-1",
        "--out",
        target.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let line = stderr_line(&out);
    assert!(
        line.contains(report.to_str().unwrap())
            && line.contains("design \"2x9-1\" is not in the report"),
        "{line}"
    );
    assert!(!target.exists());

    let id = report_matrix(&dir)["id"].as_str().unwrap().to_string();
    let unwritable = dir.join("missing-dir/x.xml");
    let out = tendon(&[
        "mjcf",
        report.to_str().unwrap(),
        "--design",
        &id,
        "--out",
        unwritable.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let line = stderr_line(&out);
    assert!(line.contains(unwritable.to_str().unwrap()), "{line}");
    assert!(!dir.join("missing-dir").exists());

    let out = tendon(&[
        "mjcf",
        dir.join("design.toml").to_str().unwrap(),
        "--design",
        &id,
        "--out",
        target.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("not a synthesis report"));
    assert!(!target.exists());

    // A configuration the export cannot serve is refused before anything is written.
    let cfg = dir.join("no-limit.toml");
    std::fs::write(&cfg, CONFIG.replace("max_force = 300.0", "")).unwrap();
    let fresh = dir.join("fresh");
    let out = tendon(&[
        "synth",
        "--quiet",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        fresh.to_str().unwrap(),
        "--mjcf",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("tendons.max_force"));
    assert!(!fresh.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
