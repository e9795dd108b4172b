//! `tendon info`: the number analysis from the command line.

use crate::common::run;

#[test]
fn info_json_has_the_bounds() {
    let out = run(&["info", "--dof", "3", "--json"], None);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["analysis"]["m_min"], 4);
    assert_eq!(v["analysis"]["m_max"], 26);
    assert_eq!(v["analysis"]["pulleys_min"], 9);
    assert_eq!(v["analysis"]["pulleys_max"], 68);
    assert!(v["pulleys"].is_null());
}

#[test]
fn info_bad_input_exits_2_with_one_line() {
    let out = run(&["info", "--dof", "0"], None);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("between 1 and"));
}
