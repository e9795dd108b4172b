//! The hand simulation of section VI: the acceptance checks of the issue, on the full 3 s run
//! of the bundled default hand (in process; a few tens of seconds in the debug build), plus
//! reproducibility and bad input.

use mcap::MessageStream;
use std::collections::BTreeMap;
use tendon_sim::{self as sim, Hand, LogOptions, SimOptions};

fn run(duration: f64, preload: f64) -> sim::SimResult {
    let opts = SimOptions {
        duration,
        settle: 0.02,
        preload,
    };
    sim::simulate(&Hand::default_hand(), &opts).expect("simulation runs")
}

fn topics(bytes: &[u8]) -> BTreeMap<String, Vec<serde_json::Value>> {
    let mut out: BTreeMap<String, Vec<serde_json::Value>> = BTreeMap::new();
    for m in MessageStream::new(bytes).expect("an MCAP file") {
        let m = m.expect("a message");
        assert_eq!(m.channel.message_encoding, "json");
        let v: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON message");
        out.entry(m.channel.topic.clone()).or_default().push(v);
    }
    out
}

#[test]
fn default_run_meets_the_acceptance_checks() {
    let res = sim::simulate(&Hand::default_hand(), &SimOptions::default()).expect("it runs");
    let hand = &res.hand;
    let t_min = hand.spec.tendons.t_min;
    let s = &res.summary;
    assert_eq!(s.control_steps, 3000);
    // Tracking after the first 0.5 s.
    assert!(s.tracking_rms_m < 1e-3, "RMS {} m", s.tracking_rms_m);
    assert_eq!(s.infeasible_steps, 0);
    assert_eq!(s.converged_steps, 3000);
    // The extrapolated warm start: most steps start at a minimizer to tolerance.
    assert!(
        s.iterations_mean < 1.0,
        "{} Newton steps per step",
        s.iterations_mean
    );
    // Every commanded tension at least t_min, every commanded constraint held, no NaN.
    for r in &res.records {
        assert!(
            r.tensions.iter().all(|t| t.is_finite() && *t >= t_min),
            "t = {}",
            r.t
        );
        assert!(
            r.max_sigma_commanded <= 0.0,
            "t = {}: σ = {}",
            r.t,
            r.max_sigma_commanded
        );
        assert!(r.forces.iter().chain(&r.commanded).all(|v| v.is_finite()));
        assert!(r.position.iter().all(|v| v.is_finite()));
    }
    // Table I for the actual penalty forces and Table II for the commanded tensions, every step.
    for r in &res.records {
        for (c, sg) in hand.connections.iter().zip(&r.sigma) {
            assert!(
                sg.iter().all(|v| *v <= 0.0),
                "t = {}: {} σ = {sg:?}",
                r.t,
                c.name
            );
        }
    }
    assert!(s.max_sigma < 0.0, "{}", s.max_sigma);
    // Newton-Euler for the object on the logged data: m Δv/Δt = Σ f_pads + m g and, the object
    // being a homogeneous sphere, I Δω/Δt = Σ moments about its barycentre.
    let obj = &hand.bodies[hand.object];
    let g = nalgebra::Vector3::from(hand.spec.gravity);
    let pads: Vec<usize> = (0..hand.connections.len())
        .filter(|&c| hand.connections[c].body_k == hand.object)
        .collect();
    assert_eq!(pads.len(), 3);
    let dt = 1.0 / hand.spec.control.rate_hz;
    for w in res.records.windows(2) {
        let f: nalgebra::Vector3<f64> = pads.iter().map(|&c| w[1].world_force[c]).sum();
        let m: nalgebra::Vector3<f64> = pads.iter().map(|&c| w[1].world_moment[c]).sum();
        let lin = obj.mass * (w[1].velocity - w[0].velocity) / dt - (f + obj.mass * g);
        let ang = obj.inertia.x * (w[1].angular_velocity - w[0].angular_velocity) / dt - m;
        assert!(
            lin.norm() < 1e-9 * (1.0 + f.norm()),
            "t = {}: linear residual {lin:?}",
            w[1].t
        );
        assert!(
            ang.norm() < 1e-9 * (1.0 + m.norm()),
            "t = {}: angular residual {ang:?}",
            w[1].t
        );
    }
    // Flexors 1 and 3 of the last finger clearly above its antagonists 2, 4, 6, 7, 8 (the paper
    // reports an order of magnitude; this hand gives about 3 times, tendon 5 being the
    // strongest flexor).
    assert!(
        s.flexor_mean > 2.5 * s.antagonist_mean,
        "{} vs {}",
        s.flexor_mean,
        s.antagonist_mean
    );
    // The log reads back with the expected topics and counts.
    let bytes = sim::mcap_bytes(&res, &LogOptions::default()).unwrap();
    let t = topics(&bytes);
    let n = res.records.len();
    for topic in [
        "/object/reference",
        "/object/actual",
        "/tendons",
        "/contacts",
        "/optimizer",
    ] {
        assert_eq!(t[topic].len(), n, "{topic}");
    }
    assert_eq!(t["/tf"].len(), hand.bodies.len() * (n / 10 + 1));
    // The scene is sent at t = 0 and then once a simulated second (for late-joining viewers).
    assert_eq!(t["/scene"].len(), 4);
    assert_eq!(t["/tendons"][0]["tensions"].as_array().unwrap().len(), 24);
    assert_eq!(t["/contacts"][0]["contacts"].as_array().unwrap().len(), 12);
    assert!(t["/tf"][0]["timestamp"]["nsec"].is_u64());
    // Plots are SVG documents.
    for (name, svg) in sim::plot::plots(&res) {
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
    }
}

#[test]
fn identical_inputs_give_identical_files() {
    let a = sim::mcap_bytes(&run(0.02, 0.01), &LogOptions::default()).unwrap();
    let b = sim::mcap_bytes(&run(0.02, 0.01), &LogOptions::default()).unwrap();
    assert!(a.len() > 1000);
    assert!(a == b, "two runs differ");
}

#[test]
fn bad_hand_files_are_rejected() {
    let text = sim::DEFAULT_HAND.replace("count = 3", "count = 0");
    let err = sim::HandSpec::from_toml(&text, "hand.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("finger.count"), "{err}");
    let text = sim::DEFAULT_HAND.replace("tolerance = 1e-10", "tolerance = -1e-10");
    let err = sim::HandSpec::from_toml(&text, "hand.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("control.tolerance"), "{err}");
    // Absent, the optimizer tolerance takes its documented default.
    let text = sim::DEFAULT_HAND.replace("tolerance = 1e-10", "");
    let spec = sim::HandSpec::from_toml(&text, "hand.toml").unwrap();
    assert_eq!(spec.control.tolerance, 1e-10);
    let err = sim::simulate(
        &Hand::default_hand(),
        &SimOptions {
            duration: -1.0,
            ..SimOptions::default()
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("duration"));
}
