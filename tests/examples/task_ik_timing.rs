//! The SCARA's inverse (`generated/models/scara.dh`) on configurations read from standard
//! input, one `q1 q2 d3 q4` a line, for the side-by-side run of `scripts/task_ik_peers.py`:
//! prints each pose (16 numbers, row-major) and the number of solutions, then the time per
//! pose of all branches, solved `ROUNDS` times over (the first argument, 2,000 by default).

use dh_runtime::nalgebra::Matrix4;
use generated::scara::{Scara, ScaraParams};
use std::hint::black_box;
use std::io::{BufRead, Write};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let p = ScaraParams::default();
    let mut poses: Vec<Matrix4<f64>> = Vec::new();
    for line in std::io::stdin().lock().lines() {
        let numbers: Vec<f64> = line?
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()?;
        let q: [f64; 4] = numbers
            .try_into()
            .map_err(|v: Vec<f64>| format!("expected 4 joints a line, got {}", v.len()))?;
        poses.push(Scara::transform(&q, &p));
    }
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for t in &poses {
        let entries: Vec<String> = (0..16)
            .map(|k| format!("{:e}", t[(k / 4, k % 4)]))
            .collect();
        let found = Scara::inverse(t, &p).solutions().count();
        writeln!(out, "pose {} solutions {found}", entries.join(" "))?;
    }
    let start = std::time::Instant::now();
    let mut found = 0usize;
    for _ in 0..rounds {
        for t in &poses {
            found += black_box(Scara::inverse(black_box(t), &p))
                .solutions()
                .count();
        }
    }
    let per_pose = start.elapsed().as_secs_f64() / (rounds * poses.len().max(1)) as f64;
    writeln!(out, "time {per_pose:e} s per pose, {found} solutions")?;
    Ok(())
}
