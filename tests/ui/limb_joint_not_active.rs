use dh_macro::dh_chain;

// a five-bar whose right shoulder nobody actuates: an error at the joint
dh_chain! {
    chain FiveBarBad {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { a0 = 1, l1 = 2, l2 = 3 }
        joints { prismatic x, y; }
        base: roty(pi/2);
        table { 0, x, 0, -pi/2; pi/2, y, 0, -pi/2; }
        limb left { joints { revolute t1; } base: trans(-a0, 0, 0); table { t1, 0, l1, 0; } }
        limb right { joints { revolute t2; } base: trans(a0, 0, 0); table { t2, 0, l1, 0; } }
        points { E1 in left = [0, 0, 0]; E2 in right = [0, 0, 0]; P in end = [0, 0, 0]; }
        rods { f1: P - E1 = l2; f2: P - E2 = l2; }
        active { t1, x }
        solve inverse;
    }
}

fn main() {}
