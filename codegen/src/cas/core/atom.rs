//! Atoms of the canonical form, interned per thread so that a monomial is a sorted list of
//! small ids.

use crate::cas::core::expr::{Expr, Func};
use crate::cas::core::poly::Poly;
use crate::cas::core::symbol::{Symbol, SymbolKind};
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::rc::Rc;

/// The function of an opaque atom.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum OpaqueFn {
    /// `sin` of an argument outside the expanded class.
    Sin,
    /// `cos` of an argument outside the expanded class.
    Cos,
    /// `1/x` of a non-monomial.
    Recip,
    /// A function applied to canonical arguments.
    Call(Func),
}

/// An indivisible quantity of the canonical form.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Atom {
    /// A symbol: a parameter, a joint variable or a constant.
    Sym(Symbol),
    /// `cos x` of a symbol `x`.
    Cos(Symbol),
    /// `sin x`, reduced by `sin^2 x -> 1 - cos^2 x`.
    Sin(Symbol),
    /// `sqrt(p)` of a prime `p`, reduced by `r^2 -> p`.
    Radical(u64),
    /// The number `pi`, kept exact.
    Pi,
    /// A function applied to canonical arguments; equal arguments make equal atoms.
    Opaque(OpaqueFn, Vec<Poly>),
}

/// The id of an interned [`Atom`]: its slot in the thread's table and the generation the slot
/// had when the atom was put there. Valid on the thread that made it, so neither it nor
/// anything holding it ([`crate::cas::Poly`], [`crate::cas::Mono`], [`crate::cas::Matrix`],
/// [`crate::cas::Factorization`]) can be sent to another thread: the marker makes them `!Send` and
/// `!Sync`, and sending one is a compile error rather than a value that changes its meaning.
/// An id whose atom was released (see [`released`]) never stands for another atom: its slot's
/// generation has moved on, and it reads as the symbol `released_atom`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct AtomId(u32, u32, std::marker::PhantomData<*const ()>);

// by hand: the slot alone (equal ids have equal slots, and two live ids never share one), as
// monomials are hashed in every polynomial map
impl std::hash::Hash for AtomId {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        state.write_u32(self.0);
    }
}

/// How an atom's square reduces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Reduction {
    None,
    /// `r^2 -> p`.
    Radical(u64),
    /// `s^2 -> 1 - c^2`, with the id of `c`.
    Sin(AtomId),
}

/// How an atom sorts for display: a class, a name with its digit runs padded, and `cos`
/// before `sin` of one angle.
pub type DisplayKey = (u8, Rc<str>, u8);

#[derive(Default)]
struct Table {
    atoms: Vec<Rc<Atom>>,
    reductions: Vec<Reduction>,
    /// The generation of each slot's atom.
    generations: Vec<u32>,
    /// The generation new atoms get: one more after every release.
    generation: u32,
    /// What a released atom reads as.
    released: Option<Rc<Atom>>,
    ids: FxHashMap<Rc<Atom>, AtomId>,
    /// Each atom's display key, made once: sorting compares keys many times (and printing a
    /// large opaque argument each time took minutes).
    display_keys: Vec<Option<DisplayKey>>,
    /// Each atom's expression, made on first use: the readable forms and the code emitters
    /// turn atoms into expressions tens of thousands of times an expansion.
    exprs: Vec<Option<Expr>>,
}

thread_local! {
    static TABLE: RefCell<Table> = RefCell::new(Table::default());
}

/// The number of atoms interned on this thread (for measuring memory in long-lived hosts).
pub fn atom_count() -> usize {
    TABLE.with(|t| t.borrow().atoms.len())
}

/// A scope whose atoms are released when it ends: every atom interned inside it is dropped
/// from the thread's table. A value made inside that outlives the scope does not change its
/// meaning: its released atoms' ids carry a generation no slot has any more, so they equal no
/// live atom and read as `released_atom`. Scopes nest (they end in the reverse order).
struct AtomScope {
    mark: usize,
}

