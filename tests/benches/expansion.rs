//! The whole derivation of a declaration (transforms, Jacobians, factored determinants,
//! solvers, code): the article's manipulator beside the serial arms, in one run, so that
//! each arm's time can be read against the hybrid's.
//!
//! `dh_chain!` runs with the host's allocator (the system's); the build step with mimalloc.
//! `--features mimalloc` measures the latter: `cargo bench -p tests --bench expansion
//! --features mimalloc`.

#[cfg(feature = "mimalloc")]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use tests::bench::keep;

fn expansion(c: &mut Criterion) {
    let mut g = c.benchmark_group("expansion");
    g.sample_size(10);
    let models = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/models"));
    let load = codegen::model::read_relative_to(models);
    for (name, model) in [
        (
            "hybrid (the article's)",
            include_str!("../../generated/models/hybrid.dh"),
        ),
        (
            "PUMA 560",
            include_str!("../../generated/models/puma560.dh"),
        ),
        ("IRB140", include_str!("../../generated/models/irb140.dh")),
        ("KR5", include_str!("../../generated/models/kr5.dh")),
        (
            "Stanford",
            include_str!("../../generated/models/stanford.dh"),
        ),
        ("UR5", include_str!("../../generated/models/ur5.dh")),
        (
            "offset arm",
            include_str!("../../generated/models/offset_arm.dh"),
        ),
        ("Jaco", include_str!("models/jaco.dh")),
        ("Panda (7 joints)", include_str!("models/panda.dh")),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| keep(codegen::expand_declaration_with(black_box(model), &load).unwrap()))
        });
    }
    g.finish();
}

/// Factoring PUMA 560's determinant in the trigonometric ring, to read beside SymPy's
/// `factor` on its half-angle image (`tests/benches/sympy_factor.py`), and the Jaco's, whose
/// large factor is proved irreducible over `Q(sqrt(3))`.
fn factoring(c: &mut Criterion) {
    for (name, model) in [
        (
            "factor_trig PUMA 560 det J",
            include_str!("../../generated/models/puma560.dh"),
        ),
        (
            "factor_trig Jaco det J (over Q(sqrt(3)))",
            include_str!("models/jaco.dh"),
        ),
    ] {
        let decl = codegen::model::parse_declaration(model).unwrap();
        let chain = codegen::model::derive_chain(&decl.chains[0]).unwrap();
        let det = chain.det_factors.unwrap().product();
        c.bench_function(name, |b| {
            b.iter(|| keep(codegen::cas::factor_trig(black_box(&det)).unwrap()))
        });
    }
}

criterion_group!(benches, expansion, factoring);
criterion_main!(benches);
