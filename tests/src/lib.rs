//! Test support shared by the integration tests: the article's fixtures and symbol table.
#![forbid(unsafe_code)]

use article::article::Symbols;
pub mod accuracy;
pub mod arm_round_trip;
pub mod bench;
pub mod delta_reference;
pub mod frames;
pub mod newton;
pub mod opw;
pub mod round_trip;
pub mod task_round_trip;

use codegen::cas::{print, Expr, Factorization, ParseError, SymbolTable};

/// Table III's 4th forward solution (Section 5.2.2), `[theta1, ..., theta5, L4]`: the
/// configuration of the article's worked example of Eq. 70.
pub const WORKED_EXAMPLE_Q: [f64; 6] = [
    -2.7628,
    std::f64::consts::FRAC_PI_3,
    -2.7336,
    1.3481,
    2.3901,
    60.0,
];

/// The error of the declaration `src` with its first `from` replaced by `to`: its message and
/// the text it is under (a test of where a mistake is reported).
pub fn mistake(src: &str, from: &str, to: &str) -> (String, String) {
    assert!(src.contains(from), "{from}");
    let src = src.replacen(from, to, 1);
    match codegen::expand_declaration(&src) {
        Ok(_) => panic!("{from} -> {to}: expands without an error"),
        Err(e) => (
            e.message.clone(),
            src[e.offset..e.offset + e.len].to_string(),
        ),
    }
}

/// The distance of two angles on the circle, in `[0, pi]`.
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
    d.min(2.0 * std::f64::consts::PI - d)
}

/// Whether two angles agree within `tol` on the circle.
pub fn angle_close(a: f64, b: f64, tol: f64) -> bool {
    angle_diff(a, b) <= tol
}

/// The symbol table of the article (joint variables and design parameters).
pub fn article_table() -> SymbolTable {
    SymbolTable::with(&Symbols::new().all())
}

/// Parses a fixture of `name = expression` lines (`#` starts a comment) into named
/// expressions, with the line number in any error.
pub fn parse_fixture(text: &str, table: &SymbolTable) -> Result<Vec<(String, Expr)>, String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let (name, src) = line
            .split_once('=')
            .ok_or_else(|| format!("line {}: expected `name = expression`", n + 1))?;
        let e = table
            .parse(src.trim())
            .map_err(|e: ParseError| format!("line {}: {e}", n + 1))?;
        out.push((name.trim().to_string(), e));
    }
    Ok(out)
}

/// The fixture entry called `name`.
pub fn entry<'a>(entries: &'a [(String, Expr)], name: &str) -> &'a Expr {
    &entries
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("fixture has no entry {name}"))
        .1
}

/// The factors of a factorization as sorted `(text, multiplicity)` pairs.
pub fn factor_texts(f: &Factorization) -> Vec<(String, u32)> {
    let mut v: Vec<(String, u32)> = f
        .factors
        .iter()
        .map(|(g, e)| (print::text(&g.to_expr()), *e))
        .collect();
    v.sort();
    v
}

/// The README's examples, compiled and run as doctests.
#[doc = include_str!("../../README.md")]
pub mod readme {}

/// The hybrid's generated solvers under the short names the tests use.
pub mod solvers {
    use dh_runtime::nalgebra::Matrix4;
    pub use dh_runtime::{
        check_rigid, trig_roots, ForwardBranch, InverseBranch, InverseError, InverseOptions,
        RigidityDefect, TrigRoots,
    };
    use generated::hybrid::{Hybrid, HybridParams};

    /// The hybrid's forward solutions.
    pub type Forward = dh_runtime::ForwardSolutions<6, 16>;
    /// The hybrid's inverse solutions.
    pub type Inverse = dh_runtime::InverseSolutions<6, 6, 16>;

    /// All 16 forward branches.
    pub fn forward(active: &[f64; 6], p: &HybridParams) -> Forward {
        Hybrid::forward(active, p)
    }

    /// The actives of a joint vector.
    pub fn actives_of(q: &[f64; 6], p: &HybridParams) -> [f64; 6] {
        Hybrid::actives(q, p)
    }

    /// The inverse solutions with options, or why there are none.
    pub fn inverse(
        t: &Matrix4<f64>,
        p: &HybridParams,
        options: &InverseOptions<6>,
    ) -> Result<Inverse, InverseError> {
        Hybrid::inverse_with(t, p, options).into_result()
    }
}
