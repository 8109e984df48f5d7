//! The parser's state and the token-level helpers every entry parser uses: expressions,
//! names, keywords and errors at a byte offset.

use super::ast::{
    ChainDecl, Column, DeclError, InverseSource, Joint, LegDecl, Param, PointDecl, RodDecl, Row,
    Spanned, UrdfOrigin,
};
use super::files::FileLoader;
use super::lex::{Tok, Token};
use crate::cas::{canonical, parse, position, CasError, Expr, Symbol, SymbolTable};
use crate::kinematics::Convention;
use std::collections::HashMap;

/// A [`DeclError`] at a byte range of the declaration text.
pub(super) fn error(src: &str, offset: usize, len: usize, message: String) -> DeclError {
    let (line, column) = position(src, offset);
    DeclError {
        offset,
        len: len.max(1),
        line,
        column,
        message,
    }
}

/// The entries of a `chain` item as parsed, before the checks that need all of them.
#[derive(Default)]
pub(super) struct RawChain {
    pub(super) convention: Option<Convention>,
    pub(super) columns: Option<[Column; 4]>,
    pub(super) table: SymbolTable,
    pub(super) roles: HashMap<String, Role>,
    pub(super) consts: HashMap<Symbol, Expr>,
    /// The constants' names where they are declared.
    pub(super) constant_names: Vec<Spanned<String>>,
    pub(super) parameters: Vec<Param>,
    pub(super) joints: Vec<Joint>,
    pub(super) rows: Option<Vec<RawRow>>,
    pub(super) base: Option<Vec<Expr>>,
    pub(super) tool: Option<Vec<Expr>>,
    pub(super) tool_point: Option<[Expr; 3]>,
    pub(super) tool_point_name: Option<String>,
    pub(super) frames: Vec<(Spanned<String>, usize)>,
    pub(super) points: Vec<PointDecl>,
    pub(super) legs: Vec<LegDecl>,
    pub(super) limbs: Vec<RawLimb>,
    pub(super) rods: Vec<RodDecl>,
    /// `coincide { A = B; }`: points held together, one of them on a limb with passive joints.
    pub(super) coincide: Vec<(Spanned<String>, Spanned<String>)>,
    pub(super) active: Option<Vec<Spanned<String>>>,
    pub(super) task: Option<Vec<Spanned<String>>>,
    pub(super) forward_raw: Vec<RawStep>,
    pub(super) inverse_raw: Vec<RawInverse>,
    pub(super) inverse_requested: bool,
    /// Where `solve forward;` names `forward`, when it does.
    pub(super) forward_requested: Option<Spanned<String>>,
    /// The names after `free` in `solve inverse { free ...; }`.
    pub(super) free_raw: Vec<Spanned<String>>,
}

/// A parsed `limb` before its rows are put in the chain's column order.
pub(super) struct RawLimb {
    pub(super) name: Spanned<String>,
    pub(super) from: Spanned<String>,
    pub(super) joints: Vec<Joint>,
    pub(super) rows: Vec<RawRow>,
    pub(super) base: Option<Vec<Expr>>,
    pub(super) frames: Vec<(Spanned<String>, usize)>,
    /// Joints and rows read from a URDF file, when the limb names one.
    pub(super) urdf: Option<UrdfLimbRows>,
}

/// A limb's rows read from its URDF file (cells in `b, theta, a, alpha` order, whatever the
/// chain's columns), where they came from, and the file's joint ranges.
pub(super) struct UrdfLimbRows {
    pub(super) rows: Vec<Row>,
    pub(super) origin: UrdfOrigin,
    pub(super) limits: Vec<(f64, f64)>,
}

/// A parsed `UNKNOWN from ±LEG ...;` before the names are resolved.
pub(super) type RawStep = (Spanned<String>, Vec<(i64, Spanned<String>)>);

/// A parsed inverse step before the names are resolved: unknowns, source, offset.
pub(super) type RawInverse = (Vec<Spanned<String>>, InverseSource, usize);

