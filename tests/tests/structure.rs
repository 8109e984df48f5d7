//! The invariants ARCHITECTURE.md states about the code's shape, read from the sources: the
//! algebra's layers import only downward, no two modules of `codegen` import each other
//! (directly or around a circle; `cas::core` is one unit), no source file is over 900 lines
//! and no function over 120 outside its `quote!` templates, nothing is lexed back into tokens
//! by the emitters, and floating point enters the algebra only where it evaluates or bounds.
#![forbid(unsafe_code)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// `text` with comments, strings and character literals blanked (newlines kept), so that
/// paths and braces can be read from what is left.
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    let blank = |out: &mut Vec<u8>, s: &[u8]| {
        out.extend(s.iter().map(|&c| if c == b'\n' { b'\n' } else { b' ' }))
    };
    while i < b.len() {
        let rest = &b[i..];
        let end = if rest.starts_with(b"//") {
            rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len())
        } else if rest.starts_with(b"/*") {
            rest.windows(2)
                .position(|w| w == b"*/")
                .map_or(rest.len(), |k| k + 2)
        } else if rest[0] == b'"' || (rest.starts_with(b"r\"") || rest.starts_with(b"r#\"")) {
            let hashes = rest.iter().skip(1).take_while(|&&c| c == b'#').count();
            let raw = rest[0] == b'r';
            let open = if raw { 2 + hashes } else { 1 };
            let mut j = open;
            loop {
                if j >= rest.len() {
                    break rest.len();
                }
                if !raw && rest[j] == b'\\' {
                    j += 2;
                    continue;
                }
                if rest[j] == b'"' && rest[j + 1..].iter().take(hashes).all(|&c| c == b'#') {
                    break j + 1 + if raw { hashes } else { 0 };
                }
                j += 1;
            }
        } else if rest[0] == b'\'' && rest.len() > 2 {
            // a character literal ('a', '\n', '{'), not a lifetime
            match (rest[1], rest.get(2), rest.get(3)) {
                (b'\\', _, _) => rest
                    .iter()
                    .skip(2)
                    .position(|&c| c == b'\'')
                    .map_or(1, |k| k + 3),
                (_, Some(b'\''), _) => 3,
                _ => 1,
            }
        } else {
            out.push(rest[0]);
            i += 1;
            continue;
        };
        blank(&mut out, &rest[..end.min(rest.len())]);
        i += end.max(1);
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The part of a source before its unit tests.
fn before_tests(text: &str) -> &str {
    text.split("\n#[cfg(test)]").next().unwrap_or(text)
}

/// The library sources of every crate (not tests, benchmarks or examples).
fn library_files() -> Vec<PathBuf> {
    [
        "codegen",
        "runtime",
        "article",
        "dh-macro",
        "hybrid-cli",
        "generated",
        "python",
    ]
    .iter()
    .flat_map(|c| rust_files(&root().join(c).join("src")))
    .collect()
}

#[test]
fn no_source_file_is_over_900_lines() {
    let mut files: Vec<PathBuf> = library_files();
    for dir in [
        "tests/tests",
        "tests/src",
        "hybrid-cli/tests",
        "tests/benches",
        "tests/examples",
    ] {
        files.extend(rust_files(&root().join(dir)));
    }
    assert!(files.len() > 100, "{} files", files.len());
    let long: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let n = std::fs::read_to_string(f).unwrap().lines().count();
            (n > 900).then(|| format!("{}: {n} lines", f.display()))
        })
        .collect();
    assert!(long.is_empty(), "{long:#?}");
}

/// The byte ranges of the `quote!` templates of `code`.
fn templates(code: &str) -> Vec<(usize, usize)> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = code[from..].find("quote!") {
        let start = from + k;
        let Some(open) = code[start + 6..].find(|c: char| !c.is_whitespace()) else {
            break;
        };
        let open = start + 6 + open;
        let (o, c) = match b[open] {
            b'{' => (b'{', b'}'),
            b'(' => (b'(', b')'),
            b'[' => (b'[', b']'),
            _ => {
                from = open;
                continue;
            }
        };
        let mut depth = 0;
        let mut end = open;
        for (j, &ch) in b.iter().enumerate().skip(open) {
            if ch == o {
                depth += 1;
            } else if ch == c {
                depth -= 1;
                if depth == 0 {
                    end = j;
                    break;
                }
            }
        }
        out.push((start, end));
        from = end.max(start + 6);
    }
    out
}

