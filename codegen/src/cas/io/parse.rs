//! A parser for expressions as the article prints them: `c1`, `s_2`, `sqrt(3)`, `√3`, `L4^2`,
//! `h1 - h2`, `theta5`, `θ_5`, `pi/2`, `π`, products by `*`, `·` or juxtaposition
//! (`3h_1`, `L_4 c_5`, `2(x + y)`).

use crate::cas::core::expr::{Expr, Func};
use crate::cas::core::number::Q;
use crate::cas::core::print::greek_name;
use crate::cas::core::symbol::{Symbol, SymbolKind};
use num_bigint::BigInt;

use std::collections::BTreeMap;
use std::fmt;

/// How names are resolved.
#[derive(Clone, Debug)]
pub struct ParseOptions {
    /// Read `c1`/`s_2` as `cos(theta1)`/`sin(theta2)` (and `cx` as `cos(x)` for an angle `x`)
    /// when no symbol of that name exists.
    pub trig_shorthand: bool,
    /// Declare unknown names as constant parameters instead of rejecting them.
    pub declare_unknown: bool,
    /// Deepest nesting of parentheses and operators accepted.
    pub max_depth: usize,
}

impl Default for ParseOptions {
    fn default() -> ParseOptions {
        ParseOptions {
            trig_shorthand: true,
            declare_unknown: false,
            max_depth: 200,
        }
    }
}

/// The symbols a parser may refer to, found by name with underscores and Greek letters
/// normalized (`θ_1`, `theta_1` and `theta1` are one name).
#[derive(Clone, Debug, Default)]
pub struct SymbolTable {
    by_key: BTreeMap<String, Symbol>,
    /// How the parser reads juxtaposition and names.
    pub options: ParseOptions,
}

/// Removes underscores and spells Greek letters out.
/// Whether an expression reads `name` as `π` (`pi`, `p_i`, or the Greek letter written out).
pub fn is_pi_name(name: &str) -> bool {
    normalize(name) == "pi"
}

pub(crate) fn normalize(name: &str) -> String {
    let mut out = String::new();
    for ch in name.chars() {
        match ch {
            '_' => {}
            c => match greek_name(c) {
                Some(n) => out.push_str(n),
                None => out.push(c),
            },
        }
    }
    out
}

impl SymbolTable {
    /// An empty table.
    pub fn new() -> SymbolTable {
        SymbolTable::default()
    }
    /// A table of these symbols.
    pub fn with(symbols: &[Symbol]) -> SymbolTable {
        let mut t = SymbolTable::new();
        for s in symbols {
            t.insert(s.clone());
        }
        t
    }
    /// Adds a symbol (replacing one of the same normalized name).
    pub fn insert(&mut self, s: Symbol) {
        self.by_key.insert(normalize(s.name()), s);
    }
    /// The symbol a name stands for, if any.
    pub fn get(&self, name: &str) -> Option<&Symbol> {
        self.by_key.get(&normalize(name))
    }
    /// Every symbol of the table.
    pub fn symbols(&self) -> impl Iterator<Item = &Symbol> {
        self.by_key.values()
    }
    /// Parses `src` with this table.
    pub fn parse(&self, src: &str) -> Result<Expr, ParseError> {
        parse(src, self)
    }
}

/// A parse error with its position (1-based line and column, in characters).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// Byte offset of the error in the input.
    pub offset: usize,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
    /// What was expected or is wrong.
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}, column {}: {}",
            self.line, self.column, self.message
        )
    }
}

impl std::error::Error for ParseError {}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(Q),
    Ident(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    Sqrt,
    Pi,
    End,
}

impl Tok {
    fn describe(&self) -> String {
        match self {
            Tok::Num(q) => format!("the number {q}"),
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Plus => "`+`".into(),
            Tok::Minus => "`-`".into(),
            Tok::Star => "`*`".into(),
            Tok::Slash => "`/`".into(),
            Tok::Caret => "`^`".into(),
            Tok::LParen => "`(`".into(),
            Tok::RParen => "`)`".into(),
            Tok::Comma => "`,`".into(),
            Tok::Sqrt => "`√`".into(),
            Tok::Pi => "`π`".into(),
            Tok::End => "the end of the input".into(),
        }
    }
    fn starts_factor(&self) -> bool {
        matches!(
            self,
            Tok::Num(_) | Tok::Ident(_) | Tok::LParen | Tok::Sqrt | Tok::Pi
        )
    }
}

/// Parses `src` into an expression, resolving names through `table`.
pub fn parse(src: &str, table: &SymbolTable) -> Result<Expr, ParseError> {
    let tokens = lex(src)?;
    let mut p = Parser {
        src,
        tokens,
        pos: 0,
        table,
        depth: 0,
    };
    let e = p.sum()?;
    if p.peek() != &Tok::End {
        return Err(p.error_here(&format!(
            "expected an operator or the end of the input, found {}",
            p.peek().describe()
        )));
    }
    Ok(e)
}

