//! The `dh_chain!` macro. The declaration grammar and the code generation live in `codegen`;
//! this crate only decides where the declaration comes from and where the code goes.
#![forbid(unsafe_code)]
