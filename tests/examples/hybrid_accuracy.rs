//! Unfiltered FK and IK accuracy of the article's manipulator: `hybrid_accuracy N` draws N
//! designs within ±40% of Eq. 68 and configurations over the full joint ranges, and reports
//! the misses (start not among the solutions to 1e-9 rad) with the smallest singularity
//! factor and the worst step conditioning at each.

use generated::hybrid::{Hybrid, HybridParams};
use std::f64::consts::PI;
use tests::angle_diff;
use tests::round_trip::Rng;

fn main() {
    if std::env::args().nth(1).as_deref() == Some("coeffs") {
        return coefficients(std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(70.0));
    }
    if std::env::args().nth(1).as_deref() == Some("s4") {
        return at_s4_zero();
    }
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let mut rng = Rng(0xACC0_2026);
    let d = HybridParams::default();
    let (mut fk_miss, mut ik_miss, mut worst_fk, mut worst_ik) = (0, 0, 0.0f64, 0.0f64);
    for s in 0..n {
        let mut f = || rng.range(0.6, 1.4);
        let p = HybridParams { L1: d.L1 * f(), b2: d.b2 * f(), b3x: d.b3x * f(), b3z: d.b3z * f(), h1: d.h1 * f(), h2: d.h2 * f() };
        let q = [rng.range(-PI, PI), rng.range(-PI, PI), rng.range(-PI, PI), rng.range(-PI, PI), rng.range(-PI / 2.0, PI / 2.0), rng.range(20.0, 120.0)];
        let active = Hybrid::actives(&q, &p);
        let err = |a: &[f64; 6]| (0..6).map(|k| if Hybrid::REVOLUTE[k] { angle_diff(a[k], q[k]) } else { (a[k] - q[k]).abs() / (1.0 + q[k].abs()) }).fold(0.0f64, f64::max);
        let fk = Hybrid::forward(&active, &p);
        let best = fk.solutions().map(|(_, s)| err(s)).fold(f64::INFINITY, f64::min);
        let nearest = fk.solutions().min_by(|a, b| err(a.1).total_cmp(&err(b.1))).map(|(_, s)| *s);
        let backward = nearest.map(|s| { let b = Hybrid::actives(&s, &p); (0..6).map(|k| (b[k] - active[k]).abs() / (1.0 + active[k].abs())).fold(0.0f64, f64::max) }).unwrap_or(f64::NAN);
        // the forward error rounding alone allows: |dq/da| times the actives' rounding
        let h = 1e-6;
        let jac = nalgebra::Matrix6::from_fn(|r, c| { let (mut a, mut b) = (q, q); a[c] += h; b[c] -= h; (Hybrid::actives(&a, &p)[r] - Hybrid::actives(&b, &p)[r]) / (2.0 * h) });
        let predicted = jac.try_inverse().map(|m| (0..6).map(|r| (0..6).map(|c| m[(r, c)].abs() * (1.0 + active[c].abs())).sum::<f64>()).fold(0.0f64, f64::max) * f64::EPSILON).unwrap_or(f64::INFINITY);
        let factors = Hybrid::singularity_factors(&q, &p);
        let small = factors.iter().map(|x| x.abs()).fold(f64::INFINITY, f64::min);
        let mut known = [0.0; 10];
        known[..6].copy_from_slice(&q);
        for (i, a) in Hybrid::ACTIVE_INDEX.iter().zip(&active) { known[*i] = *a; }
        let cond = Hybrid::FORWARD_STEPS.iter().map(|st| { let [a, b, c] = st(&known, &p); let r2 = a * a + b * b; (r2 - c * c) / r2 }).fold(f64::INFINITY, f64::min);
        if !(best <= 1e-9) {
            fk_miss += 1;
            worst_fk = worst_fk.max(best);
            println!("FK miss {s}: err {best:.2e}, backward {backward:.1e}, predicted {predicted:.1e}, min |factor| {small:.2e} ({:?}), min (r2-c2)/r2 {cond:.2e}, q {q:?}", factors.map(|x| format!("{x:.1e}")));
        }
        let t = Hybrid::transform(&q, &p);
        let ik = Hybrid::inverse(&t, &p);
        let best = ik.solutions().map(|s| err(&s.joints)).fold(f64::INFINITY, f64::min);
        if !(best <= 1e-9) {
            ik_miss += 1;
            worst_ik = worst_ik.max(best);
            println!("IK miss {s}: err {best:.2e}, min |factor| {small:.2e}, q {q:?}");
        }
    }
    println!("{n} samples: FK {fk_miss} misses (worst {worst_fk:.2e}), IK {ik_miss} misses (worst {worst_ik:.2e})");
}

/// `hybrid_accuracy s4`: configurations with theta4 = 0 exactly.
pub fn at_s4_zero() {
    let mut rng = Rng(7);
    let d = HybridParams::default();
    let mut all_fail = 0;
    let mut miss = 0;
    for s in 0..20000 {
        let mut f = || rng.range(0.6, 1.4);
        let p = HybridParams { L1: d.L1 * f(), b2: d.b2 * f(), b3x: d.b3x * f(), b3z: d.b3z * f(), h1: d.h1 * f(), h2: d.h2 * f() };
        let q = [rng.range(-PI, PI), rng.range(-PI, PI), rng.range(-PI, PI), 0.0, rng.range(-1.4, 1.4), rng.range(20.0, 120.0)];
        let active = Hybrid::actives(&q, &p);
        let fk = Hybrid::forward(&active, &p);
        if fk.solutions().count() == 0 {
            all_fail += 1;
            if all_fail < 4 {
                let mut known = [0.0; 10];
                known[..6].copy_from_slice(&q);
                for (i, a) in Hybrid::ACTIVE_INDEX.iter().zip(&active) { known[*i] = *a; }
                let c: Vec<String> = Hybrid::FORWARD_STEPS.iter().map(|st| { let [a, b, c] = st(&known, &p); format!("a {a:.3e} b {b:.3e} c {c:.3e} (c2-r2)/r2 {:.2e}", (c * c - a * a - b * b) / (a * a + b * b)) }).collect();
                println!("{s}: {:?} {c:?}", fk.branches().map(|b| b.unknown()));
            }
        }
        if !fk.solutions().any(|(_, x)| (0..6).all(|k| angle_diff(x[k], q[k]) <= 1e-9 || (!Hybrid::REVOLUTE[k] && (x[k] - q[k]).abs() < 1e-9 * (1.0 + q[k].abs())))) { miss += 1; }
    }
    println!("theta4 = 0: 20000 samples, {all_fail} with no solution, {miss} misses");
}

/// `hybrid_accuracy coeffs L6`: the forward steps' coefficients at Eq. 69 with that L6.
pub fn coefficients(l6: f64) {
    let p = HybridParams::default();
    let active = [std::f64::consts::FRAC_PI_3, 49.0, 81.0, 60.0, 59.0, l6];
    for k in 0..16 {
        let (mut known, mut sc) = Hybrid::forward_start(&active);
        for (s, step) in Hybrid::FORWARD_PLAN.steps.iter().enumerate() {
            let [a, b, c] = step(&known, &sc, &p);
            println!("branch {k} step {s}: a {a:e} b {b:e} c {c:e}");
            let r = dh_runtime::roots_sin_cos(a, b, c, 1e-12);
            let Ok(r) = r else { break };
            let r = r[(k >> s) & 1];
            let u = Hybrid::FORWARD_PLAN.unknowns[s];
            known[u] = r[0];
            sc[u] = [r[1], r[2]];
        }
    }
}
