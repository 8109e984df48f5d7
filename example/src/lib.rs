//! What a user crate looks like: a model folder compiled by its `build.rs` (one call to
//! `codegen::build::build_script`) and a declaration in the `dh_chain!` macro; the crate depends
//! on `dh-runtime` and `dh-macro` only, and `codegen` as a build-dependency.
//!
//! ```
//! use dh_example::{Slider, SliderParams, Wrist, WristParams};
//!
//! let p = WristParams::default();
//! let q = [0.4, 1.2, -0.3];
//! let active = Wrist::actives(&q, &p);
//! // forward: every branch, the start among the solved ones
//! assert!(Wrist::forward(&active, &p).iter().filter_map(|b| b.solved()).any(|s| {
//!     s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9)
//! }));
//! // inverse of its pose
//! let pose = Wrist::transform(&q, &p);
//! assert!(Wrist::inverse(&pose, &p).iter().filter_map(|b| b.solved()).any(|s| {
//!     s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9)
//! }));
//! # let _ = (Slider, SliderParams::default());
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

include!(concat!(env!("OUT_DIR"), "/wrist.rs"));

dh_macro::dh_chain! {
    // A translational platform of the 3-UPU kind: a universal joint at the base, a prismatic
    // strut, a universal joint at the platform, and two more legs that keep the platform
    // parallel to the base.
    chain Slider {
        convention: distal;
        columns: d, theta, a, alpha;
        parameters { m = 25, n = 14, e = 10, g = 6 }
        joints { revolute u1, u2; prismatic strut; }
        table {
            0, u1,  0,     pi/2;
            0, u2,  strut, 0;
            0, -u2, 0,     -pi/2;
            0, -u1, 0,     0;
        }
        points {
            M2 in base = [m, 0, n];
            M3 in base = [m, 0, -n];
            H2 in end = [e, 0, g];
            H3 in end = [e, 0, -g];
        }
        legs {
            La = H2 - M2;
            Lb = H3 - M3;
        }
        active { strut, La, Lb }
        solve forward {
            u2 from Lb - La;
            u1 from La + Lb;
        }
        solve inverse {
            u1, u2, strut from translation base;
        }
    }
}
