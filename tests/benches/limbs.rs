//! Mechanisms declared as limbs, all solutions per call: the Delta robot's forward (both
//! modes) and inverse (eight branches) beside a hand-written three-sphere solver of the kind
//! machine controllers use (`tests::delta_reference`), Newton tracking, and the planar
//! five-bar and 3-RRR.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use generated::delta::{Delta, DeltaParams};
use generated::five_bar::{FiveBar, FiveBarParams};
use generated::planar_3rrr::{Planar3Rrr, Planar3RrrParams};
use tests::bench::keep;
use tests::delta_reference::{self, Dims};
use tests::round_trip::Rng;

const CASES: usize = 64;

fn delta(c: &mut Criterion) {
    let mut g = c.benchmark_group("Delta, per call");
    let p = DeltaParams::default();
    let dims = Dims {
        rb: p.rb,
        re: p.re,
        la: p.la,
        lb: p.lb,
    };
    let mut rng = Rng(35);
    let mut actives = Vec::new();
    let mut positions = Vec::new();
    while actives.len() < CASES {
        let t = [0; 3].map(|_| rng.range(-0.6, 1.3));
        if let Some(m) = delta_reference::forward(&dims, &t) {
            actives.push(t);
            positions.push(if m[0][2] < m[1][2] { m[0] } else { m[1] });
        }
    }
    let poses: Vec<_> = (positions.iter())
        .map(|q| <Delta as dh_runtime::Chain<3>>::transform(q, &p))
        .collect();
    let mut k = 0;
    g.bench_function("forward, both modes (generated)", |b| {
        b.iter(|| {
            k = (k + 1) % CASES;
            keep(Delta::forward(black_box(&actives[k]), &p))
        })
    });
    g.bench_function("forward, both modes (hand-written trilateration)", |b| {
        b.iter(|| {
            k = (k + 1) % CASES;
            keep(delta_reference::forward(&dims, black_box(&actives[k])))
        })
    });
    g.bench_function("inverse, 8 branches (generated)", |b| {
        b.iter(|| {
            k = (k + 1) % CASES;
            keep(Delta::inverse(black_box(&poses[k]), &p))
        })
    });
    g.bench_function("inverse, 2 per arm (hand-written)", |b| {
        b.iter(|| {
            k = (k + 1) % CASES;
            keep(delta_reference::inverse(&dims, black_box(&positions[k])))
        })
    });
    let guesses: Vec<[f64; 3]> = positions.iter().map(|q| q.map(|x| x + 0.5)).collect();
    g.bench_function("forward_near from 0.5 mm away (generated)", |b| {
        b.iter(|| {
            k = (k + 1) % CASES;
            keep(Delta::forward_near(black_box(&actives[k]), &guesses[k], &p))
        })
    });
    g.finish();
}

fn planar(c: &mut Criterion) {
    let mut g = c.benchmark_group("planar limbs, per call");
    let p = FiveBarParams::default();
    let mut rng = Rng(36);
    let mut five = Vec::new();
    while five.len() < CASES {
        let q = [rng.range(-2.0, 2.0), rng.range(1.0, 4.0)];
        let t = <FiveBar as dh_runtime::Chain<2>>::transform(&q, &p);
        if let Some(s) = FiveBar::inverse(&t, &p).solutions().next() {
            five.push((s.active, t));
        }
    }
    let mut k = 0;
    g.bench_function("five-bar forward, both modes", |b| {
        b.iter(|| {
            k = (k + 1) % CASES;
            keep(FiveBar::forward(black_box(&five[k].0), &p))
        })
    });
    g.bench_function("five-bar inverse, 4 branches", |b| {
        b.iter(|| {
            k = (k + 1) % CASES;
            keep(FiveBar::inverse(black_box(&five[k].1), &p))
        })
    });
    let p = Planar3RrrParams::default();
    let mut rrr = Vec::new();
    while rrr.len() < CASES {
        let q = [
            rng.range(2.0, 8.0),
            rng.range(2.0, 7.0),
            rng.range(-3.1, 3.1),
        ];
        let t = <Planar3Rrr as dh_runtime::Chain<3>>::transform(&q, &p);
        if let Some(s) = Planar3Rrr::inverse(&t, &p).solutions().next() {
            rrr.push((s.active, t));
        }
    }
    g.bench_function("3-RRR forward, every mode (degree 6)", |b| {
        b.iter(|| {
            k = (k + 1) % CASES;
            keep(Planar3Rrr::forward(black_box(&rrr[k].0), &p))
        })
    });
    g.bench_function("3-RRR inverse, 8 branches", |b| {
        b.iter(|| {
            k = (k + 1) % CASES;
            keep(Planar3Rrr::inverse(black_box(&rrr[k].1), &p))
        })
    });
    g.finish();
}

criterion_group!(benches, delta, planar);
criterion_main!(benches);
