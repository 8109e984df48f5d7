//! Factoring of a polynomial in two variables over the rationals by Hensel lifting: at a point
//! `y = a` where the leading coefficient in `x` survives and the image stays square-free, the
//! image's factors over the integers (see [`crate::cas::factoring::kronecker`]) are made monic and lifted,
//! exactly in rational arithmetic, to factors of the monic form `H / lc_x(H)` modulo
//! `(y - a)^D`, where `D` exceeds the `y`-degree of every `lc_x(H) * factor / lc_x(factor)`.
//! Each true factor is then `lc_x(H)` times the product of some of the lifted ones, truncated;
//! subsets are tried, fewest first, as exact divisors. Every factor is found, so what is left
//! at the end is irreducible.

use crate::cas::core::number::Q;
use num_traits::{One, Zero};

/// A polynomial in one variable, coefficients from degree 0 up, no trailing zero.
pub(in crate::cas) type Uni = Vec<Q>;

/// A polynomial in `x` and `y`: entry `j` is the coefficient of `y^j`, a polynomial in `x`.
pub(in crate::cas) type Bi = Vec<Uni>;

fn trim(a: &mut Uni) {
    while a.last().is_some_and(Zero::is_zero) {
        a.pop();
    }
}

fn trim_bi(a: &mut Bi) {
    for row in a.iter_mut() {
        trim(row);
    }
    while a.last().is_some_and(Vec::is_empty) {
        a.pop();
    }
}

fn add(a: &Uni, b: &Uni) -> Uni {
    let mut out: Uni = (0..a.len().max(b.len()))
        .map(|k| {
            let x = a.get(k).cloned().unwrap_or_else(Q::zero);
            x + b.get(k).cloned().unwrap_or_else(Q::zero)
        })
        .collect();
    trim(&mut out);
    out
}

fn scale(a: &Uni, q: &Q) -> Uni {
    let mut out: Uni = a.iter().map(|c| c * q).collect();
    trim(&mut out);
    out
}

fn mul(a: &Uni, b: &Uni) -> Uni {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut out = vec![Q::zero(); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        if x.is_zero() {
            continue;
        }
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    trim(&mut out);
    out
}

/// `(a / b, a mod b)` for `b` not zero.
fn div_rem(a: &Uni, b: &Uni) -> (Uni, Uni) {
    let mut r = a.clone();
    trim(&mut r);
    if r.len() < b.len() {
        return (Vec::new(), r);
    }
    let lead = b[b.len() - 1].clone();
    let mut q = vec![Q::zero(); r.len() - b.len() + 1];
    while r.len() >= b.len() {
        let shift = r.len() - b.len();
        let f = &r[r.len() - 1] / &lead;
        for (k, bk) in b.iter().enumerate() {
            r[k + shift] -= &f * bk;
        }
        q[shift] = f;
        r.pop();
        trim(&mut r);
    }
    trim(&mut q);
    (q, r)
}

/// The inverse of `a` modulo `m` (`a` and `m` coprime), by the extended Euclidean algorithm.
fn inverse_mod(a: &Uni, m: &Uni) -> Option<Uni> {
    let (mut r0, mut r1) = (m.clone(), div_rem(a, m).1);
    let (mut t0, mut t1): (Uni, Uni) = (Vec::new(), vec![Q::one()]);
    while !r1.is_empty() {
        let (q, r) = div_rem(&r0, &r1);
        let t = add(&t0, &scale(&mul(&q, &t1), &-Q::one()));
        (r0, r1) = (r1, r);
        (t0, t1) = (t1, t);
    }
    // r0 is the gcd: a nonzero constant when coprime
    if r0.len() != 1 {
        return None;
    }
    let inv = Q::one() / &r0[0];
    Some(div_rem(&scale(&t0, &inv), m).1)
}

/// `p(x, y + a)` (with `-a`, the inverse shift).
pub(in crate::cas) fn shift(p: &Bi, a: &Q) -> Bi {
    let n = p.len();
    let mut out: Bi = vec![Vec::new(); n];
    // (y + a)^j = sum_k C(j, k) a^(j - k) y^k
    for (j, row) in p.iter().enumerate() {
        let mut binomial = Q::one();
        let powers: Vec<Q> = (0..=j)
            .scan(Q::one(), |acc, _| {
                let v = acc.clone();
                *acc *= a;
                Some(v)
            })
            .collect();
        for k in 0..=j {
            let c = &binomial * &powers[j - k];
            out[k] = add(&out[k], &scale(row, &c));
            binomial = binomial * Q::from_integer((j - k).into()) / Q::from_integer((k + 1).into());
        }
    }
    trim_bi(&mut out);
    out
}

/// `a * b` modulo `y^d`.
fn mul_bi(a: &Bi, b: &Bi, d: usize) -> Bi {
    let mut out: Bi = vec![Vec::new(); (a.len() + b.len()).saturating_sub(1).min(d)];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            if i + j < d && !x.is_empty() && !y.is_empty() {
                out[i + j] = add(&out[i + j], &mul(x, y));
            }
        }
    }
    trim_bi(&mut out);
    out
}

fn x_degree(p: &Bi) -> usize {
    p.iter()
        .map(|r| r.len())
        .max()
        .unwrap_or(0)
        .saturating_sub(1)
}

/// The coefficient of `x^i`, as a polynomial in `y` (untrimmed).
pub(in crate::cas) fn column(p: &Bi, i: usize) -> Uni {
    p.iter()
        .map(|row| row.get(i).cloned().unwrap_or_else(Q::zero))
        .collect()
}

