//! Derivation speed: the article's `T1 C T2` in canonical form, and Eq. 82 (canonicalizing
//! and factoring `jp64 jp55 - jp54 jp65` built from the printed J_p entries of A6).
#![forbid(unsafe_code)]

use article::article::{transforms, Symbols};
use codegen::cas::{canonical, factor, Expr, SymbolTable};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

/// Keeps a result without criterion's volatile copy of it (see `benches/kinematics.rs`).
#[inline(always)]
fn keep<T>(result: T) {
    black_box(&result);
}

/// Appendix A.2, Eq. A6, as transcribed for the tests (see tests/fixtures/paper/README.md).
const A6: &str = include_str!("../../tests/fixtures/paper/a6.txt");

fn jp_entry(table: &SymbolTable, name: &str) -> Expr {
    let line = A6
        .lines()
        .find(|l| l.split('=').next().map(str::trim) == Some(name))
        .unwrap_or_else(|| panic!("a6.txt has no {name}"));
    let src = line.split_once('=').map(|(_, r)| r).unwrap_or_default();
    table.parse(src).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn bench(c: &mut Criterion) {
    let s = Symbols::new();
    c.bench_function("canonical T1 C T2 from Tables I and II", |b| {
        b.iter(|| keep(transforms(black_box(&s)).unwrap()))
    });

    let table = SymbolTable::with(&s.all());
    let [jp54, jp55, jp64, jp65] = ["jp54", "jp55", "jp64", "jp65"].map(|n| jp_entry(&table, n));
    let e = &jp64 * &jp55 - &jp54 * &jp65;
    c.bench_function(
        "Eq. 82: canonicalize and factor jp64 jp55 - jp54 jp65",
        |b| b.iter(|| keep(factor(&canonical(black_box(&e)).unwrap()).unwrap())),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
