//! The PUMA 560's end transform and Jacobian as the build step compiled them, over a batch of
//! configurations read from standard input (one `q1 .. q6` a line), for the side-by-side run
//! of `scripts/python_batch_peers.py`: prints the time per pose of each, the batch evaluated
//! `ROUNDS` times over (the first argument, 20 by default), and a checksum of the results.

use generated::puma560::{Puma560, Puma560Params};
use std::hint::black_box;
use std::io::BufRead;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let p = Puma560Params::default();
    let mut qs: Vec<[f64; 6]> = Vec::new();
    for line in std::io::stdin().lock().lines() {
        let numbers: Vec<f64> = line?
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()?;
        qs.push(
            numbers
                .try_into()
                .map_err(|v: Vec<f64>| format!("expected 6 joints a line, got {}", v.len()))?,
        );
    }
    let n = (rounds * qs.len()).max(1) as f64;
    // into a batch of results, as the Python call returns one
    let mut transforms = vec![[0.0; 16]; qs.len()];
    let start = std::time::Instant::now();
    for _ in 0..rounds {
        for (q, out) in qs.iter().zip(transforms.iter_mut()) {
            let t = Puma560::transform(black_box(q), &p);
            out.copy_from_slice(t.transpose().as_slice());
        }
        black_box(&transforms);
    }
    println!(
        "transform {:.2} ns",
        start.elapsed().as_secs_f64() * 1e9 / n
    );
    let mut jacobians = vec![[0.0; 36]; qs.len()];
    let start = std::time::Instant::now();
    for _ in 0..rounds {
        for (q, out) in qs.iter().zip(jacobians.iter_mut()) {
            let j = Puma560::jacobian(black_box(q), &p);
            out.copy_from_slice(j.transpose().as_slice());
        }
        black_box(&jacobians);
    }
    println!("jacobian {:.2} ns", start.elapsed().as_secs_f64() * 1e9 / n);
    let sum: f64 = transforms
        .iter()
        .flatten()
        .chain(jacobians.iter().flatten())
        .sum();
    println!("checksum {sum:e}");
    Ok(())
}
