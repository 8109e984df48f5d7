use dh_macro::dh_chain;

dh_chain! {
    chain Bad {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { pi = 3 }
        joints { revolute q1; }
        table {
            q1, 0, 1, pi/2;
        }
    }
}

fn main() {}
