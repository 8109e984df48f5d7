//! A [`Dag`]'s statements as tokens: one `let` per node, one `sin_cos` per angle, literals
//! inline. The scalar printer and the lane printer (`Lanes<L>`, the arm driver's batched pose
//! check) differ only in how a constant, a parameter, a call and an angle's sine and cosine
//! are written; [`Body`] writes both.

use super::code::{ident, Code};
use crate::cas::Func;
use crate::emit::dag::{Dag, NodeId, Op};
use proc_macro2::{Delimiter, Ident, Span, TokenStream};
use rustc_hash::{FxHashMap, FxHashSet};

/// What a body computes over.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Target {
    /// `f64`.
    Scalar,
    /// `::dh_runtime::Lanes<L>`: `L` evaluations at once.
    Lanes,
}

/// A bound node's name: declared (a joint's, a parameter's, a sine's or cosine's), or a
/// computed value's `x<n>`, written where it is read.
#[derive(Clone, PartialEq)]
enum Name {
    Declared(Ident),
    Value,
}

/// The names a body has bound so far, and the angles whose sine and cosine are.
#[derive(Default, Clone, PartialEq)]
pub(super) struct Bound {
    names: FxHashMap<NodeId, Name>,
    sin_cos: FxHashSet<NodeId>,
}

/// A body being written.
pub(super) struct Body<'a> {
    dag: &'a Dag,
    target: Target,
    order: &'a [NodeId],
    pub(super) code: Code,
    pub(super) bound: Bound,
}

impl<'a> Body<'a> {
    /// A body over `target` of the nodes in `order`, with `bound` already bound.
    pub(super) fn new(dag: &'a Dag, target: Target, order: &'a [NodeId], bound: Bound) -> Self {
        Body {
            dag,
            target,
            order,
            code: Code::new(),
            bound,
        }
    }

    /// `::dh_runtime::Lanes::<L>`.
    fn lanes_type(&mut self) {
        self.code.path("::dh_runtime::Lanes");
        self.code
            .punct(':')
            .punct(':')
            .punct('<')
            .word("L")
            .punct('>');
    }

    /// `::dh_runtime::Lanes::<L>::splat(` ... `)` around what `inner` writes.
    fn splat(&mut self, inner: impl FnOnce(&mut Code)) {
        self.lanes_type();
        self.code.path("::splat").open(Delimiter::Parenthesis);
        inner(&mut self.code);
        self.code.close();
    }

    /// Writes node `n` where it is read: a constant inline, a bound name, or NaN for a node
    /// not bound.
    fn arg(&mut self, n: NodeId) {
        let lanes = self.target == Target::Lanes;
        match (self.dag.op(n), self.bound.names.get(&n)) {
            (Op::Const(v), _) if lanes => {
                let v = *v;
                self.splat(|c| {
                    c.constant(v);
                });
            }
            (Op::Const(v), _) => {
                self.code.constant(*v);
            }
            (_, Some(Name::Declared(id))) => {
                let id = id.clone();
                self.code.ident(&id);
            }
            (_, Some(Name::Value)) => {
                self.code.value(n);
            }
            (_, None) => self.missing(),
        }
    }

    /// NaN, for a node that is none (a printer bug, never a panic).
    fn missing(&mut self) {
        if self.target == Target::Lanes {
            self.splat(|c| {
                c.path("f64::NAN");
            });
        } else {
            self.code.path("f64::NAN");
        }
    }

    /// `let NAME = q[i];`
    pub(super) fn bind_joint(&mut self, n: NodeId, i: usize, name: &str) {
        let id = ident(name);
        self.code.word("let").ident(&id).assign().word("q");
        self.code
            .open(Delimiter::Bracket)
            .index(i)
            .close()
            .punct(';');
        self.bound.names.insert(n, Name::Declared(id));
    }

