//! A hand-written Delta robot solver of the kind machine controllers use (three-sphere
//! trilateration forward, one `a cos + b sin + c` per arm inverse), independent of the
//! generated code: the reference the tests and benchmarks compare `generated::delta` with.
//! Geometry as in `generated/models/delta.dh`: shoulders at radius `rb` and angles 0,
//! `2 pi / 3`, `-2 pi / 3` about z, upper arms `la` going down for positive angles, forearms
//! `lb`, platform anchors at radius `re` at the same angles.

/// The Delta's dimensions.
#[derive(Clone, Copy, Debug)]
pub struct Dims {
    /// Base radius.
    pub rb: f64,
    /// Platform radius.
    pub re: f64,
    /// Upper arm length.
    pub la: f64,
    /// Forearm length.
    pub lb: f64,
}

const ANGLES: [f64; 3] = [
    0.0,
    2.0 * std::f64::consts::FRAC_PI_3,
    -2.0 * std::f64::consts::FRAC_PI_3,
];

/// The centre of arm `i`'s sphere for its shoulder angle: the elbow less the platform anchor's
/// offset, so that the platform's position is on every sphere.
fn centre(d: &Dims, i: usize, t: f64) -> [f64; 3] {
    let (s, c) = ANGLES[i].sin_cos();
    let r = d.rb + d.la * t.cos() - d.re;
    [c * r, s * r, -d.la * t.sin()]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Both platform positions for the shoulder angles (trilateration), `None` where the spheres
/// do not meet.
pub fn forward(d: &Dims, t: &[f64; 3]) -> Option<[[f64; 3]; 2]> {
    let [c1, c2, c3] = [0, 1, 2].map(|i| centre(d, i, t[i]));
    let u = sub(c2, c1);
    let dist = dot(u, u).sqrt();
    let ex = scale(u, 1.0 / dist);
    let w = sub(c3, c1);
    let i = dot(ex, w);
    let v = sub(w, scale(ex, i));
    let j = dot(v, v).sqrt();
    let ey = scale(v, 1.0 / j);
    let ez = cross(ex, ey);
    let x = dist / 2.0;
    let y = (i * i + j * j) / (2.0 * j) - i * x / j;
    let z2 = d.lb * d.lb - x * x - y * y;
    if z2 < 0.0 {
        return None;
    }
    let z = z2.sqrt();
    let base = [0, 1, 2].map(|k| c1[k] + x * ex[k] + y * ey[k]);
    Some([1.0, -1.0].map(|s| [0, 1, 2].map(|k| base[k] + s * z * ez[k])))
}

/// Both shoulder angles of every arm for the platform position (`None` for an arm that cannot
/// reach it).
pub fn inverse(d: &Dims, p: &[f64; 3]) -> [Option<[f64; 2]>; 3] {
    [0, 1, 2].map(|i| {
        let (s, c) = ANGLES[i].sin_cos();
        // the platform anchor in the arm's plane
        let ax = c * p[0] + s * p[1] + d.re - d.rb;
        let ay = -s * p[0] + c * p[1];
        let az = p[2];
        let a = -2.0 * d.la * ax;
        let b = 2.0 * d.la * az;
        let cc = ax * ax + ay * ay + az * az + d.la * d.la - d.lb * d.lb;
        let r = (a * a + b * b).sqrt();
        if cc.abs() > r {
            return None;
        }
        let (phase, spread) = (b.atan2(a), (-cc / r).acos());
        Some([phase + spread, phase - spread])
    })
}

/// Two Delta solvers' forward modes on 1,000 random actuations (seeded): the same number at
/// each, every mode of `a` among `b`'s within `tol`; the number of modes found.
pub fn same_modes(
    a: impl Fn(&[f64; 3]) -> Vec<[f64; 3]>,
    b: impl Fn(&[f64; 3]) -> Vec<[f64; 3]>,
    tol: f64,
    seed: u64,
) -> usize {
    let mut rng = crate::round_trip::Rng(seed);
    let mut modes = 0;
    for k in 0..1_000 {
        let t = [0; 3].map(|_| rng.range(-0.6, 1.3));
        let (ma, mb) = (a(&t), b(&t));
        assert_eq!(ma.len(), mb.len(), "sample {k}");
        for s in &ma {
            let near = |r: &[f64; 3]| (0..3).all(|i| (r[i] - s[i]).abs() <= tol);
            assert!(mb.iter().any(near), "sample {k}: {s:?} not among {mb:?}");
        }
        modes += ma.len();
    }
    modes
}
