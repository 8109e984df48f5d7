//! A value-numbered computation graph whose nodes carry their exact values.

use crate::cas::print::split_sign;
use crate::cas::{canonical, CasError, Expr, Func, Matrix, Node, Poly, Symbol};
use hashbrown::HashTable;
use num_traits::One;

/// The most terms a sum takes one after another; a longer one is summed in halves.
const LONG_SUM: usize = 64;
/// A node of a [`Dag`], by index.
pub type NodeId = usize;

/// One step of straight-line code.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// A joint variable, by index into the joint array.
    Joint(usize, Symbol),
    /// A parameter field.
    Param(Symbol),
    /// A literal (no operation).
    Const(f64),
    /// `sin` of a joint or computed value; paired with `Cos` of the same argument in one
    /// `sin_cos` call.
    Sin(NodeId),
    /// `cos`, paired with `Sin` of the same argument.
    Cos(NodeId),
    /// `a + b`.
    Add(NodeId, NodeId),
    /// `a - b`.
    Sub(NodeId, NodeId),
    /// `a * b`.
    Mul(NodeId, NodeId),
    /// `a / b`.
    Div(NodeId, NodeId),
    /// `-a`.
    Neg(NodeId),
    /// A function call.
    Call(Func, Vec<NodeId>),
}

#[derive(Clone, Debug)]
struct NodeData {
    op: Op,
    value: Poly,
}

/// The graph. Build values with the methods below, then read them with [`Dag::ops`].
#[derive(Clone, Debug, Default)]
pub struct Dag {
    nodes: Vec<NodeData>,
    /// Each node by its value's hash up to sign, so that one lookup finds a value or its
    /// negation without making the negation, and no value is held twice.
    by_value: HashTable<(u64, NodeId)>,
    joints: Vec<Symbol>,
}

impl Dag {
    /// A graph whose joint variables are `joints`, in the order of the joint array.
    pub fn new(joints: &[Symbol]) -> Dag {
        Dag {
            joints: joints.to_vec(),
            ..Dag::default()
        }
    }

