//! Every rejected declaration is a compile error at the offending tokens (trybuild).
#![forbid(unsafe_code)]

#[test]
fn malformed_declarations_are_spanned_compile_errors() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
}
