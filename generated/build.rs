//! Turns each model file in `models/` into Rust in `OUT_DIR` (same grammar and pipeline as
//! `dh_chain!`). A bad declaration fails the build with its file, line and column.
#![forbid(unsafe_code)]

use std::path::Path;

fn main() {
    let models = Path::new("models");
    println!("cargo:rerun-if-changed=models");
    let out_dir = std::env::var("OUT_DIR").unwrap_or_else(|_| ".".into());
    let mut entries: Vec<_> = match std::fs::read_dir(models) {
        Ok(dir) => dir.filter_map(Result::ok).map(|e| e.path()).collect(),
        Err(e) => fail(&format!("cannot read {}: {e}", models.display())),
    };
    entries.sort();
    for path in entries
        .iter()
        .filter(|p| p.extension().is_some_and(|x| x == "dh"))
    {
        println!("cargo:rerun-if-changed={}", path.display());
        let src = std::fs::read_to_string(path)
            .unwrap_or_else(|e| fail(&format!("cannot read {}: {e}", path.display())));
        let tokens = codegen::expand_declaration(&src).unwrap_or_else(|e| {
            fail(&format!(
                "{}:{}:{}: {}",
                path.display(),
                e.line,
                e.column,
                e.message
            ))
        });
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("model");
        let code = format!(
            "// Generated from {} by generated/build.rs; do not edit.\n{}",
            path.display(),
            codegen::emit::rust::pretty(&tokens)
        );
        let out = Path::new(&out_dir).join(format!("{stem}.rs"));
        if let Err(e) = std::fs::write(&out, code) {
            fail(&format!("cannot write {}: {e}", out.display()));
        }
    }
}

fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    std::process::exit(1)
}
