use dh_macro::dh_chain;

dh_chain! {
    chain Bad {
        convention: distal;
        columns: theta, d, a, alpha;
        joints { revolute q1; }
        table { }
    }
}

fn main() {}
