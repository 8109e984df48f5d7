use dh_macro::dh_chain;

dh_chain! {
    chain Bad {
        convention: distal;
        columns: theta, d, a, alpha;
        joints { revolute q1, q2, q3; }
        table {
            q1, 0, 0, pi/2;
            q2, 0, 1, 0;
            q3, 0, 1, 0;
        }
        solve inverse { q1, q2, q3 from orientation; }
    }
}

fn main() {}
