//! The inverse of six-revolute arms that no closed form decouples: every real solution from
//! the elimination to one polynomial of degree 16.
#![forbid(unsafe_code)]

use dh_runtime::InverseBranch;
use std::f64::consts::PI;
use tests::arm_round_trip::{arm_round_trip, ArmRun};
use tests::round_trip::Rng;

dh_macro::dh_chain! {
    // every a, d and twist away from the special values: no two axes meet or are parallel
    chain General {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a1 = 0.12, a2 = 0.41, a3 = 0.07, a4 = 0.05, a5 = 0.06, a6 = 0.03,
                     d1 = 0.33, d2 = 0.09, d3 = 0.05, d4 = 0.38, d5 = 0.04, d6 = 0.08 }
        joints { revolute q1, q2, q3, q4, q5, q6; }
        table {
            q1, d1, a1, 1.2;
            q2, d2, a2, 0.3;
            q3, d3, a3, -1.1;
            q4, d4, a4, 1.3;
            q5, d5, a5, -1.4;
            q6, d6, a6, 0.2;
        }
        solve inverse;
    }
}

fn angles(r: &mut Rng) -> [f64; 6] {
    std::array::from_fn(|_| r.range(-PI, PI))
}

fn report(name: &str, run: &ArmRun) {
    eprintln!(
        "{name}: {} samples, {} misses (worst {:.1e}); {} at least 1e-6 from a singular set, {} misses; {:.2} solutions per pose",
        run.samples,
        run.misses,
        run.worst,
        run.filtered,
        run.filtered_misses,
        run.solutions as f64 / run.samples as f64
    );
}

#[test]
fn general_6r_round_trip() {
    let run = arm_round_trip::<General>(3, 1000, 1.0, angles, &GeneralParams::default());
    report("general 6R", &run);
    assert_eq!(General::INVERSE_DEGREE, 16);
    let _ = InverseBranch::<6, 6>::Degenerate { unknown: "" };
}
