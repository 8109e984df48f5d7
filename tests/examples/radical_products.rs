//! Factors N products of two random trigonometric polynomials over the field of the given
//! square roots (a fixed sequence; `Q(sqrt(2), sqrt(3))` by default) and prints those that
//! come back with `proved` unset:
//! `cargo run --release -p tests --example radical_products -- 2000` or `-- 300 2,3,5`.

use codegen::cas::{canonical, factor_trig, print, Poly, Symbol, SymbolTable};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(300);
    let radicals = args.get(2).map(String::as_str).unwrap_or("2,3");
    let symbols = [Symbol::revolute("q1"), Symbol::constant("b")];
    let table = SymbolTable::with(&symbols);
    let mut names: Vec<String> = vec!["1".into()];
    for r in radicals.split(',') {
        match r.trim().parse::<u64>() {
            Ok(k) => names.push(format!("sqrt({k})")),
            Err(_) => {
                eprintln!("`{r}` is not a whole number: give the radicals as `2,3,5`");
                std::process::exit(2);
            }
        }
    }
    names.extend(["cos(q1)", "sin(q1)", "b"].map(String::from));
    let atoms: Vec<Poly> = names
        .iter()
        .map(|s| canonical(&table.parse(s).expect("an atom parses")).expect("and is canonical"))
        .collect();
    let choices = atoms.len() as u64;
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
            let (i, j) = (next(choices) as usize, next(choices) as usize);
            p.add(&c.mul(&atoms[i]).mul(&atoms[j]))
        })
    };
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