/// The coefficient of `x^i y^j`, the rows and columns grown to hold it.
pub(in crate::cas) fn slot(p: &mut Bi, i: usize, j: usize) -> &mut Q {
    if p.len() <= j {
        p.resize(j + 1, Vec::new());
    }
    if p[j].len() <= i {
        p[j].resize(i + 1, Q::zero());
    }
    &mut p[j][i]
}

/// The leading coefficient in `x`, as a polynomial in `y`.
fn lead_x(p: &Bi) -> Uni {
    trimmed(column(p, x_degree(p)))
}

/// The inverse of a power series with nonzero constant term, modulo `y^d`.
fn series_inverse(a: &Uni, d: usize) -> Uni {
    let mut out = vec![Q::zero(); d];
    let inv0 = Q::one() / &a[0];
    out[0] = inv0.clone();
    for k in 1..d {
        let mut s = Q::zero();
        for j in 1..=k.min(a.len() - 1) {
            s += &a[j] * &out[k - j];
        }
        out[k] = -s * &inv0;
    }
    trim(&mut out);
    out
}

/// Lifts the monic, pairwise coprime factors `w` of `h(x, 0)` (`h` monic in `x` modulo `y^d`)
/// to factors of `h` modulo `y^d`.
pub(in crate::cas) fn lift(h: &Bi, w: &[Uni], d: usize) -> Option<Vec<Bi>> {
    let r = w.len();
    let product = w.iter().fold(vec![Q::one()], |acc, f| mul(&acc, f));
    // s_i (product / w_i) = 1 modulo w_i, so that sum_i s_i product / w_i = 1
    let mut s = Vec::with_capacity(r);
    for wi in w {
        let cofactor = div_rem(&product, wi).0;
        s.push(inverse_mod(&cofactor, wi)?);
    }
    let mut f: Vec<Bi> = w.iter().map(|wi| vec![wi.clone()]).collect();
    for m in 1..d {
        if crate::cas::limits::exhausted()
            || !crate::cas::limits::spend((r * m * product.len()) as u64)
        {
            return None;
        }
        let prod = f
            .iter()
            .skip(1)
            .fold(f[0].clone(), |acc, g| mul_bi(&acc, g, m + 1));
        let want = h.get(m).cloned().unwrap_or_default();
        let have = prod.get(m).cloned().unwrap_or_default();
        let e = add(&want, &scale(&have, &-Q::one()));
        if e.is_empty() {
            continue;
        }
        for (i, fi) in f.iter_mut().enumerate() {
            let delta = div_rem(&mul(&e, &s[i]), &w[i]).1;
            if fi.len() <= m {
                fi.resize(m + 1, Vec::new());
            }
            fi[m] = delta;
        }
    }
    for fi in &mut f {
        trim_bi(fi);
    }
    Some(f)
}

/// The monic form of `h` modulo `y^d` (`h`'s leading coefficient in `x` is a unit there).
pub(in crate::cas) fn monic(h: &Bi, d: usize) -> Bi {
    let inv = series_inverse(&lead_x(h), d);
    mul_bi(
        h,
        &inv.iter().map(|c| vec![c.clone()]).collect::<Vec<_>>(),
        d,
    )
}

/// `lead * product(factors)` modulo `y^d`.
pub(in crate::cas) fn candidate(lead: &Uni, factors: &[&Bi], d: usize) -> Bi {
    let start: Bi = lead.iter().map(|c| vec![c.clone()]).collect();
    factors.iter().fold(start, |acc, f| mul_bi(&acc, f, d))
}

/// The leading coefficient in `x` as a polynomial in `y` (public to the factoring driver).
pub(in crate::cas) fn leading(p: &Bi) -> Uni {
    lead_x(p)
}

/// The degree in `y`.
pub(in crate::cas) fn y_degree(p: &Bi) -> usize {
    p.len().saturating_sub(1)
}

/// `a * b`.
pub(in crate::cas) fn product(a: &Bi, b: &Bi) -> Bi {
    mul_bi(a, b, usize::MAX)
}

/// `a` without trailing zeros.
pub(in crate::cas) fn trimmed(mut a: Uni) -> Uni {
    trim(&mut a);
    a
}

/// The monic gcd of two polynomials in one variable (empty when both are zero).
pub(in crate::cas) fn gcd(a: &Uni, b: &Uni) -> Uni {
    let (mut a, mut b) = (trimmed(a.clone()), trimmed(b.clone()));
    while !b.is_empty() {
        let r = div_rem(&a, &b).1;
        a = b;
        b = r;
    }
    make_monic(&a)
}

/// `a` divided by its leading coefficient.
pub(in crate::cas) fn make_monic(a: &Uni) -> Uni {
    match a.last() {
        Some(lead) => {
            let inv = Q::one() / lead;
            scale(a, &inv)
        }
        None => Vec::new(),
    }
}

/// The derivative.
pub(in crate::cas) fn derivative(a: &Uni) -> Uni {
    trimmed(
        a.iter()
            .enumerate()
            .skip(1)
            .map(|(k, c)| c * Q::from_integer((k as i64).into()))
            .collect(),
    )
}

/// `p` with every coefficient in `x` divided by `d` (a polynomial in `y` dividing them all).
pub(in crate::cas) fn divide_rows(p: &Bi, d: &Uni) -> Bi {
    if d.len() <= 1 {
        return p.clone();
    }
    let n = p.iter().map(Vec::len).max().unwrap_or(0);
    let mut out: Bi = Vec::new();
    for i in 0..n {
        let q = div_rem(&trimmed(column(p, i)), d).0;
        for (j, c) in q.into_iter().enumerate() {
            *slot(&mut out, i, j) = c;
        }
    }
    trim_bi(&mut out);
    out
}
