//! `tendon dexterity` end to end: UD1/UF1 of a structure matrix, the spherical mechanism (local and
//! global measures, the inversion symmetry of its designs), the readable form and bad input.

mod common;

use common::{example, floats, json, refused, text};

#[test]
fn structure_matrix_measures() {
    let v = json(&["dexterity", &example("eq7.json"), "--json"], None);
    assert!((v["ud1"].as_f64().unwrap() - 0.6172).abs() < 5e-5, "{v}");
    assert!((v["uf1"].as_f64().unwrap() - 1.0690).abs() < 5e-5, "{v}");
    // h > 0 spans the null space of Aᵀ (A = eq 7, rows = tendons).
    let h = floats(&v["h"]);
    assert!(h.iter().all(|&x| x > 0.0), "{h:?}");
    assert!(
        (h[0] - h[1]).abs() < 1e-9 && (h[0] + h[1] - h[2]).abs() < 1e-9,
        "{h:?}"
    );
    let s = floats(&v["singular_values"]);
    assert_eq!(s.len(), 2);
    let cond = v["condition"].as_f64().unwrap();
    assert!((cond - s[0].max(s[1]) / s[0].min(s[1])).abs() < 1e-9, "{v}");
    let r = &v["radius"];
    assert!(
        r["r_min"].as_f64().unwrap() <= r["r_max"].as_f64().unwrap(),
        "{r}"
    );
    assert!(
        r["lower_bound"].as_f64().unwrap() <= r["r_min"].as_f64().unwrap() + 1e-9,
        "{r}"
    );
    assert!(
        r["r_max"].as_f64().unwrap() <= r["upper_bound"].as_f64().unwrap() + 1e-9,
        "{r}"
    );
}

#[test]
fn spherical_designs_and_their_inversion() {
    let (lb, lp) = (1.1236_f64, 1.1439_f64);
    let s = lb * lb + lp * lp;
    let at = |lb: f64, lp: f64| {
        json(
            &[
                "dexterity",
                "--spherical",
                "--lb",
                &lb.to_string(),
                "--lp",
                &lp.to_string(),
                "--euler",
                "10,-20,30",
                "--json",
            ],
            None,
        )
    };
    let a = at(lb, lp);
    let b = at(lb / s, lp / s);
    let (ua, ub) = (a["ud1"].as_f64().unwrap(), b["ud1"].as_f64().unwrap());
    assert!(ua > 0.0 && ua < 1.0, "{a}");
    assert!((ua - ub).abs() < 1e-9, "inverted design: UD1 {ua} vs {ub}");

    let g = json(
        &[
            "dexterity",
            "--spherical",
            "--lb",
            "1.1236",
            "--lp",
            "1.1439",
            "--global",
            "--samples",
            "300",
            "--json",
        ],
        None,
    );
    assert_eq!(g["drawn"], 300, "{g}");
    let kept = g["samples"].as_u64().unwrap();
    assert!(
        (1..=300).contains(&kept),
        "samples inside the workspace: {g}"
    );
    for key in ["ud_g", "uf_g"] {
        let x = g[key].as_f64().unwrap();
        assert!(x.is_finite() && x > 0.0, "{key}: {g}");
    }
}

#[test]
fn readable_form() {
    let t = text(&["dexterity", &example("eq7.json")], None);
    assert!(t.starts_with("UD1 = 0.617"), "{t}");
    assert!(t.contains("UF1 = 1.069"), "{t}");
    assert!(t.contains("r_u in ["), "{t}");
}

#[test]
fn bad_input_exits_2_with_one_line() {
    refused(&["dexterity", "-"], Some("1 0\n0 1\n"), "");
    refused(
        &["dexterity", "--spherical", "--lb", "-1", "--lp", "1"],
        None,
        "l_b = -1",
    );
    refused(
        &[
            "dexterity",
            "--spherical",
            "--lb",
            "1",
            "--lp",
            "1",
            "--euler",
            "1,2",
        ],
        None,
        "--euler needs three angles",
    );
    refused(
        &["dexterity", "/nonexistent/j.json"],
        None,
        "/nonexistent/j.json",
    );
}
