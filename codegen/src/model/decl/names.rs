//! Which names a declaration may give. Every declared name becomes a Rust identifier in the
//! generated code and a symbol in the expressions, so a name is refused where it would change
//! what an expression means (`pi`, a function's name), where Rust cannot carry it, or where it
//! would collide with a name the generated code gives (its arguments `q`, `p`, `sc`, its
//! values `x12`, the sines and cosines `s_q1`, `c_q1`, the chain types).

/// Names Rust accepts in no identifier position, not even as raw identifiers.
const NOT_IDENTIFIERS: [&str; 5] = ["self", "Self", "super", "crate", "_"];

/// Names an expression reads as something else: `pi` and the functions of the expression
/// syntax (compared ignoring case, as the parser reads function names). `e` is no constant of
/// the syntax (`exp(1)` is Euler's number), so it may name a parameter.
const EXPRESSION_WORDS: [&str; 16] = [
    "sin", "cos", "tan", "sqrt", "atan2", "asin", "arcsin", "acos", "arccos", "atan", "arctan",
    "abs", "exp", "ln", "log", "pi",
];

/// The names of the generated functions' arguments.
const ARGUMENTS: [&str; 3] = ["q", "p", "sc"];

/// The standard prelude's variants, which a `let` binding cannot shadow.
const PRELUDE_VARIANTS: [&str; 4] = ["Some", "None", "Ok", "Err"];

/// The standard prelude's types and traits and the primitive types, which a chain type would
/// shadow in its own generated code (`impl Default for ...`, `Option<f64>`, `[f64; 6]`).
const PRELUDE_TYPES: [&str; 40] = [
    "Option",
    "Some",
    "None",
    "Result",
    "Ok",
    "Err",
    "Default",
    "Clone",
    "Copy",
    "Debug",
    "PartialEq",
    "Eq",
    "PartialOrd",
    "Ord",
    "Hash",
    "Send",
    "Sync",
    "Sized",
    "Unpin",
    "Drop",
    "Fn",
    "FnMut",
    "FnOnce",
    "Box",
    "Vec",
    "String",
    "ToString",
    "ToOwned",
    "Iterator",
    "IntoIterator",
    "Extend",
    "From",
    "Into",
    "TryFrom",
    "TryInto",
    "AsRef",
    "AsMut",
    "FromIterator",
    "DoubleEndedIterator",
    "ExactSizeIterator",
];

/// Whether `name` is an identifier as Rust writes one: a letter or `_`, then letters, digits
/// and `_` (Unicode's identifier classes).
pub(super) fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c == '_' || unicode_ident::is_xid_start(c))
        && chars.all(unicode_ident::is_xid_continue)
}

/// `x` followed by digits: a computed value's name in the generated code.
fn is_value_name(name: &str) -> bool {
    name.strip_prefix('x')
        .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
}

/// Why `name` cannot name a parameter, constant, joint, leg, point or frame, if it cannot.
pub(super) fn refused(name: &str) -> Option<String> {
    if !is_identifier(name) {
        return Some(format!(
            "`{name}` is not an identifier: a name is a letter or `_` followed by letters, \
             digits and `_`"
        ));
    }
    if NOT_IDENTIFIERS.contains(&name) {
        return Some(format!(
            "`{name}` is reserved in Rust and cannot name anything in a declaration; choose \
             another name"
        ));
    }
    let lower = name.to_lowercase();
    if crate::cas::is_pi_name(name) || lower == "pi" {
        return Some(format!(
            "`{name}` is reserved: expressions read it as the constant `pi`; choose another name"
        ));
    }
    if EXPRESSION_WORDS.contains(&lower.as_str()) {
        return Some(format!(
            "`{name}` is reserved: expressions read it as the function `{lower}`; choose \
             another name"
        ));
    }
    if ARGUMENTS.contains(&name) || is_value_name(name) {
        return Some(format!(
            "`{name}` is a name the generated code gives its own values (`q`, `p`, `sc`, \
             `x<digits>`); choose another name"
        ));
    }
    if PRELUDE_VARIANTS.contains(&name) {
        return Some(format!(
            "`{name}` is a variant of Rust's prelude, which the generated code cannot bind; \
             choose another name"
        ));
    }
    None
}

/// Why `name` cannot name a chain (a Rust type, with `NAMEParams` beside it), if it cannot.
pub(super) fn refused_chain(name: &str) -> Option<String> {
    if let Some(why) = refused(name) {
        return Some(why);
    }
    if !name.starts_with(|c: char| c.is_uppercase()) {
        return Some(format!(
            "a chain's name names a Rust type and starts with an uppercase letter (`{}`), \
             so it cannot collide with the generated code's values",
            upper_first(name)
        ));
    }
    if PRELUDE_TYPES.contains(&name) {
        return Some(format!(
            "`{name}` is a name of Rust's prelude, which the chain's generated code uses; \
             choose another name"
        ));
    }
    None
}

fn upper_first(name: &str) -> String {
    let mut chars = name.chars();
    match chars.next() {
        Some(c) => c.to_uppercase().chain(chars).collect(),
        None => String::new(),
    }
}

/// Why `name`, among a chain's angles and parameters `inputs`, cannot be declared, if it
/// cannot: `s_X` and `c_X` are the names of the sine and cosine of `X` in the generated code
/// (and `X`'s shorthand in expressions).
pub(super) fn clashes_with_trig(name: &str, inputs: &[&str]) -> Option<String> {
    let rest = name
        .strip_prefix("s_")
        .or_else(|| name.strip_prefix("c_"))?;
    (inputs.contains(&rest) || is_value_name(rest)).then(|| {
        format!(
            "`{name}` is the name the generated code gives the {} of `{rest}` (and its \
             shorthand in expressions); choose another name",
            if name.starts_with('s') {
                "sine"
            } else {
                "cosine"
            }
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refused_names_say_why() {
        for ok in [
            "q1", "theta2", "L4", "θ1", "a_2", "type", "union", "gen", "Puma", "xy", "x", "e",
        ] {
            assert_eq!(refused(ok), None, "{ok}");
        }
        for bad in [
            "pi", "p_i", "PI", "Pi", "sqrt", "Sqrt", "cos", "ln", "q", "p", "sc",
        ] {
            assert!(refused(bad).is_some(), "{bad}");
        }
        for bad in ["x0", "x12", "self", "_", "a²", "None", "Some", "Ok", "Err"] {
            assert!(refused(bad).is_some(), "{bad}");
        }
        assert!(refused_chain("arm").unwrap().contains("`Arm`"));
        assert!(refused_chain("Default").is_some());
        assert!(refused_chain("Option").is_some());
        assert_eq!(refused_chain("Puma560"), None);
        assert!(clashes_with_trig("s_q1", &["q1"]).is_some());
        assert!(clashes_with_trig("c_x3", &[]).is_some());
        assert_eq!(clashes_with_trig("s_q1", &["q2"]), None);
        assert_eq!(clashes_with_trig("sq1", &["q1"]), None);
    }
}
