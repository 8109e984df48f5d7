//! Names that are keywords of some Rust edition (written raw in the generated code), a name
//! outside ASCII and `e` (no constant of the expression syntax) compile and run.
use dh_macro::dh_chain;

dh_chain! {
    chain Strange {
        convention: distal;
        columns: theta, d, a, alpha;
        parameters { type = 0.5, gen = 0.2, union = 0.1, e = 1, async = 0.3 }
        joints { revolute loop, yield, θ3; prismatic move; }
        table {
            loop, type, gen, pi/2;
            yield, async, union, 0;
            θ3, 0, e, 0;
            0, move, 0, 0;
        }
    }
}

fn main() {
    let p = StrangeParams::default();
    let q = [0.1, 0.2, 0.3, 0.4];
    let t = Strange::transform(&q, &p);
    assert_eq!(t[(3, 3)], 1.0);
    assert!((t.fixed_view::<3, 3>(0, 0).determinant() - 1.0).abs() < 1e-12);
    let j = Strange::jacobian(&q, &p);
    assert!(j.iter().all(|x| x.is_finite()));
}
