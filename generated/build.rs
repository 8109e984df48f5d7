//! Turns each model file in `models/` into Rust in `OUT_DIR` (same grammar and pipeline as
//! `dh_chain!`). A bad declaration fails the build with its file, line and column.
#![forbid(unsafe_code)]

/// The algebra allocates small polynomials by the tens of thousands per model; mimalloc
/// serves them in a fraction of the system allocator's instructions.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    codegen::build::build_script("models");
}