/// Each function of `code` with its length in lines, not counting lines inside `quote!`.
fn function_lengths(code: &str) -> Vec<(String, usize, usize)> {
    let b = code.as_bytes();
    let quoted = templates(code);
    let line_of = |at: usize| code[..at].matches('\n').count() + 1;
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = code[from..].find("fn ") {
        let start = from + k;
        from = start + 3;
        if start > 0 && (b[start - 1].is_ascii_alphanumeric() || b[start - 1] == b'_') {
            continue;
        }
        let name: String = code[start + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        // the body: the first `{` before a `;` (a declaration without a body has none)
        let Some(open) = code[start..].find(['{', ';']).map(|j| start + j) else {
            continue;
        };
        if b[open] != b'{' {
            continue;
        }
        let mut depth = 0;
        let mut end = open;
        for (j, &ch) in b.iter().enumerate().skip(open) {
            match ch {
                b'{' => depth += 1,
                b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = j;
                        break;
                    }
                }
                _ => {}
            }
        }
        let (first, last) = (line_of(start), line_of(end));
        let in_templates: usize = quoted
            .iter()
            .filter(|&&(s, e)| s >= start && e <= end)
            .map(|&(s, e)| line_of(e) - line_of(s))
            .sum();
        out.push((name, first, last - first + 1 - in_templates));
    }
    out
}

#[test]
fn no_function_is_over_120_lines_outside_its_templates() {
    let mut long = Vec::new();
    let mut counted = 0;
    for f in library_files() {
        let text = std::fs::read_to_string(&f).unwrap();
        let code = code_only(before_tests(&text));
        for (name, line, n) in function_lengths(&code) {
            counted += 1;
            if n > 120 {
                long.push(format!("{}:{line} {name}: {n} lines", f.display()));
            }
        }
    }
    assert!(counted > 800, "{counted} functions");
    assert!(long.is_empty(), "{long:#?}");
}

#[test]
fn function_lengths_count_what_they_should() {
    let code = "fn a() {\n    x;\n    quote! {\n        y\n        z\n    };\n}\nfn b();\n";
    assert_eq!(function_lengths(code), vec![("a".to_string(), 1, 4)]);
    let stripped = code_only("let s = \"{ // }\"; // {\nlet c = '{';");
    assert!(!stripped.contains('{'), "{stripped}");
}

/// The module of each file under `src` (`a::b` for `src/a/b.rs` and `src/a/b/mod.rs`).
fn modules(src: &Path) -> BTreeMap<String, PathBuf> {
    rust_files(src)
        .into_iter()
        .map(|f| {
            let rel = f.strip_prefix(src).unwrap().with_extension("");
            let mut parts: Vec<String> = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
                parts.pop();
            }
            (parts.join("::"), f)
        })
        .collect()
}

/// The modules each module of `codegen` names in its code (outside its unit tests), by
/// `crate::`, `super::` and `self::` paths and the `{...}` groups of `use`; `cas::core`'s
/// files count as one module.
fn codegen_imports() -> BTreeMap<String, BTreeSet<String>> {
    let src = root().join("codegen/src");
    let mods = modules(&src);
    let unit = |m: &str| -> String {
        if m.starts_with("cas::core::") {
            "cas::core".to_string()
        } else {
            m.to_string()
        }
    };
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, f) in &mods {
        let code = code_only(before_tests(&std::fs::read_to_string(f).unwrap()));
        let own: Vec<&str> = if m.is_empty() {
            vec![]
        } else {
            m.split("::").collect()
        };
        let mut deps = BTreeSet::new();
        let words: Vec<&str> = code
            .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':' || c == '{' || c == ','))
            .collect();
        for w in words {
            let w = w.trim_matches(|c| c == ',' || c == '{');
            let Some((head, rest)) = w.split_once("::") else {
                continue;
            };
            let mut path: Vec<&str> = match head {
                "crate" => vec![],
                "self" => own.clone(),
                "super" => own[..own.len().saturating_sub(1)].to_vec(),
                _ => continue,
            };
            let (prefix, group) = match rest.split_once('{') {
                Some((p, g)) => (p, Some(g)),
                None => (rest, None),
            };
            for seg in prefix.split("::").filter(|s| !s.is_empty()) {
                if seg == "super" {
                    path.pop();
                } else {
                    path.push(seg);
                }
            }
            let mut candidates = vec![path.clone()];
            if let Some(g) = group {
                for name in g
                    .split(',')
                    .map(|s| s.trim_matches(|c: char| !c.is_alphanumeric() && c != '_'))
                {
                    let mut p = path.clone();
                    p.push(name);
                    candidates.push(p);
                }
            }
            for c in candidates {
                // the longest prefix that is a module
                for k in (1..=c.len()).rev() {
                    let cand = c[..k].join("::");
                    if mods.contains_key(&cand) {
                        let (a, b) = (unit(&cand), unit(m));
                        if a != b && !b.starts_with(&format!("{a}::")) && !a.is_empty() {
                            deps.insert(a);
                        }
                        break;
                    }
                }
            }
        }
        edges.entry(unit(m)).or_default().extend(deps);
    }
    edges
}

