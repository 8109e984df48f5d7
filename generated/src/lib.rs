//! The article's hybrid manipulator, derived with `codegen`.
#![forbid(unsafe_code)]

pub mod article;
