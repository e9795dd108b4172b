//! Fuzz the hand description of `tendon simulate --hand` (TOML, `HandSpec::from_toml`): any input
//! parses to a validated hand or returns an error, never a panic; a parsed hand builds or returns
//! an error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use tendon_sim::{Hand, HandSpec};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(spec) = HandSpec::from_toml(text, "<fuzz>") else {
        return;
    };
    let _ = Hand::build(&spec);
});
