use dh_macro::dh_chain;

// A planar arm: no row of its rotation depends on q2 and q3 alone.
dh_chain! {
    chain Planar {
        convention: distal;
        columns: theta, d, a, alpha;
        joints { revolute q1, q2, q3; }
        table {
            q1, 0, 1, 0;
            q2, 0, 1, 0;
            q3, 0, 1, 0;
        }
        solve inverse { q2, q3 from orientation; q1 from orientation; }
    }
}

fn main() {}
