//! Fuzz the structure-matrix parsers (JSON and text): any input either parses to a valid matrix
//! or returns an error; never a panic. A parsed matrix round-trips through its JSON form.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(a) = tendon_core::matrix::parse_str(text, "<fuzz>") {
            assert!(a.m() > 0 && a.n() > 0);
            let json = serde_json::to_string(&a).expect("serialize");
            let b = tendon_core::matrix::parse_str(&json, "<roundtrip>").expect("re-parse");
            assert_eq!(a.to_rows(), b.to_rows());
            let _ = a.to_normalized();
            let _ = tendon_core::matrix::warnings(&a);
        }
    }
});
