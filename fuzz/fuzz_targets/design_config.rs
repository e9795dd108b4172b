//! Fuzz the design configuration of `tendon synth` (TOML): any input parses to a validated
//! configuration or returns an error, never a panic; a parsed configuration round-trips through
//! its JSON form (the Python path) and its kinematics and radius lists can be built.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tendon_synth::design::DesignConfig;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(cfg) = DesignConfig::from_toml_str(text, "<fuzz>") else {
        return;
    };
    let json = serde_json::to_string(&cfg).expect("a configuration serializes");
    let again = DesignConfig::from_json_str(&json, "<roundtrip>").expect("the JSON form re-parses");
    assert_eq!(again, cfg);
    let _ = cfg.kinematics();
    for i in 0..cfg.n() {
        let _ = cfg.radii_at(i);
    }
});
