//! Judging a candidate step on the poses the arm reaches: the pose entries are not
//! independent (the rotation is orthogonal, the pose reachable), so whether a determinant or a
//! coefficient vanishes is a question about the poses. Sample poses rank the candidates
//! quickly; the forward kinematics substituted for the pose confirms the chosen one exactly.

use crate::cas::number::to_f64;
use crate::cas::{AtomId, CasError, Matrix, Mono, Poly, Symbol};
use crate::model::decl::ChainDecl;
use std::collections::HashMap;

/// `p` with the pose symbols replaced by the end transform's entries: its value at every
/// pose the arm reaches, as a polynomial in the joints. The pose symbols are not independent
/// (the rotation is orthogonal, the pose reachable), so whether a determinant or a
/// coefficient vanishes is decided on the poses, not on `p`.
pub(super) struct OnPoses {
    atoms: Vec<(AtomId, Poly)>,
}

impl OnPoses {
    pub(super) fn new(pose: &[Symbol; 12], fk: &Matrix) -> OnPoses {
        let atoms = (0..12)
            .filter_map(|k| {
                let atom = *Poly::sym(&pose[k]).atoms().iter().next()?;
                let entry = if k < 9 {
                    fk.get(k / 3, k % 3).clone()
                } else {
                    fk.get(k - 9, 3).clone()
                };
                Some((atom, entry))
            })
            .collect();
        OnPoses { atoms }
    }

    pub(super) fn apply(&self, p: &Poly) -> Result<Poly, CasError> {
        let mut out = Poly::zero();
        for (mono, q) in p.terms() {
            let mut term = Poly::one();
            let mut rest = Vec::new();
            for &(a, e) in mono.factors() {
                match self.atoms.iter().find(|(b, _)| *b == a) {
                    Some((_, value)) => term = term.try_mul(&value.pow(e)?)?,
                    None => rest.push((a, e)),
                }
            }
            let rest = Poly::term(Mono(rest), q.clone());
            out = out.add(&term.try_mul(&rest)?);
        }
        Ok(out)
    }
}

/// Sample poses the arm reaches, to rank candidate steps quickly: each a configuration with
/// its pose, and the same with one joint moved at a time (which tells the joints a
/// determinant depends on over the poses). The chosen step is then confirmed exactly.
pub(super) struct Samples {
    /// `points[k][0]` is configuration `k`; `points[k][1 + j]` has joint `j` moved.
    points: Vec<Vec<HashMap<AtomId, f64>>>,
    values: Vec<Vec<HashMap<String, f64>>>,
}

const SAMPLES: usize = 3;

impl Samples {
    pub(super) fn new(
        decl: &ChainDecl,
        joints: &[Symbol],
        pose: &[Symbol; 12],
        fk: &Matrix,
    ) -> Result<Samples, CasError> {
        // a fixed sequence: the ranking, hence the emitted code, is deterministic
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut values = Vec::new();
        for _ in 0..SAMPLES {
            let mut base = HashMap::new();
            for p in &decl.parameters {
                let d = p.default.unwrap_or(1.0);
                base.insert(
                    p.symbol.name().to_string(),
                    d * (0.8 + 0.4 * next()) + 0.01 * next(),
                );
            }
            for j in joints {
                base.insert(j.name().to_string(), 2.0 * next() - 1.0 + 0.3);
            }
            let mut row = vec![base.clone()];
            for j in joints {
                let mut moved = base.clone();
                moved.insert(j.name().to_string(), base[j.name()] + 0.7 + next());
                row.push(moved);
            }
            for v in &mut row {
                let lookup = |s: &Symbol| v.get(s.name()).copied();
                let m = fk.eval(&lookup)?;
                for k in 0..12 {
                    let x = if k < 9 {
                        m[4 * (k / 3) + k % 3]
                    } else {
                        m[4 * (k - 9) + 3]
                    };
                    v.insert(pose[k].name().to_string(), x);
                }
            }
            values.push(row);
        }
        let points = values
            .iter()
            .map(|r| r.iter().map(|_| HashMap::new()).collect())
            .collect();
        Ok(Samples { points, values })
    }

    /// `p` at every sample: `[k][variant]`.
    pub(super) fn eval(&mut self, p: &Poly) -> Result<Vec<Vec<f64>>, CasError> {
        let mut out = Vec::with_capacity(self.values.len());
        for (row, cache_row) in self.values.iter().zip(&mut self.points) {
            let mut r = Vec::with_capacity(row.len());
            for (v, cache) in row.iter().zip(cache_row.iter_mut()) {
                let mut acc = 0.0;
                for (mono, q) in p.terms() {
                    let mut t = to_f64(q);
                    for &(a, e) in mono.factors() {
                        let x = match cache.get(&a) {
                            Some(x) => *x,
                            None => {
                                let lookup = |s: &Symbol| v.get(s.name()).copied();
                                let x = a.to_expr().eval(&lookup)?;
                                cache.insert(a, x);
                                x
                            }
                        };
                        t *= x.powi(e as i32);
                    }
                    acc += t;
                }
                r.push(acc);
            }
            out.push(r);
        }
        Ok(out)
    }
}

/// How a sampled quantity behaves over the poses.
pub(super) struct Behaviour {
    pub(super) zero: bool,
    pub(super) constant: bool,
    /// The number of joints it depends on.
    pub(super) depends: usize,
}

/// `values[k][variant]` with `scale[k][variant]` the size of the terms it was made of.
pub(super) fn behaviour(values: &[Vec<f64>], scale: &[Vec<f64>]) -> Behaviour {
    let tol = |k: usize, v: usize| 1e-9 * (1.0 + scale[k][v]);
    let zero = values
        .iter()
        .enumerate()
        .all(|(k, r)| r.iter().enumerate().all(|(v, x)| x.abs() <= tol(k, v)));
    let first = values[0][0];
    let constant = values.iter().enumerate().all(|(k, r)| {
        r.iter()
            .enumerate()
            .all(|(v, x)| (x - first).abs() <= tol(k, v))
    });
    let variants = values[0].len();
    let depends = (1..variants)
        .filter(|&j| {
            values
                .iter()
                .enumerate()
                .any(|(k, r)| (r[j] - r[0]).abs() > tol(k, j).max(tol(k, 0)))
        })
        .count();
    Behaviour {
        zero,
        constant,
        depends,
    }
}
