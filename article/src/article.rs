//! The article's reference limb built with the algebra: Tables I and II and `C_u^l` (Eq. 1).
//! The declaration moves to a model file once the grammar exists; the numbers here are the
//! tables' cells, not derived results.

use codegen::cas::{CasError, Expr, Matrix, Symbol};
use codegen::kinematics::{chain_transform, constant_transform, Convention, DhRow};

/// The symbols of the article: joint variables and design parameters.
pub struct Symbols {
    /// `theta1` to `theta5`.
    pub theta: [Symbol; 5],
    /// `L1` to `L6`.
    pub l: [Symbol; 6],
    /// `b2` of Eq. 4.
    pub b2: Symbol,
    /// `b3x` of Eq. 5.
    pub b3x: Symbol,
    /// `b3z` of Eq. 5.
    pub b3z: Symbol,
    /// `h1` of Eq. 6-7.
    pub h1: Symbol,
    /// `h2` of Eq. 23-24.
    pub h2: Symbol,
}

impl Symbols {
    /// The article's symbols.
    pub fn new() -> Symbols {
        let theta = std::array::from_fn(|i| Symbol::revolute(&format!("theta{}", i + 1)));
        let l = std::array::from_fn(|i| {
            if i == 0 {
                Symbol::constant("L1")
            } else {
                Symbol::prismatic(&format!("L{}", i + 1))
            }
        });
        Symbols {
            theta,
            l,
            b2: Symbol::constant("b2"),
            b3x: Symbol::constant("b3x"),
            b3z: Symbol::constant("b3z"),
            h1: Symbol::constant("h1"),
            h2: Symbol::constant("h2"),
        }
    }

    /// Every symbol, joints first.
    pub fn all(&self) -> Vec<Symbol> {
        let mut v: Vec<Symbol> = self.theta.to_vec();
        v.extend(self.l.iter().cloned());
        v.extend([&self.b2, &self.b3x, &self.b3z, &self.h1, &self.h2].map(Clone::clone));
        v
    }
}

impl Default for Symbols {
    fn default() -> Symbols {
        Symbols::new()
    }
}

fn row(b: Expr, theta: Expr, a: Expr, alpha: Expr) -> DhRow {
    DhRow { b, theta, a, alpha }
}

/// Table I (lower mechanism, frame 4_l to frame 1), distal convention.
pub fn table_one(s: &Symbols) -> Vec<DhRow> {
    let t = |i: usize| Expr::sym(&s.theta[i]);
    let half_pi = Expr::pi() * Expr::rational(1, 2);
    vec![
        row(Expr::zero(), t(0), Expr::zero(), -half_pi.clone()),
        row(Expr::sym(&s.l[0]), t(1), Expr::zero(), -half_pi),
        row(Expr::zero(), t(2), Expr::zero(), Expr::zero()),
    ]
}

/// Table II (upper mechanism, frame 8 to frame 4_u), distal convention.
pub fn table_two(s: &Symbols) -> Vec<DhRow> {
    let t = |i: usize| Expr::sym(&s.theta[i]);
    let half_pi = Expr::pi() * Expr::rational(1, 2);
    vec![
        row(Expr::zero(), t(3), Expr::zero(), half_pi.clone()),
        row(Expr::zero(), t(4), Expr::sym(&s.l[3]), Expr::zero()),
        row(Expr::zero(), -t(4), Expr::zero(), -half_pi),
        row(Expr::zero(), -t(3), Expr::zero(), Expr::zero()),
    ]
}

/// `C_u^l` of Eq. 1: a rotation by `pi/3` about `y`, written from its angle.
pub fn c_u_l() -> Result<Matrix, CasError> {
    let angle = Expr::pi() * Expr::rational(-1, 3);
    let (c, s) = (angle.cos(), angle.sin());
    let (z, o) = (Expr::zero(), Expr::one());
    #[rustfmt::skip]
    let m = [
        c.clone(), z.clone(), s.clone(), z.clone(),
        z.clone(), o.clone(), z.clone(), z.clone(),
        -s, z.clone(), c, z.clone(),
        z.clone(), z.clone(), z, o,
    ];
    constant_transform(&m)
}

/// `T1`, `T2` and `T = T1 C T2` (Eq. 2).
pub fn transforms(s: &Symbols) -> Result<(Matrix, Matrix, Matrix), CasError> {
    let t1 = chain_transform(Convention::Distal, &table_one(s))?;
    let t2 = chain_transform(Convention::Distal, &table_two(s))?;
    let t = t1.mul(&c_u_l()?)?.mul(&t2)?;
    Ok((t1, t2, t))
}