/// A parsed table row before the columns are put in order: cells, or a fixed transform.
pub(super) type RawRow = Result<Spanned<Vec<Expr>>, Vec<Expr>>;

/// The parser: the declaration text, its tokens, the position and the loader of the files
/// it names.
pub(super) struct Parser<'a> {
    pub(super) src: &'a str,
    pub(super) tokens: Vec<Token>,
    pub(super) pos: usize,
    pub(super) load: FileLoader<'a>,
}

/// What a name in a chain stands for, to reject clashes.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Role {
    Parameter,
    Constant,
    Joint,
    Leg,
    Point,
    Rod,
    Limb,
}

impl Role {
    pub(super) fn describe(self) -> &'static str {
        match self {
            Role::Parameter => "a parameter",
            Role::Constant => "a constant",
            Role::Joint => "a joint",
            Role::Leg => "a leg length",
            Role::Point => "a point",
            Role::Rod => "a rod",
            Role::Limb => "a limb",
        }
    }
}

impl<'a> Parser<'a> {
    pub(super) fn peek(&self) -> &Tok {
        &self.tokens[self.pos].tok
    }
    pub(super) fn here(&self) -> (usize, usize) {
        let t = &self.tokens[self.pos];
        (t.start, t.end - t.start)
    }
    pub(super) fn bump(&mut self) -> &Token {
        let t = &self.tokens[self.pos];
        if self.pos + 1 < self.tokens.len() {
            self.pos += 1;
        }
        t
    }
    pub(super) fn describe(t: &Tok) -> String {
        match t {
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Number(s) => format!("`{s}`"),
            Tok::Punct(c) => format!("`{c}`"),
            Tok::Str(s) => format!("`\"{s}\"`"),
            Tok::End => "the end of the declaration".into(),
        }
    }
    pub(super) fn err_at(&self, offset: usize, len: usize, message: String) -> DeclError {
        error(self.src, offset, len, message)
    }
    /// An error over a name.
    pub(super) fn err_on(&self, name: &Spanned<String>, message: String) -> DeclError {
        self.err_at(name.offset, name.value.len(), message)
    }
    pub(super) fn err_here(&self, expected: &str) -> DeclError {
        let (at, len) = self.here();
        self.err_at(
            at,
            len,
            format!("expected {expected}, found {}", Self::describe(self.peek())),
        )
    }
    pub(super) fn punct(&mut self, c: char) -> Result<(), DeclError> {
        if self.peek() == &Tok::Punct(c) {
            self.bump();
            Ok(())
        } else {
            Err(self.err_here(&format!("`{c}`")))
        }
    }
    pub(super) fn ident(&mut self, expected: &str) -> Result<Spanned<String>, DeclError> {
        match self.peek().clone() {
            Tok::Ident(s) => {
                let offset = self.bump().start;
                Ok(Spanned { value: s, offset })
            }
            _ => Err(self.err_here(expected)),
        }
    }

    /// The source text of an expression: tokens up to a `,`, `;`, `]`, `}` or unmatched `)`
    /// at depth zero.
    pub(super) fn expr_text(&mut self, what: &str) -> Result<(usize, &'a str), DeclError> {
        let start_pos = self.pos;
        let mut depth = 0usize;
        loop {
            match self.peek() {
                Tok::End => break,
                Tok::Punct('(') => depth += 1,
                Tok::Punct(')') if depth == 0 => break,
                Tok::Punct(')') => depth -= 1,
                Tok::Punct(',' | ';' | ']' | '}' | '{' | '[' | ':' | '=') if depth == 0 => break,
                _ => {}
            }
            self.bump();
        }
        if self.pos == start_pos {
            return Err(self.err_here(what));
        }
        let start = self.tokens[start_pos].start;
        let end = self.tokens[self.pos - 1].end;
        Ok((start, &self.src[start..end]))
    }