impl AtomScope {
    /// Marks the table's current end.
    fn enter() -> AtomScope {
        AtomScope { mark: atom_count() }
    }
}

impl Drop for AtomScope {
    fn drop(&mut self) {
        TABLE.with(|t| {
            let mut t = t.borrow_mut();
            // a generation that cannot advance any more keeps its atoms: an id is never reused
            let Some(next) = t.generation.checked_add(1) else {
                return;
            };
            if t.atoms.len() <= self.mark {
                return;
            }
            let gone: Vec<Rc<Atom>> = t.atoms.drain(self.mark..).collect();
            for a in &gone {
                t.ids.remove(a);
            }
            let mark = self.mark;
            t.reductions.truncate(mark);
            t.generations.truncate(mark);
            t.exprs.truncate(mark);
            t.generation = next;
            t.display_keys.truncate(mark);
        });
    }
}

/// Runs `f` and then releases every atom it interned, so that a host which uses the algebra
/// for ever on one thread (a server, a proc-macro) stays bounded. What `f` returns should hold
/// no value of the algebra (text, numbers, `bool`, an [`Expr`] are fine): a [`Poly`] it
/// returns is not wrong, but its new atoms read as `released_atom` and equal nothing live.
pub fn released<T>(f: impl FnOnce() -> T) -> T {
    let _scope = AtomScope::enter();
    f()
}

impl AtomId {
    /// The id of an atom, interned on first use.
    pub fn of(atom: Atom) -> AtomId {
        if let Some(id) = TABLE.with(|t| t.borrow().ids.get(&atom).copied()) {
            return id;
        }
        let reduction = match &atom {
            Atom::Radical(p) => Reduction::Radical(*p),
            Atom::Sin(s) => Reduction::Sin(AtomId::of(Atom::Cos(s.clone()))),
            // a constant angle's sine and cosine (`sin(3/10)`, `sin(pi/5)`): `s^2 = 1 - c^2`
            // holds for any argument
            Atom::Opaque(OpaqueFn::Sin, args) => {
                Reduction::Sin(AtomId::of(Atom::Opaque(OpaqueFn::Cos, args.clone())))
            }
            _ => Reduction::None,
        };
        TABLE.with(|t| {
            let mut t = t.borrow_mut();
            let generation = t.generation;
            let id = AtomId(t.atoms.len() as u32, generation, std::marker::PhantomData);
            let rc = Rc::new(atom);
            t.atoms.push(rc.clone());
            t.reductions.push(reduction);
            t.generations.push(generation);
            t.ids.insert(rc, id);
            id
        })
    }

    /// A number that tells this id apart from every other live one (its slot).
    pub(crate) fn slot_number(self) -> u32 {
        self.0
    }

    /// The slot of a live id, `None` for a released one.
    fn slot(self, t: &Table) -> Option<usize> {
        let i = self.0 as usize;
        (t.generations.get(i) == Some(&self.1)).then_some(i)
    }

    /// Whether the id's atom is still interned (not released).
    pub(crate) fn is_live(self) -> bool {
        TABLE.with(|t| self.slot(&t.borrow()).is_some())
    }

    /// The atom an id stands for (`released_atom` once it has been released).
    pub fn atom(self) -> Rc<Atom> {
        TABLE.with(|t| {
            let mut t = t.borrow_mut();
            match self.slot(&t) {
                Some(i) => t.atoms[i].clone(),
                None => t
                    .released
                    .get_or_insert_with(|| Rc::new(Atom::Sym(Symbol::constant("released_atom"))))
                    .clone(),
            }
        })
    }

    pub(crate) fn reduction(self) -> Reduction {
        TABLE.with(|t| {
            let t = t.borrow();
            self.slot(&t).map_or(Reduction::None, |i| t.reductions[i])
        })
    }

    /// Whether the atom is an opaque function application (outside the canonical class).
    pub fn is_opaque(self) -> bool {
        matches!(*self.atom(), Atom::Opaque(..))
    }

