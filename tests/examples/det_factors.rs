//! Prints the factored determinant of each chain of a model file, and how long factoring it
//! takes: `det_factors MODEL.dh [--sympy]`. With `--sympy`, also the determinant as a
//! polynomial in `c_q`, `s_q` and the parameters, for `tests/benches/sympy_factor.py`.

use codegen::cas::{factor_trig, Atom, Poly};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let sympy = args.iter().any(|a| a == "--sympy");
    for path in args.iter().filter(|a| !a.starts_with("--")) {
        let src = std::fs::read_to_string(path).unwrap_or_default();
        let decl = match codegen::model::parse_declaration(&src) {
            Ok(d) => d,
            Err(e) => {
                eprintln!("{path}: {e}");
                continue;
            }
        };
        for chain in &decl.chains {
            let c = match codegen::model::derive_chain(chain) {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("{path}: {e}");
                    continue;
                }
            };
            let Some(f) = &c.det_factors else {
                println!("{path}: no determinant");
                continue;
            };
            let det = f.product();
            let runs = 20;
            let start = Instant::now();
            for _ in 0..runs {
                let _ = factor_trig(&det);
            }
            let each = start.elapsed() / runs;
            println!(
                "{path}: {} terms, unit {}, proved {}, factoring takes {each:?}",
                det.len(),
                f.unit,
                f.proved
            );
            for (p, e) in &f.factors {
                println!("  ^{e} {}", codegen::cas::print::text(&p.to_expr()));
            }
            if sympy {
                println!("sympy: {}", plain(&det));
            }
        }
    }
}

/// The polynomial with `c_q`, `s_q` for the cosine and sine of `q`, and `**` for powers.
fn plain(p: &Poly) -> String {
    let terms: Vec<String> = p
        .terms()
        .iter()
        .map(|(m, q)| {
            let mut parts = vec![format!("({q})")];
            for &(a, e) in m.factors() {
                let name = match &*a.atom() {
                    Atom::Sym(s) => s.name().to_string(),
                    Atom::Cos(s) => format!("c_{}", s.name()),
                    Atom::Sin(s) => format!("s_{}", s.name()),
                    Atom::Radical(r) => format!("sqrt({r})"),
                    Atom::Pi => "pi".into(),
                    // a constant angle's cosine or sine, or a function outside the class
                    _ => format!("({})", codegen::cas::print::text(&a.to_expr())),
                };
                parts.push(format!("{name}**{e}"));
            }
            parts.join("*")
        })
        .collect();
    terms.join(" + ")
}
