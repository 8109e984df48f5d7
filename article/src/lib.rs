//! The article's application, on the code generated from `models/hybrid.dh`: Tables I and II
//! built with the algebra ([`article`]), `J_eq` and the manipulability index with the
//! singularity classification ([`analysis`]), the figures' data ([`figures`]), the Section 5.3
//! trajectory ([`trajectory`]) and the Section 7 design search ([`design`]), and the article's
//! designs and worked examples, each defined once ([`designs`]).
//!
//! ```
//! use article::designs;
//! use generated::hybrid::Hybrid;
//!
//! // Section 5.2: the worked example's actives (Eq. 69) have 16 joint-space solutions
//! let solutions = Hybrid::forward(&designs::EQ69_ACTIVE, &designs::eq68());
//! assert_eq!(solutions.iter().filter(|b| b.solved().is_some()).count(), 16);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analysis;
pub mod article;
pub mod design;
pub mod designs;
pub mod figures;
pub mod trajectory;
