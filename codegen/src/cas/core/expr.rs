//! Interned expression trees: structurally equal expressions share one node, so equality and
//! hashing of [`Expr`] are pointer operations.

use crate::cas::core::number::{int, q_pow, Q};
use crate::cas::core::symbol::Symbol;
use crate::cas::CasError;
use num_traits::{One, Zero};
use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::hash::{Hash, Hasher};
use std::rc::Rc;

/// Functions that pass through to emitted code. Only `sqrt` of a constant is reduced.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// `sqrt(x)`.
    Sqrt,
    /// `atan2(y, x)`.
    Atan2,
    /// `asin(x)`.
    Asin,
    /// `acos(x)`.
    Acos,
    /// `atan(x)`.
    Atan,
    /// `tan(x)`.
    Tan,
    /// `abs(x)`.
    Abs,
    /// `exp(x)`.
    Exp,
    /// `ln(x)`.
    Ln,
}

impl Func {
    /// The function's name as the parser reads it.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sqrt => "sqrt",
            Func::Atan2 => "atan2",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Tan => "tan",
            Func::Abs => "abs",
            Func::Exp => "exp",
            Func::Ln => "ln",
        }
    }
    /// How many arguments the function takes.
    pub fn arity(self) -> usize {
        match self {
            Func::Atan2 => 2,
            _ => 1,
        }
    }
    /// The function a name stands for.
    pub fn from_name(name: &str) -> Option<Func> {
        Some(match name {
            "sqrt" => Func::Sqrt,
            "atan2" => Func::Atan2,
            "asin" | "arcsin" => Func::Asin,
            "acos" | "arccos" => Func::Acos,
            "atan" | "arctan" => Func::Atan,
            "tan" => Func::Tan,
            "abs" => Func::Abs,
            "exp" => Func::Exp,
            "ln" | "log" => Func::Ln,
            _ => return None,
        })
    }
    /// The function at `args` (NaN for a missing argument).
    pub fn apply(self, args: &[f64]) -> f64 {
        let arg = |k: usize| args.get(k).copied().unwrap_or(f64::NAN);
        let args = [arg(0), arg(1)];
        match self {
            Func::Sqrt => args[0].sqrt(),
            Func::Atan2 => args[0].atan2(args[1]),
            Func::Asin => args[0].asin(),
            Func::Acos => args[0].acos(),
            Func::Atan => args[0].atan(),
            Func::Tan => args[0].tan(),
            Func::Abs => args[0].abs(),
            Func::Exp => args[0].exp(),
            Func::Ln => args[0].ln(),
        }
    }
}

/// One node of an expression tree.
#[derive(PartialEq, Eq, Debug)]
pub enum Node {
    /// An exact rational number.
    Num(Q),
    /// A symbol.
    Sym(Symbol),
    /// `pi`.
    Pi,
    /// A sum (flattened, at least two terms).
    Add(Vec<Expr>),
    /// A product (flattened, at least two factors).
    Mul(Vec<Expr>),
    /// An integer power.
    Pow(Expr, i64),
    /// `sin` of an expression.
    Sin(Expr),
    /// `cos` of an expression.
    Cos(Expr),
    /// Another function applied to its arguments.
    Call(Func, Vec<Expr>),
}

impl Hash for Node {
    fn hash<H: Hasher>(&self, state: &mut H) {
        std::mem::discriminant(self).hash(state);
        match self {
            Node::Num(q) => q.hash(state),
            Node::Sym(s) => s.hash(state),
            Node::Pi => {}
            Node::Add(xs) | Node::Mul(xs) => xs.hash(state),
            Node::Pow(b, n) => {
                b.hash(state);
                n.hash(state);
            }
            Node::Sin(x) | Node::Cos(x) => x.hash(state),
            Node::Call(f, xs) => {
                f.hash(state);
                xs.hash(state);
            }
        }
    }
}

/// An interned expression. Cloning is cheap; `==` compares structure in O(1).
#[derive(Clone)]
pub struct Expr(Rc<Node>);

thread_local! {
    static INTERNER: RefCell<rustc_hash::FxHashSet<Rc<Node>>> = RefCell::new(rustc_hash::FxHashSet::default());
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        Rc::ptr_eq(&self.0, &other.0)
    }
}
impl Eq for Expr {}
impl Hash for Expr {
    fn hash<H: Hasher>(&self, state: &mut H) {
        (Rc::as_ptr(&self.0) as usize).hash(state)
    }
}

impl Expr {
    fn intern(node: Node) -> Expr {
        INTERNER.with(|set| {
            let mut set = set.borrow_mut();
            if let Some(rc) = set.get(&node) {
                return Expr(rc.clone());
            }
            let rc = Rc::new(node);
            set.insert(rc.clone());
            Expr(rc)
        })
    }

