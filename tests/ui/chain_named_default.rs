use dh_macro::dh_chain;

dh_chain! {
    chain Default {
        convention: distal;
        columns: theta, d, a, alpha;
        joints { revolute q1; }
        table {
            q1, 0, 1, 0;
        }
    }
}

fn main() {}
