//! Judging a candidate step on the poses the arm reaches: the pose entries are not
//! independent (the rotation is orthogonal, the pose reachable), so whether a determinant or a
//! coefficient vanishes is a question about the poses. Sample poses rank the candidates
//! quickly; the forward kinematics substituted for the pose confirms the chosen one exactly.

use crate::cas::number::to_f64;
use crate::cas::{AtomId, CasError, Matrix, Mono, Poly, Symbol};
use crate::model::decl::ChainDecl;
use rustc_hash::FxHashMap;

/// `p` with the pose symbols replaced by the end transform's entries: its value at every
/// pose the arm reaches, as a polynomial in the joints. The pose symbols are not independent
/// (the rotation is orthogonal, the pose reachable), so whether a determinant or a
/// coefficient vanishes is decided on the poses, not on `p`.
pub(super) struct OnPoses {
    atoms: Vec<(AtomId, Poly)>,
}

impl OnPoses {
    pub(super) fn new(pose: &[Symbol; 12], fk: &Matrix) -> OnPoses {
        OnPoses::substituting(pose, (0..12).map(|k| (k, pose_entry(fk, k).clone())))
    }

    /// The pose symbols `k` replaced by the values given, the others kept.
    pub(super) fn substituting(
        pose: &[Symbol; 12],
        values: impl IntoIterator<Item = (usize, Poly)>,
    ) -> OnPoses {
        let atoms = (values.into_iter())
            .filter_map(|(k, value)| Some((*Poly::sym(&pose[k]).atoms().iter().next()?, value)))
            .collect();
        OnPoses { atoms }
    }

    pub(super) fn apply(&self, p: &Poly) -> Result<Poly, CasError> {
        let mut out = Poly::zero();
        for (mono, q) in p.terms() {
            let mut term = Poly::one();
            // the factors left keep their order, so they stay a sorted monomial
            let mut rest = Mono::one();
            for &(a, e) in mono.factors() {
                match self.atoms.iter().find(|(b, _)| *b == a) {
                    Some((_, value)) => term = term.try_mul(&value.pow(e)?)?,
                    None => rest.0.push((a, e)),
                }
            }
            let rest = Poly::term(rest, q.clone());
            out = out.add(&term.try_mul(&rest)?);
        }
        Ok(out)
    }
}

/// Entry `k` of a transform's first three rows in the order of the pose symbols: the
/// rotation row-major, then the translation.
pub(super) fn pose_entry(m: &Matrix, k: usize) -> &Poly {
    if k < 9 {
        m.get(k / 3, k % 3)
    } else {
        m.get(k - 9, 3)
    }
}

/// `E_0 E_1 ... E_n` from the elements' values at a point, row-major: the product of the
/// elements' values, where the end transform's polynomials are each far longer than an
/// element's entries.
fn end_transform_of(values: &[Vec<f64>]) -> [f64; 16] {
    let mut m = [0.0; 16];
    for k in 0..4 {
        m[5 * k] = 1.0;
    }
    for v in values {
        m = std::array::from_fn(|i| {
            let (r, c) = (i / 4, i % 4);
            (0..4).map(|k| m[4 * r + k] * v[4 * k + c]).sum()
        });
    }
    m
}

/// Sample poses the arm reaches, to rank candidate steps quickly: each a configuration with
/// its pose, and the same with one joint moved at a time (which tells the joints a
/// determinant depends on over the poses). The chosen step is then confirmed exactly.
pub(super) struct Samples {
    /// The symbols' values at each point: point `k * variants + v` is configuration `k`
    /// (`v = 0`) or it with joint `v - 1` moved.
    values: Vec<FxHashMap<String, f64>>,
    /// Each atom met so far at every point.
    atoms: FxHashMap<AtomId, Vec<f64>>,
    /// The configuration and its one-joint moves.
    variants: usize,
}

const SAMPLES: usize = 3;

impl Samples {
    /// `holder[j]`: the elements joint `j` is in.
    pub(super) fn new(
        decl: &ChainDecl,
        joints: &[Symbol],
        holder: &[Vec<usize>],
        pose: &[Symbol; 12],
        elems: &[Matrix],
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
            let mut base = FxHashMap::default();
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
            // the joints the caller gives are parameters of the search: never moved
            for g in &decl.free_joints {
                base.insert(g.value.name().to_string(), 2.0 * next() - 1.0 + 0.3);
            }
            let mut row = vec![base.clone()];
            for j in joints {
                let mut moved = base.clone();
                moved.insert(j.name().to_string(), base[j.name()] + 0.7 + next());
                row.push(moved);
            }
            let mut at_base: Vec<Vec<f64>> = Vec::with_capacity(elems.len());
            for (index, v) in row.iter_mut().enumerate() {
                let lookup = |s: &Symbol| v.get(s.name()).copied();
                // the configuration itself, or it with joint `index - 1` moved: only that
                // joint's elements are evaluated again
                let moved = index.checked_sub(1).and_then(|j| holder.get(j));
                let mut at = Vec::with_capacity(elems.len());
                for (k, e) in elems.iter().enumerate() {
                    match (moved, at_base.get(k)) {
                        (Some(m), Some(kept)) if !m.contains(&k) => at.push(kept.clone()),
                        _ => at.push(e.eval(&lookup)?),
                    }
                }
                let m = end_transform_of(&at);
                if index == 0 {
                    at_base = at;
                }
                for k in 0..12 {
                    let x = if k < 9 {
                        m[4 * (k / 3) + k % 3]
                    } else {
                        m[4 * (k - 9) + 3]
                    };
                    v.insert(pose[k].name().to_string(), x);
                }
            }
            values.extend(row);
        }
        Ok(Samples {
            values,
            atoms: FxHashMap::default(),
            variants: joints.len() + 1,
        })
    }

    /// `a` at every point, evaluated the first time it is met.
    fn atom(&mut self, a: AtomId) -> Result<&[f64], CasError> {
        if !self.atoms.contains_key(&a) {
            let e = a.to_expr();
            let at = self
                .values
                .iter()
                .map(|v| e.eval(&|s: &Symbol| v.get(s.name()).copied()))
                .collect::<Result<Vec<f64>, _>>()?;
            self.atoms.insert(a, at);
        }
        Ok(&self.atoms[&a])
    }

    /// `p` at every point (`k * variants + v`): each term's coefficient once, each factor's
    /// values by one lookup.
    pub(super) fn eval(&mut self, p: &Poly) -> Result<Sampled, CasError> {
        let n = self.values.len();
        let mut sum = vec![0.0; n];
        let mut size = vec![0.0; n];
        let mut term = vec![0.0; n];
        for (mono, q) in p.terms() {
            term.fill(to_f64(q));
            for &(a, e) in mono.factors() {
                let values = self.atom(a)?;
                if e == 1 {
                    for (t, x) in term.iter_mut().zip(values) {
                        *t *= x;
                    }
                } else {
                    for (t, x) in term.iter_mut().zip(values) {
                        *t *= x.powi(e as i32);
                    }
                }
            }
            for ((s, z), t) in sum.iter_mut().zip(size.iter_mut()).zip(&term) {
                *s += t;
                *z += t.abs();
            }
        }
        Ok(Sampled {
            values: sum,
            size,
            variants: self.variants,
        })
    }
}

