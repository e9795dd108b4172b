//! Synthesis Steps 4-6 (Ludvig Algorithm 4): filters, radius optimization, report files.

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use tendon_core::NormalizedMatrix;
use tendon_synth::design::config::{ForceMethod, Optimizer, Sharing};
use tendon_synth::design::geometry::GeometryProblem;
use tendon_synth::design::task::TaskModel;
use tendon_synth::design::{DesignConfig, NoProgress, report, synthesize_structures};

fn nm(rows: &[[i8; 3]]) -> NormalizedMatrix {
    NormalizedMatrix::from_rows(&rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>()).unwrap()
}

/// A few feasible 3-joint structures of 4, 5 and 6 tendons.
fn sample_structures() -> Vec<NormalizedMatrix> {
    vec![
        nm(&[[1, 1, 1], [-1, 1, 1], [0, -1, 1], [0, 0, -1]]),
        nm(&[[1, 1, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1]]),
        nm(&[[1, 1, 1], [-1, -1, -1], [0, 1, 1], [0, -1, 1], [0, 0, -1]]),
        nm(&[
            [1, 0, 0],
            [-1, 0, 0],
            [1, 1, 0],
            [-1, -1, 0],
            [1, 1, 1],
            [-1, -1, -1],
        ]),
    ]
}

