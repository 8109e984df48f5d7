//! The build step for any crate with model files: each `NAME.dh` in a folder becomes
//! `OUT_DIR/NAME.rs`, through the same pipeline as `dh_chain!`. A crate's `build.rs` is one
//! call:
//!
//! ```text
//! // build.rs (with `codegen` as a build-dependency and `dh-runtime` as a dependency)
//! fn main() {
//!     codegen::build::build_script("models");
//! }
//! ```
//!
//! and its library includes each file: `include!(concat!(env!("OUT_DIR"), "/NAME.rs"));`.

use std::fmt;
use std::path::{Path, PathBuf};

/// Why the build step failed: where, and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BuildError {
    /// A file or folder could not be read or written.
    Io {
        /// The path.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
    /// A declaration is malformed or cannot be derived.
    Declaration {
        /// The model file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Io { path, message } => write!(f, "{}: {message}", path.display()),
            BuildError::Declaration {
                path,
                line,
                column,
                message,
            } => write!(f, "{}:{line}:{column}: {message}", path.display()),
        }
    }
}

impl std::error::Error for BuildError {}

fn io(path: &Path, e: std::io::Error) -> BuildError {
    BuildError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// The model files (`*.dh`) of a folder, sorted.
pub fn model_files(models: &Path) -> Result<Vec<PathBuf>, BuildError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(models)
        .map_err(|e| io(models, e))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "dh"))
        .collect();
    files.sort();
    Ok(files)
}

/// The Rust source for one model file's text (`origin` names it in the header); the files it
/// names are read beside it, inside its folder.
pub fn compile_source(src: &str, origin: &Path) -> Result<String, BuildError> {
    let dir = origin.parent().unwrap_or(Path::new("."));
    compile_source_in(src, origin, &crate::model::Folder::new(dir, dir))
}

/// [`compile_source`] reading the files the declaration names through `folder`.
fn compile_source_in(
    src: &str,
    origin: &Path,
    folder: &crate::model::Folder,
) -> Result<String, BuildError> {
    let load = |name: &str| folder.read(name);
    let tokens =
        crate::expand_declaration_with(src, &load).map_err(|e| BuildError::Declaration {
            path: origin.to_path_buf(),
            line: e.line,
            column: e.column,
            message: e.message,
        })?;
    Ok(format!(
        "// Generated from {} by codegen::build; do not edit.\n{}",
        origin.display(),
        crate::emit::rust::pretty(&tokens)
    ))
}

/// What a folder of models compiled into: the files written, and every file the
/// declarations read (a build script reruns when one of them changes).
pub struct Compiled {
    /// The Rust files written (or left as they were), one per model.
    pub written: Vec<PathBuf>,
    /// The model files and the files they name, as read.
    pub read: Vec<PathBuf>,
}

/// Compiles every `NAME.dh` in `models` into `out_dir/NAME.rs`; returns the files written.
/// A file is rewritten only when its text changes, so that unchanged models do not rebuild
/// their dependents.
pub fn compile_models(models: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, BuildError> {
    compile_folder(models, models, out_dir).map(|c| c.written)
}

/// [`compile_models`], the files the declarations name read inside `root` (the crate's
/// folder, holding `models`), with every file read.
pub fn compile_folder(models: &Path, root: &Path, out_dir: &Path) -> Result<Compiled, BuildError> {
    let mut compiled = Compiled {
        written: Vec::new(),
        read: Vec::new(),
    };
    for path in model_files(models)? {
        let src = crate::model::read_regular_file(&path, crate::model::limits::MAX_SOURCE as u64)
            .map_err(|message| BuildError::Io {
            path: path.clone(),
            message,
        })?;
        let folder = crate::model::Folder::new(models, root);
        let code = compile_source_in(&src, &path, &folder)?;
        compiled.read.push(path.clone());
        compiled.read.extend(folder.files_read());
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("model");
        let out = out_dir.join(format!("{stem}.rs"));
        if std::fs::read_to_string(&out).ok().as_deref() != Some(code.as_str()) {
            std::fs::write(&out, code).map_err(|e| io(&out, e))?;
        }
        compiled.written.push(out);
    }
    Ok(compiled)
}

/// The whole of a build script: tells Cargo to rerun when the folder or a model changes,
/// compiles the folder into `OUT_DIR`, and on failure prints `FILE:LINE:COLUMN: message` and
/// exits with status 1 (which fails the build with that message).
pub fn build_script(models: &str) {
    let models = Path::new(models);
    println!("cargo:rerun-if-changed={}", models.display());
    let out_dir = std::env::var_os("OUT_DIR").map_or_else(|| PathBuf::from("."), PathBuf::from);
    // the files a declaration names are read inside the crate's folder
    let root =
        std::env::var_os("CARGO_MANIFEST_DIR").map_or_else(|| models.to_path_buf(), PathBuf::from);
    match compile_folder(models, &root, &out_dir) {
        Ok(compiled) => {
            for f in &compiled.read {
                println!("cargo:rerun-if-changed={}", f.display());
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
