use std::fmt;
use std::rc::Rc;

/// What a symbol stands for. The kind decides time dependence and how code treats it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SymbolKind {
    /// A design parameter, constant in time (`L1`, `h2`).
    Constant,
    /// A revolute joint angle (`theta1`).
    Revolute,
    /// A prismatic joint length (`L4`).
    Prismatic,
    /// The time derivative of another symbol (`theta1_dot`).
    Rate,
}

/// A named symbol. Two symbols are the same when name and kind are.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Symbol {
    name: Rc<str>,
    kind: SymbolKind,
}

impl Symbol {
    /// A symbol of the given kind.
    pub fn new(name: &str, kind: SymbolKind) -> Symbol {
        Symbol {
            name: Rc::from(name),
            kind,
        }
    }
    /// A design parameter or constant.
    pub fn constant(name: &str) -> Symbol {
        Symbol::new(name, SymbolKind::Constant)
    }
    /// A revolute joint variable (an angle).
    pub fn revolute(name: &str) -> Symbol {
        Symbol::new(name, SymbolKind::Revolute)
    }
    /// A prismatic joint variable (a length).
    pub fn prismatic(name: &str) -> Symbol {
        Symbol::new(name, SymbolKind::Prismatic)
    }
    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The kind.
    pub fn kind(&self) -> SymbolKind {
        self.kind
    }
    /// The symbol of this symbol's time derivative, `name_dot`.
    pub fn rate(&self) -> Symbol {
        Symbol::new(&format!("{}_dot", self.name), SymbolKind::Rate)
    }
    /// Joint variables depend on time; parameters do not.
    pub fn is_joint(&self) -> bool {
        matches!(self.kind, SymbolKind::Revolute | SymbolKind::Prismatic)
    }
}

impl fmt::Debug for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)
    }
}
