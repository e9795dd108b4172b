//! `tendon distribute` end to end: the torque task under each criterion (checked against τ = Aᵀf,
//! f ≥ 0), the elastic motor positions (eq 60), the inverse position task (eqs 13-14) and bad
//! input.

mod common;

use common::{example, floats, json, refused, text};

/// Ludvig Fig. 3 / eq (7), rows = tendons.
const EQ7: [[f64; 2]; 3] = [[1.0, 1.0], [-1.0, 1.0], [0.0, -1.0]];

fn torque_of(f: &[f64]) -> [f64; 2] {
    let mut tau = [0.0; 2];
    for (row, fj) in EQ7.iter().zip(f) {
        for (t, a) in tau.iter_mut().zip(row) {
            *t += a * fj;
        }
    }
    tau
}

#[test]
fn each_criterion_holds_the_torque_with_pulling_tendons() {
    let eq7 = example("eq7.json");
    let tau = [0.1, -0.2];
    let mut objectives = Vec::new();
    for criterion in ["sum", "max", "norm"] {
        let v = json(
            &[
                "distribute",
                &eq7,
                "--torque",
                "0.1,-0.2",
                "--criterion",
                criterion,
                "--json",
            ],
            None,
        );
        assert_eq!(v["criterion"], criterion);
        let f = floats(&v["forces"]);
        assert_eq!(f.len(), 3);
        assert!(f.iter().all(|&x| x >= -1e-9), "{criterion}: {f:?}");
        let t = torque_of(&f);
        for k in 0..2 {
            assert!((t[k] - tau[k]).abs() < 1e-7, "{criterion}: Aᵀf = {t:?}");
        }
        let objective = v["objective"].as_f64().unwrap();
        let expected = match criterion {
            "sum" => f.iter().sum::<f64>(),
            "max" => f.iter().cloned().fold(0.0, f64::max),
            _ => f.iter().map(|x| x * x).sum::<f64>().sqrt(),
        };
        assert!(
            (objective - expected).abs() < 1e-7,
            "{criterion}: {objective} vs {expected}"
        );
        objectives.push((criterion, objective, f));
    }
    // The README's answer for `max`, and the LP path (`--solver`) agrees with the closed form.
    let max = &objectives[1];
    assert!((max.1 - 0.3).abs() < 1e-7, "{max:?}");
    let lp = json(
        &[
            "distribute",
            &eq7,
            "--torque",
            "0.1,-0.2",
            "--criterion",
            "max",
            "--solver",
            "--json",
        ],
        None,
    );
    assert!(
        (lp["objective"].as_f64().unwrap() - 0.3).abs() < 1e-6,
        "{lp}"
    );
}

#[test]
fn bounds_on_the_forces_hold() {
    let v = json(
        &[
            "distribute",
            &example("eq7.json"),
            "--torque",
            "0.1,-0.2",
            "--fmin",
            "1",
            "--fmax",
            "5",
            "--json",
        ],
        None,
    );
    let f = floats(&v["forces"]);
    assert!(
        f.iter().all(|&x| (1.0 - 1e-7..=5.0 + 1e-7).contains(&x)),
        "{f:?}"
    );
    let t = torque_of(&f);
    assert!(
        (t[0] - 0.1).abs() < 1e-7 && (t[1] + 0.2).abs() < 1e-7,
        "{t:?}"
    );
}

#[test]
fn motor_positions_of_elastic_tendons() {
    let v = json(
        &[
            "distribute",
            &example("eq7.json"),
            "--torque",
            "0.1,-0.2",
            "--q",
            "0.2,0.1",
            "--stiffness",
            "2000,2000,2000",
            "--motor-radius",
            "0.01",
            "--json",
        ],
        None,
    );
    let f = floats(&v["forces"]);
    let phi = floats(&v["motor_positions"]);
    // Eq 60: φ = A q + K⁻¹ f / R_m².
    for j in 0..3 {
        let expected = EQ7[j][0] * 0.2 + EQ7[j][1] * 0.1 + f[j] / (2000.0 * 0.01 * 0.01);
        assert!((phi[j] - expected).abs() < 1e-9, "tendon {j}: {phi:?}");
    }
}

#[test]
fn inverse_position_task() {
    let eq7 = example("eq7.json");
    // φ = A q for q = (0.2, −0.1): consistent, and q comes back.
    let v = json(
        &["distribute", &eq7, "--positions", "0.1,-0.3,0.1", "--json"],
        None,
    );
    assert_eq!(v["consistent"], true, "{v}");
    let q = floats(&v["q"]);
    assert!(
        (q[0] - 0.2).abs() < 1e-9 && (q[1] + 0.1).abs() < 1e-9,
        "{q:?}"
    );
    assert_eq!(v["defects"], serde_json::json!([]));
    // Tendon 3 given too much: no q reaches these motor positions (eq 14).
    let v = json(
        &["distribute", &eq7, "--positions", "0.1,-0.3,0.5", "--json"],
        None,
    );
    assert_eq!(v["consistent"], false, "{v}");
    assert!(!v["defects"].as_array().unwrap().is_empty(), "{v}");
    let t = text(&["distribute", &eq7, "--positions", "0.1,-0.3,0.1"], None);
    assert!(t.contains("motor positions are consistent (eq 14)"), "{t}");
}

#[test]
fn readable_form() {
    let t = text(
        &[
            "distribute",
            &example("eq7.json"),
            "--torque",
            "0.1,-0.2",
            "--criterion",
            "max",
        ],
        None,
    );
    assert!(t.starts_with("forces = ["), "{t}");
    assert!(t.contains("Max = 0.300000"), "{t}");
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let eq7 = example("eq7.json");
    refused(&["distribute", &eq7], None, "--torque");
    refused(&["distribute", &eq7, "--torque", "0.1,0.2,0.3"], None, "3");
    refused(
        &[
            "distribute",
            &eq7,
            "--torque",
            "0.1,0.2",
            "--criterion",
            "cube",
        ],
        None,
        "cube",
    );
    refused(&["distribute", &eq7, "--positions", "0.1,0.2"], None, "2");
    refused(
        &["distribute", "-", "--torque", "0.1"],
        Some("1 x\n"),
        "'x'",
    );
    refused(
        &["distribute", "/nonexistent/a.txt", "--torque", "0.1"],
        None,
        "/nonexistent/a.txt",
    );
}
