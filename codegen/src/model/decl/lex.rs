//! The declaration's tokens: identifiers, numbers, punctuation and strings, each with its
//! byte range.

#[derive(Clone, Debug, PartialEq)]
pub(super) enum Tok {
    Ident(String),
    Number(String),
    Punct(char),
    /// A `"..."` string (a file name), without its quotes.
    Str(String),
    End,
}

pub(super) struct Token {
    pub(super) tok: Tok,
    pub(super) start: usize,
    pub(super) end: usize,
}

pub(super) fn lex(src: &str) -> Result<Vec<Token>, (usize, String)> {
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
