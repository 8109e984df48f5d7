//! The declaration grammar. One text syntax serves model files and the `dh_chain!` macro (whose
//! tokens are printed into it); every error carries the byte offset of the offending text.
//!
//! ```text
//! chain Puma560 {
//!     convention: distal;                 // or proximal
//!     columns: theta, d, a, alpha;        // any order of b (or d), theta, a, alpha
//!     parameters { a2 = 0.4318, d4 }      // symbolic, supplied at run time; defaults optional
//!     constants { half = 1/2 }            // folded into the formulas; a value is required
//!     joints { revolute q1, q2, q3; prismatic d3; }
//!     table {
//!         q1, 0, 0, pi/2;
//!         fixed: roty(-pi/3);             // a constant transform between rows
//!         ...
//!     }
//!     base: trans(0, 0, 0.5) * rotz(pi/2);   // optional fixed transforms
//!     tool: trans(0, 0, 0.1);
//!     tool_point flange: [0, 0, 0.05];       // optional (named) point in the last frame
//! }
//! ```

use crate::cas::{canonical, parse, position, CasError, Expr, Symbol, SymbolKind, SymbolTable};
use crate::kinematics::Convention;
use std::collections::HashMap;
use std::fmt;

/// The size limits of a declaration (beyond them, derivation time and memory grow past what a
/// build step should spend; the algebra's own limits are in `cas::limits`).
pub mod limits {
    /// Largest declaration text, in bytes.
    pub const MAX_SOURCE: usize = 1 << 20;
    /// Most joints in one chain.
    pub const MAX_JOINTS: usize = 12;
    /// Most table elements (D-H rows and fixed transforms) in one chain.
    pub const MAX_ROWS: usize = 24;
    /// The work budget (term products) of the search for an arm's closed-form inverse, within
    /// its chain's: an arm that does not fit has no inverse rather than no code.
    pub const MAX_ARM_INVERSE_WORK: u64 = 1_000_000;
}

/// Names Rust accepts in no identifier position, not even as raw identifiers.
const RESERVED: [&str; 5] = ["self", "Self", "super", "crate", "_"];

/// The names of the rows of the twist `[omega; v]`, as `task { ... }` and `DET_ROWS` say them.
pub const TWIST_ROWS: [&str; 6] = ["wx", "wy", "wz", "vx", "vy", "vz"];

/// The row of the twist `[omega; v]` a task component names.
pub fn task_row(name: &str) -> Option<usize> {
    TWIST_ROWS.iter().position(|r| *r == name)
}

/// A value with the byte offset where it was declared.
#[derive(Clone, Debug)]
pub struct Spanned<T> {
    /// The value.
    pub value: T,
    /// Byte offset in the declaration text.
    pub offset: usize,
}

/// A D-H column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    /// Offset along z (`b` in the article, `d` elsewhere).
    B,
    /// Rotation about z.
    Theta,
    /// Length along x.
    A,
    /// Twist about x.
    Alpha,
}

/// A design parameter, supplied at run time.
#[derive(Clone, Debug)]
pub struct Param {
    /// Its symbol.
    pub symbol: Symbol,
    /// Its declared default, if any.
    pub default: Option<f64>,
    /// Where it is declared.
    pub offset: usize,
}

/// A joint variable.
#[derive(Clone, Debug)]
pub struct Joint {
    /// Its symbol (revolute or prismatic).
    pub symbol: Symbol,
    /// Where it is declared.
    pub offset: usize,
}

/// One `chain` item.
#[derive(Clone, Debug)]
pub struct ChainDecl {
    /// The chain's name.
    pub name: Spanned<String>,
    /// Distal or proximal D-H.
    pub convention: Convention,
    /// The order of the table's columns.
    pub columns: [Column; 4],
    /// The design parameters.
    pub parameters: Vec<Param>,
    /// The joints, in declaration order.
    pub joints: Vec<Joint>,
    /// D-H rows (cells in `b, theta, a, alpha` order, constants substituted) and fixed
    /// transforms between them.
    pub rows: Vec<Row>,
    /// A fixed transform before the first row (row-major 4x4).
    pub base: Option<Vec<Expr>>,
    /// A fixed transform after the last row.
    pub tool: Option<Vec<Expr>>,
    /// A point in the last frame whose velocity the Jacobian gives.
    pub tool_point: Option<[Expr; 3]>,
    /// The tool point's name (`tool_point NAME: [...]`).
    pub tool_point_name: Option<String>,
    /// Named frames: `frame NAME;` in the table names the frame after the elements before it.
    pub frames: Vec<(Spanned<String>, usize)>,
    /// Points fixed in frames (closed-loop mechanisms).
    pub points: Vec<PointDecl>,
    /// Legs: a distance between two points with its actuated length.
    pub legs: Vec<LegDecl>,
    /// The active joints (chain joints or leg lengths), in the order of the active vector.
    pub active: Vec<Spanned<Symbol>>,
    /// The rows of the end body's twist `[wx, wy, wz, vx, vy, vz]` the mechanism controls
    /// (`task { wx, wy, wz }`), when declared; else the rows that do not vanish identically.
    pub task: Option<Vec<Spanned<usize>>>,
    /// The declared order of the forward solution: each unknown from a sum or difference of
    /// leg constraints.
    pub forward: Vec<SolveStep>,
    /// The declared order of the inverse solution.
    pub inverse: Vec<InverseStepDecl>,
    /// `solve inverse;`: the closed-form inverse found from the table, an error where the
    /// table does not decouple (without it, a six-joint arm gets it where it exists).
    pub inverse_requested: bool,
    /// Each joint's range, where the declaration gives them (a URDF's limits).
    pub limits: Option<Vec<(f64, f64)>>,
    /// Where the chain came from a URDF file: the file and the angles snapped.
    pub urdf: Option<UrdfOrigin>,
}

/// A chain read from a URDF file: which, and what was snapped.
#[derive(Clone, Debug)]
pub struct UrdfOrigin {
    /// The file as the declaration names it, with the base and tip links.
    pub file: String,
    /// `base` and `tip` links.
    pub links: (String, String),
    /// Each angle snapped to a multiple of `pi/12`, one line each.
    pub snaps: Vec<String>,
}