#[test]
fn no_modules_of_codegen_import_each_other() {
    let edges = codegen_imports();
    assert!(edges.len() > 40, "{} modules", edges.len());
    // the known edges are seen
    assert!(edges["model::chain"].contains("model::elements"));
    assert!(edges["cas::factoring::radical_field"].contains("cas::factoring::field"));
    // a circle: a module reachable from one of its own imports
    let mut circles = Vec::new();
    for (m, deps) in &edges {
        let mut seen = BTreeSet::new();
        let mut todo: Vec<&String> = deps.iter().collect();
        while let Some(d) = todo.pop() {
            if d == m {
                circles.push(m.clone());
                break;
            }
            if seen.insert(d.clone()) {
                todo.extend(edges.get(d).into_iter().flatten());
            }
        }
    }
    assert!(
        circles.is_empty(),
        "modules on an import circle: {circles:#?}"
    );
}

#[test]
fn the_algebras_layers_import_only_downward() {
    let layers = ["core", "factoring", "algebra", "io"];
    let cas = root().join("codegen/src/cas");
    let mut wrong = Vec::new();
    let mut checked = 0;
    for (level, layer) in layers.iter().enumerate() {
        for f in rust_files(&cas.join(layer)) {
            checked += 1;
            let code = code_only(before_tests(&std::fs::read_to_string(&f).unwrap()));
            for (k, _) in code.match_indices("crate::cas::") {
                let rest = &code[k + "crate::cas::".len()..];
                let target: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                let ok = match layers.iter().position(|l| *l == target) {
                    Some(l) => l <= level,
                    // the ground floor, and the groups of it (`crate::cas::{limits, CasError}`)
                    None => matches!(target.as_str(), "limits" | "CasError" | "error" | ""),
                };
                if !ok {
                    wrong.push(format!("{}: crate::cas::{target}", f.display()));
                }
            }
            if code.contains("super::super::") {
                wrong.push(format!(
                    "{}: super::super:: (the root's re-exports)",
                    f.display()
                ));
            }
        }
    }
    assert!(checked > 25, "{checked} files");
    assert!(wrong.is_empty(), "{wrong:#?}");
    // the ground floor depends on nothing above it
    for ground in ["limits.rs", "error.rs"] {
        let code = code_only(&std::fs::read_to_string(cas.join(ground)).unwrap());
        for layer in layers {
            assert!(
                !code.contains(&format!("cas::{layer}")),
                "{ground} imports {layer}"
            );
        }
    }
}

#[test]
fn the_emitters_build_tokens_and_never_lex_text() {
    let mut found = Vec::new();
    for f in rust_files(&root().join("codegen/src/emit")) {
        let code = code_only(before_tests(&std::fs::read_to_string(&f).unwrap()));
        for banned in ["parse::<TokenStream>", "parse_str", "from_str", ".parse()"] {
            if code.contains(banned) {
                found.push(format!("{}: {banned}", f.display()));
            }
        }
    }
    assert!(found.is_empty(), "{found:#?}");
}

#[test]
fn floating_point_enters_the_algebra_only_to_evaluate_or_bound() {
    // evaluation (`eval`, `to_f64`, `Func::apply`) and the coefficient bounds that choose a
    // lifting precision or a lattice scale, never part of a result
    let allowed = [
        "core/number.rs",
        "core/rational.rs",
        "core/expr.rs",
        "core/poly.rs",
        "algebra/matrix.rs",
        "factoring/kronecker.rs",
        "factoring/van_hoeij.rs",
    ];
    let cas = root().join("codegen/src/cas");
    let mut found = Vec::new();
    for f in rust_files(&cas) {
        let code = code_only(before_tests(&std::fs::read_to_string(&f).unwrap()));
        let rel = f
            .strip_prefix(&cas)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        if code.contains("f64") && !allowed.contains(&rel.as_str()) {
            found.push(rel);
        }
    }
    assert!(found.is_empty(), "{found:#?}");
}

/// Every benchmark routine keeps its result behind a reference (`keep`): criterion 0.5's
/// `black_box`, which `Bencher::iter` applies to what the routine returns, copies it back one
/// volatile word at a time, which for an inverse's branches costs more than the solver.
#[test]
fn every_benchmark_keeps_its_result_without_a_copy() {
    let mut bad = Vec::new();
    for dir in ["tests/benches", "article/benches"] {
        for file in rust_files(&root().join(dir)) {
            let text = std::fs::read_to_string(&file).unwrap();
            let mut rest = text.as_str();
            while let Some(at) = rest.find("b.iter(") {
                let body = &rest[at + "b.iter(".len()..];
                let mut depth = 1;
                let end = body
                    .char_indices()
                    .find(|&(_, c)| {
                        depth += match c {
                            '(' | '[' | '{' => 1,
                            ')' | ']' | '}' => -1,
                            _ => 0,
                        };
                        depth == 0
                    })
                    .map_or(body.len(), |(i, _)| i);
                if !body[..end].contains("keep(") {
                    let line = text[..text.len() - rest.len() + at].lines().count();
                    bad.push(format!("{}:{line}", file.display()));
                }
                rest = &body[end..];
            }
        }
    }
    assert!(
        bad.is_empty(),
        "results handed to criterion's copy: {bad:?}"
    );
}