/// The 1-based line and column (in characters) of a byte offset.
pub fn position(src: &str, offset: usize) -> (usize, usize) {
    // an offset inside a character counts as that character's start
    let mut at = offset.min(src.len());
    while !src.is_char_boundary(at) {
        at -= 1;
    }
    let before = &src[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn error_at(src: &str, offset: usize, message: String) -> ParseError {
    let (line, column) = position(src, offset);
    ParseError {
        offset,
        line,
        column,
        message,
    }
}

fn lex(src: &str) -> Result<Vec<(Tok, usize)>, ParseError> {
    let mut out = Vec::new();
    let chars: Vec<(usize, char)> = src.char_indices().collect();
    let mut i = 0;
    while i < chars.len() {
        let (at, c) = chars[i];
        let single = match c {
            '+' => Some(Tok::Plus),
            '-' | '−' => Some(Tok::Minus),
            '*' | '·' | '×' => Some(Tok::Star),
            '/' => Some(Tok::Slash),
            '^' => Some(Tok::Caret),
            '(' | '[' | '{' => Some(Tok::LParen),
            ')' | ']' | '}' => Some(Tok::RParen),
            ',' => Some(Tok::Comma),
            '√' => Some(Tok::Sqrt),
            'π' => Some(Tok::Pi),
            _ => None,
        };
        if let Some(t) = single {
            out.push((t, at));
            i += 1;
            continue;
        }
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        if c.is_ascii_digit() || c == '.' {
            let q = number(src, &chars, &mut i)?;
            out.push((Tok::Num(q), at));
            continue;
        }
        if c.is_alphabetic() || c == '_' {
            let mut name = String::new();
            while i < chars.len() && (chars[i].1.is_alphanumeric() || chars[i].1 == '_') {
                if chars[i].1 == 'π' {
                    break;
                }
                name.push(chars[i].1);
                i += 1;
            }
            out.push((Tok::Ident(name), at));
            continue;
        }
        return Err(error_at(src, at, format!("unexpected character `{c}`")));
    }
    out.push((Tok::End, src.len()));
    Ok(out)
}

/// The number that starts at `chars[*i]` (digits, a decimal point, an exponent `e` followed
/// by digits), exactly; `*i` moves past it.
fn number(src: &str, chars: &[(usize, char)], i: &mut usize) -> Result<Q, ParseError> {
    let at = chars[*i].0;
    let start = *i;
    let mut digits = String::new();
    let mut frac_digits = 0u32;
    let mut seen_dot = false;
    while *i < chars.len() && (chars[*i].1.is_ascii_digit() || chars[*i].1 == '.') {
        if chars[*i].1 == '.' {
            if seen_dot {
                return Err(error_at(
                    src,
                    chars[*i].0,
                    "a number has two decimal points".into(),
                ));
            }
            seen_dot = true;
        } else {
            digits.push(chars[*i].1);
            if seen_dot {
                frac_digits += 1;
            }
        }
        *i += 1;
    }
    if digits.is_empty() {
        return Err(error_at(src, at, "expected digits in a number".into()));
    }
    if digits.len() > crate::cas::limits::MAX_NUMBER_DIGITS {
        return Err(error_at(
            src,
            at,
            format!(
                "a number with more than {} digits",
                crate::cas::limits::MAX_NUMBER_DIGITS
            ),
        ));
    }
    let mut exp10: i64 = -i64::from(frac_digits);
    // An exponent only when `e` is followed by digits: `3e_1` is 3 times e_1.
    if *i < chars.len() && (chars[*i].1 == 'e' || chars[*i].1 == 'E') {
        let mut j = *i + 1;
        let mut sign = 1i64;
        if j < chars.len() && (chars[j].1 == '+' || chars[j].1 == '-') {
            sign = if chars[j].1 == '-' { -1 } else { 1 };
            j += 1;
        }
        if j < chars.len() && chars[j].1.is_ascii_digit() {
            let mut e = String::new();
            while j < chars.len() && chars[j].1.is_ascii_digit() {
                e.push(chars[j].1);
                j += 1;
            }
            let e: i64 = e.parse().map_err(|_| {
                error_at(
                    src,
                    chars[*i].0,
                    "the exponent of a number is too large".into(),
                )
            })?;
            if e > 400 {
                return Err(error_at(
                    src,
                    chars[*i].0,
                    "the exponent of a number is too large".into(),
                ));
            }
            exp10 += sign * e;
            *i = j;
        }
    }
    let mantissa: BigInt = digits
        .parse()
        .map_err(|_| error_at(src, chars[start].0, "malformed number".into()))?;
    let ten = BigInt::from(10);
    let q = if exp10 >= 0 {
        Q::from_integer(mantissa * num_traits::pow(ten, exp10 as usize))
    } else {
        Q::new(mantissa, num_traits::pow(ten, (-exp10) as usize))
    };
    Ok(q)
}

struct Parser<'a> {
    src: &'a str,
    tokens: Vec<(Tok, usize)>,
    pos: usize,
    table: &'a SymbolTable,
    depth: usize,
}

impl Parser<'_> {
    fn peek(&self) -> &Tok {
        &self.tokens[self.pos].0
    }
    fn offset(&self) -> usize {
        self.tokens[self.pos].1
    }
    fn bump(&mut self) -> Tok {
        let t = self.tokens[self.pos].0.clone();
        if self.pos + 1 < self.tokens.len() {
            self.pos += 1;
        }
        t
    }
    fn error_here(&self, message: &str) -> ParseError {
        error_at(self.src, self.offset(), message.to_string())
    }
    fn enter(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > self.table.options.max_depth {
            return Err(self.error_here(&format!(
                "the expression nests deeper than {} levels",
                self.table.options.max_depth
            )));
        }
        Ok(())
    }

    fn sum(&mut self) -> Result<Expr, ParseError> {
        let start = self.offset();
        self.enter()?;
        let mut terms = vec![self.signed()?];
        loop {
            match self.peek() {
                Tok::Plus => {
                    self.bump();
                    terms.push(self.signed()?);
                }
                Tok::Minus => {
                    self.bump();
                    terms.push(-self.signed()?);
                }
                _ => break,
            }
        }
        self.depth -= 1;
        let e = Expr::add_all(terms);
        self.small_numbers(&e, start)?;
        Ok(e)
    }

    fn signed(&mut self) -> Result<Expr, ParseError> {
        match self.peek() {
            Tok::Minus => {
                self.bump();
                self.enter()?;
                let e = -self.signed()?;
                self.depth -= 1;
                Ok(e)
            }
            Tok::Plus => {
                self.bump();
                self.signed()
            }
            _ => self.product(),
        }
    }

    /// A product of factors, built once at the end: folding factor by factor would copy and
    /// intern every prefix (quadratic in the number of factors).
    fn product(&mut self) -> Result<Expr, ParseError> {
        let start = self.offset();
        let mut factors = vec![self.power()?];
        loop {
            match self.peek() {
                Tok::Star => {
                    self.bump();
                    factors.push(self.factor_operand()?);
                }
                Tok::Slash => {
                    self.bump();
                    let at = self.offset();
                    let rhs = self.factor_operand()?;
                    if rhs.is_zero() {
                        return Err(error_at(self.src, at, "division by zero".into()));
                    }
                    factors.push(rhs.pow(-1));
                }
                t if t.starts_factor() => factors.push(self.power()?),
                _ => break,
            }
        }
        let e = if factors.len() == 1 {
            factors.pop().unwrap_or_else(Expr::one)
        } else {
            Expr::mul_all(factors)
        };
        self.small_numbers(&e, start)?;
        Ok(e)
    }

    /// An error when folding made a number longer than the algebra accepts.
    fn small_numbers(&self, e: &Expr, at: usize) -> Result<(), ParseError> {
        let too_long =
            |q: &crate::cas::core::number::Q| q.bits() > crate::cas::limits::MAX_NUMBER_BITS;
        let long = match e.node() {
            crate::cas::core::expr::Node::Num(q) => too_long(q),
            crate::cas::core::expr::Node::Mul(xs) | crate::cas::core::expr::Node::Add(xs) => {
                xs.iter().any(|x| x.as_num().is_some_and(too_long))
            }
            _ => false,
        };
        if long {
            return Err(error_at(
                self.src,
                at,
                format!(
                    "the numbers here fold into one of more than {} bits",
                    crate::cas::limits::MAX_NUMBER_BITS
                ),
            ));
        }
        Ok(())
    }

    /// The operand after `*` or `/`, which may carry a sign (`a * -b`).
    fn factor_operand(&mut self) -> Result<Expr, ParseError> {
        match self.peek() {
            Tok::Minus => {
                self.bump();
                self.enter()?;
                let e = -self.factor_operand()?;
                self.depth -= 1;
                Ok(e)
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Expr, ParseError> {
        let base = self.primary()?;
        if self.peek() != &Tok::Caret {
            return Ok(base);
        }
        self.bump();
        let at = self.offset();
        let paren = self.peek() == &Tok::LParen;
        if paren {
            self.bump();
        }
        let mut sign = 1i64;
        match self.peek() {
            Tok::Minus => {
                sign = -1;
                self.bump();
            }
            Tok::Plus => {
                self.bump();
            }
            _ => {}
        }
        let n = match self.bump() {
            Tok::Num(q) if q.is_integer() => q.to_integer(),
            other => {
                return Err(error_at(
                    self.src,
                    at,
                    format!("expected an integer exponent, found {}", other.describe()),
                ))
            }
        };
        if paren {
            self.expect(Tok::RParen, "`)` to close the exponent")?;
        }
        let n: i64 = i64::try_from(n)
            .ok()
            .filter(|n| *n <= i64::from(crate::cas::limits::MAX_EXPONENT))
            .ok_or_else(|| {
                error_at(
                    self.src,
                    at,
                    format!(
                        "the exponent exceeds the limit of {}",
                        crate::cas::limits::MAX_EXPONENT
                    ),
                )
            })?;
        Ok(base.pow(sign * n))
    }

    fn expect(&mut self, t: Tok, what: &str) -> Result<(), ParseError> {
        if *self.peek() == t {
            self.bump();
            Ok(())
        } else {
            Err(self.error_here(&format!(
                "expected {what}, found {}",
                self.peek().describe()
            )))
        }
    }

    fn primary(&mut self) -> Result<Expr, ParseError> {
        let at = self.offset();
        match self.bump() {
            Tok::Num(q) => Ok(Expr::num(q)),
            Tok::Pi => Ok(Expr::pi()),
            Tok::Sqrt => {
                self.enter()?;
                let arg = self.primary()?;
                self.depth -= 1;
                Ok(arg.sqrt())
            }
            Tok::LParen => {
                let e = self.sum()?;
                self.expect(Tok::RParen, "`)`")?;
                Ok(e)
            }
            Tok::Ident(name) => self.identifier(&name, at),
            other => Err(error_at(
                self.src,
                at,
                format!(
                    "expected a number, a name or `(`, found {}",
                    other.describe()
                ),
            )),
        }
    }

    fn identifier(&mut self, name: &str, at: usize) -> Result<Expr, ParseError> {
        let lname = name.to_ascii_lowercase();
        let is_function = Func::from_name(&lname).is_some() || lname == "sin" || lname == "cos";
        if self.peek() == &Tok::LParen && self.table.get(name).is_none() {
            // `c5 (...)` is c_5 times (...) when c5 is shorthand and not a function.
            let shorthand =
                !is_function && self.table.options.trig_shorthand && self.shorthand(name).is_some();
            if !shorthand {
                return self.call(name, at);
            }
        }
        if let Some(s) = self.table.get(name) {
            return Ok(Expr::sym(s));
        }
        if normalize(name) == "pi" {
            return Ok(Expr::pi());
        }
        if self.table.options.trig_shorthand {
            if let Some(e) = self.shorthand(name) {
                return Ok(e);
            }
        }
        if self.table.options.declare_unknown {
            return Ok(Expr::sym(&Symbol::new(name, SymbolKind::Constant)));
        }
        Err(error_at(self.src, at, format!("unknown symbol `{name}`")))
    }

    /// `c1` -> `cos(theta1)`, `s_q3` -> `sin(q3)` when that angle exists.
    fn shorthand(&self, name: &str) -> Option<Expr> {
        let key = normalize(name);
        // split after the first character (not byte: names may be any Unicode identifier)
        let first = key.chars().next()?;
        let (head, rest) = key.split_at(first.len_utf8());
        if rest.is_empty() || !(head == "c" || head == "s") {
            return None;
        }
        let angle = self
            .table
            .get(&format!("theta{rest}"))
            .or_else(|| self.table.get(rest))?;
        let x = Expr::sym(angle);
        Some(if head == "c" { x.cos() } else { x.sin() })
    }

    fn call(&mut self, name: &str, at: usize) -> Result<Expr, ParseError> {
        let lname = name.to_ascii_lowercase();
        let func = Func::from_name(&lname);
        if func.is_none() && lname != "sin" && lname != "cos" {
            return Err(error_at(
                self.src,
                at,
                format!("unknown function `{name}` (known: sin, cos, tan, sqrt, atan2, asin, acos, atan, abs, exp, ln)"),
            ));
        }
        self.bump(); // (
        self.enter()?;
        let mut args = Vec::new();
        if self.peek() != &Tok::RParen {
            args.push(self.sum()?);
            while self.peek() == &Tok::Comma {
                self.bump();
                args.push(self.sum()?);
            }
        }
        self.expect(Tok::RParen, "`,` or `)` in the arguments")?;
        self.depth -= 1;
        let arity = func.map_or(1, Func::arity);
        if args.len() != arity {
            return Err(error_at(
                self.src,
                at,
                format!(
                    "`{name}` takes {arity} argument{}, found {}",
                    if arity == 1 { "" } else { "s" },
                    args.len()
                ),
            ));
        }
        Ok(match (lname.as_str(), func) {
            ("sin", _) => args[0].sin(),
            ("cos", _) => args[0].cos(),
            (_, Some(f)) => Expr::call(f, args),
            _ => Expr::zero(),
        })
    }
}
