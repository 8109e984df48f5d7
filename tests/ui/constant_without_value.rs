use dh_macro::dh_chain;

dh_chain! {
    chain Bad {
        convention: distal;
        columns: theta, d, a, alpha;
        constants { offset }
        joints { revolute q1; }
        table {
            q1, offset, 1, 0;
        }
    }
}

fn main() {}
