//! The elements of a chain's table (each D-H row's transform and each fixed transform) and
//! the transforms between its named frames: what the chain, the mechanisms and both inverses
//! are built from.

use super::decl::{ChainDecl, Row};
use crate::cas::{CasError, Matrix};
use crate::kinematics::{dh_transform, Convention, DhRow};

/// The transform of every element of the table (rows and fixed transforms) and the tool.
pub(super) fn elements(decl: &ChainDecl) -> Result<Vec<Matrix>, CasError> {
    row_elements(decl.convention, &decl.rows)
}

/// The transform of each row of a table in a convention.
pub(super) fn row_elements(convention: Convention, rows: &[Row]) -> Result<Vec<Matrix>, CasError> {
    let mut out = Vec::with_capacity(rows.len());
    for row in rows {
        out.push(match row {
            Row::Dh(r) => {
                let [b, theta, a, alpha] = r.value.clone();
                dh_transform(convention, &DhRow { b, theta, a, alpha })?
            }
            Row::Fixed(m) => Matrix::from_exprs(4, 4, m)?,
        });
    }
    Ok(out)
}

/// The position of a frame in the element sequence: `None` for the world (`base`).
pub(super) fn frame_index(decl: &ChainDecl, name: &str) -> Option<usize> {
    match name {
        "base" => None,
        "end" => Some(decl.rows.len()),
        n => decl
            .frames
            .iter()
            .find(|(f, _)| f.value == n)
            .map(|(_, k)| *k),
    }
}

/// The transform from frame `to` coordinates to frame `from` coordinates, `from` earlier.
pub(super) fn relative(
    decl: &ChainDecl,
    elements: &[Matrix],
    from: Option<usize>,
    to: Option<usize>,
) -> Result<Matrix, CasError> {
    let mut m = Matrix::identity(4);
    if from.is_none() && to.is_some() {
        if let Some(b) = &decl.base {
            m = Matrix::from_exprs(4, 4, b)?;
        }
    }
    let (start, stop) = (from.unwrap_or(0), to.unwrap_or(0));
    for e in elements.iter().take(stop).skip(start) {
        m = m.mul(e)?;
    }
    if to == Some(decl.rows.len()) {
        if let Some(t) = &decl.tool {
            m = m.mul(&Matrix::from_exprs(4, 4, t)?)?;
        }
    }
    Ok(m)
}
