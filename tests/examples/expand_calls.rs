//! Expands a model file N times, for instruction counts of the derivation under
//! `valgrind --tool=callgrind`: `expand_calls MODEL.dh N` (`--features mimalloc`: with the
//! build step's allocator). `N = 0` prints the expansion instead, to compare two builds.

#[cfg(feature = "mimalloc")]
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("generated/models/puma560.dh");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let src = match std::fs::read_to_string(path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
    };
    if n == 0 {
        println!("{}", codegen::expand_declaration(&src).unwrap());
        return;
    }
    let mut tokens = 0;
    for _ in 0..n {
        match codegen::expand_declaration(&src) {
            Ok(t) => tokens += t.into_iter().count(),
            Err(e) => {
                eprintln!("{path}: {e}");
                std::process::exit(1);
            }
        }
    }
    println!("{tokens} top-level tokens");
}
