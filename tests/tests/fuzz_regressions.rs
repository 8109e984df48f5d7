//! Inputs the fuzz targets (`fuzz/`) once crashed on, replayed through the same code: each
//! must now give a value or a typed error.
#![forbid(unsafe_code)]

use codegen::cas::{canonical, display, print, Symbol, SymbolTable};

fn inputs(dir: &str) -> Vec<(String, Vec<u8>)> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut out: Vec<_> = std::fs::read_dir(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .map(|e| {
            let p = e.unwrap().path();
            (p.display().to_string(), std::fs::read(&p).unwrap())
        })
        .collect();
    out.sort();
    out
}

#[test]
fn expression_parser_regressions() {
    let mut symbols: Vec<Symbol> = (1..=5)
        .map(|k| Symbol::revolute(&format!("theta{k}")))
        .collect();
    symbols.push(Symbol::prismatic("L4"));
    for p in ["L1", "b2", "b3x", "b3z", "h1", "h2"] {
        symbols.push(Symbol::constant(p));
    }
    let table = SymbolTable::with(&symbols);
    let cases = inputs("fixtures/fuzz/parse_expression");
    assert!(!cases.is_empty());
    for (name, data) in cases {
        let Ok(src) = std::str::from_utf8(&data) else {
            continue;
        };
        // a non-ASCII name is an unknown symbol with a position, not a panic
        match table.parse(src) {
            Ok(e) => {
                if let Ok(p) = canonical(&e) {
                    let _ = display(&p).map(|d| print::latex(&d));
                }
            }
            Err(e) => assert!(e.line >= 1 && e.column >= 1, "{name}: {e}"),
        }
    }
}

#[test]
fn declaration_regressions() {
    for (name, data) in inputs("fixtures/fuzz/expand_declaration") {
        let Ok(src) = std::str::from_utf8(&data) else {
            continue;
        };
        if let Err(e) = codegen::expand_declaration(src) {
            assert!(e.line >= 1 && !e.message.is_empty(), "{name}");
        }
    }
}
