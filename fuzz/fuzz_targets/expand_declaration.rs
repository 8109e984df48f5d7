//! The declaration grammar and the whole pipeline behind it (derivation, emission): any input
//! must expand or give a `DeclError`, never a panic, a hang or memory blow-up.
#![no_main]
#![forbid(unsafe_code)]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    // a smaller budget than the library's, so that the instrumented build stays within the
    // fuzzer's per-input timeout; past it the expansion must fail cleanly. One thread for
    // every input, as a proc-macro server: the expansion releases what it interned.
    let _ = codegen::cas::limits::with_work_limit(50_000, || {
        let _ = codegen::expand_declaration(src);
        Ok::<(), codegen::cas::CasError>(())
    });
});
