//! Every rejected declaration is a compile error at the offending tokens, and every name a
//! declaration accepts compiles (trybuild).
#![forbid(unsafe_code)]

#[test]
fn malformed_declarations_are_spanned_compile_errors() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
    // names Rust reserves in some edition, written raw by the generated code, compile and run
    t.pass("ui/pass/*.rs");
}
