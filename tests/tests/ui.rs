//! Every rejected declaration is a compile error at the offending tokens (trybuild). The names
//! a declaration accepts are compiled and run in `reliability.rs` (a pass case here would
//! build every dependency again in trybuild's own target folder: three minutes of CI).
#![forbid(unsafe_code)]

#[test]
fn malformed_declarations_are_spanned_compile_errors() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
}
