//! Every assembly mode of a mechanism whose forward kinematics was eliminated to one
//! polynomial (the planar 3-RPR, degree 6; the octahedral 3-3 platform, degree 16), beside
//! one Newton solve of the same mechanism from a nearby start, and the derivations.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use generated::octahedral::{Octahedral, OctahedralParams};
use generated::planar_3rpr::{Planar3Rpr, Planar3RprParams};
use tests::bench::keep;
use tests::round_trip::{platform_pose, Rng};

const POSES: usize = 64;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("mechanism forward, per actuation");
    let p = Planar3RprParams::default();
    let mut rng = Rng(7);
    let cases: Vec<([f64; 3], [f64; 3])> = (0..POSES)
        .map(|_| {
            let q = [
                rng.range(1.0, 9.0),
                rng.range(1.0, 9.0),
                rng.range(-3.1, 3.1),
            ];
            (Planar3Rpr::actives(&q, &p), q)
        })
        .collect();
    let mut k = 0;
    g.bench_function("3-RPR, eliminated, every mode", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(Planar3Rpr::forward(black_box(&cases[k].0), &p))
        })
    });
    g.bench_function("3-RPR, the univariate's coefficients alone", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(Planar3Rpr::forward_univariate(black_box(&cases[k].0), &p))
        })
    });
    let coefficients: Vec<[f64; 7]> = cases
        .iter()
        .map(|(a, _)| Planar3Rpr::forward_univariate(a, &p))
        .collect();
    g.bench_function("3-RPR, the univariate's real roots alone", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(dh_runtime::real_roots(black_box(&coefficients[k])))
        })
    });
    g.bench_function("3-RPR, Newton from a start 0.05 off, one mode", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            let (active, q) = &cases[k];
            let guess = q.map(|x| x + 0.05);
            keep(Planar3Rpr::forward_near(black_box(active), &guess, &p))
        })
    });
    let p = OctahedralParams::default();
    let platform: Vec<([f64; 6], [f64; 6])> = (0..POSES)
        .map(|_| {
            let q = platform_pose(&mut rng);
            (Octahedral::actives(&q, &p), q)
        })
        .collect();
    g.bench_function("octahedral 3-3, degree 16, every mode", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(Octahedral::forward(black_box(&platform[k].0), &p))
        })
    });
    g.bench_function(
        "octahedral 3-3, Newton from a start 0.05 off, one mode",
        |b| {
            b.iter(|| {
                k = (k + 1) % POSES;
                let (active, q) = &platform[k];
                let guess = q.map(|x| x + 0.05);
                keep(Octahedral::forward_near(black_box(active), &guess, &p))
            })
        },
    );
    g.finish();
    let mut g = c.benchmark_group("mechanism derivation");
    g.sample_size(20);
    let model = include_str!("../../generated/models/planar_3rpr.dh");
    g.bench_function("3-RPR: expand the declaration", |b| {
        b.iter(|| keep(codegen::expand_declaration(black_box(model)).unwrap()))
    });
    let model = include_str!("../../generated/models/octahedral.dh");
    g.bench_function("octahedral 3-3: expand the declaration", |b| {
        b.iter(|| keep(codegen::expand_declaration(black_box(model)).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