fn finger() -> DesignConfig {
    DesignConfig::bundled()
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("tendon-design-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn coordinate_descent_beats_1000_random_catalogue_assignments() {
    let cfg = finger();
    let task = TaskModel::from_config(&cfg);
    // 11 pulleys: 5²·4⁴·3⁵ ≈ 1.6·10⁶ assignments, far above exact_limit: coordinate descent.
    let a = nm(&[[1, 1, 1], [-1, -1, -1], [0, 1, 1], [0, -1, 1], [0, 0, -1]]);
    let problem = GeometryProblem::new(&a, &cfg, &task);
    assert!(problem.assignments() > cfg.optimizer.exact_limit);
    let g = problem.optimize(&cfg.optimizer).unwrap();
    assert!(!g.exhaustive);
    let mut rng = StdRng::seed_from_u64(7);
    let mut best_random = f64::INFINITY;
    for _ in 0..1000 {
        let pick: Vec<usize> = problem
            .choices()
            .iter()
            .map(|c| rng.random_range(0..c.len()))
            .collect();
        best_random = best_random.min(problem.evaluate(&pick).peak_force);
    }
    assert!(
        g.worst.peak_force <= best_random * (1.0 + 1e-9),
        "optimized {} vs best random {best_random}",
        g.worst.peak_force
    );
}

#[test]
fn exhaustive_search_is_never_beaten_by_descent() {
    let cfg = finger();
    let task = TaskModel::from_config(&cfg);
    // (38)-like 3×4: 5·4·3 · 5·4·3 = 3600 assignments, within exact_limit.
    let a = nm(&[[1, 1, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1]]);
    let problem = GeometryProblem::new(&a, &cfg, &task);
    assert_eq!(problem.assignments(), 3600);
    let exact = problem.optimize(&cfg.optimizer).unwrap();
    assert!(exact.exhaustive && exact.evaluations == 3600);
    let descent = problem
        .optimize(&Optimizer {
            exact_limit: 0,
            ..cfg.optimizer.clone()
        })
        .unwrap();
    assert!(!descent.exhaustive && descent.evaluations < 3600);
    assert!(exact.worst.peak_force <= descent.worst.peak_force * (1.0 + 1e-9));
    // Sharing one radius per joint leaves 5·4·3 = 60 choices, never better than per pulley.
    let mut shared = cfg.clone();
    shared.pulleys.sharing = Sharing::Joint;
    let p2 = GeometryProblem::new(&a, &shared, &task);
    assert_eq!(p2.assignments(), 60);
    let g2 = p2.optimize(&shared.optimizer).unwrap();
    assert!(exact.worst.peak_force <= g2.worst.peak_force * (1.0 + 1e-9));
}

#[test]
fn bounding_box_task_is_conservative() {
    let cfg = finger();
    let mut boxed = cfg.clone();
    boxed.task.method = ForceMethod::Box;
    let (ball, bx) = (TaskModel::from_config(&cfg), TaskModel::from_config(&boxed));
    for a in sample_structures() {
        let p = GeometryProblem::new(&a, &cfg, &ball);
        let pick: Vec<usize> = p.choices().iter().map(|c| c.len() - 1).collect();
        let exact = p.evaluate(&pick).peak_force;
        let bound = GeometryProblem::new(&a, &boxed, &bx)
            .evaluate(&pick)
            .peak_force;
        assert!(bound >= exact * (1.0 - 1e-12), "{bound} < {exact}");
    }
}

#[test]
fn filter_counts_and_report_files() {
    let mut cfg = finger();
    cfg.filters = Default::default();
    cfg.filters.max_pulleys = Some(11);
    cfg.filters.symmetry_ratio = Some(2.0);
    let r = synthesize_structures(&cfg, sample_structures(), &NoProgress).unwrap();
    let passed: Vec<usize> = r.filters.iter().map(|s| s.passed).collect();
    // Pulleys 9, 6, 11, 12: the budget drops the 3×6; the symmetry filter drops structure (34)
    // (one tendon against three: F*(τ)/F*(−τ) = 3 for τ = (1, 1, 1)).
    assert_eq!(passed, vec![4, 3, 3, 2, 2]);
    assert_eq!(r.designs.len(), 2);
    assert!(
        r.designs
            .iter()
            .all(|d| d.symmetry_ratio <= 2.0 && d.pulleys <= 11)
    );
    let mut ranks: Vec<usize> = r.designs.iter().map(|d| d.rank).collect();
    ranks.sort();
    assert_eq!(ranks, vec![1, 2]);

    let dir = temp_dir("report");
    let mut all = finger();
    all.filters = Default::default();
    let mut r = synthesize_structures(&all, sample_structures(), &NoProgress).unwrap();
    assert_eq!(r.designs.len(), 4);
    let files = report::write(&mut r, &dir, 3).unwrap();
    assert_eq!(files.len(), 5);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    let designs = json["designs"].as_array().unwrap();
    assert_eq!(designs.len(), r.designs.len());
    for key in [
        "radii",
        "matrix",
        "peak_force",
        "modularity",
        "distinct_radii",
        "pulleys",
        "score",
    ] {
        assert!(designs.iter().all(|d| !d[key].is_null()), "{key}");
    }
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for d in &r.designs {
        let row = format!("| {} | {} | {} |", d.rank, d.id, d.tendons);
        assert_eq!(
            md.lines().filter(|l| l.starts_with(&row)).count(),
            1,
            "{row}"
        );
    }
    let mut svgs = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        assert!(!name.starts_with('.'), "temporary file left behind: {name}");
        if name.ends_with(".svg") {
            svgs += 1;
            let text = std::fs::read_to_string(&path).unwrap();
            let doc = roxmltree::Document::parse(&text).unwrap();
            assert_eq!(doc.root_element().tag_name().name(), "svg");
            let polylines = doc
                .descendants()
                .filter(|n| n.has_tag_name("polyline"))
                .count();
            let d = r
                .designs
                .iter()
                .find(|d| d.svg.as_deref() == Some(&name))
                .unwrap();
            assert_eq!(polylines, d.tendons, "one path per tendon in {name}");
        }
    }
    assert_eq!(svgs, 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn config_file_errors_name_the_key() {
    let dir = temp_dir("config");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("design.toml");
    let text = tendon_synth::design::config::DEFAULT_TOML.replace("force = 10.0", "force = [1]");
    std::fs::write(&path, text).unwrap();
    let e = DesignConfig::read_path(path.to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("design.toml") && e.contains("task.force"), "{e}");
    let text = tendon_synth::design::config::DEFAULT_TOML.replace(
        "max_radius = [0.010, 0.008, 0.006]",
        "max_radius = [0.010, 0.003, 0.006]",
    );
    std::fs::write(&path, text).unwrap();
    let e = DesignConfig::read_path(path.to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("mechanism.max_radius") && e.contains("joint 2"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn documented_example_parses_and_matches_the_defaults() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/design.toml");
    let cfg = DesignConfig::read_path(path).unwrap();
    let text = std::fs::read_to_string(path).unwrap();
    let defaults: DesignConfig = DesignConfig::from_toml_str(
        "[mechanism]\nlink_lengths = [0.045, 0.030, 0.025]\njoint_ranges = [[0.0, 1.5708], [0.0, 1.5708], [0.0, 1.5708]]\nmax_radius = [0.010, 0.008, 0.006]\n[task]\nkind = \"fingertip_force\"\nforce = 10.0\n[tendons]\nmax_force = 400.0\n",
        "<defaults>",
    )
    .unwrap();
    // The example states every default explicitly.
    assert_eq!(cfg, defaults);
    // Every key of the configuration appears in the example (set or commented out).
    let json = serde_json::to_value(DesignConfig::bundled()).unwrap();
    for (table, keys) in json.as_object().unwrap() {
        assert!(text.contains(&format!("[{table}]")), "[{table}]");
        for key in keys.as_object().unwrap().keys() {
            assert!(text.contains(&format!("{key} =")), "{table}.{key}");
        }
    }
}
