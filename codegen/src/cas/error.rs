use std::fmt;

/// Errors of the computer algebra system.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CasError {
    /// Division by an expression whose canonical form is zero.
    DivisionByZero,
    /// The square root of a negative constant.
    SqrtOfNegative(String),
    /// An operation would exceed one of the [`crate::cas::limits`].
    TooLarge(String),
    /// Equality is not decided for these expressions (they contain opaque atoms).
    Undecidable(String),
    /// An operation is not defined for this input (e.g. the derivative of an opaque atom).
    Unsupported(String),
    /// Matrix shapes do not fit the operation.
    Shape(String),
    /// A symbol has no value during numeric evaluation.
    Unbound(String),
    /// A term does not match any of the monomials given to [`crate::cas::collect()`].
    NotCollectable(String),
}

impl fmt::Display for CasError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CasError::DivisionByZero => write!(f, "division by zero"),
            CasError::SqrtOfNegative(s) => write!(f, "square root of the negative constant {s}"),
            CasError::TooLarge(s) => write!(f, "too large: {s}"),
            CasError::Undecidable(s) => write!(f, "equality is not decided: {s}"),
            CasError::Unsupported(s) => write!(f, "unsupported: {s}"),
            CasError::Shape(s) => write!(f, "matrix shape: {s}"),
            CasError::Unbound(s) => write!(f, "no value for symbol `{s}`"),
            CasError::NotCollectable(s) => write!(f, "cannot collect: {s}"),
        }
    }
}

impl std::error::Error for CasError {}
