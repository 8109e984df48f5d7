//! The article's hybrid manipulator, derived with `codegen`.
#![forbid(unsafe_code)]

pub mod analysis;
pub mod article;
pub mod design;
pub mod figures;
pub mod inverse;
pub mod solve;
pub mod trajectory;

/// Code generated from `models/article_limb.dh` by the build step: Table I (`Lower`),
/// Table II (`Upper`) and the whole reference limb `T1 C_u^l T2` (`ReferenceLimb`).
pub mod article_limb {
    include!(concat!(env!("OUT_DIR"), "/article_limb.rs"));
}

/// Code generated from `models/puma560.dh`: the PUMA 560, a reference serial arm.
pub mod puma560 {
    include!(concat!(env!("OUT_DIR"), "/puma560.rs"));
}

/// Code generated from `models/hybrid.dh`: the article's whole manipulator, its reference limb
/// with the legs of both parallel mechanisms (`jacobian` is `J_s` at the end effector).
pub mod hybrid {
    include!(concat!(env!("OUT_DIR"), "/hybrid.rs"));
}
