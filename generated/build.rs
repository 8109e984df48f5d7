//! Turns each model file in `models/` into Rust in `OUT_DIR` (same grammar and pipeline as
//! `dh_chain!`). A bad declaration fails the build with its file, line and column.
#![forbid(unsafe_code)]

fn main() {
    codegen::build::build_script("models");
}
