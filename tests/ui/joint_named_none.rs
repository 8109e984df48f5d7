use dh_macro::dh_chain;

dh_chain! {
    chain Bad {
        convention: distal;
        columns: theta, d, a, alpha;
        joints { revolute None, q2; }
        table {
            None, 0, 1, 0;
            q2, 0, 1, 0;
        }
    }
}

fn main() {}
