//! The user build step: every `models/*.dh` becomes `OUT_DIR/*.rs`.
#![forbid(unsafe_code)]

fn main() {
    codegen::build::build_script("models");
}