    pub(super) fn expr(
        &mut self,
        table: &SymbolTable,
        consts: &HashMap<Symbol, Expr>,
        what: &str,
    ) -> Result<Expr, DeclError> {
        let (start, text) = self.expr_text(what)?;
        let e = parse(text, table).map_err(|e| {
            let len = text[e.offset.min(text.len())..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(text.len() - e.offset.min(text.len()));
            let hint = if e.message.starts_with("unknown symbol") {
                "; declare it under `parameters`, `constants` or `joints`"
            } else {
                ""
            };
            self.err_at(start + e.offset, len, format!("{}{hint}", e.message))
        })?;
        let e = if consts.is_empty() { e } else { e.subs(consts) };
        // an expression that is undefined somewhere (`x/(h1 - h1)`) means nothing: refuse it
        // here, at its text, rather than derive from it
        if e.may_divide() {
            if let Err(err @ (CasError::DivisionByZero | CasError::SqrtOfNegative(_))) =
                canonical(&e)
            {
                return Err(self.err_at(start, text.len().max(1), format!("{what}: {err}")));
            }
        }
        Ok(e)
    }

    pub(super) fn chain(&mut self) -> Result<ChainDecl, DeclError> {
        let name = self.ident("the chain's name")?;
        self.chain_name(&name)?;
        self.punct('{')?;
        if self.peek() == &Tok::Ident("urdf".into()) {
            return self.urdf_chain(name);
        }
        let mut raw = RawChain::default();
        loop {
            if self.peek() == &Tok::Punct('}') {
                self.bump();
                break;
            }
            let key = self.ident("an entry (`convention`, `columns`, `parameters`, `constants`, `joints`, `table`, `base`, `tool`, `tool_point`) or `}`")?;
            self.entry(&key, &mut raw)?;
        }
        self.lower(name, raw)
    }

    /// A string literal.
    pub(super) fn string(&mut self, expected: &str) -> Result<Spanned<String>, DeclError> {
        match self.peek().clone() {
            Tok::Str(s) => {
                let offset = self.bump().start;
                Ok(Spanned { value: s, offset })
            }
            _ => Err(self.err_here(expected)),
        }
    }

    /// `KEY: "value"`.
    pub(super) fn string_entry(&mut self, key: &str) -> Result<Spanned<String>, DeclError> {
        let k = self.ident(&format!("`{key}`"))?;
        if k.value != key {
            return Err(self.err_on(&k, format!("expected `{key}`, found `{}`", k.value)));
        }
        self.punct(':')?;
        self.string(&format!("the {key} as a string (`\"...\"`)"))
    }

    pub(super) fn keyword(&mut self, word: &str) -> Result<(), DeclError> {
        let kw = self.ident(&format!("`{word}`"))?;
        if kw.value != word {
            return Err(self.err_on(&kw, format!("expected `{word}`, found `{}`", kw.value)));
        }
        Ok(())
    }

    pub(super) fn declare(
        &self,
        roles: &mut HashMap<String, Role>,
        n: &Spanned<String>,
        role: Role,
    ) -> Result<(), DeclError> {
        self.rust_name(n)?;
        if let Some(prev) = roles.get(&n.value) {
            let what = if *prev == role && role == Role::Joint {
                format!("joint `{}` is declared twice", n.value)
            } else {
                format!("`{}` is already declared as {}", n.value, prev.describe())
            };
            return Err(self.err_on(n, what));
        }
        roles.insert(n.value.clone(), role);
        Ok(())
    }

    /// An error at `n` when it cannot name a parameter, constant, joint, leg, point or frame
    /// (see `names`).
    pub(super) fn rust_name(&self, n: &Spanned<String>) -> Result<(), DeclError> {
        match super::names::refused(&n.value) {
            Some(why) => Err(self.err_on(n, why)),
            None => Ok(()),
        }
    }

    /// An error at `n` when it cannot name a chain (see `names`).
    pub(super) fn chain_name(&self, n: &Spanned<String>) -> Result<(), DeclError> {
        match super::names::refused_chain(&n.value) {
            Some(why) => Err(self.err_on(n, why)),
            None => Ok(()),
        }
    }
}
