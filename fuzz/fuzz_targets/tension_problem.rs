//! Fuzz the tension-problem parser of `tendon optimize` (reduced and model form JSON): any input
//! parses or returns an error, never a panic; a parsed problem reduces or returns an error, its
//! reduced form round-trips through JSON, and a small one solves or returns an error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tendon_core::tension::problem::{Problem, parse_problem};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(problem) = parse_problem(text, "<fuzz>") else {
        return;
    };
    let Ok(reduced) = problem.to_reduced() else {
        return;
    };
    let json = serde_json::to_string(&reduced).expect("a reduced problem serializes");
    let again = parse_problem(&json, "<roundtrip>").expect("the reduced form re-parses");
    assert!(matches!(again, Problem::Reduced(_)));
    // Solve only what finishes quickly (the iteration cap and the sizes come from the input).
    let small = reduced.particular.len() <= 64
        && reduced.basis.first().map_or(0, Vec::len) <= 32
        && reduced.settings.max_iterations <= 500;
    if small {
        let _ = Problem::Reduced(Box::new(reduced)).solve(false);
    }
});
