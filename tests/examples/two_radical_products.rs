//! Factors N products of two random trigonometric polynomials over `Q(sqrt(2), sqrt(3))` (a
//! fixed sequence) and prints those that come back with `proved` unset:
//! `cargo run --release -p tests --example two_radical_products -- 2000`.

use codegen::cas::{canonical, factor_trig, print, Poly, Symbol, SymbolTable};

fn main() {
    let symbols = [Symbol::revolute("q1"), Symbol::constant("b")];
    let table = SymbolTable::with(&symbols);
    let atoms: Vec<Poly> = ["1", "sqrt(2)", "sqrt(3)", "cos(q1)", "sin(q1)", "b"]
        .iter()
        .map(|s| canonical(&table.parse(s).expect("an atom parses")).expect("and is canonical"))
        .collect();
    let mut seed = 0x1234_5678_9abc_def1u64;
    let mut next = move |n: u64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed % n
    };
    // up to three terms, each a coefficient in -3..=3 times two atoms
    let mut random = || {
        (0..1 + next(3)).fold(Poly::zero(), |p, _| {
            let c = Poly::int(next(7) as i64 - 3);
            let (i, j) = (next(6) as usize, next(6) as usize);
            p.add(&c.mul(&atoms[i]).mul(&atoms[j]))
        })
    };
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let text = |p: &Poly| print::text(&p.to_expr());
    let mut unproved = 0;
    for _ in 0..n {
        let (a, b) = (random(), random());
        let p = a.mul(&b);
        if p.is_zero() {
            continue;
        }
        let f = match factor_trig(&p) {
            Ok(f) => f,
            Err(e) => {
                println!("({}) ({}): {e}", text(&a), text(&b));
                continue;
            }
        };
        assert_eq!(f.product(), p, "the factors multiply back");
        if !f.proved {
            unproved += 1;
            let factors: Vec<String> = f.factors.iter().map(|(g, _)| text(g)).collect();
            println!("not proved: ({}) ({}) -> {factors:?}", text(&a), text(&b));
        }
    }
    println!("{unproved} of {n} not proved");
}