    /// Whether anything besides the interner and one holder refers to this node. A node that
    /// is not shared has one parent (or is the root), so a traversal from the root that
    /// remembers the shared nodes meets it once, and need not remember it.
    pub(crate) fn is_shared(&self) -> bool {
        Rc::strong_count(&self.0) > 2
    }

    /// Number of distinct nodes held by this thread's interner.
    pub fn interned_count() -> usize {
        INTERNER.with(|set| set.borrow().len())
    }

    /// Drops the interned nodes no live `Expr` refers to (the interner keeps every node it
    /// has made until then). A long-running thread that derives many unrelated expressions
    /// calls this between them to bound its memory; `expand_declaration` calls it at the end.
    pub fn release_unused() {
        INTERNER.with(|set| {
            let mut set = set.borrow_mut();
            // a freed parent releases its children, so repeat until nothing changes
            loop {
                let before = set.len();
                set.retain(|rc| Rc::strong_count(rc) > 1);
                if set.len() == before {
                    break;
                }
            }
        })
    }

    /// The node this expression is.
    pub fn node(&self) -> &Node {
        &self.0
    }

    /// A rational number.
    pub fn num(q: Q) -> Expr {
        Expr::intern(Node::Num(q))
    }
    /// An integer.
    pub fn int(n: i64) -> Expr {
        Expr::num(int(n))
    }
    /// The fraction `n / d`.
    pub fn rational(n: i64, d: i64) -> Expr {
        Expr::num(crate::cas::core::number::ratio(n, d))
    }
    /// `0`.
    pub fn zero() -> Expr {
        Expr::int(0)
    }
    /// `1`.
    pub fn one() -> Expr {
        Expr::int(1)
    }
    /// `pi`.
    pub fn pi() -> Expr {
        Expr::intern(Node::Pi)
    }
    /// A symbol.
    pub fn sym(s: &Symbol) -> Expr {
        Expr::intern(Node::Sym(s.clone()))
    }
    /// `sqrt(n)` of an integer, kept as a radical atom.
    pub fn sqrt_int(n: i64) -> Expr {
        Expr::call(Func::Sqrt, vec![Expr::int(n)])
    }

    /// The number, if the expression is one.
    pub fn as_num(&self) -> Option<&Q> {
        match self.node() {
            Node::Num(q) => Some(q),
            _ => None,
        }
    }
    /// Whether the expression is the number 0 (structurally; [`crate::cas::equal`] decides equality).
    pub fn is_zero(&self) -> bool {
        self.as_num().is_some_and(|q| q.is_zero())
    }
    /// Whether the expression is the number 1 (structurally).
    pub fn is_one(&self) -> bool {
        self.as_num().is_some_and(|q| q.is_one())
    }

    /// A sum, flattened, with its numeric terms folded into one trailing constant (up to
    /// [`MAX_NUMBER_BITS`](crate::cas::limits::MAX_NUMBER_BITS): past it the numbers stay
    /// apart, so that building a sum of many long fractions is not quadratic in their length,
    /// and the parser and the canonical form refuse the long one).
    pub fn add_all<I: IntoIterator<Item = Expr>>(terms: I) -> Expr {
        let terms = terms.into_iter();
        let mut out = Vec::with_capacity(terms.size_hint().0 + 1);
        let mut constant = Q::zero();
        let mut fold = |q: &Q, out: &mut Vec<Expr>| {
            if constant.bits() > crate::cas::limits::MAX_NUMBER_BITS {
                out.push(Expr::num(q.clone()));
            } else {
                constant += q;
            }
        };
        for t in terms {
            match t.node() {
                Node::Add(inner) => {
                    for u in inner {
                        match u.as_num() {
                            Some(q) => fold(q, &mut out),
                            None => out.push(u.clone()),
                        }
                    }
                }
                Node::Num(q) => fold(q, &mut out),
                _ => out.push(t.clone()),
            }
        }
        if !constant.is_zero() {
            out.push(Expr::num(constant));
        }
        match out.len() {
            0 => Expr::zero(),
            1 => out.pop().unwrap_or_else(Expr::zero),
            _ => Expr::intern(Node::Add(out)),
        }
    }

