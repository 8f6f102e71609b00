//! Arbitrary UTF-8 text as a proof file: the checker and both report renderers must never
//! panic, whatever the text, and the JSON report must be well-formed JSON of the documented
//! shape.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let trace = quatlab::check::check_source("fuzz.proof", text);
    let files = std::slice::from_ref(&trace);
    let code = quatlab::check::exit_code(files);
    assert!((0..=2).contains(&code), "exit code {code}");
    let text_out = quatlab::render::text_report(files);
    assert!(!text_out.is_empty());
    let json_out = quatlab::render::json_report(files).to_string();
    let back: serde_json::Value = serde_json::from_str(&json_out).expect("the report is JSON");
    assert!(back.get("files").is_some_and(|f| f.is_array()));
    assert!(back.get("summary").is_some_and(|s| s.is_object()));
});