    /// The operation of a node.
    pub fn op(&self, n: NodeId) -> &Op {
        &self.nodes[n].op
    }
    /// The exact value of a node.
    pub fn value(&self, n: NodeId) -> &Poly {
        &self.nodes[n].value
    }
    /// The length of the joint array the graph reads.
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }
    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }
    /// Whether there is no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    fn push(&mut self, op: Op, value: Poly) -> NodeId {
        let id = self.nodes.len();
        let hash = value.hash_up_to_sign();
        let nodes = &self.nodes;
        match self
            .by_value
            .find_mut(hash, |&(_, n)| nodes[n].value == value)
        {
            Some(slot) => slot.1 = id,
            None => {
                self.by_value.insert_unique(hash, (hash, id), |&(h, _)| h);
            }
        }
        self.nodes.push(NodeData { op, value });
        id
    }

    /// The node whose value is `value`.
    fn find(&self, value: &Poly) -> Option<NodeId> {
        self.find_hashed(value, value.hash_up_to_sign())
    }

    fn find_hashed(&self, value: &Poly, hash: u64) -> Option<NodeId> {
        self.by_value
            .find(hash, |&(_, n)| self.nodes[n].value == *value)
            .map(|&(_, n)| n)
    }

    /// A new node whose value no node has (as [`Dag::lookup`] just found): no probe, and the
    /// hash it computed.
    fn push_unique(&mut self, op: Op, value: Poly, hash: u64) -> NodeId {
        let id = self.nodes.len();
        self.by_value.insert_unique(hash, (hash, id), |&(h, _)| h);
        self.nodes.push(NodeData { op, value });
        id
    }

    /// A node for a value that is already known, a constant, or the negation of a known one.
    fn known(&mut self, value: &Poly) -> Option<NodeId> {
        self.lookup(value).ok()
    }

    /// [`Dag::known`], or the value's hash when no node has the value.
    fn lookup(&mut self, value: &Poly) -> Result<NodeId, u64> {
        let hash = value.hash_up_to_sign();
        if let Some(n) = self.find_hashed(value, hash) {
            return Ok(n);
        }
        if let Some(q) = value.as_constant() {
            return Ok(self.constant_poly(Poly::constant(q)));
        }
        // radicals and `pi` alone (no opaque atom among them): a literal; the first other atom
        // ends the walk
        let constant = value
            .terms()
            .iter()
            .all(|(m, _)| m.factors().iter().all(|&(a, _)| is_constant_atom(a)));
        if constant {
            return Ok(self.constant_poly(value.clone()));
        }
        let negation = self
            .by_value
            .find(hash, |&(_, n)| self.nodes[n].value.is_negation_of(value))
            .map(|&(_, n)| n);
        match negation {
            Some(n) => Ok(self.push_unique(Op::Neg(n), value.clone(), hash)),
            None => Err(hash),
        }
    }

    fn constant_poly(&mut self, value: Poly) -> NodeId {
        if let Some(n) = self.find(&value) {
            return n;
        }
        let v = value.eval(&|_| None).unwrap_or(f64::NAN);
        self.push(Op::Const(v), value)
    }

    /// A literal.
    pub fn constant(&mut self, q: i64) -> NodeId {
        self.constant_poly(Poly::int(q))
    }

    /// The value of a literal node.
    pub fn is_const(&self, n: NodeId) -> Option<f64> {
        match self.nodes[n].op {
            Op::Const(v) => Some(v),
            _ => None,
        }
    }

    fn symbol(&mut self, s: &Symbol) -> NodeId {
        let value = Poly::sym(s);
        if let Some(n) = self.find(&value) {
            return n;
        }
        let op = match self.joints.iter().position(|j| j == s) {
            Some(i) => Op::Joint(i, s.clone()),
            None => Op::Param(s.clone()),
        };
        self.push(op, value)
    }

    /// `a + b`, folded and shared.
    pub fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let value = self.value(a).add(self.value(b));
        let hash = match self.lookup(&value) {
            Ok(n) => return n,
            Err(hash) => hash,
        };
        if self.is_zero(a) {
            return b;
        }
        if self.is_zero(b) {
            return a;
        }
        self.push_unique(Op::Add(a, b), value, hash)
    }

    /// `a - b`, folded and shared.
    pub fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let value = self.value(a).sub(self.value(b));
        let hash = match self.lookup(&value) {
            Ok(n) => return n,
            Err(hash) => hash,
        };
        if self.is_zero(b) {
            return a;
        }
        if self.is_zero(a) {
            return self.neg(b);
        }
        self.push_unique(Op::Sub(a, b), value, hash)
    }

    /// `-a`, folded and shared.
    pub fn neg(&mut self, a: NodeId) -> NodeId {
        let value = self.value(a).neg();
        match self.lookup(&value) {
            Ok(n) => n,
            Err(hash) => self.push_unique(Op::Neg(a), value, hash),
        }
    }

    /// `a * b`, folded and shared.
    pub fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let value = self.value(a).mul(self.value(b));
        let hash = match self.lookup(&value) {
            Ok(n) => return n,
            Err(hash) => hash,
        };
        for (x, y) in [(a, b), (b, a)] {
            if let Some(q) = self.value(x).as_constant() {
                if q.is_one() {
                    return y;
                }
                if (-q.clone()).is_one() {
                    return self.neg(y);
                }
            }
        }
        self.push_unique(Op::Mul(a, b), value, hash)
    }

    fn is_zero(&self, n: NodeId) -> bool {
        self.value(n).is_zero()
    }

    /// `(true, x)` when `n` is `-x` (a negation or a negative constant).
    fn strip_neg(&mut self, n: NodeId) -> (bool, NodeId) {
        match self.nodes[n].op {
            Op::Neg(x) => (true, x),
            Op::Const(v) if v < 0.0 => {
                let value = self.value(n).neg();
                (true, self.constant_poly(value))
            }
            _ => (false, n),
        }
    }

    /// The sum of products `sum a_k b_k`: zero terms skipped, signs of negated factors folded
    /// into subtractions, positive terms first.
    pub fn dot(&mut self, pairs: &[(NodeId, NodeId)]) -> NodeId {
        let mut terms: Vec<(bool, NodeId)> = Vec::with_capacity(pairs.len());
        for &(a, b) in pairs {
            if self.is_zero(a) || self.is_zero(b) {
                continue;
            }
            let (na, a) = self.strip_neg(a);
            let (nb, b) = self.strip_neg(b);
            let product = self.mul(a, b);
            let (np, product) = self.strip_neg(product);
            terms.push((na ^ nb ^ np, product));
        }
        // -a - b - c is computed as -(a + b + c): one negation, and the sum can be shared.
        if !terms.is_empty() && terms.iter().all(|(negative, _)| *negative) {
            let positive: Vec<(bool, NodeId)> = terms.iter().map(|&(_, t)| (false, t)).collect();
            let sum = self.sum_terms(positive);
            return self.neg(sum);
        }
        self.sum_terms(terms)
    }

    fn sum_terms(&mut self, mut terms: Vec<(bool, NodeId)>) -> NodeId {
        terms.sort_by_key(|(negative, _)| *negative);
        match self.signed_sum(&terms) {
            Some((s, false)) => s,
            Some((s, true)) => self.neg(s),
            None => self.constant(0),
        }
    }

    /// The sum of `terms` (positive ones first) as a node and whether it stands for the
    /// negated sum (all terms negative). Up to [`LONG_SUM`] terms, one after another; a longer
    /// sum in halves, so that its chain of dependent additions stays short: a determinant's
    /// factor of thousands of terms as one chain overflows the compiler's stack, and the
    /// halves' rounding is the smaller.
    fn signed_sum(&mut self, terms: &[(bool, NodeId)]) -> Option<(NodeId, bool)> {
        if terms.len() > LONG_SUM {
            let (left, right) = terms.split_at(terms.len() / 2);
            let (Some(l), Some(r)) = (self.signed_sum(left), self.signed_sum(right)) else {
                return None;
            };
            return Some(match (l, r) {
                ((a, false), (b, false)) => (self.add(a, b), false),
                ((a, false), (b, true)) => (self.sub(a, b), false),
                ((a, true), (b, false)) => (self.sub(b, a), false),
                ((a, true), (b, true)) => (self.add(a, b), true),
            });
        }
        let all_negative = terms.iter().all(|(negative, _)| *negative);
        let mut acc: Option<NodeId> = None;
        for &(negative, t) in terms {
            acc = Some(match acc {
                None => t,
                Some(s) if negative && !all_negative => self.sub(s, t),
                Some(s) => self.add(s, t),
            });
        }
        acc.map(|s| (s, all_negative))
    }

    /// `(sin x, cos x)` of a node, one `sin_cos` call.
    pub fn sin_cos(&mut self, x: NodeId) -> Result<(NodeId, NodeId), CasError> {
        let (s, c) = match crate::cas::memo::sin_cos_of(self.value(x)) {
            Some(sc) => sc,
            None => {
                let arg = self.value(x).to_expr();
                let sc = (canonical(&arg.sin())?, canonical(&arg.cos())?);
                crate::cas::memo::keep_sin_cos(self.value(x), &sc);
                sc
            }
        };
        if let (Some(sn), Some(cn)) = (self.find(&s), self.find(&c)) {
            return Ok((sn, cn));
        }
        // a constant angle (`0.3`, `pi/5`): its sine and cosine are literals
        if self.is_const(x).is_some() {
            return Ok((self.constant_poly(s), self.constant_poly(c)));
        }
        let sn = match self.known(&s) {
            Some(n) => n,
            None => self.push(Op::Sin(x), s),
        };
        let cn = match self.known(&c) {
            Some(n) => n,
            None => self.push(Op::Cos(x), c),
        };
        Ok((sn, cn))
    }

    /// Emits an expression, keeping its structure (the display form is a good input).
    pub fn expr(&mut self, e: &Expr) -> Result<NodeId, CasError> {
        Ok(match e.node() {
            Node::Num(q) => self.constant_poly(Poly::constant(q.clone())),
            Node::Pi => self.constant_poly(canonical(e)?),
            Node::Sym(s) => self.symbol(s),
            Node::Add(terms) if terms.len() > LONG_SUM => {
                let mut signed = Vec::with_capacity(terms.len());
                for t in terms {
                    let (negative, abs) = split_sign(t);
                    signed.push((negative, self.expr(&abs)?));
                }
                signed.sort_by_key(|(negative, _)| *negative);
                match self.signed_sum(&signed) {
                    Some((s, false)) => s,
                    Some((s, true)) => self.neg(s),
                    None => self.constant(0),
                }
            }
            Node::Add(terms) => {
                let mut acc: Option<NodeId> = None;
                for t in terms {
                    let (negative, abs) = split_sign(t);
                    let n = self.expr(&abs)?;
                    acc = Some(match (acc, negative) {
                        (None, false) => n,
                        (None, true) => self.neg(n),
                        (Some(s), false) => self.add(s, n),
                        (Some(s), true) => self.sub(s, n),
                    });
                }
                acc.unwrap_or_else(|| self.constant(0))
            }
            Node::Mul(factors) => {
                let mut acc: Option<NodeId> = None;
                for f in factors {
                    let n = self.expr(f)?;
                    acc = Some(match acc {
                        None => n,
                        Some(a) => self.mul(a, n),
                    });
                }
                acc.unwrap_or_else(|| self.constant(1))
            }
            Node::Pow(b, n) => {
                let base = self.expr(b)?;
                let k = n.unsigned_abs();
                let mut acc = self.constant(1);
                let mut sq = base;
                let mut e2 = k;
                while e2 > 0 {
                    if e2 & 1 == 1 {
                        acc = self.mul(acc, sq);
                    }
                    e2 >>= 1;
                    if e2 > 0 {
                        sq = self.mul(sq, sq);
                    }
                }
                if *n < 0 {
                    let one = self.constant(1);
                    let value = canonical(e)?;
                    match self.known(&value) {
                        Some(n) => n,
                        None => self.push(Op::Div(one, acc), value),
                    }
                } else {
                    acc
                }
            }
            Node::Sin(a) | Node::Cos(a) => {
                let x = self.expr(a)?;
                let (s, c) = self.sin_cos(x)?;
                if matches!(e.node(), Node::Sin(_)) {
                    s
                } else {
                    c
                }
            }
            Node::Call(f, args) => {
                if args.len() != f.arity() {
                    return Err(crate::cas::arity_error(*f, args.len()));
                }
                let value = canonical(e)?;
                if let Some(n) = self.known(&value) {
                    return Ok(n);
                }
                let ids = args
                    .iter()
                    .map(|a| self.expr(a))
                    .collect::<Result<Vec<_>, _>>()?;
                self.push(Op::Call(*f, ids), value)
            }
        })
    }

    /// A graph over `inputs` computing each of `polys`, and their nodes.
    pub fn of_polys<'a>(
        inputs: &[Symbol],
        polys: impl IntoIterator<Item = &'a Poly>,
    ) -> Result<(Dag, Vec<NodeId>), CasError> {
        let mut dag = Dag::new(inputs);
        let nodes = polys
            .into_iter()
            .map(|p| dag.poly(p))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((dag, nodes))
    }

    /// Emits a canonical polynomial through its display form.
    pub fn poly(&mut self, p: &Poly) -> Result<NodeId, CasError> {
        if let Some(n) = self.known(p) {
            return Ok(n);
        }
        let (e, to_check) = match crate::cas::display_to_check(p)? {
            crate::cas::Shown::Checked(e) => (e, false),
            crate::cas::Shown::ToCheck(e) => (e, true),
        };
        let n = self.expr(&e)?;
        // past a spent budget the products stop (and the expansion fails as too large), so
        // the value is exact only within it
        let exact = !crate::cas::limits::exhausted();
        if to_check && exact {
            // the node's value is the form's, computed exactly: the display form's check
            if self.value(n) != p {
                return Err(CasError::Unsupported(format!(
                    "the display form {e} differs from its input"
                )));
            }
            crate::cas::checked_display(p, &e);
        }
        debug_assert!(!exact || self.value(n) == p);
        Ok(n)
    }

    /// The product of two matrices of nodes (row-major), zero and one entries elided.
    pub fn matmul(
        &mut self,
        a: &[NodeId],
        b: &[NodeId],
        n: usize,
        k: usize,
        m: usize,
    ) -> Vec<NodeId> {
        let mut out = Vec::with_capacity(n * m);
        for r in 0..n {
            for c in 0..m {
                let pairs: Vec<(NodeId, NodeId)> =
                    (0..k).map(|i| (a[r * k + i], b[i * m + c])).collect();
                out.push(self.dot(&pairs));
            }
        }
        out
    }

    /// Nodes for every entry of a canonical matrix.
    pub fn matrix(&mut self, m: &Matrix) -> Result<Vec<NodeId>, CasError> {
        m.entries().iter().map(|p| self.poly(p)).collect()
    }

    /// The nodes needed for `outputs`, in evaluation order.
    pub fn schedule(&self, outputs: &[NodeId]) -> Vec<NodeId> {
        let mut needed = vec![false; self.nodes.len()];
        let mut stack: Vec<NodeId> = outputs.to_vec();
        while let Some(n) = stack.pop() {
            if needed[n] {
                continue;
            }
            needed[n] = true;
            match &self.nodes[n].op {
                Op::Sin(x) | Op::Cos(x) | Op::Neg(x) => stack.push(*x),
                Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => {
                    stack.push(*a);
                    stack.push(*b)
                }
                Op::Call(_, args) => stack.extend(args),
                Op::Joint(..) | Op::Param(_) | Op::Const(_) => {}
            }
        }
        (0..self.nodes.len()).filter(|&n| needed[n]).collect()
    }

    /// The critical path of `outputs` in operations (a `sin_cos` weighs as much as the 20
    /// dependent steps of its reduction and polynomials): what bounds the latency of a call.
    pub fn depth(&self, outputs: &[NodeId]) -> usize {
        let mut depth = vec![0usize; self.nodes.len()];
        for id in self.schedule(outputs) {
            let d = |n: &NodeId| depth[*n];
            depth[id] = match &self.nodes[id].op {
                Op::Sin(x) | Op::Cos(x) => d(x) + 20,
                Op::Neg(x) => d(x) + 1,
                Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => d(a).max(d(b)) + 1,
                Op::Call(_, args) => args.iter().map(d).max().unwrap_or(0) + 20,
                Op::Joint(..) | Op::Param(_) | Op::Const(_) => 0,
            };
        }
        outputs.iter().map(|n| depth[*n]).max().unwrap_or(0)
    }

    /// Operations needed for `outputs`: every +, -, *, /, negation and call, with each
    /// `sin_cos` pair counted once.
    pub fn ops(&self, outputs: &[NodeId]) -> usize {
        let order = self.schedule(outputs);
        let mut sincos_args = rustc_hash::FxHashSet::default();
        let mut n = 0;
        for id in order {
            match &self.nodes[id].op {
                Op::Sin(x) | Op::Cos(x) => {
                    if sincos_args.insert(*x) {
                        n += 1;
                    }
                }
                Op::Add(..)
                | Op::Sub(..)
                | Op::Mul(..)
                | Op::Div(..)
                | Op::Neg(_)
                | Op::Call(..) => n += 1,
                Op::Joint(..) | Op::Param(_) | Op::Const(_) => {}
            }
        }
        n
    }
}

fn is_constant_atom(a: crate::cas::AtomId) -> bool {
    matches!(
        *a.atom(),
        crate::cas::Atom::Radical(_) | crate::cas::Atom::Pi
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cas::limits::with_work_limit;

    /// A display form remembered from before is turned into nodes without a check of its
    /// own; past a spent budget the products stop, and the expansion fails as too large
    /// instead of asserting a value that cannot be exact there.
    #[test]
    fn a_remembered_display_past_a_spent_budget_is_too_large() {
        let (a, q) = (Symbol::constant("a_2"), Symbol::revolute("q2"));
        let p = Poly::sym(&a).mul(&Poly::cos_of(&q)).add(&Poly::sin_of(&q));
        crate::cas::with_expansion_memo(|| {
            let mut first = Dag::new(std::slice::from_ref(&q));
            let n = first.poly(&p).unwrap();
            assert_eq!(first.value(n), &p);
            let spent = with_work_limit(0, || {
                let mut dag = Dag::new(std::slice::from_ref(&q));
                // use up the budget, then emit the remembered form
                let _ = crate::cas::limits::spend(1);
                dag.poly(&p).map(|_| ())
            });
            assert!(matches!(spent, Err(CasError::TooLarge(_))), "{spent:?}");
        });
    }
}
