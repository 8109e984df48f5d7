//! The article's notation read, and the display step: readable forms checked equal to their input.

pub(in crate::cas) mod display;
pub(in crate::cas) mod parse;
