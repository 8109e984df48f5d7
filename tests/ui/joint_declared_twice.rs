use dh_macro::dh_chain;

dh_chain! {
    chain Bad {
        convention: distal;
        columns: theta, d, a, alpha;
        joints { revolute q1, q2; prismatic q1; }
        table {
            q1, 0, 1, 0;
            q2, 0, 1, 0;
        }
    }
}

fn main() {}