    /// `let NAME = p.NAME;` (over lanes, splat).
    pub(super) fn bind_param(&mut self, n: NodeId, name: &str) {
        let id = ident(name);
        self.code.word("let").ident(&id).assign();
        let field = |c: &mut Code| {
            c.word("p").punct('.').ident(&id);
        };
        if self.target == Target::Lanes {
            self.splat(field);
        } else {
            field(&mut self.code);
        }
        self.code.punct(';');
        self.bound.names.insert(n, Name::Declared(id));
    }

    /// Binds the joint or parameter `x` unless it is bound, and its name.
    pub(super) fn bind_input(&mut self, x: NodeId) -> Option<Ident> {
        if let Some(Name::Declared(id)) = self.bound.names.get(&x) {
            return Some(id.clone());
        }
        match self.dag.op(x) {
            Op::Joint(i, sym) => self.bind_joint(x, *i, sym.name()),
            Op::Param(sym) => self.bind_param(x, sym.name()),
            _ => return None,
        }
        match self.bound.names.get(&x) {
            Some(Name::Declared(id)) => Some(id.clone()),
            _ => None,
        }
    }

    /// Names the `sin` and `cos` nodes of argument `x` in the schedule `s_BASE` and `c_BASE`
    /// (`_` for a half the body does not read).
    pub(super) fn sin_cos_names(&mut self, x: NodeId, base: &str) -> [Ident; 2] {
        let unread = Ident::new("_", Span::call_site());
        let mut names = [unread.clone(), unread];
        for &m in self.order {
            let slot = match self.dag.op(m) {
                Op::Sin(y) if *y == x => 0,
                Op::Cos(y) if *y == x => 1,
                _ => continue,
            };
            let id = ident(&format!("{}_{base}", ["s", "c"][slot]));
            self.bound.names.insert(m, Name::Declared(id.clone()));
            names[slot] = id;
        }
        self.bound.sin_cos.insert(x);
        names
    }

    /// `let s = sc[i][0]; let c = sc[i][1];` for the halves read.
    pub(super) fn sin_cos_given(&mut self, i: usize, names: &[Ident; 2]) {
        for (k, name) in names.iter().enumerate() {
            if name == "_" {
                continue;
            }
            self.code.word("let").ident(name).assign().word("sc");
            self.code.open(Delimiter::Bracket).index(i).close();
            self.code
                .open(Delimiter::Bracket)
                .index(k)
                .close()
                .punct(';');
        }
    }

    /// One statement for node `n`, in the order of the schedule.
    pub(super) fn statement(&mut self, n: NodeId) {
        let dag = self.dag;
        match dag.op(n) {
            Op::Const(_) => {}
            Op::Joint(..) | Op::Param(_) if self.bound.names.contains_key(&n) => {}
            Op::Joint(i, s) => self.bind_joint(n, *i, s.name()),
            Op::Param(s) => self.bind_param(n, s.name()),
            Op::Sin(x) | Op::Cos(x) => {
                if self.bound.sin_cos.contains(x) {
                    return;
                }
                self.sin_cos_statement(*x);
            }
            op => {
                self.code.word("let").value(n).assign();
                self.arithmetic(op);
                self.code.punct(';');
                self.bound.names.insert(n, Name::Value);
            }
        }
    }

    /// The statements of `nodes` in a block of their own whose value is every name they bind,
    /// bound again outside it: `let (x1, x2,) = { let x1 = ..; let x2 = ..; (x1, x2,) };`.
    /// A body of thousands of `let`s nests as many scopes, which overflows the compiler's
    /// stack; in blocks, the nesting is the blocks' number plus one block's size.
    pub(super) fn block(&mut self, nodes: &[NodeId]) {
        let before: FxHashSet<NodeId> = self.bound.names.keys().copied().collect();
        let outer = std::mem::take(&mut self.code);
        for &n in nodes {
            self.statement(n);
        }
        let inner = std::mem::replace(&mut self.code, outer).finish();
        let mut new: Vec<NodeId> = (self.bound.names.keys())
            .copied()
            .filter(|n| !before.contains(n))
            .collect();
        new.sort_unstable();
        let names = |body: &mut Self| {
            body.code.open(Delimiter::Parenthesis);
            for &n in &new {
                body.arg(n);
                body.code.comma();
            }
            body.code.close();
        };
        self.code.word("let");
        names(self);
        self.code.assign().open(Delimiter::Brace).extend(inner);
        names(self);
        self.code.close().punct(';');
    }

