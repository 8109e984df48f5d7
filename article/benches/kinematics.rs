//! Generated code against the numeric product of the D-H matrices with nalgebra, and the
//! expansion time of a 6-DOF declaration.
#![forbid(unsafe_code)]

use criterion::{criterion_group, criterion_main, Criterion};
use dh_runtime::nalgebra::Matrix4;
use generated::article_limb::{ReferenceLimb, ReferenceLimbParams};
use generated::puma560::{Puma560, Puma560Params};
use std::f64::consts::PI;
use std::hint::black_box;

#[rustfmt::skip]
/// The textbook D-H matrix, one `sin_cos` per angle: the usual numeric baseline.
fn distal(b: f64, theta: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct, -st * ca, st * sa, a * ct,
        st, ct * ca, -ct * sa, a * st,
        0.0, sa, ca, b,
        0.0, 0.0, 0.0, 1.0,
    )
}

fn puma_numeric(q: &[f64; 6], p: &Puma560Params) -> Matrix4<f64> {
    distal(0., q[0], 0., PI / 2.)
        * distal(0., q[1], p.a2, 0.)
        * distal(p.d3, q[2], p.a3, -PI / 2.)
        * distal(p.d4, q[3], 0., PI / 2.)
        * distal(0., q[4], 0., -PI / 2.)
        * distal(0., q[5], 0., 0.)
}

fn limb_numeric(q: &[f64; 6], l1: f64) -> Matrix4<f64> {
    let (s, co) = (-PI / 3.).sin_cos();
    let c = Matrix4::new(
        co, 0., s, 0., 0., 1., 0., 0., -s, 0., co, 0., 0., 0., 0., 1.,
    );
    distal(0., q[0], 0., -PI / 2.)
        * distal(l1, q[1], 0., -PI / 2.)
        * distal(0., q[2], 0., 0.)
        * c
        * distal(0., q[3], 0., PI / 2.)
        * distal(0., q[4], q[5], 0.)
        * distal(0., -q[4], 0., -PI / 2.)
        * distal(0., -q[3], 0., 0.)
}

/// Keeps a result without copying it back: criterion 0.5's `black_box`, which `iter` applies
/// to the routine's result, reads it with a volatile load per word, which for the hybrid's
/// 16 branches costs more than the solver (as `tests::bench::keep`).
#[inline(always)]
fn keep<T>(result: T) {
    black_box(&result);
}

fn bench(c: &mut Criterion) {
    let q = [0.3, -1.1, 0.7, 2.0, -0.4, 1.3];
    let p = Puma560Params::default();
    c.bench_function("PUMA 560 transform: generated", |b| {
        b.iter(|| keep(Puma560::transform(black_box(&q), black_box(&p))))
    });
    c.bench_function("PUMA 560 transform: nalgebra D-H product", |b| {
        b.iter(|| keep(puma_numeric(black_box(&q), black_box(&p))))
    });
    let ql = [-2.7628, PI / 3., -2.7336, 1.3481, 2.3901, 60.0];
    let pl = ReferenceLimbParams::default();
    c.bench_function("T1 C T2: generated", |b| {
        b.iter(|| keep(ReferenceLimb::transform(black_box(&ql), black_box(&pl))))
    });
    c.bench_function("T1 C T2: nalgebra D-H product", |b| {
        b.iter(|| keep(limb_numeric(black_box(&ql), black_box(pl.L1))))
    });
    c.bench_function("PUMA 560 jacobian: generated", |b| {
        b.iter(|| keep(Puma560::jacobian(black_box(&q), black_box(&p))))
    });
    let hp = generated::hybrid::HybridParams::default();
    let active = article::designs::EQ69_ACTIVE;
    c.bench_function("hybrid forward kinematics: all 16 branches", |b| {
        b.iter(|| {
            keep(generated::hybrid::Hybrid::forward(
                black_box(&active),
                black_box(&hp),
            ))
        })
    });
    c.bench_function(
        "hybrid forward kinematics: 16 branches with their poses, grouped",
        |b| {
            b.iter(|| {
                keep({
                    generated::hybrid::Hybrid::forward_with_poses(
                        black_box(&active),
                        black_box(&hp),
                    )
                })
            })
        },
    );
    // Newton-Raphson from a start 0.05 rad off Table III's 4th solution finds that one only.
    let mut start = [-2.7628, PI / 3., -2.7336, 1.3481, 2.3901, 60.0];
    for k in [0, 2, 3, 4] {
        start[k] += 0.05;
    }
    c.bench_function(
        "hybrid forward kinematics: Newton-Raphson from a nearby start (one solution)",
        |b| {
            b.iter(|| {
                keep({
                    article::analysis::newton_forward(
                        black_box(&active),
                        black_box(&start),
                        &hp,
                        50,
                    )
                })
            })
        },
    );
    // the same start for the generated tracking solver, and one iteration of it (a target
    // whose first step overshoots the tolerance: max_iterations 1)
    c.bench_function(
        "hybrid forward kinematics: forward_near from the same start (one solution)",
        |b| {
            b.iter(|| {
                keep({
                    generated::hybrid::Hybrid::forward_near(
                        black_box(&active),
                        black_box(&start),
                        &hp,
                    )
                })
            })
        },
    );
    let one = dh_runtime::NearOptions {
        max_iterations: 1,
        ..dh_runtime::NearOptions::default()
    };
    c.bench_function(
        "hybrid forward kinematics: forward_near, one iteration",
        |b| {
            b.iter(|| {
                keep({
                    generated::hybrid::Hybrid::forward_near_with(
                        black_box(&active),
                        black_box(&start),
                        &hp,
                        &one,
                    )
                })
            })
        },
    );
    let pose = generated::hybrid::Hybrid::transform(&ql, &hp);
    c.bench_function("hybrid inverse kinematics: all 4 solutions", |b| {
        b.iter(|| {
            keep(generated::hybrid::Hybrid::inverse(
                black_box(&pose),
                black_box(&hp),
            ))
        })
    });
    c.bench_function("hybrid J_p and J_s", |b| {
        b.iter(|| {
            keep({
                let q = black_box(&ql);
                (
                    generated::hybrid::Hybrid::jp(q, &hp),
                    generated::hybrid::Hybrid::jacobian(q, &hp),
                )
            })
        })
    });
    let model = include_str!("../../generated/models/puma560.dh");
    c.bench_function(
        "expand a 6-DOF declaration (transforms, Jacobian, det factors, code)",
        |b| b.iter(|| keep(codegen::expand_declaration(black_box(model)).unwrap())),
    );
}