/// A quantity at every sample point: `values[k * variants + v]` at configuration `k`
/// (`v = 0`) or it with joint `v - 1` moved.
#[derive(Clone)]
pub(super) struct Sampled {
    pub(super) values: Vec<f64>,
    /// The sum of the sizes of its terms at each point: its rounding is relative to these,
    /// since cancellation leaves round-off of their size, not of the value's.
    pub(super) size: Vec<f64>,
    pub(super) variants: usize,
}

/// How a sampled quantity behaves over the poses.
pub(super) struct Behaviour {
    pub(super) zero: bool,
    pub(super) constant: bool,
    /// The number of joints it depends on.
    pub(super) depends: usize,
}

/// The tolerance a value made of terms of size `scale` is judged to: relative to its terms,
/// since cancellation leaves round-off of their size, not of the value's; and nothing
/// absolute, so that an arm judged at lengths in metres is judged the same in nanometres or
/// light years.
pub(super) fn tolerance(scale: f64) -> f64 {
    1e-9 * scale
}

/// `values` with `scale` the size of the terms it was made of, at the same points; `most` as
/// in [`depends`].
pub(super) fn behaviour(
    values: &Sampled,
    scale: &[f64],
    most: impl Fn(bool) -> usize,
) -> Behaviour {
    let x = &values.values[..];
    let tol: Vec<f64> = scale[..x.len()].iter().map(|&s| tolerance(s)).collect();
    let first = x[0];
    let (mut zero, mut constant) = (true, true);
    for (v, t) in x.iter().zip(&tol) {
        zero &= v.abs() <= *t;
        constant &= (v - first).abs() <= *t;
    }
    Behaviour {
        zero,
        constant,
        depends: depends(x, &tol, values.variants, most(constant)),
    }
}

/// The number of joints whose move changes `x` past the tolerances `tol` at some
/// configuration, counting no further than `most + 1`: the search asks this of every pair of
/// equations, and past `most` the candidate cannot rank better.
fn depends(x: &[f64], tol: &[f64], variants: usize, most: usize) -> usize {
    let mut depends = 0;
    for j in 1..variants {
        if depends > most {
            break;
        }
        let moves = x
            .chunks_exact(variants)
            .zip(tol.chunks_exact(variants))
            .any(|(xs, ts)| (xs[j] - xs[0]).abs() > ts[j].max(ts[0]));
        depends += usize::from(moves);
    }
    depends
}

/// [`behaviour`] of the determinant `a_1 b_2 - a_2 b_1` of two forms' `[a, b]` at the
/// samples, its tolerance from the sizes of its two products. The search asks this of every
/// pair of equations, so the determinant, its tolerances and whether it is zero or constant
/// are one pass, written into the buffers `det` and `tol` (as long as the samples).
pub(super) fn pair_behaviour(
    [a1, b1]: &[Sampled; 2],
    [a2, b2]: &[Sampled; 2],
    det: &mut Sampled,
    tol: &mut [f64],
    most: impl Fn(bool) -> usize,
) -> Behaviour {
    let n = det.values.len();
    let sizes = (&a1.size[..n], &b1.size[..n], &a2.size[..n], &b2.size[..n]);
    let (a1, b1, a2, b2) = (
        &a1.values[..n],
        &b1.values[..n],
        &a2.values[..n],
        &b2.values[..n],
    );
    let (d, t) = (&mut det.values[..n], &mut tol[..n]);
    // the values and tolerances first, in a loop without branches (it vectorizes), then the
    // tests, which mostly fail within a few points
    let (sa1, sb1, sa2, sb2) = sizes;
    for k in 0..n {
        d[k] = a1[k] * b2[k] - a2[k] * b1[k];
        // each product's rounding: its factors' sizes, not their values
        t[k] = tolerance(sa1[k] * sb2[k] + sa2[k] * sb1[k]);
    }
    let first = d.first().copied().unwrap_or(0.0);
    let zero = d.iter().zip(t.iter()).all(|(v, tk)| v.abs() <= *tk);
    let constant = d
        .iter()
        .zip(t.iter())
        .all(|(v, tk)| (v - first).abs() <= *tk);
    Behaviour {
        zero,
        constant,
        depends: depends(d, t, det.variants, most(constant)),
    }
}
