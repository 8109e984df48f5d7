//! All solutions of the general six-revolute inverse (elimination to degree 16) per pose,
//! beside one Newton-Raphson solve of the same arm from a nearby start.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dh_runtime::nalgebra::Matrix4;
use generated::general_6r::{General6r, General6rParams};
use std::f64::consts::PI;
use tests::bench::keep;
use tests::newton::newton;
use tests::round_trip::Rng;

dh_macro::dh_chain! {
    // a PUMA 560 whose wrist axes do not meet (offsets at joint 5)
    chain Skewed {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318, d5 = 0.05, a5 = 0.04 }
        joints { revolute q1, q2, q3, q4, q5, q6; }
        table {
            q1, 0,  0,  pi/2;
            q2, 0,  a2, 0;
            q3, d3, a3, -pi/2;
            q4, d4, 0,  pi/2;
            q5, d5, a5, -pi/2;
            q6, 0,  0,  0;
        }
        solve inverse;
    }
}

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
    let s = SkewedParams::default();
    let poses: Vec<Matrix4<f64>> = qs.iter().map(|q| Skewed::transform(q, &s)).collect();
    g.bench_function("skewed wrist, all solutions", |b| {
        b.iter(|| {
            k = (k + 1) % POSES;
            keep(Skewed::inverse(black_box(&poses[k]), &s))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
