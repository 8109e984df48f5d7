//! The user build step (`codegen::build`): a model folder compiled into Rust, errors as
//! `FILE:LINE:COLUMN: message`.
#![forbid(unsafe_code)]

use codegen::build::{compile_models, BuildError};
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dh-build-step-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("models")).unwrap();
    std::fs::create_dir_all(dir.join("out")).unwrap();
    dir
}

#[test]
fn a_model_folder_becomes_one_rust_file_per_model() {
    let dir = scratch("ok");
    std::fs::write(
        dir.join("models/arm.dh"),
        "chain Arm { convention: distal; columns: theta, d, a, alpha; \
         joints { revolute q1, q2; } table { q1, 0, 1, 0; q2, 0, 1, 0; } }",
    )
    .unwrap();
    std::fs::write(dir.join("models/notes.txt"), "not a model").unwrap();
    let written = compile_models(&dir.join("models"), &dir.join("out")).unwrap();
    assert_eq!(written, vec![dir.join("out/arm.rs")]);
    let code = std::fs::read_to_string(&written[0]).unwrap();
    assert!(code.contains("pub struct Arm") && code.contains("::dh_runtime::nalgebra"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_model_names_its_file_line_and_column() {
    let dir = scratch("bad");
    let path = dir.join("models/broken.dh");
    std::fs::write(
        &path,
        "chain Arm {\n    convention: distal;\n    columns: theta, d, a, alpha;\n    \
         joints { revolute q1; }\n    table { q1, 0, 1; }\n}\n",
    )
    .unwrap();
    let e = compile_models(&dir.join("models"), &dir.join("out")).unwrap_err();
    let BuildError::Declaration { line, .. } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(*line, 5);
    let text = e.to_string();
    assert!(
        text.starts_with(&format!("{}:5:", path.display())),
        "{text}"
    );
    // a missing folder is an I/O error naming it
    let missing = compile_models(&dir.join("nope"), &dir.join("out")).unwrap_err();
    assert!(matches!(missing, BuildError::Io { .. }));
    assert!(missing.to_string().contains("nope"));
    let _ = std::fs::remove_dir_all(&dir);
}
