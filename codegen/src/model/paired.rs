//! The forward kinematics of a platform held at three points, each by two legs from the base
//! (a 6-3 Gough-Stewart platform, or the octahedral 3-3): found here from the legs, solved
//! by `dh_runtime::PairedForward` through one polynomial of degree 16.
//!
//! The class: a virtual chain of the platform's pose, six legs whose lengths are the actives,
//! each from a point no joint moves to a point of the end body, and three distinct end points
//! (by their coordinates), each joined by two legs from distinct anchors; or three distinct
//! base points so joined to the platform (a 3-6 platform, solved from the platform's side). Each point then lies
//! on the circle where its two legs' spheres meet, and the platform's side lengths are three
//! equations, each biquadratic in two of the circles' half-angle tangents: their two
//! resultants give the univariate in the first, of degree `2 * 4 + 4 * 2 = 16` (the degrees
//! in each tangent of the first resultant and of the third equation).

use crate::cas::{CasError, Poly, Symbol};

/// The degree of the univariate: each side equation has degree 2 in each tangent, their
/// resultant in the shared one degree 4 in each of the others, and the resultant of that with
/// the third `4 * 2 + 2 * 4`.
pub const PAIRED_DEGREE: usize = 2 * 2 * 2 + 2 * 2 * 2;

/// A platform held at three points by pairs of legs.
#[derive(Clone, Debug)]
pub struct PairedLegs {
    /// Each platform point's two legs, as indices into the actives.
    pub pairs: [[usize; 2]; 3],
    /// Each platform point's two base anchors in the base frame, in the order of `pairs`.
    pub anchors: [[[Poly; 3]; 2]; 3],
    /// Each platform point in the end frame.
    pub platform: [[Poly; 3]; 3],
    /// The platform points' names.
    pub names: [String; 3],
    /// Whether the roles are swapped: three base points each joined by two legs to six
    /// platform points (a 3-6 platform), `anchors` then in the end frame and `platform` in
    /// the base frame, the pose found that of the base in the end frame.
    pub inverted: bool,
}

fn not_paired(why: String) -> CasError {
    CasError::Unsupported(format!(
        "{why}, not a platform held at three points by two legs each (a 6-3 or octahedral \
         3-3 Gough-Stewart platform)"
    ))
}

/// A point a leg joins: its name, the frame it is declared in and its position in the base
/// frame.
pub type LegEnd<'a> = (&'a str, &'a str, &'a [Poly; 3]);

/// The three pairs of legs of a mechanism with the chain `joints`, the actives `active` and
/// the legs `legs` (each its length and the two points it joins), or why it has none.
/// `platform_local` gives an end point's coordinates in the end frame.
pub fn paired_legs(
    (joints, active): (&[Symbol], &[Symbol]),
    legs: &[(&Symbol, [LegEnd; 2])],
    platform_local: impl Fn(&str) -> Result<[Poly; 3], CasError>,
) -> Result<PairedLegs, CasError> {
    let moves = |p: &[Poly; 3]| joints.iter().any(|j| p.iter().any(|c| c.involves(j)));
    if legs.len() != 6 || active.len() != 6 || joints.len() != 6 {
        return Err(not_paired(format!(
            "{} legs, {} actives and {} joints, not six of each",
            legs.len(),
            active.len(),
            joints.len()
        )));
    }
    // each leg as (active index, its base point and name, its end point and name), each
    // point in its own body's frame
    let mut ends: Vec<End> = Vec::with_capacity(6);
    for (length, [a, b]) in legs {
        let Some(index) = active.iter().position(|x| x == *length) else {
            return Err(not_paired(format!("leg `{length}` is not an active")));
        };
        let (anchor, end) = match (a.1, b.1) {
            (_, "end") if !moves(a.2) => (a, b),
            ("end", _) if !moves(b.2) => (b, a),
            _ => {
                return Err(not_paired(format!(
                    "leg `{length}` does not join a fixed point to a point in `end`"
                )))
            }
        };
        let local = platform_local(end.0)?;
        ends.push((index, (anchor.2.clone(), anchor.0), (local, end.0)));
    }
    // held at three points of the platform, or (the same solved from the platform's side)
    // at three points of the base
    let bases: Vec<End> = (ends.iter())
        .map(|(i, a, b)| (*i, b.clone(), a.clone()))
        .collect();
    match three_points(&ends, "platform") {
        Ok(paired) => Ok(paired),
        Err(on_platform) => match three_points(&bases, "base") {
            Ok(paired) => Ok(PairedLegs {
                inverted: true,
                ..paired
            }),
            Err(_) => Err(on_platform),
        },
    }
}

/// A leg as its active's index, the point it starts from and the one it meets, each with its
/// name.
type End<'a> = (usize, ([Poly; 3], &'a str), ([Poly; 3], &'a str));

/// The legs grouped by the points they meet on one body (`side`), three pairs, or why not.
fn three_points(legs: &[End], side: &str) -> Result<PairedLegs, CasError> {
    // the points by their coordinates: a vertex may be declared once per leg
    let mut vertices: Vec<([Poly; 3], String, Vec<usize>)> = Vec::new();
    for (k, (_, _, (local, name))) in legs.iter().enumerate() {
        match vertices.iter_mut().find(|(at, _, _)| at == local) {
            Some((_, _, members)) => members.push(k),
            None => vertices.push((local.clone(), name.to_string(), vec![k])),
        }
    }
    if vertices.len() != 3 || vertices.iter().any(|(_, _, members)| members.len() != 2) {
        return Err(not_paired(format!(
            "the legs meet the {side} at {} points ({})",
            vertices.len(),
            (vertices.iter())
                .map(|(_, n, members)| format!("`{n}` by {}", members.len()))
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let pair = |k: usize| [vertices[k].2[0], vertices[k].2[1]];
    for (k, (_, name, _)) in vertices.iter().enumerate() {
        let [i, j] = pair(k);
        if legs[i].1 .0 == legs[j].1 .0 {
            return Err(not_paired(format!(
                "the two legs to `{name}` start at one anchor"
            )));
        }
    }
    Ok(PairedLegs {
        pairs: std::array::from_fn(|k| pair(k).map(|i| legs[i].0)),
        anchors: std::array::from_fn(|k| pair(k).map(|i| legs[i].1 .0.clone())),
        platform: std::array::from_fn(|k| vertices[k].0.clone()),
        names: std::array::from_fn(|k| vertices[k].1.clone()),
        inverted: false,
    })
}