    /// A product, flattened, with its numeric factors folded into one leading coefficient (up
    /// to [`MAX_NUMBER_BITS`](crate::cas::limits::MAX_NUMBER_BITS), as [`Expr::add_all`]).
    pub fn mul_all<I: IntoIterator<Item = Expr>>(factors: I) -> Expr {
        let factors = factors.into_iter();
        let mut out = Vec::with_capacity(factors.size_hint().0 + 1);
        let mut coeff = Q::one();
        let mut fold = |q: &Q, out: &mut Vec<Expr>| {
            if coeff.bits() > crate::cas::limits::MAX_NUMBER_BITS {
                out.push(Expr::num(q.clone()));
            } else {
                coeff *= q;
            }
        };
        for f in factors {
            match f.node() {
                Node::Mul(inner) => {
                    for u in inner {
                        match u.as_num() {
                            Some(q) => fold(q, &mut out),
                            None => out.push(u.clone()),
                        }
                    }
                }
                Node::Num(q) => fold(q, &mut out),
                _ => out.push(f.clone()),
            }
        }
        if coeff.is_zero() {
            // `0 * x` is 0 only where `x` is defined: a factor that may divide by zero stays,
            // so that canonicalization can refuse it
            if !out.iter().any(Expr::may_divide) {
                return Expr::zero();
            }
            out.insert(0, Expr::zero());
            return Expr::intern(Node::Mul(out));
        }
        if !coeff.is_one() || out.is_empty() {
            out.insert(0, Expr::num(coeff));
        }
        match out.len() {
            1 => out.pop().unwrap_or_else(Expr::one),
            _ => Expr::intern(Node::Mul(out)),
        }
    }

    /// `self^n` for an integer `n`; numeric bases are evaluated (`0^-n` stays symbolic and
    /// is rejected by canonicalization).
    pub fn pow(&self, n: i64) -> Expr {
        if n == 0 {
            // `x^0` is 1 only where `x` is defined
            if self.may_divide() {
                return Expr::intern(Node::Pow(self.clone(), 0));
            }
            return Expr::one();
        }
        if n == 1 {
            return self.clone();
        }
        match self.node() {
            // folded only while the result stays small; a larger power stays a node, which
            // canonicalization refuses (`limits::MAX_NUMBER_BITS`)
            Node::Num(q)
                if !(q.is_zero() && n < 0)
                    && q.bits().saturating_mul(n.unsigned_abs())
                        <= crate::cas::limits::MAX_NUMBER_BITS =>
            {
                Expr::num(q_pow(q, n))
            }
            // `(b^m)^n = b^(m n)` except for two negative exponents, which would drop the
            // condition `b != 0` (`(b^-1)^-1` is not `b` where `b = 0`)
            Node::Pow(b, m) if !(*m < 0 && n < 0) => match m.checked_mul(n) {
                Some(k) => b.pow(k),
                None => Expr::intern(Node::Pow(self.clone(), n)),
            },
            _ => Expr::intern(Node::Pow(self.clone(), n)),
        }
    }

    /// Whether the expression contains a negative power or a function call, so that it may be
    /// undefined somewhere (a division by zero, `sqrt` of a negative). Walks the tree with an
    /// explicit stack: no recursion whose depth the input sets.
    pub fn may_divide(&self) -> bool {
        let mut stack = vec![self.clone()];
        let mut seen = std::collections::HashSet::new();
        while let Some(e) = stack.pop() {
            if !seen.insert(e.clone()) {
                continue;
            }
            match e.node() {
                Node::Num(_) | Node::Sym(_) | Node::Pi => {}
                Node::Pow(_, n) if *n < 0 => return true,
                // the root of a non-negative number is defined
                Node::Call(Func::Sqrt, args)
                    if args.len() == 1 && args[0].as_num().is_some_and(|q| !q.is_negative()) => {}
                Node::Call(..) => return true,
                Node::Pow(b, _) | Node::Sin(b) | Node::Cos(b) => stack.push(b.clone()),
                Node::Add(xs) | Node::Mul(xs) => stack.extend(xs.iter().cloned()),
            }
        }
        false
    }

    /// `sin` of the expression.
    pub fn sin(&self) -> Expr {
        Expr::intern(Node::Sin(self.clone()))
    }
    /// `cos` of the expression.
    pub fn cos(&self) -> Expr {
        Expr::intern(Node::Cos(self.clone()))
    }
    /// `sqrt` of the expression.
    pub fn sqrt(&self) -> Expr {
        Expr::call(Func::Sqrt, vec![self.clone()])
    }
    /// A function applied to arguments.
    pub fn call(func: Func, args: Vec<Expr>) -> Expr {
        Expr::intern(Node::Call(func, args))
    }

    /// `self / d`: multiplication by the inverse for a numeric `d`, a power `d^-1` otherwise.
    pub fn checked_div(&self, d: &Expr) -> Result<Expr, CasError> {
        match d.as_num() {
            Some(q) if q.is_zero() => Err(CasError::DivisionByZero),
            Some(q) => Ok(Expr::mul_all([Expr::num(q.recip()), self.clone()])),
            None => Ok(Expr::mul_all([self.clone(), d.pow(-1)])),
        }
    }

