use codegen::emit::*;
use codegen::model::*;
fn main() {
    let src = std::fs::read_to_string(std::env::args().nth(1).unwrap()).unwrap();
    let t0 = std::time::Instant::now();
    let d = parse_declaration(&src).unwrap_or_else(|e| panic!("{e}"));
    for c in &d.chains {
        let c = derive_chain(c).unwrap();
        let code = emit_chain(&c).unwrap_or_else(|e| panic!("{e}"));
        println!("{:?} {:?}", code.ops, t0.elapsed());
        if std::env::args().nth(2).is_some() {
            println!("{}", rust::pretty(&code.tokens));
        }
    }
}