/// What an inverse step reads from the given end transform.
#[derive(Clone, Debug)]
pub enum InverseSource {
    /// The rotation part of the end transform.
    Orientation,
    /// The translation of the end frame seen from the named frame.
    Translation(Spanned<String>),
}

/// `theta2, theta3 from orientation;`, `theta1 from orientation;` or
/// `theta4, theta5, L4 from translation F4u;`.
#[derive(Clone, Debug)]
pub struct InverseStepDecl {
    /// The joints the step yields.
    pub unknowns: Vec<Spanned<Symbol>>,
    /// What it reads from the given transform.
    pub source: InverseSource,
    /// Where the step starts (for errors found while deriving it).
    pub offset: usize,
}

/// `UNKNOWN from L5 + L6;`: solve the sum of those legs' constraints for `UNKNOWN`.
#[derive(Clone, Debug)]
pub struct SolveStep {
    pub unknown: Spanned<Symbol>,
    /// `(sign, leg length)` of each constraint in the combination.
    pub legs: Vec<(i64, Spanned<Symbol>)>,
}

/// `NAME in FRAME = [x, y, z];`
#[derive(Clone, Debug)]
pub struct PointDecl {
    pub name: Spanned<String>,
    /// `base`, `end` or a frame named in the table.
    pub frame: Spanned<String>,
    pub coords: [Expr; 3],
}

/// `LENGTH = TO - FROM;`: the leg vector from point `from` to point `to`, of length `length`.
#[derive(Clone, Debug)]
pub struct LegDecl {
    pub length: Symbol,
    pub to: Spanned<String>,
    pub from: Spanned<String>,
    pub offset: usize,
}

/// A row of a table.
#[derive(Clone, Debug)]
pub enum Row {
    /// A D-H row, cells in `b, theta, a, alpha` order.
    Dh(Spanned<[Expr; 4]>),
    /// `fixed: roty(-pi/3);`, a constant transform (row-major 4x4).
    Fixed(Vec<Expr>),
}

/// A whole declaration (a model file or a macro invocation).
#[derive(Clone, Debug)]
pub struct Declaration {
    /// The chains, in order.
    pub chains: Vec<ChainDecl>,
}

/// A declaration error: where and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeclError {
    /// Byte offset of the offending text.
    pub offset: usize,
    /// Byte length of the offending text (at least 1).
    pub len: usize,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for DeclError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

impl std::error::Error for DeclError {}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Number(String),
    Punct(char),
    /// A `"..."` string (a file name), without its quotes.
    Str(String),
    End,
}

struct Token {
    tok: Tok,
    start: usize,
    end: usize,
}

fn lex(src: &str) -> Result<Vec<Token>, (usize, String)> {
    let bytes: Vec<(usize, char)> = src.char_indices().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let end_of = |k: usize| bytes.get(k).map_or(src.len(), |b| b.0);
    while i < bytes.len() {
        let (at, c) = bytes[i];
        if c.is_whitespace() {
            i += 1;
        } else if c == '/' && bytes.get(i + 1).is_some_and(|b| b.1 == '/') {
            while i < bytes.len() && bytes[i].1 != '\n' {
                i += 1;
            }
        } else if c.is_alphabetic() || c == '_' {
            while i < bytes.len() && (bytes[i].1.is_alphanumeric() || bytes[i].1 == '_') {
                i += 1;
            }
            out.push(Token {
                tok: Tok::Ident(src[at..end_of(i)].to_string()),
                start: at,
                end: end_of(i),
            });
        } else if c.is_ascii_digit() || c == '.' {
            while i < bytes.len() && (bytes[i].1.is_ascii_alphanumeric() || bytes[i].1 == '.') {
                i += 1;
            }
            out.push(Token {
                tok: Tok::Number(src[at..end_of(i)].to_string()),
                start: at,
                end: end_of(i),
            });
        } else if c == '"' {
            let body = i + 1;
            i = body;
            while i < bytes.len() && bytes[i].1 != '"' && bytes[i].1 != '\n' {
                i += 1;
            }
            if bytes.get(i).map(|b| b.1) != Some('"') {
                return Err((at, "a string without its closing `\"`".into()));
            }
            out.push(Token {
                tok: Tok::Str(src[end_of(body)..end_of(i)].to_string()),
                start: at,
                end: end_of(i + 1),
            });
            i += 1;
        } else if "{}[]();:,=*/+-^√π·".contains(c) {
            i += 1;
            out.push(Token {
                tok: Tok::Punct(c),
                start: at,
                end: end_of(i),
            });
        } else {
            return Err((at, format!("unexpected character `{c}`")));
        }
    }
    out.push(Token {
        tok: Tok::End,
        start: src.len(),
        end: src.len(),
    });
    Ok(out)
}

/// Reads a file a declaration names (a URDF file), by the name written in the declaration.
pub type FileLoader<'a> = &'a dyn Fn(&str) -> Result<String, String>;

