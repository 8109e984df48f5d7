//! The expression parser and what follows it on success: canonical form, display, printers.
//! Any input must give a value or a typed error, never a panic, a hang or memory blow-up.
#![no_main]
#![forbid(unsafe_code)]

use codegen::cas::{canonical, display, print, Symbol, SymbolTable};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    // one thread for every input, as a long-lived host uses the algebra: `released` and
    // `release_unused` must keep the tables bounded (the fuzzer's RSS limit checks it)
    let table = SymbolTable::with(&symbols());
    codegen::cas::released(|| {
        let _ = codegen::cas::limits::with_work_limit(20_000, || {
            run(&table, src);
            Ok::<(), codegen::cas::CasError>(())
        });
    });
    codegen::cas::Expr::release_unused();
});

/// The article's symbols.
fn symbols() -> Vec<Symbol> {
    let mut symbols: Vec<Symbol> = (1..=5)
        .map(|k| Symbol::revolute(&format!("theta{k}")))
        .collect();
    symbols.push(Symbol::prismatic("L4"));
    for p in ["L1", "b2", "b3x", "b3z", "h1", "h2"] {
        symbols.push(Symbol::constant(p));
    }
    symbols
}

fn run(table: &SymbolTable, src: &str) {
    if let Ok(e) = table.parse(src) {
        let _ = print::text(&e);
        if let Ok(p) = canonical(&e) {
            if let Ok(d) = display(&p) {
                let _ = (print::text(&d), print::latex(&d));
            }
        }
    }
}