    /// The sine and cosine of `x`: over lanes a joint's read from `sc`, anything else by
    /// `sin_cos` (scalar) or its lane method.
    fn sin_cos_statement(&mut self, x: NodeId) {
        let lanes = self.target == Target::Lanes;
        let base = match self.dag.op(x) {
            Op::Joint(i, s) if lanes => {
                let names = self.sin_cos_names(x, s.name());
                self.sin_cos_given(*i, &names);
                return;
            }
            Op::Joint(_, s) | Op::Param(s) => s.name().to_string(),
            _ => format!("x{x}"),
        };
        let [s, c] = self.sin_cos_names(x, &base);
        self.code.word("let").open(Delimiter::Parenthesis);
        self.code.ident(&s).comma().ident(&c).close().assign();
        if lanes {
            self.arg(x);
            self.code.punct('.').word("sin_cos");
            self.code.open(Delimiter::Parenthesis).close();
        } else {
            self.code
                .path("::dh_runtime::sin_cos")
                .open(Delimiter::Parenthesis);
            self.arg(x);
            self.code.close();
        }
        self.code.punct(';');
    }

    /// An arithmetic node's value from its arguments.
    fn arithmetic(&mut self, op: &Op) {
        let binary = |body: &mut Self, a: NodeId, sign: char, b: NodeId| {
            body.arg(a);
            body.code.binary(sign);
            body.arg(b);
        };
        match op {
            Op::Add(a, b) => binary(self, *a, '+', *b),
            Op::Sub(a, b) => binary(self, *a, '-', *b),
            Op::Mul(a, b) => binary(self, *a, '*', *b),
            Op::Div(a, b) => binary(self, *a, '/', *b),
            Op::Neg(a) => {
                self.code.punct('-');
                self.arg(*a);
            }
            Op::Call(func, args) => self.call(*func, args),
            _ => self.missing(),
        }
    }

    /// A call: `f64`'s method of the same name (`a.atan2(b)`); over lanes, that method lane
    /// by lane (`a.map(f64::sqrt)`, `a.zip(b, f64::atan2)`).
    fn call(&mut self, f: Func, args: &[NodeId]) {
        let Some((&first, rest)) = args.split_first() else {
            return self.missing();
        };
        self.arg(first);
        self.code.punct('.');
        if self.target == Target::Lanes {
            match rest.first() {
                Some(&second) if f == Func::Atan2 => {
                    self.code.word("zip").open(Delimiter::Parenthesis);
                    self.arg(second);
                    self.code.comma();
                }
                _ => {
                    self.code.word("map").open(Delimiter::Parenthesis);
                }
            }
            self.code.path("f64").punct(':').punct(':').word(f.name());
            self.code.close();
            return;
        }
        self.code.word(f.name()).open(Delimiter::Parenthesis);
        for (k, &a) in rest.iter().enumerate() {
            if k > 0 {
                self.code.comma();
            }
            self.arg(a);
        }
        self.code.close();
    }

    /// `a, b, c` of the outputs `nodes`.
    pub(super) fn list(&mut self, nodes: &[NodeId]) {
        for (k, &n) in nodes.iter().enumerate() {
            if k > 0 {
                self.code.comma();
            }
            self.arg(n);
        }
    }

    /// `[a, b, c]`.
    pub(super) fn array(&mut self, nodes: &[NodeId]) {
        self.code.open(Delimiter::Bracket);
        self.list(nodes);
        self.code.close();
    }

    /// The tokens written, and the names bound.
    pub(super) fn finish(self) -> (TokenStream, Bound) {
        (self.code.finish(), self.bound)
    }
}
