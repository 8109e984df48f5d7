//! The closed-form inverse of five industrial arms, derived from their tables alone.
#![forbid(unsafe_code)]

use generated::irb140::{Irb140, Irb140Params};
use generated::kr5::{Kr5, Kr5Params};
use generated::puma560::{Puma560, Puma560Params};
use generated::stanford::{Stanford, StanfordParams};
use generated::ur5::{Ur5, Ur5Params};
use std::f64::consts::PI;
use tests::arm_round_trip::{arm_round_trip, ArmRun};
use tests::round_trip::Rng;

const SAMPLES: usize = 100_000;

fn angles(r: &mut Rng) -> [f64; 6] {
    std::array::from_fn(|_| r.range(-PI, PI))
}

fn report(name: &str, run: &ArmRun) {
    eprintln!(
        "{name}: {} samples, {} misses (worst {:.1e}); {} at least 1e-6 from a singular set, {} misses (worst {:.1e}); {:.2} solutions per pose",
        run.samples,
        run.misses,
        run.worst,
        run.filtered,
        run.filtered_misses,
        run.filtered_worst,
        run.solutions as f64 / run.samples as f64
    );
}

#[test]
fn puma560_round_trip() {
    let run = arm_round_trip::<Puma560>(1, SAMPLES, 1.0, angles, &Puma560Params::default());
    report("PUMA 560", &run);
}

#[test]
fn irb140_round_trip() {
    let run = arm_round_trip::<Irb140>(2, SAMPLES, 1.0, angles, &Irb140Params::default());
    report("IRB 140", &run);
}

#[test]
fn kr5_round_trip() {
    let run = arm_round_trip::<Kr5>(3, SAMPLES, 1.5, angles, &Kr5Params::default());
    report("KR5", &run);
}

#[test]
fn stanford_round_trip() {
    let sample = |r: &mut Rng| {
        let mut q = angles(r);
        q[2] = r.range(0.3048, 1.27);
        q
    };
    let run = arm_round_trip::<Stanford>(4, SAMPLES, 1.5, sample, &StanfordParams::default());
    report("Stanford", &run);
}

#[test]
fn ur5_round_trip() {
    let run = arm_round_trip::<Ur5>(5, SAMPLES, 1.0, angles, &Ur5Params::default());
    report("UR5", &run);
}