/// Reads files relative to the current directory.
pub fn read_relative_to(dir: &std::path::Path) -> impl Fn(&str) -> Result<String, String> + '_ {
    move |name: &str| {
        let path = dir.join(name);
        let meta = std::fs::metadata(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        if meta.len() > limits::MAX_SOURCE as u64 * 16 {
            return Err(format!(
                "{} is {} bytes long; at most {} are read",
                path.display(),
                meta.len(),
                limits::MAX_SOURCE * 16
            ));
        }
        std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// Parses a declaration; a URDF file it names is read relative to the current directory.
pub fn parse_declaration(src: &str) -> Result<Declaration, DeclError> {
    parse_declaration_with(src, &read_relative_to(std::path::Path::new(".")))
}

/// Parses a declaration, reading the files it names with `load`.
pub fn parse_declaration_with(src: &str, load: FileLoader<'_>) -> Result<Declaration, DeclError> {
    if src.len() > limits::MAX_SOURCE {
        return Err(error(
            src,
            0,
            1,
            format!(
                "the declaration is {} bytes long; at most {} are accepted",
                src.len(),
                limits::MAX_SOURCE
            ),
        ));
    }
    let tokens = lex(src).map_err(|(at, m)| error(src, at, 1, m))?;
    let mut p = Parser {
        src,
        tokens,
        pos: 0,
        load,
    };
    let mut chains: Vec<ChainDecl> = Vec::new();
    while p.peek() != &Tok::End {
        let kw = p.ident("`chain`")?;
        if kw.value != "chain" {
            return Err(p.err_at(
                kw.offset,
                kw.value.len(),
                format!("expected `chain`, found `{}`", kw.value),
            ));
        }
        let c = p.chain()?;
        if chains.iter().any(|x| x.name.value == c.name.value) {
            return Err(p.err_on(
                &c.name,
                format!("chain `{}` is declared twice", c.name.value),
            ));
        }
        chains.push(c);
    }
    if chains.is_empty() {
        return Err(error(src, 0, 1, "the declaration has no `chain`".into()));
    }
    Ok(Declaration { chains })
}

fn error(src: &str, offset: usize, len: usize, message: String) -> DeclError {
    let (line, column) = position(src, offset);
    DeclError {
        offset,
        len: len.max(1),
        line,
        column,
        message,
    }
}

/// A parsed `UNKNOWN from ±LEG ...;` before the names are resolved.
/// The entries of a `chain` item as parsed, before the checks that need all of them.
#[derive(Default)]
struct RawChain {
    convention: Option<Convention>,
    columns: Option<[Column; 4]>,
    table: SymbolTable,
    roles: HashMap<String, Role>,
    consts: HashMap<Symbol, Expr>,
    parameters: Vec<Param>,
    joints: Vec<Joint>,
    rows: Option<Vec<RawRow>>,
    base: Option<Vec<Expr>>,
    tool: Option<Vec<Expr>>,
    tool_point: Option<[Expr; 3]>,
    tool_point_name: Option<String>,
    frames: Vec<(Spanned<String>, usize)>,
    points: Vec<PointDecl>,
    legs: Vec<LegDecl>,
    active: Option<Vec<Spanned<String>>>,
    task: Option<Vec<Spanned<String>>>,
    forward_raw: Vec<RawStep>,
    inverse_raw: Vec<RawInverse>,
    inverse_requested: bool,
}

type RawStep = (Spanned<String>, Vec<(i64, Spanned<String>)>);

/// A parsed inverse step before the names are resolved: unknowns, source, offset.
type RawInverse = (Vec<Spanned<String>>, InverseSource, usize);

/// A parsed table row before the columns are put in order: cells, or a fixed transform.
type RawRow = Result<Spanned<Vec<Expr>>, Vec<Expr>>;

struct Parser<'a> {
    src: &'a str,
    tokens: Vec<Token>,
    pos: usize,
    load: FileLoader<'a>,
}

/// What a name in a chain stands for, to reject clashes.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    Parameter,
    Constant,
    Joint,
    Leg,
    Point,
}

impl Role {
    fn describe(self) -> &'static str {
        match self {
            Role::Parameter => "a parameter",
            Role::Constant => "a constant",
            Role::Joint => "a joint",
            Role::Leg => "a leg length",
            Role::Point => "a point",
        }
    }
}