fn expand_hybrid(c: &mut Criterion) {
    let model = include_str!("../../generated/models/hybrid.dh");
    c.bench_function("derive and emit models/hybrid.dh", |b| {
        b.iter(|| keep(codegen::expand_declaration(black_box(model)).unwrap()))
    });
}

/// The design search's inner loop: `w_m` at many actives (single-branch FK and the factored
/// determinants), in parallel on every core.
fn manipulability_throughput(c: &mut Criterion) {
    use rayon::prelude::*;
    let p = generated::hybrid::HybridParams::default();
    let branch = article::analysis::worked_example_branch();
    let n = 200_000;
    let actives: Vec<[f64; 6]> = (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            [
                1.0 + 0.3 * t,
                50.0 + 6.0 * (7.0 * t).fract(),
                76.0 + 10.0 * (13.0 * t).fract(),
                62.0,
                63.0,
                67.0,
            ]
        })
        .collect();
    let mut g = c.benchmark_group("manipulability");
    g.throughput(criterion::Throughput::Elements(n as u64));
    g.sample_size(20);
    g.bench_function("w_m evaluations, rayon on all cores", |b| {
        b.iter(|| {
            keep({
                actives
                    .par_iter()
                    .map(|a| {
                        article::analysis::manipulability_of_actives(a, &p, branch).unwrap_or(0.0)
                    })
                    .sum::<f64>()
            })
        })
    });
    g.bench_function("w_m evaluations, one thread", |b| {
        b.iter(|| {
            keep({
                actives
                    .iter()
                    .map(|a| {
                        article::analysis::manipulability_of_actives(a, &p, branch).unwrap_or(0.0)
                    })
                    .sum::<f64>()
            })
        })
    });
    g.finish();
}

/// The solvers the lower and upper mechanisms get from their declarations alone.
fn mechanisms(c: &mut Criterion) {
    use generated::lower::{LowerMechanism, LowerMechanismParams};
    use generated::upper::{UpperMechanism, UpperMechanismParams};
    let (pl, pu) = (
        LowerMechanismParams::default(),
        UpperMechanismParams::default(),
    );
    let (ql, qu) = ([-2.7628, PI / 3., -2.7336], [1.3481, 2.3901, 60.0]);
    let (al, au) = (
        LowerMechanism::actives(&ql, &pl),
        UpperMechanism::actives(&qu, &pu),
    );
    let (tl, tu) = (
        LowerMechanism::transform(&ql, &pl),
        UpperMechanism::transform(&qu, &pu),
    );
    c.bench_function("lower mechanism forward kinematics: all 4 branches", |b| {
        b.iter(|| keep(LowerMechanism::forward(black_box(&al), black_box(&pl))))
    });
    c.bench_function("lower mechanism inverse kinematics: all branches", |b| {
        b.iter(|| keep(LowerMechanism::inverse(black_box(&tl), black_box(&pl))))
    });
    c.bench_function("upper mechanism forward kinematics: all 4 branches", |b| {
        b.iter(|| keep(UpperMechanism::forward(black_box(&au), black_box(&pu))))
    });
    c.bench_function("upper mechanism inverse kinematics: all branches", |b| {
        b.iter(|| keep(UpperMechanism::inverse(black_box(&tu), black_box(&pu))))
    });
}

criterion_group!(
    benches,
    bench,
    mechanisms,
    expand_hybrid,
    manipulability_throughput
);
criterion_main!(benches);
