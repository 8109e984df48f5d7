// A polynomial holds per-thread atom ids: sending one to another thread must not compile.
use codegen::cas::{Poly, Symbol};

fn main() {
    let p = Poly::sym(&Symbol::constant("h2"));
    std::thread::spawn(move || p.len());
}
