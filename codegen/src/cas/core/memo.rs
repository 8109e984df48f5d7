//! Forms kept for the rest of one expansion: an expansion shows the same polynomial in its
//! formulas, its code and its solvers (the hybrid's 415 displays are of 113 polynomials), its
//! code takes the sine and cosine of a few angles hundreds of times (350 calls, 5 angles), and
//! every formula and function names the same few symbols.
//!
//! The forms hold atoms, which are valid only until the expansion releases them, so they are
//! kept in a scope ([`with_expansion_memo`]) and dropped when it ends, by return or by
//! unwinding: a long-lived host keeps none.

use crate::cas::core::expr::Expr;
use crate::cas::core::poly::Poly;
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::rc::Rc;

#[derive(Default)]
struct Memo {
    displays: FxHashMap<Poly, Expr>,
    sin_cos: FxHashMap<Poly, (Poly, Poly)>,
    names: FxHashMap<NameForm, FxHashMap<String, Rc<str>>>,
}

/// How a symbol's name is written.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum NameForm {
    /// In the article's notation, as text or LaTeX, of a rate (`_dot`) or not.
    Notation { latex: bool, rate: bool },
}

thread_local! {
    static MEMO: RefCell<Option<Memo>> = const { RefCell::new(None) };
}

/// Runs `f` with the forms it makes kept for reuse until it ends.
pub fn with_expansion_memo<T>(f: impl FnOnce() -> T) -> T {
    struct Restore(Option<Memo>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let previous = self.0.take();
            MEMO.with(|m| *m.borrow_mut() = previous);
        }
    }
    let previous = MEMO.with(|m| m.borrow_mut().replace(Memo::default()));
    let _restore = Restore(previous);
    f()
}

/// The display form of `p` made earlier in the scope.
pub(crate) fn display_of(p: &Poly) -> Option<Expr> {
    MEMO.with(|m| m.borrow().as_ref().and_then(|m| m.displays.get(p).cloned()))
}

/// Keeps `p`'s display form (outside a scope, nothing is kept).
pub(crate) fn keep_display(p: &Poly, e: &Expr) {
    MEMO.with(|m| {
        if let Some(m) = m.borrow_mut().as_mut() {
            m.displays.insert(p.clone(), e.clone());
        }
    });
}

/// The canonical `(sin x, cos x)` of an angle `x` made earlier in the scope, unless a scope
/// nested in it has released one of their atoms since (a key's own atoms cannot be stale: a
/// released id equals no live one).
pub(crate) fn sin_cos_of(x: &Poly) -> Option<(Poly, Poly)> {
    let found = MEMO.with(|m| m.borrow().as_ref().and_then(|m| m.sin_cos.get(x).cloned()))?;
    let live = |p: &Poly| p.atoms().iter().all(|a| a.is_live());
    (live(&found.0) && live(&found.1)).then_some(found)
}

/// Keeps the canonical `(sin x, cos x)` of `x`.
pub(crate) fn keep_sin_cos(x: &Poly, sin_cos: &(Poly, Poly)) {
    MEMO.with(|m| {
        if let Some(m) = m.borrow_mut().as_mut() {
            m.sin_cos.insert(x.clone(), sin_cos.clone());
        }
    });
}

/// `name` written in `form`: made by `make` the first time in the scope (outside a scope,
/// every time). Shared, so that printing a name does not copy it.
pub(crate) fn name_text(form: NameForm, name: &str, make: impl FnOnce() -> String) -> Rc<str> {
    let kept = MEMO.with(|m| {
        m.borrow()
            .as_ref()
            .and_then(|m| m.names.get(&form)?.get(name).cloned())
    });
    if let Some(text) = kept {
        return text;
    }
    let text: Rc<str> = make().into();
    MEMO.with(|m| {
        if let Some(m) = m.borrow_mut().as_mut() {
            m.names
                .entry(form)
                .or_default()
                .insert(name.to_string(), text.clone());
        }
    });
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cas::{released, Symbol};

    /// Forms are kept only inside a scope, are gone after it, and a sine whose atoms a nested
    /// scope released is not handed out again.
    #[test]
    fn forms_live_as_long_as_their_scope_and_their_atoms() {
        let x = Poly::sym(&Symbol::revolute("q1"));
        let sc = (
            Poly::sin_of(&Symbol::revolute("q1")),
            Poly::cos_of(&Symbol::revolute("q1")),
        );
        keep_sin_cos(&x, &sc);
        assert!(sin_cos_of(&x).is_none(), "kept outside a scope");
        with_expansion_memo(|| {
            keep_sin_cos(&x, &sc);
            assert_eq!(sin_cos_of(&x), Some(sc.clone()));
            // an angle and its sine made and released inside a nested scope
            let y = Poly::sym(&Symbol::revolute("q1"));
            let stale = released(|| {
                let s = Poly::sin_of(&Symbol::revolute("fresh_angle"));
                keep_sin_cos(&y, &(s.clone(), s.clone()));
                s
            });
            assert!(!stale.atoms().iter().all(|a| a.is_live()));
            assert!(sin_cos_of(&y).is_none(), "a released atom handed out");
        });
        assert!(sin_cos_of(&x).is_none(), "kept past its scope");
    }
}
