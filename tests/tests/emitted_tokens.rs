//! The emitted tokens of every model the workspace holds (`generated/models`, the benchmark
//! models, the example crate's), each as its token count and a 64-bit FNV-1a hash of the
//! printed token stream. The snapshot documents them; a change of any emitted token, of its
//! spacing or of the order of the items fails here, so a change meant to leave the output
//! alone is shown to (update the snapshot with `cargo insta review` only where the output is
//! meant to change).
#![forbid(unsafe_code)]

use std::path::Path;

/// FNV-1a, 64 bits: stable across platforms and releases, unlike `DefaultHasher`.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn tokens_of_folder(folder: &str, out: &mut String) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(folder);
    let mut models: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "dh"))
        .collect();
    models.sort();
    assert!(!models.is_empty(), "no model in {folder}");
    for path in models {
        let src = std::fs::read_to_string(&path).unwrap();
        let load = codegen::model::read_relative_to(&dir);
        let tokens = codegen::expand_declaration_with(&src, &load)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let count = tokens.clone().into_iter().count();
        let text = tokens.to_string();
        let name = path.file_name().unwrap().to_string_lossy();
        out.push_str(&format!(
            "{folder}/{name}: {count} top-level tokens, {} bytes, fnv1a {:016x}\n",
            text.len(),
            fnv1a(text.as_bytes())
        ));
    }
}

#[test]
fn the_emitted_tokens_of_every_model_are_those_recorded() {
    let mut table = String::new();
    for folder in ["generated/models", "tests/benches/models", "example/models"] {
        tokens_of_folder(folder, &mut table);
    }
    insta::assert_snapshot!("emitted_tokens", table);
}

#[test]
fn the_hash_tells_one_byte_apart() {
    assert_ne!(fnv1a(b"x1 + x2"), fnv1a(b"x1 - x2"));
    assert_ne!(fnv1a(b"::a"), fnv1a(b": :a"));
    assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
}
