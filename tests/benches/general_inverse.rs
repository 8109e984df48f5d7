//! All solutions of the general six-revolute inverse (elimination to degree 16) per pose,
//! beside one Newton-Raphson solve of the same arm from a nearby start.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dh_runtime::nalgebra::Matrix4;
use generated::general_6r::{General6r, General6rParams};
use std::f64::consts::PI;
use tests::bench::keep;
use tests::newton::newton;
use tests::round_trip::Rng;

const POSES: usize = 64;

fn configurations(seed: u64) -> Vec<[f64; 6]> {
    let mut rng = Rng(seed);
    (0..POSES)
        .map(|_| std::array::from_fn(|_| rng.range(-PI, PI)))
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("general inverse, per pose");
    let p = General6rParams::default();
    let qs = configurations(1);
    let poses: Vec<Matrix4<f64>> = qs.iter().map(|q| General6r::transform(q, &p)).collect();
    let mut k = 0;
    g.bench_function("general 6R, all solutions", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(General6r::inverse(black_box(&poses[k]), &p))
        })
    });
    g.bench_function("general 6R, one Newton solve from 0.05 rad away", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(newton::<General6r>(
                black_box(&poses[k]),
                qs[k].map(|x| x + 0.05),
                &p,
            ))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