    /// True when the atom is, or contains, the symbol `s`.
    pub fn involves(self, s: &Symbol) -> bool {
        match &*self.atom() {
            Atom::Sym(x) | Atom::Cos(x) | Atom::Sin(x) => x == s,
            Atom::Radical(_) | Atom::Pi => false,
            Atom::Opaque(_, args) => args.iter().any(|a| a.involves(s)),
        }
    }

    /// The atom as an expression.
    pub fn to_expr(self) -> Expr {
        self.kept(|t| &mut t.exprs, AtomId::make_expr)
    }

    /// `make(self)`, made once while the atom's slot is live and kept in the table's `column`
    /// (by live slot only, so a stale id never reads what its slot's next atom keeps).
    fn kept<T: Clone>(
        self,
        column: fn(&mut Table) -> &mut Vec<Option<T>>,
        make: fn(AtomId) -> T,
    ) -> T {
        let known = TABLE.with(|t| {
            let mut t = t.borrow_mut();
            let i = self.slot(&t)?;
            column(&mut t).get(i)?.clone()
        });
        if let Some(value) = known {
            return value;
        }
        let value = make(self);
        TABLE.with(|t| {
            let mut t = t.borrow_mut();
            if let Some(i) = self.slot(&t) {
                let kept = column(&mut t);
                if kept.len() <= i {
                    kept.resize(i + 1, None);
                }
                kept[i] = Some(value.clone());
            }
        });
        value
    }

    fn make_expr(self) -> Expr {
        match &*self.atom() {
            Atom::Sym(s) => Expr::sym(s),
            Atom::Cos(s) => Expr::sym(s).cos(),
            Atom::Sin(s) => Expr::sym(s).sin(),
            Atom::Radical(p) => Expr::sqrt_int(*p as i64),
            Atom::Pi => Expr::pi(),
            Atom::Opaque(f, args) => {
                let args: Vec<Expr> = args.iter().map(Poly::to_expr).collect();
                match f {
                    OpaqueFn::Sin => args[0].sin(),
                    OpaqueFn::Cos => args[0].cos(),
                    OpaqueFn::Recip => args[0].pow(-1),
                    OpaqueFn::Call(func) => Expr::call(*func, args),
                }
            }
        }
    }

    /// A key that orders atoms the way the article writes them: radicals, `pi`, parameters,
    /// lengths, angles, rates, then `c_k` and `s_k` by angle, then opaque atoms. It depends on
    /// content only, so printed output does not depend on the order atoms were made in.
    pub fn display_key(self) -> DisplayKey {
        self.kept(|t| &mut t.display_keys, AtomId::make_display_key)
    }

    fn make_display_key(self) -> DisplayKey {
        match &*self.atom() {
            Atom::Radical(p) => (0, format!("{p:020}").into(), 0),
            Atom::Pi => (1, "".into(), 0),
            Atom::Sym(s) => {
                let rank = match s.kind() {
                    SymbolKind::Constant => 2,
                    SymbolKind::Prismatic => 3,
                    SymbolKind::Revolute => 4,
                    SymbolKind::Rate => 5,
                };
                (rank, natural_key(s.name()).into(), 0)
            }
            Atom::Cos(s) => (6, natural_key(s.name()).into(), 0),
            Atom::Sin(s) => (6, natural_key(s.name()).into(), 1),
            Atom::Opaque(..) => (7, crate::cas::core::print::text(&self.to_expr()).into(), 0),
        }
    }
}

/// Orders `theta2` before `theta10` by padding digit runs.
fn natural_key(name: &str) -> String {
    let mut out = String::new();
    let mut digits = String::new();
    for ch in name.chars() {
        if ch.is_ascii_digit() {
            digits.push(ch);
        } else {
            if !digits.is_empty() {
                out.push_str(&format!("{digits:0>8}"));
                digits.clear();
            }
            out.push(ch);
        }
    }
    if !digits.is_empty() {
        out.push_str(&format!("{digits:0>8}"));
    }
    out
}