impl<'a> Parser<'a> {
    fn peek(&self) -> &Tok {
        &self.tokens[self.pos].tok
    }
    fn here(&self) -> (usize, usize) {
        let t = &self.tokens[self.pos];
        (t.start, t.end - t.start)
    }
    fn bump(&mut self) -> &Token {
        let t = &self.tokens[self.pos];
        if self.pos + 1 < self.tokens.len() {
            self.pos += 1;
        }
        t
    }
    fn describe(t: &Tok) -> String {
        match t {
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Number(s) => format!("`{s}`"),
            Tok::Punct(c) => format!("`{c}`"),
            Tok::Str(s) => format!("`\"{s}\"`"),
            Tok::End => "the end of the declaration".into(),
        }
    }
    fn err_at(&self, offset: usize, len: usize, message: String) -> DeclError {
        error(self.src, offset, len, message)
    }
    /// An error over a name.
    fn err_on(&self, name: &Spanned<String>, message: String) -> DeclError {
        self.err_at(name.offset, name.value.len(), message)
    }
    fn err_here(&self, expected: &str) -> DeclError {
        let (at, len) = self.here();
        self.err_at(
            at,
            len,
            format!("expected {expected}, found {}", Self::describe(self.peek())),
        )
    }
    fn punct(&mut self, c: char) -> Result<(), DeclError> {
        if self.peek() == &Tok::Punct(c) {
            self.bump();
            Ok(())
        } else {
            Err(self.err_here(&format!("`{c}`")))
        }
    }
    fn ident(&mut self, expected: &str) -> Result<Spanned<String>, DeclError> {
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
    fn expr_text(&mut self, what: &str) -> Result<(usize, &'a str), DeclError> {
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

    fn expr(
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

    fn chain(&mut self) -> Result<ChainDecl, DeclError> {
        let name = self.ident("the chain's name")?;
        self.rust_name(&name)?;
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
    fn string(&mut self, expected: &str) -> Result<Spanned<String>, DeclError> {
        match self.peek().clone() {
            Tok::Str(s) => {
                let offset = self.bump().start;
                Ok(Spanned { value: s, offset })
            }
            _ => Err(self.err_here(expected)),
        }
    }

    /// `KEY: "value"`.
    fn string_entry(&mut self, key: &str) -> Result<Spanned<String>, DeclError> {
        let k = self.ident(&format!("`{key}`"))?;
        if k.value != key {
            return Err(self.err_on(&k, format!("expected `{key}`, found `{}`", k.value)));
        }
        self.punct(':')?;
        self.string(&format!("the {key} as a string (`\"...\"`)"))
    }

    /// A chain read from a URDF file: `urdf: "arm.urdf", base: "base_link", tip: "tool0";`,
    /// then optionally `snap: 0.0001;` (angles within that many radians of a multiple of
    /// `pi/12` become it) and `solve inverse;`.
    fn urdf_chain(&mut self, name: Spanned<String>) -> Result<ChainDecl, DeclError> {
        let file = self.string_entry("urdf")?;
        self.punct(',')?;
        let base = self.string_entry("base")?;
        self.punct(',')?;
        let tip = self.string_entry("tip")?;
        self.punct(';')?;
        let (mut snap, mut inverse_requested) = (None, false);
        loop {
            if self.peek() == &Tok::Punct('}') {
                self.bump();
                break;
            }
            let key =
                self.ident("`snap`, `solve inverse;` or `}` (a URDF chain's table is the file's)")?;
            match key.value.as_str() {
                "snap" => {
                    self.dup(&key, snap.is_some())?;
                    self.punct(':')?;
                    let (at, len) = self.here();
                    let tol = match self.peek().clone() {
                        Tok::Number(n) => n.parse::<f64>().ok().filter(|t| (0.0..0.1).contains(t)),
                        _ => None,
                    };
                    let Some(tol) = tol else {
                        return Err(self.err_at(at, len, "expected a tolerance in radians below 0.1 (`snap: 0.0001;`)".into()));
                    };
                    self.bump();
                    self.punct(';')?;
                    snap = Some(tol);
                }
                "solve" => {
                    let kind = self.ident("`inverse`")?;
                    if kind.value != "inverse" || self.peek() != &Tok::Punct(';') {
                        return Err(self.err_on(&kind, "a URDF chain takes `solve inverse;` (the closed-form inverse, found from its joints)".into()));
                    }
                    self.dup(&kind, inverse_requested)?;
                    self.bump();
                    inverse_requested = true;
                }
                other => {
                    return Err(self.err_on(&key, format!("unknown entry `{other}` of a URDF chain: expected `snap` or `solve inverse;` (its joints and table come from the file)")))
                }
            }
        }
        let at_file =
            |p: &Self, message: String| p.err_at(file.offset, file.value.len() + 2, message);
        let text = (self.load)(&file.value)
            .map_err(|e| at_file(self, format!("cannot read the URDF file: {e}")))?;
        let chain = super::urdf::urdf_chain(&text, &base.value, &tip.value, snap, file.offset)
            .map_err(|e| at_file(self, format!("{}: {e}", file.value)))?;
        if chain.joints.len() > limits::MAX_JOINTS || chain.rows.len() > limits::MAX_ROWS {
            return Err(at_file(self, format!(
                "{}: {} joints and {} table elements between `{}` and `{}`; a chain has at most {} and {}",
                file.value, chain.joints.len(), chain.rows.len(), base.value, tip.value, limits::MAX_JOINTS, limits::MAX_ROWS
            )));
        }
        for j in &chain.joints {
            if j.symbol.name() == name.value {
                return Err(at_file(
                    self,
                    format!("joint `{}` has the chain's name", j.symbol.name()),
                ));
            }
        }
        Ok(ChainDecl {
            name,
            convention: Convention::Distal,
            columns: [Column::B, Column::Theta, Column::A, Column::Alpha],
            parameters: Vec::new(),
            joints: chain.joints,
            rows: chain.rows,
            base: None,
            tool: chain.tool,
            tool_point: None,
            tool_point_name: None,
            frames: Vec::new(),
            points: Vec::new(),
            legs: Vec::new(),
            active: Vec::new(),
            task: None,
            forward: Vec::new(),
            inverse: Vec::new(),
            inverse_requested,
            limits: Some(chain.limits),
            urdf: Some(UrdfOrigin {
                file: file.value,
                links: (base.value, tip.value),
                snaps: chain.snaps,
            }),
        })
    }

    /// One entry of a `chain` item (`convention: ...;`, `table { ... }`, ...) into `raw`.
    fn entry(&mut self, key: &Spanned<String>, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            convention,
            table,
            consts,
            base,
            tool,
            tool_point,
            tool_point_name,
            active,
            forward_raw,
            inverse_raw,
            inverse_requested,
            ..
        } = raw;
        match key.value.as_str() {
            "convention" => {
                self.dup(key, convention.is_some())?;
                self.punct(':')?;
                let v = self.ident("`distal` or `proximal`")?;
                *convention = Some(match v.value.as_str() {
                    "distal" | "classical" | "standard" => Convention::Distal,
                    "proximal" | "modified" => Convention::Proximal,
                    other => {
                        return Err(self.err_at(
                            v.offset,
                            other.len(),
                            format!("unknown convention `{other}`: expected `distal` (classical) or `proximal` (modified)"),
                        ))
                    }
                });
                self.punct(';')?;
            }
            "columns" => self.columns_entry(key, raw)?,
            "parameters" | "constants" => self.values_entry(key, raw)?,
            "joints" => self.joints_entry(raw)?,
            "table" => self.table_entry(key, raw)?,
            "base" | "tool" => {
                self.dup(key, if key.value == "base" { base.is_some() } else { tool.is_some() })?;
                self.punct(':')?;
                let t = self.transform(table, consts)?;
                self.punct(';')?;
                if key.value == "base" {
                    *base = Some(t);
                } else {
                    *tool = Some(t);
                }
            }
            "points" => self.points_entry(raw)?,
            "legs" => self.legs_entry(raw)?,
            "active" => {
                self.dup(key, active.is_some())?;
                self.punct('{')?;
                let mut list = Vec::new();
                while self.peek() != &Tok::Punct('}') {
                    list.push(self.ident("a joint or leg length")?);
                    if self.peek() == &Tok::Punct(',') {
                        self.bump();
                    } else {
                        break;
                    }
                }
                self.punct('}')?;
                *active = Some(list);
            }
            "task" => self.task_entry(key, raw)?,
            "solve" => {
                let kind = self.ident("`forward` or `inverse`")?;
                match kind.value.as_str() {
                    "forward" => self.forward_block(forward_raw)?,
                    "inverse" if self.peek() == &Tok::Punct(';') => {
                        // `solve inverse;`: the closed-form inverse, found from the table
                        self.dup(&kind, *inverse_requested)?;
                        self.bump();
                        *inverse_requested = true;
                    }
                    "inverse" => self.inverse_block(inverse_raw)?,
                    other => {
                        return Err(self.err_on(
                            &kind,
                            format!("expected `forward` or `inverse`, found `{other}`"),
                        ))
                    }
                }
            }
            "tool_point" => {
                self.dup(key, tool_point.is_some())?;
                // an optional name: `tool_point end_effector: [...]`
                if let Tok::Ident(_) = self.peek() {
                    *tool_point_name = Some(self.ident("a name")?.value);
                }
                self.punct(':')?;
                self.punct('[')?;
                let x = self.expr(table, consts, "a coordinate")?;
                self.punct(',')?;
                let y = self.expr(table, consts, "a coordinate")?;
                self.punct(',')?;
                let z = self.expr(table, consts, "a coordinate")?;
                self.punct(']')?;
                self.punct(';')?;
                *tool_point = Some([x, y, z]);
            }
            other => {
                return Err(self.err_at(key.offset, other.len(), format!("unknown entry `{other}`: expected `convention`, `columns`, `parameters`, `constants`, `joints`, `table`, `base`, `tool`, `tool_point`, `points`, `legs`, `active`, `task` or `solve`")))
            }
        }
        Ok(())
    }

    /// An error at `key` when its entry was already given.
    fn dup(&self, key: &Spanned<String>, seen: bool) -> Result<(), DeclError> {
        if seen {
            Err(self.err_at(
                key.offset,
                key.value.len(),
                format!("`{}` is given twice", key.value),
            ))
        } else {
            Ok(())
        }
    }

    /// `columns: b, theta, a, alpha;`.
    fn columns_entry(
        &mut self,
        key: &Spanned<String>,
        raw: &mut RawChain,
    ) -> Result<(), DeclError> {
        let RawChain { columns, .. } = raw;
        self.dup(key, columns.is_some())?;
        self.punct(':')?;
        let mut cols = Vec::new();
        loop {
            let c = self.ident("a column name (`b`, `d`, `theta`, `a`, `alpha`)")?;
            let col = match c.value.as_str() {
                "b" | "d" => Column::B,
                "theta" => Column::Theta,
                "a" => Column::A,
                "alpha" => Column::Alpha,
                other => {
                    return Err(self.err_at(
                        c.offset,
                        other.len(),
                        format!(
                        "unknown column `{other}`: expected `b` (or `d`), `theta`, `a` or `alpha`"
                    ),
                    ))
                }
            };
            if cols.contains(&col) {
                return Err(self.err_on(&c, format!("column `{}` is named twice", c.value)));
            }
            cols.push(col);
            if self.peek() == &Tok::Punct(',') {
                self.bump();
            } else {
                break;
            }
        }
        if cols.len() != 4 {
            return Err(self.err_on(key, format!("`columns` names {} columns; a D-H table has 4 (b, theta, a, alpha in any order)", cols.len())));
        }
        *columns = Some([cols[0], cols[1], cols[2], cols[3]]);
        self.punct(';')?;
        Ok(())
    }

    /// `parameters { ... }` or `constants { ... }`.
    fn values_entry(&mut self, key: &Spanned<String>, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            table,
            roles,
            consts,
            parameters,
            ..
        } = raw;
        let is_param = key.value == "parameters";
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let n = self.ident("a name")?;
            self.declare(
                roles,
                &n,
                if is_param {
                    Role::Parameter
                } else {
                    Role::Constant
                },
            )?;
            let value = if self.peek() == &Tok::Punct('=') {
                self.bump();
                let e = self.expr(&SymbolTable::new(), &HashMap::new(), "a value")?;
                let v = canonical(&e)
                    .ok()
                    .filter(|p| p.is_constant() || !p.has_opaque())
                    .and_then(|p| p.eval(&|_| None).ok())
                    .filter(|v| v.is_finite());
                match v {
                    Some(v) => Some((e, v)),
                    None => {
                        return Err(self.err_on(
                            &n,
                            format!("the value of `{}` is not a finite number", n.value),
                        ))
                    }
                }
            } else {
                None
            };
            let sym = Symbol::constant(&n.value);
            if is_param {
                table.insert(sym.clone());
                parameters.push(Param {
                    symbol: sym,
                    default: value.map(|v| v.1),
                    offset: n.offset,
                });
            } else {
                let Some((e, _)) = value else {
                    return Err(self.err_on(&n, format!("constant `{}` needs a value (`{} = ...`); a symbol supplied at run time belongs under `parameters`", n.value, n.value)));
                };
                table.insert(sym.clone());
                consts.insert(sym, e);
            }
            if self.peek() == &Tok::Punct(',') {
                self.bump();
            } else {
                break;
            }
        }
        self.punct('}')?;
        Ok(())
    }

    /// `joints { revolute q1; prismatic d2; }`.
    fn joints_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            table,
            roles,
            joints,
            ..
        } = raw;
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let kind = self.ident("`revolute` or `prismatic`")?;
            let k = match kind.value.as_str() {
                "revolute" => SymbolKind::Revolute,
                "prismatic" => SymbolKind::Prismatic,
                other => {
                    return Err(self.err_at(
                        kind.offset,
                        other.len(),
                        format!("unknown joint kind `{other}`: expected `revolute` or `prismatic`"),
                    ))
                }
            };
            loop {
                let n = self.ident("a joint name")?;
                self.declare(roles, &n, Role::Joint)?;
                let sym = Symbol::new(&n.value, k);
                table.insert(sym.clone());
                joints.push(Joint {
                    symbol: sym,
                    offset: n.offset,
                });
                if self.peek() == &Tok::Punct(',') {
                    self.bump();
                } else {
                    break;
                }
            }
            self.punct(';')?;
        }
        self.punct('}')?;
        Ok(())
    }

    /// `table { ... }`: D-H rows, fixed transforms and named frames.
    fn table_entry(&mut self, key: &Spanned<String>, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            table,
            consts,
            rows,
            frames,
            ..
        } = raw;
        self.dup(key, rows.is_some())?;
        self.punct('{')?;
        let mut list = Vec::new();
        while self.peek() != &Tok::Punct('}') {
            if self.peek() == &Tok::Ident("frame".into()) {
                self.bump();
                let n = self.ident("a frame name")?;
                if n.value == "base"
                    || n.value == "end"
                    || frames.iter().any(|(f, _)| f.value == n.value)
                {
                    return Err(self.err_on(
                        &n,
                        format!(
                            "frame `{}` is named twice (`base` and `end` are predefined)",
                            n.value
                        ),
                    ));
                }
                frames.push((n, list.len()));
                self.punct(';')?;
                continue;
            }
            if self.peek() == &Tok::Ident("fixed".into()) {
                self.bump();
                self.punct(':')?;
                list.push(Err(self.transform(table, consts)?));
                self.punct(';')?;
                continue;
            }
            let row_at = self.here().0;
            let mut cells = vec![self.expr(table, consts, "a cell")?];
            while self.peek() == &Tok::Punct(',') {
                self.bump();
                cells.push(self.expr(table, consts, "a cell")?);
            }
            let row_end = self.tokens[self.pos.saturating_sub(1)].end;
            if cells.len() != 4 {
                return Err(self.err_at(
                    row_at,
                    row_end - row_at,
                    format!("this row has {} cells; a D-H row has 4", cells.len()),
                ));
            }
            list.push(Ok(Spanned {
                value: cells,
                offset: row_at,
            }));
            if self.peek() != &Tok::Punct('}') {
                self.punct(';')?;
            }
        }
        self.punct('}')?;
        if !list.iter().any(Result::is_ok) {
            return Err(self.err_on(
                key,
                "the table is empty: a chain needs at least one row".into(),
            ));
        }
        *rows = Some(list);
        Ok(())
    }

    /// `points { NAME in FRAME = [x, y, z]; }`.
    fn points_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            table,
            roles,
            consts,
            points,
            ..
        } = raw;
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let n = self.ident("a point name")?;
            self.declare(roles, &n, Role::Point)?;
            let kw = self.ident("`in`")?;
            if kw.value != "in" {
                return Err(self.err_on(&kw, format!("expected `in FRAME`, found `{}`", kw.value)));
            }
            let frame = self
                .ident("a frame name (`base`, `end` or one named by `frame NAME;` in the table)")?;
            self.punct('=')?;
            self.punct('[')?;
            let x = self.expr(table, consts, "a coordinate")?;
            self.punct(',')?;
            let y = self.expr(table, consts, "a coordinate")?;
            self.punct(',')?;
            let z = self.expr(table, consts, "a coordinate")?;
            self.punct(']')?;
            self.punct(';')?;
            points.push(PointDecl {
                name: n,
                frame,
                coords: [x, y, z],
            });
        }
        self.punct('}')?;
        Ok(())
    }

    /// `legs { LENGTH = TO - FROM; }`.
    fn legs_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            table, roles, legs, ..
        } = raw;
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let n = self.ident("a leg length name")?;
            self.declare(roles, &n, Role::Leg)?;
            self.punct('=')?;
            let to = self.ident("a point")?;
            self.punct('-')?;
            let from = self.ident("a point")?;
            self.punct(';')?;
            let sym = Symbol::prismatic(&n.value);
            table.insert(sym.clone());
            legs.push(LegDecl {
                length: sym,
                to,
                from,
                offset: n.offset,
            });
        }
        self.punct('}')?;
        Ok(())
    }

    /// `task { wx, wy, wz }`: the rows of the twist the mechanism controls.
    fn task_entry(&mut self, key: &Spanned<String>, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain { task, .. } = raw;
        self.dup(key, task.is_some())?;
        self.punct('{')?;
        let mut list = Vec::new();
        while self.peek() != &Tok::Punct('}') {
            let row = self.ident("a twist component (`wx`, `wy`, `wz`, `vx`, `vy`, `vz`)")?;
            if task_row(&row.value).is_none() {
                return Err(self.err_on(&row, format!("unknown twist component `{}`: expected `wx`, `wy`, `wz`, `vx`, `vy` or `vz`", row.value)));
            }
            if list.iter().any(|r: &Spanned<String>| r.value == row.value) {
                return Err(self.err_on(&row, format!("`{}` is named twice", row.value)));
            }
            list.push(row);
            if self.peek() == &Tok::Punct(',') {
                self.bump();
            } else {
                break;
            }
        }
        self.punct('}')?;
        *task = Some(list);
        Ok(())
    }

    /// The checks that need the whole chain, and the lowering into a [`ChainDecl`].
    fn lower(&self, name: Spanned<String>, raw: RawChain) -> Result<ChainDecl, DeclError> {
        let RawChain {
            convention,
            columns,
            parameters,
            joints,
            rows,
            base,
            tool,
            tool_point,
            tool_point_name,
            frames,
            points,
            legs,
            active,
            task,
            forward_raw,
            inverse_raw,
            inverse_requested,
            ..
        } = raw;
        let missing = |what: &str| {
            error(
                self.src,
                name.offset,
                name.value.len(),
                format!("chain `{}` has no {what}", name.value),
            )
        };
        let convention = convention
            .ok_or_else(|| missing("`convention: distal;` or `convention: proximal;`"))?;
        let columns = columns
            .ok_or_else(|| missing("`columns: b, theta, a, alpha;` (in the order of the table)"))?;
        let rows = rows.ok_or_else(|| missing("`table { ... }`"))?;
        if joints.is_empty() {
            return Err(missing("joints (`joints { revolute q1, q2; }`)"));
        }
        if joints.len() > limits::MAX_JOINTS {
            let j = &joints[limits::MAX_JOINTS];
            return Err(self.err_at(
                j.offset,
                j.symbol.name().len(),
                format!("more than {} joints in one chain", limits::MAX_JOINTS),
            ));
        }
        if rows.len() > limits::MAX_ROWS {
            return Err(self.err_at(
                name.offset,
                name.value.len(),
                format!(
                    "chain `{}` has {} table rows; at most {} are accepted",
                    name.value,
                    rows.len(),
                    limits::MAX_ROWS
                ),
            ));
        }
        let rows: Vec<Row> = rows
            .into_iter()
            .map(|r| {
                let r = match r {
                    Ok(r) => r,
                    Err(fixed) => return Row::Fixed(fixed),
                };
                let mut cells: [Expr; 4] = std::array::from_fn(|_| Expr::zero());
                for (k, col) in columns.iter().enumerate() {
                    let slot = match col {
                        Column::B => 0,
                        Column::Theta => 1,
                        Column::A => 2,
                        Column::Alpha => 3,
                    };
                    cells[slot] = r.value[k].clone();
                }
                Row::Dh(Spanned {
                    value: cells,
                    offset: r.offset,
                })
            })
            .collect();
        for j in &joints {
            let used = rows.iter().any(|r| match r {
                Row::Dh(r) => r.value.iter().any(|c| c.symbols().contains(&j.symbol)),
                Row::Fixed(m) => m.iter().any(|c| c.symbols().contains(&j.symbol)),
            });
            if !used {
                return Err(self.err_at(
                    j.offset,
                    j.symbol.name().len(),
                    format!("joint `{}` does not appear in the table", j.symbol.name()),
                ));
            }
        }
        for pt in &points {
            let f = &pt.frame.value;
            if f != "base" && f != "end" && !frames.iter().any(|(n, _)| &n.value == f) {
                return Err(self.err_at(pt.frame.offset, f.len(), format!("unknown frame `{f}`: expected `base`, `end` or a frame named by `frame {f};` in the table")));
            }
        }
        for leg in &legs {
            for end in [&leg.to, &leg.from] {
                if !points.iter().any(|p| p.name.value == end.value) {
                    return Err(self.err_on(
                        end,
                        format!("unknown point `{}`; declare it under `points`", end.value),
                    ));
                }
            }
        }
        for (k, leg) in legs.iter().enumerate() {
            if leg.to.value == leg.from.value {
                return Err(self.err_on(
                    &leg.from,
                    format!(
                        "leg `{}` joins point `{}` to itself: its length is always zero",
                        leg.length.name(),
                        leg.to.value
                    ),
                ));
            }
            let same = legs[..k].iter().find(|l| {
                (l.to.value == leg.to.value && l.from.value == leg.from.value)
                    || (l.to.value == leg.from.value && l.from.value == leg.to.value)
            });
            if let Some(l) = same {
                return Err(self.err_on(
                    &leg.to,
                    format!(
                        "leg `{}` joins the same points as leg `{}`: the two constraints are \
                         one",
                        leg.length.name(),
                        l.length.name()
                    ),
                ));
            }
        }
        let mut active_syms: Vec<Spanned<Symbol>> = Vec::new();
        for a in active.unwrap_or_default() {
            if active_syms.iter().any(|s| s.value.name() == a.value) {
                return Err(self.err_on(&a, format!("`{}` is named twice in `active`", a.value)));
            }
            let sym = joints
                .iter()
                .map(|j| &j.symbol)
                .chain(legs.iter().map(|l| &l.length))
                .find(|s| s.name() == a.value)
                .cloned();
            match sym {
                Some(s) => active_syms.push(Spanned {
                    value: s,
                    offset: a.offset,
                }),
                None => {
                    return Err(self.err_on(
                        &a,
                        format!("`{}` is neither a joint nor a leg length", a.value),
                    ))
                }
            }
        }
        let mut forward: Vec<SolveStep> = Vec::new();
        for (unknown, terms) in forward_raw {
            let unknown = self.joint_named(&joints, &unknown)?;
            if active_syms.iter().any(|a| a.value == unknown.value) {
                return Err(self.err_at(
                    unknown.offset,
                    unknown.value.name().len(),
                    format!(
                        "`{}` is active: its value is given, not solved for",
                        unknown.value.name()
                    ),
                ));
            }
            if forward.iter().any(|s| s.unknown.value == unknown.value) {
                return Err(self.err_at(
                    unknown.offset,
                    unknown.value.name().len(),
                    format!("`{}` is solved for twice", unknown.value.name()),
                ));
            }
            let mut list = Vec::new();
            for (sign, t) in terms {
                let Some(l) = legs.iter().find(|l| l.length.name() == t.value) else {
                    return Err(self.err_on(&t, format!("`{}` is not a leg", t.value)));
                };
                list.push((
                    sign,
                    Spanned {
                        value: l.length.clone(),
                        offset: t.offset,
                    },
                ));
            }
            forward.push(SolveStep {
                unknown,
                legs: list,
            });
        }
        let mut inverse: Vec<InverseStepDecl> = Vec::new();
        for (unknowns, source, offset) in inverse_raw {
            let list = unknowns
                .iter()
                .map(|u| self.joint_named(&joints, u))
                .collect::<Result<Vec<_>, _>>()?;
            for (k, u) in list.iter().enumerate() {
                let earlier = inverse
                    .iter()
                    .flat_map(|s| s.unknowns.iter())
                    .chain(&list[..k]);
                if earlier.clone().any(|e| e.value == u.value) {
                    return Err(self.err_at(
                        u.offset,
                        u.value.name().len(),
                        format!("`{}` is solved for twice", u.value.name()),
                    ));
                }
            }
            if let InverseSource::Translation(f) = &source {
                if f.value != "base" && !frames.iter().any(|(n, _)| n.value == f.value) {
                    return Err(self.err_on(
                        f,
                        format!(
                            "`{}` is neither `base` nor a frame named in the table",
                            f.value
                        ),
                    ));
                }
            }
            inverse.push(InverseStepDecl {
                unknowns: list,
                source,
                offset,
            });
        }
        Ok(ChainDecl {
            name,
            convention,
            columns,
            parameters,
            joints,
            rows,
            base,
            tool,
            tool_point,
            tool_point_name,
            frames,
            points,
            legs,
            active: active_syms,
            task: task.map(|t| {
                t.into_iter()
                    .map(|r| Spanned {
                        offset: r.offset,
                        value: task_row(&r.value).unwrap_or(0),
                    })
                    .collect()
            }),
            forward,
            inverse,
            inverse_requested,
            limits: None,
            urdf: None,
        })
    }

    /// The joint a solve step names, or an error at the name.
    fn joint_named(
        &self,
        joints: &[Joint],
        name: &Spanned<String>,
    ) -> Result<Spanned<Symbol>, DeclError> {
        match joints.iter().find(|j| j.symbol.name() == name.value) {
            Some(j) => Ok(Spanned {
                value: j.symbol.clone(),
                offset: name.offset,
            }),
            None => Err(self.err_on(
                name,
                format!("`{}` is not a joint of the chain", name.value),
            )),
        }
    }

    /// `{ UNKNOWN from ±LEG ...; ... }` after `solve forward`.
    fn forward_block(&mut self, out: &mut Vec<RawStep>) -> Result<(), DeclError> {
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let unknown = self.ident("an unknown joint")?;
            self.keyword("from")?;
            let mut terms = vec![(1, self.ident("a leg length")?)];
            loop {
                let sign = match self.peek() {
                    Tok::Punct('+') => 1,
                    Tok::Punct('-') => -1,
                    _ => break,
                };
                self.bump();
                terms.push((sign, self.ident("a leg length")?));
            }
            self.punct(';')?;
            out.push((unknown, terms));
        }
        self.punct('}')
    }

    /// `{ J, ... from orientation; J, J, L from translation FRAME; ... }` after
    /// `solve inverse`.
    fn inverse_block(&mut self, out: &mut Vec<RawInverse>) -> Result<(), DeclError> {
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let first = self.ident("an unknown joint")?;
            let offset = first.offset;
            let mut unknowns = vec![first];
            while self.peek() == &Tok::Punct(',') {
                self.bump();
                unknowns.push(self.ident("an unknown joint")?);
            }
            self.keyword("from")?;
            let what = self.ident("`orientation` or `translation`")?;
            let source = match what.value.as_str() {
                "orientation" => {
                    if unknowns.len() > 2 {
                        return Err(self.err_on(&unknowns[2], "the orientation yields one joint (a rotation about the base z axis) or two (the spherical angles of a row of the rotation)".to_string()));
                    }
                    InverseSource::Orientation
                }
                "translation" => {
                    if unknowns.len() != 3 {
                        return Err(self.err_on(&what, format!("a translation yields three unknowns (two angles and a length), found {}", unknowns.len())));
                    }
                    InverseSource::Translation(
                        self.ident("the frame the translation is seen from")?,
                    )
                }
                other => {
                    return Err(self.err_on(
                        &what,
                        format!("expected `orientation` or `translation`, found `{other}`"),
                    ))
                }
            };
            self.punct(';')?;
            out.push((unknowns, source, offset));
        }
        self.punct('}')
    }

    fn keyword(&mut self, word: &str) -> Result<(), DeclError> {
        let kw = self.ident(&format!("`{word}`"))?;
        if kw.value != word {
            return Err(self.err_on(&kw, format!("expected `{word}`, found `{}`", kw.value)));
        }
        Ok(())
    }

    fn declare(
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

    /// An error at `n` when it cannot name a Rust item or binding: the generated code uses
    /// every declared name as an identifier, and `self`, `Self`, `super`, `crate` and `_`
    /// cannot be one, even raw.
    fn rust_name(&self, n: &Spanned<String>) -> Result<(), DeclError> {
        if RESERVED.contains(&n.value.as_str()) {
            return Err(self.err_on(
                n,
                format!(
                    "`{}` is reserved in Rust and cannot name anything in a declaration; \
                     choose another name",
                    n.value
                ),
            ));
        }
        Ok(())
    }

    /// `rotx(e) * trans(x, y, z) * ...` as a row-major 4x4 list of expressions.
    fn transform(
        &mut self,
        table: &SymbolTable,
        consts: &HashMap<Symbol, Expr>,
    ) -> Result<Vec<Expr>, DeclError> {
        let mut acc = identity();
        loop {
            let f = self.ident("`rotx`, `roty`, `rotz` or `trans`")?;
            self.punct('(')?;
            let m = match f.value.as_str() {
                "rotx" | "roty" | "rotz" => {
                    let e = self.expr(table, consts, "an angle")?;
                    rotation(&f.value, &e)
                }
                "trans" => {
                    let x = self.expr(table, consts, "a coordinate")?;
                    self.punct(',')?;
                    let y = self.expr(table, consts, "a coordinate")?;
                    self.punct(',')?;
                    let z = self.expr(table, consts, "a coordinate")?;
                    let mut m = identity();
                    m[3] = x;
                    m[7] = y;
                    m[11] = z;
                    m
                }
                other => {
                    return Err(self.err_at(
                        f.offset,
                        other.len(),
                        format!(
                        "unknown transform `{other}`: expected `rotx`, `roty`, `rotz` or `trans`"
                    ),
                    ))
                }
            };
            self.punct(')')?;
            acc = mat_mul(&acc, &m);
            if self.peek() == &Tok::Punct('*') {
                self.bump();
            } else {
                return Ok(acc);
            }
        }
    }
}

pub(super) fn identity() -> Vec<Expr> {
    (0..16)
        .map(|k| {
            if k % 5 == 0 {
                Expr::one()
            } else {
                Expr::zero()
            }
        })
        .collect()
}

pub(super) fn rotation(axis: &str, e: &Expr) -> Vec<Expr> {
    let (c, s) = (e.cos(), e.sin());
    let mut m = identity();
    let (i, j) = match axis {
        "rotx" => (1, 2),
        "roty" => (2, 0),
        _ => (0, 1),
    };
    m[i * 4 + i] = c.clone();
    m[j * 4 + j] = c;
    m[i * 4 + j] = -s.clone();
    m[j * 4 + i] = s;
    m
}

pub(super) fn mat_mul(a: &[Expr], b: &[Expr]) -> Vec<Expr> {
    (0..16)
        .map(|k| {
            let (r, c) = (k / 4, k % 4);
            Expr::add_all((0..4).map(|i| &a[r * 4 + i] * &b[i * 4 + c]))
        })
        .collect()
}
