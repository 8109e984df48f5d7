//! The general six-revolute arm's inverse (`generated/models/general_6r.dh`) on poses read
//! from standard input, for `scripts/general_6r_peers.py`: each line holds a configuration's
//! six joints; the pose is this crate's forward kinematics of it. Prints the time per pose of
//! all solutions (the mean over `REPEATS` passes), the solutions per pose, how many starts
//! were found to 1e-8 and the largest pose error of any solution.

use dh_runtime::nalgebra::Matrix4;
use generated::general_6r::{General6r, General6rParams};
use std::io::BufRead;
use std::time::Instant;

const REPEATS: usize = 20;

fn main() {
    let p = General6rParams::default();
    let qs: Vec<[f64; 6]> = (std::io::stdin().lock().lines())
        .map_while(Result::ok)
        .filter_map(|line| {
            let v: Vec<f64> = line
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            (v.len() == 6).then(|| std::array::from_fn(|k| v[k]))
        })
        .collect();
    let poses: Vec<Matrix4<f64>> = qs.iter().map(|q| General6r::transform(q, &p)).collect();
    let started = Instant::now();
    let mut count = 0usize;
    for _ in 0..REPEATS {
        for t in &poses {
            count += std::hint::black_box(General6r::inverse(t, &p))
                .solutions()
                .count();
        }
    }
    let per_pose = started.elapsed().as_secs_f64() / (REPEATS * poses.len().max(1)) as f64;
    let (mut found, mut worst) = (0usize, 0.0f64);
    for (q, t) in qs.iter().zip(&poses) {
        let ik = General6r::inverse(t, &p);
        let mut nearest = f64::INFINITY;
        for s in ik.solutions() {
            worst = worst.max((General6r::transform(&s.joints, &p) - t).abs().max());
            nearest = nearest.min(tests::arm_round_trip::distance(
                &General6r::REVOLUTE,
                &s.joints,
                q,
            ));
        }
        found += usize::from(nearest < 1e-8);
    }
    println!(
        "{{\"seconds_per_pose\": {per_pose:e}, \"solutions_per_pose\": {}, \"starts_found\": {found}, \"poses\": {}, \"largest_pose_error\": {worst:e}}}",
        count as f64 / (REPEATS * poses.len().max(1)) as f64,
        poses.len()
    );
}