    /// Substitutes expressions for symbols.
    pub fn subs(&self, map: &HashMap<Symbol, Expr>) -> Expr {
        let mut memo = rustc_hash::FxHashMap::default();
        self.subs_memo(map, &mut memo)
    }

    fn subs_memo(
        &self,
        map: &HashMap<Symbol, Expr>,
        memo: &mut rustc_hash::FxHashMap<Expr, Expr>,
    ) -> Expr {
        if let Some(e) = memo.get(self) {
            return e.clone();
        }
        let out = match self.node() {
            Node::Num(_) | Node::Pi => self.clone(),
            Node::Sym(s) => map.get(s).cloned().unwrap_or_else(|| self.clone()),
            Node::Add(ts) => Expr::add_all(ts.iter().map(|t| t.subs_memo(map, memo))),
            Node::Mul(fs) => Expr::mul_all(fs.iter().map(|t| t.subs_memo(map, memo))),
            Node::Pow(b, n) => b.subs_memo(map, memo).pow(*n),
            Node::Sin(a) => a.subs_memo(map, memo).sin(),
            Node::Cos(a) => a.subs_memo(map, memo).cos(),
            Node::Call(f, args) => {
                Expr::call(*f, args.iter().map(|a| a.subs_memo(map, memo)).collect())
            }
        };
        memo.insert(self.clone(), out.clone());
        out
    }

    /// Evaluates with f64 arithmetic; `value` gives each symbol its number.
    pub fn eval(&self, value: &dyn Fn(&Symbol) -> Option<f64>) -> Result<f64, CasError> {
        Ok(match self.node() {
            Node::Num(q) => crate::cas::core::number::to_f64(q),
            Node::Pi => std::f64::consts::PI,
            Node::Sym(s) => value(s).ok_or_else(|| CasError::Unbound(s.name().to_string()))?,
            Node::Add(ts) => {
                let mut acc = 0.0;
                for t in ts {
                    acc += t.eval(value)?;
                }
                acc
            }
            Node::Mul(fs) => {
                let mut acc = 1.0;
                for t in fs {
                    acc *= t.eval(value)?;
                }
                acc
            }
            Node::Pow(b, n) => b.eval(value)?.powi(*n as i32),
            Node::Sin(a) => a.eval(value)?.sin(),
            Node::Cos(a) => a.eval(value)?.cos(),
            Node::Call(f, args) => {
                if args.len() != f.arity() {
                    return Err(arity_error(*f, args.len()));
                }
                let vals = args
                    .iter()
                    .map(|a| a.eval(value))
                    .collect::<Result<Vec<_>, _>>()?;
                f.apply(&vals)
            }
        })
    }

    /// The symbols that occur in this expression, sorted by name.
    pub fn symbols(&self) -> Vec<Symbol> {
        fn walk(e: &Expr, seen: &mut HashSet<Expr>, out: &mut Vec<Symbol>) {
            if !seen.insert(e.clone()) {
                return;
            }
            match e.node() {
                Node::Sym(s) => out.push(s.clone()),
                Node::Num(_) | Node::Pi => {}
                Node::Add(xs) | Node::Mul(xs) | Node::Call(_, xs) => {
                    xs.iter().for_each(|x| walk(x, seen, out))
                }
                Node::Pow(b, _) | Node::Sin(b) | Node::Cos(b) => walk(b, seen, out),
            }
        }
        let mut out = Vec::new();
        walk(self, &mut HashSet::new(), &mut out);
        out.sort();
        out.dedup();
        out
    }
}

pub(crate) fn arity_error(f: Func, n: usize) -> CasError {
    CasError::Unsupported(format!(
        "`{}` takes {} argument(s), not {n}",
        f.name(),
        f.arity()
    ))
}

macro_rules! binop {
    ($trait:ident, $method:ident, $body:expr) => {
        impl std::ops::$trait<Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                let f: fn(Expr, Expr) -> Expr = $body;
                f(self, rhs)
            }
        }
        impl std::ops::$trait<&Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                let f: fn(Expr, Expr) -> Expr = $body;
                f(self.clone(), rhs.clone())
            }
        }
        impl std::ops::$trait<&Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                let f: fn(Expr, Expr) -> Expr = $body;
                f(self, rhs.clone())
            }
        }
        impl std::ops::$trait<Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                let f: fn(Expr, Expr) -> Expr = $body;
                f(self.clone(), rhs)
            }
        }
    };
}

binop!(Add, add, |a, b| Expr::add_all([a, b]));
binop!(Sub, sub, |a, b| Expr::add_all([a, -b]));
binop!(Mul, mul, |a, b| Expr::mul_all([a, b]));

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::mul_all([Expr::int(-1), self])
    }
}
impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        -(self.clone())
    }
}
