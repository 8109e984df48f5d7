//! Limbs closed at a point through passive joints (`coincide { T2 = M2; }`), reduced to the
//! distances they keep: a limb whose passive joints meet at one point `C` (a spherical or
//! universal joint) and end at a point `A` holds `A` on a sphere about `C`. Where the closing
//! point `B` coincides with `A`, the passive angles only point the limb at `B`, and what is
//! left is `|B - C| = |A - C|`: a rod where that distance is fixed by the design, a leg where
//! it is one prismatic active (an S-P-S or U-P-U limb). The reduced mechanism is derived as
//! one declared with those rods or legs, so both give the same formulas.
//!
//! A single passive axis through `C` turns `A` on a circle: the closure then keeps the
//! distance alone only where `B` keeps to that circle's plane at every configuration (a
//! planar mechanism), which is checked exactly.
//!
//! Trailing passive joints about `A` itself (the second spherical joint of an S-P-S limb)
//! move nothing the closure keeps. The passive angles are not solved for: the leg's or the
//! rod's direction gives them.

use super::decl::{LegDecl, LimbDecl, Param, PointDecl, RodDecl, Row, Spanned};
use super::elements::row_elements;
use super::limbs::numeric_rank;
use crate::cas::{canonical, factor_trig, CasError, Expr, Matrix, Poly, Symbol, SymbolKind};
use crate::kinematics::Convention;

/// What the reduction reads besides the parts it rewrites.
pub(super) struct Closing<'a> {
    /// The chain's convention, which the limbs share.
    pub convention: Convention,
    /// The design parameters, with their defaults for a generic configuration.
    pub parameters: &'a [Param],
    /// The declared actives: a limb joint not among them is passive.
    pub active: &'a [Spanned<Symbol>],
    /// Whether a name is declared already (for the names the reduction adds).
    pub taken: &'a dyn Fn(&str) -> bool,
    /// The chain's rows, base and tool transforms, and named frames: where the points are.
    pub chain: ChainFrames<'a>,
}

/// The parts of the chain that place its frames in the world.
pub(super) struct ChainFrames<'a> {
    pub rows: &'a [Row],
    pub base: Option<&'a [Expr]>,
    pub tool: Option<&'a [Expr]>,
    pub frames: &'a [(Spanned<String>, usize)],
}

/// The parts of a mechanism the reduction rewrites: its limbs, points, legs and rods.
pub(super) type Parts = (Vec<LimbDecl>, Vec<PointDecl>, Vec<LegDecl>, Vec<RodDecl>);

/// The parts rewritten, and one line per limb reduced saying what it became.
pub(super) type Closed = (
    Vec<LimbDecl>,
    Vec<PointDecl>,
    Vec<LegDecl>,
    Vec<RodDecl>,
    Vec<String>,
);

/// The parts as the reduction rewrites them.
struct Rewritten {
    limbs: Vec<LimbDecl>,
    points: Vec<PointDecl>,
    legs: Vec<LegDecl>,
    rods: Vec<RodDecl>,
    notes: Vec<String>,
}

/// An error at a byte range of the declaration.
pub(super) struct ClosureError {
    pub offset: usize,
    pub len: usize,
    pub message: String,
}

fn at(s: &Spanned<String>, message: String) -> ClosureError {
    ClosureError {
        offset: s.offset,
        len: s.value.len().max(1),
        message,
    }
}

/// A coincidence as declared: `A = B`.
pub(super) type Coincidence = (Spanned<String>, Spanned<String>);

/// The limb a point sits on, and the index of its frame in the limb's elements.
fn on_limb(limbs: &[LimbDecl], frame: &str) -> Option<(usize, usize)> {
    limbs.iter().enumerate().find_map(|(k, l)| {
        if l.name.value == frame {
            return Some((k, l.rows.len()));
        }
        (l.frames.iter().find(|(n, _)| n.value == frame)).map(|(_, i)| (k, *i))
    })
}

/// What a closing limb becomes.
struct Reduction {
    limb: usize,
    /// The rows the limb keeps (those before its first passive joint).
    keep: usize,
    /// The centre of the passive joints, in `frame`.
    center: [Expr; 3],
    frame: String,
    /// The closing point on the limb, and the point it coincides with.
    ends: [String; 2],
    distance: Distance,
}

/// The distance a reduced limb keeps.
enum Distance {
    /// Fixed by the design: a rod of this length.
    Fixed(Expr),
    /// A prismatic active: a leg of this length.
    Active(Symbol),
}

/// Every limb with passive joints, reduced through its coincidence to a rod or a leg; each
/// such limb must be closed exactly once, and each coincidence must close one.
pub(super) fn close_limbs(
    ctx: &Closing,
    (limbs, points, legs, rods): Parts,
    coincide: &[Coincidence],
) -> Result<Closed, ClosureError> {
    let mut parts = Rewritten {
        limbs,
        points,
        legs,
        rods,
        notes: Vec::new(),
    };
    let mut closed: Vec<Option<&Spanned<String>>> = vec![None; parts.limbs.len()];
    let mut reductions = Vec::new();
    for (a, b) in coincide {
        let ((k, frame_index), end_name, end, other) = closing_end(ctx, &parts, (a, b))?;
        if let Some(first) = closed[k] {
            return Err(at(
                end_name,
                format!(
                    "limb `{}` is closed twice (also at `{}`): a limb closes at one point",
                    parts.limbs[k].name.value, first.value
                ),
            ));
        }
        closed[k] = Some(end_name);
        let passive = passive_joints(ctx, &parts.limbs[k]);
        let r = reduce(
            ctx,
            (&parts.limbs, k),
            &passive,
            (&end, frame_index),
            &other,
        )?;
        reductions.push(check_reduction(&parts, r, &end, &other)?);
    }
    let open = (0..parts.limbs.len()).find_map(|k| {
        let first = passive_joints(ctx, &parts.limbs[k]).first().cloned();
        first.filter(|_| closed[k].is_none()).map(|j| (k, j))
    });
    if let Some((k, j)) = open {
        let limb = &parts.limbs[k];
        let decl = limb.joints.iter().find(|d| d.symbol == j);
        return Err(ClosureError {
            offset: decl.map_or(limb.name.offset, |d| d.offset),
            len: j.name().len(),
            message: format!(
                "joint `{}` of limb `{}` is neither active nor closed: name it in `active`, \
                 or close the limb at a point with `coincide {{ POINT = POINT; }}`",
                j.name(),
                limb.name.value
            ),
        });
    }
    apply(ctx, &mut parts, reductions);
    Ok((
        parts.limbs,
        parts.points,
        parts.legs,
        parts.rods,
        parts.notes,
    ))
}

/// A limb's joints that are not among the actives.
fn passive_joints(ctx: &Closing, l: &LimbDecl) -> Vec<Symbol> {
    (l.joints.iter().map(|j| j.symbol.clone()))
        .filter(|s| !ctx.active.iter().any(|a| &a.value == s))
        .collect()
}

/// Which of the two points is on a limb with passive joints (that limb and the point's frame
/// index in it, the point's name as written, and the point), and the other point.
#[allow(clippy::type_complexity)]
fn closing_end<'a>(
    ctx: &Closing,
    parts: &Rewritten,
    (a, b): (&'a Spanned<String>, &'a Spanned<String>),
) -> Result<((usize, usize), &'a Spanned<String>, PointDecl, PointDecl), ClosureError> {
    let point = |n: &Spanned<String>| -> Result<&PointDecl, ClosureError> {
        let found = parts.points.iter().find(|p| p.name.value == n.value);
        found.ok_or_else(|| {
            at(
                n,
                format!("unknown point `{}`; declare it under `points`", n.value),
            )
        })
    };
    let (pa, pb) = (point(a)?, point(b)?);
    let closing = |p: &PointDecl| {
        on_limb(&parts.limbs, &p.frame.value)
            .filter(|(k, _)| !passive_joints(ctx, &parts.limbs[*k]).is_empty())
    };
    match (closing(pa), closing(pb)) {
        (Some(_), Some(_)) => Err(at(
            a,
            format!(
                "points `{}` and `{}` are both on limbs with passive joints: a coincidence \
                 closes one such limb at a point of another body",
                a.value, b.value
            ),
        )),
        (None, None) => Err(at(
            a,
            format!(
                "neither `{}` nor `{}` is on a limb with passive joints: a coincidence \
                 closes a limb through its passive joints",
                a.value, b.value
            ),
        )),
        (Some(e), None) => Ok((e, a, pa.clone(), pb.clone())),
        (None, Some(e)) => Ok((e, b, pb.clone(), pa.clone())),
    }
}

/// A reduction the rest of the declaration allows: no other point of the limb left on the
/// rows it loses, and a leg only between points of the chain.
fn check_reduction(
    parts: &Rewritten,
    r: Reduction,
    end: &PointDecl,
    other: &PointDecl,
) -> Result<Reduction, ClosureError> {
    let limb = &parts.limbs[r.limb];
    let lost = (parts.points.iter()).find(|p| {
        p.name.value != end.name.value
            && on_limb(&parts.limbs, &p.frame.value)
                .is_some_and(|(l, i)| l == r.limb && (r.keep == 0 || i > r.keep))
    });
    if let Some(p) = lost {
        return Err(at(
            &p.name,
            format!(
                "point `{}` sits on limb `{}` after its passive joints, which are not solved \
                 for: only the point the limb closes at may",
                p.name.value, limb.name.value
            ),
        ));
    }
    if let Distance::Active(_) = &r.distance {
        if r.keep > 0 {
            return Err(at(
                &limb.name,
                format!(
                    "limb `{}` keeps an actuated length from a point that its actives move: a \
                     leg runs between points of the chain",
                    limb.name.value
                ),
            ));
        }
        if on_limb(&parts.limbs, &other.frame.value).is_some() {
            return Err(at(
                &other.name,
                format!(
                    "limb `{}` closes an actuated length at `{}`, a point of another limb: a \
                     leg runs between points of the chain",
                    limb.name.value, other.name.value
                ),
            ));
        }
    }
    Ok(r)
}

/// The centre, the distance and the rows kept of one closing limb; `end` is its point at
/// the coincidence with its frame's element index, `other` the point it meets.
fn reduce(
    ctx: &Closing,
    (limbs, k): (&[LimbDecl], usize),
    passive: &[Symbol],
    (end, end_index): (&PointDecl, usize),
    other: &PointDecl,
) -> Result<Reduction, ClosureError> {
    let limb = &limbs[k];
    let algebra = |e: CasError| at(&limb.name, format!("limb `{}`: {e}", limb.name.value));
    if let Some(j) = passive.iter().find(|j| j.kind() != SymbolKind::Revolute) {
        let decl = limb.joints.iter().find(|d| &d.symbol == j);
        return Err(ClosureError {
            offset: decl.map_or(limb.name.offset, |d| d.offset),
            len: j.name().len(),
            message: format!(
                "joint `{}` of limb `{}` is a passive slide: a limb closes at a point through \
                 passive revolute joints about one centre (an actuated slide is an active)",
                j.name(),
                limb.name.value
            ),
        });
    }
    let (first, after) = split_rows(limb, passive, (end, end_index))?;
    let elems = row_elements(ctx.convention, &limb.rows).map_err(algebra)?;
    let (local, center, squared) = center_of(limb, passive, (&elems, first), (end, end_index))
        .map_err(|e| match e {
            Found::Algebra(e) => algebra(e),
            Found::Error(e) => e,
        })?;
    let joints: Vec<Symbol> = limb.joints.iter().map(|j| j.symbol.clone()).collect();
    let rank = turning_rank(ctx, &local, passive, &joints).map_err(algebra)?;
    let planar = || -> Result<bool, CasError> {
        let turn = Turn {
            first,
            center: &center,
            local: &local,
        };
        in_its_plane(ctx, (limbs, k), passive, &elems, &turn, other)
    };
    if rank == 0 {
        return Err(at(
            &end.name,
            format!(
                "point `{}` sits at the centre of limb `{}`'s passive joints, which then turn \
                 nothing the closure holds: close the limb at a point away from its centre",
                end.name.value, limb.name.value
            ),
        ));
    }
    if rank == 1 && !planar().map_err(algebra)? {
        return Err(at(
            &limb.name,
            format!(
                "limb `{}`'s passive joints {} turn `{}` about one axis only, and the point \
                 it closes at does not keep to that turn's plane: closing it at a point needs \
                 two axes through the centre (a universal or spherical joint), or a planar \
                 mechanism",
                limb.name.value,
                names(passive),
                end.name.value
            ),
        ));
    }
    let distance = distance_kept(limb, &after, &squared, (end, other))?;
    // the centre in the frame of the chain the limb starts from, when no row is kept
    let (center, frame) = if first == 0 {
        let base = match &limb.base {
            Some(b) => Matrix::from_exprs(4, 4, b).map_err(algebra)?,
            None => Matrix::identity(4),
        };
        let center = apply_to(&base, &center, true);
        (
            before_tool(ctx, &limb.from.value, center).map_err(algebra)?,
            limb.from.value.clone(),
        )
    } else {
        (center, limb.name.value.clone())
    };
    Ok(Reduction {
        limb: k,
        keep: first,
        center: center.map(|c| c.to_expr()),
        frame,
        ends: [end.name.value.clone(), other.name.value.clone()],
        distance,
    })
}

/// A point given in a frame as a limb starts from it, in that frame as a point declared in it
/// is placed: a limb starts from the chain's last frame before its tool, and a point in that
/// frame is placed after the tool, so the point is moved back through the tool's inverse.
fn before_tool(ctx: &Closing, frame: &str, point: [Poly; 3]) -> Result<[Poly; 3], CasError> {
    let last = ctx.chain.rows.len();
    let at_end = frame == "end"
        || ctx
            .chain
            .frames
            .iter()
            .any(|(n, k)| n.value == frame && *k == last);
    let Some(tool) = ctx.chain.tool.filter(|_| at_end) else {
        return Ok(point);
    };
    let t = Matrix::from_exprs(4, 4, tool)?;
    // `R^T (p - d)` for the tool's rotation `R` and translation `d`
    let moved: [Poly; 3] = std::array::from_fn(|r| point[r].sub(t.get(r, 3)));
    Ok(std::array::from_fn(|c| {
        (0..3).fold(Poly::zero(), |acc, r| acc.add(&t.get(r, c).mul(&moved[r])))
    }))
}

/// The names of joints as the messages list them.
fn names(joints: &[Symbol]) -> String {
    (joints.iter().map(|j| format!("`{}`", j.name())))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether a row involves a symbol.
fn involves(row: &Row, s: &Symbol) -> bool {
    match row {
        Row::Dh(r) => r.value.iter().any(|c| c.symbols().contains(s)),
        Row::Fixed(m) => m.iter().any(|c| c.symbols().contains(s)),
    }
}

/// The index of the limb's first row with a passive joint, and the actives after it, which
/// must not appear before it; the closing point must sit after it.
fn split_rows(
    limb: &LimbDecl,
    passive: &[Symbol],
    (end, end_index): (&PointDecl, usize),
) -> Result<(usize, Vec<Symbol>), ClosureError> {
    let first = (limb.rows.iter())
        .position(|r| passive.iter().any(|p| involves(r, p)))
        .unwrap_or(limb.rows.len());
    let after: Vec<Symbol> = (limb.joints.iter().map(|j| j.symbol.clone()))
        .filter(|j| !passive.contains(j))
        .filter(|j| limb.rows[first..].iter().any(|r| involves(r, j)))
        .collect();
    if let Some(j) = (after.iter()).find(|j| limb.rows[..first].iter().any(|r| involves(r, j))) {
        return Err(at(
            &limb.name,
            format!(
                "joint `{}` of limb `{}` appears both before and after its passive joints",
                j.name(),
                limb.name.value
            ),
        ));
    }
    if end_index <= first {
        return Err(at(
            &end.name,
            format!(
                "point `{}` sits before limb `{}`'s passive joints, which then cannot close it",
                end.name.value, limb.name.value
            ),
        ));
    }
    Ok((first, after))
}

/// Why no centre was found: the algebra's error, or the limb's.
enum Found {
    Algebra(CasError),
    Error(ClosureError),
}

impl From<CasError> for Found {
    fn from(e: CasError) -> Found {
        Found::Algebra(e)
    }
}

/// The closing point and the centre in the coordinates of the frame before the first
/// passive row, and the squared distance between them, free of the passive joints: the
/// centre is the first origin of the frames from that row to the point's that no joint
/// moves and that keeps the distance.
#[allow(clippy::type_complexity)]
fn center_of(
    limb: &LimbDecl,
    passive: &[Symbol],
    (elems, first): (&[Matrix], usize),
    (end, end_index): (&PointDecl, usize),
) -> Result<([Poly; 3], [Poly; 3], Poly), Found> {
    let mut m = Matrix::identity(4);
    let mut origins = vec![origin(&m)];
    for e in &elems[first..end_index] {
        m = m.mul(e)?;
        origins.push(origin(&m));
    }
    let coords = (end.coords.iter().map(canonical)).collect::<Result<Vec<_>, _>>()?;
    let coords: [Poly; 3] = std::array::from_fn(|r| coords[r].clone());
    let local = apply_to(&m, &coords, true);
    let fixed =
        |c: &[Poly; 3]| !(c.iter()).any(|x| limb.joints.iter().any(|j| x.involves(&j.symbol)));
    let found = origins.iter().filter(|c| fixed(c)).find_map(|c| {
        let d: [Poly; 3] = std::array::from_fn(|k| local[k].sub(&c[k]));
        let squared = Poly::dot(d.iter().zip(&d));
        (!passive.iter().any(|p| squared.involves(p))).then(|| (c.clone(), squared))
    });
    let Some((center, squared)) = found else {
        return Err(Found::Error(at(
            &limb.name,
            format!(
                "limb `{}`'s passive joints {} do not meet at one point that keeps `{}` at a \
                 fixed distance: a limb closes at a point through a spherical or universal \
                 joint (axes through one point)",
                limb.name.value,
                names(passive),
                end.name.value
            ),
        )));
    };
    Ok((local, center, squared))
}

/// The distance a closed limb keeps: fixed (a rod of its square root) or one prismatic
/// active after the passive joints (a leg); every active after them must set it.
fn distance_kept(
    limb: &LimbDecl,
    after: &[Symbol],
    squared: &Poly,
    (end, other): (&PointDecl, &PointDecl),
) -> Result<Distance, ClosureError> {
    let in_distance: Vec<&Symbol> = after.iter().filter(|j| squared.involves(j)).collect();
    if let Some(j) = after.iter().find(|j| !in_distance.contains(j)) {
        return Err(at(
            &limb.name,
            format!(
                "active `{}` of limb `{}` moves nothing its closure at `{}` keeps",
                j.name(),
                limb.name.value,
                other.name.value
            ),
        ));
    }
    let printed = crate::cas::print::sympy(&squared.to_expr());
    match in_distance[..] {
        [] => square_root(squared).map(Distance::Fixed).ok_or_else(|| {
            at(
                &limb.name,
                format!(
                    "limb `{}` keeps `{}` at the distance sqrt({printed}) from its centre, \
                     which is not a polynomial in the parameters: name that length as a \
                     parameter",
                    limb.name.value, end.name.value
                ),
            )
        }),
        [l] if l.kind() == SymbolKind::Prismatic
            && squared.sub(&Poly::sym(l).mul(&Poly::sym(l))).is_zero() =>
        {
            Ok(Distance::Active(l.clone()))
        }
        _ => Err(at(
            &limb.name,
            format!(
                "limb `{}` keeps `{}` at the distance sqrt({printed}) from its centre: a \
                 closed limb's distance is fixed by the design or is one prismatic active",
                limb.name.value, end.name.value
            ),
        )),
    }
}

/// A closing limb's turn about its centre: the index of its first passive row, the centre
/// and the closing point in the coordinates of the frame before that row.
struct Turn<'a> {
    first: usize,
    center: &'a [Poly; 3],
    local: &'a [Poly; 3],
}

/// Where the passive joints turn the closing point about one axis `n` only: whether the
/// point it meets keeps the closing point's height along `n` over the centre, at every
/// configuration (a planar mechanism's, whose axes are all normal to its plane). The closure
/// then holds the distance alone, as for a spherical joint.
fn in_its_plane(
    ctx: &Closing,
    (limbs, k): (&[LimbDecl], usize),
    passive: &[Symbol],
    elems: &[Matrix],
    turn: &Turn,
    other: &PointDecl,
) -> Result<bool, CasError> {
    let limb = &limbs[k];
    let Some(row) =
        (turn.first..limb.rows.len()).find(|&i| passive.iter().any(|p| involves(&limb.rows[i], p)))
    else {
        return Ok(false);
    };
    // the joint's axis: z before its row (distal) or after it (proximal)
    let through = match ctx.convention {
        Convention::Distal => row,
        Convention::Proximal => row + 1,
    };
    let mut m = Matrix::identity(4);
    for e in &elems[turn.first..through] {
        m = m.mul(e)?;
    }
    let axis: [Poly; 3] = std::array::from_fn(|r| m.get(r, 2).clone());
    let rise: [Poly; 3] = std::array::from_fn(|r| turn.local[r].sub(&turn.center[r]));
    let height = Poly::dot(rise.iter().zip(&axis));
    if limb.joints.iter().any(|j| height.involves(&j.symbol)) {
        return Ok(false);
    }
    let mut before = frame_in_world(ctx, limbs, &limb.from.value, false)?;
    if let Some(b) = &limb.base {
        before = before.mul(&Matrix::from_exprs(4, 4, b)?)?;
    }
    for e in &elems[..turn.first] {
        before = before.mul(e)?;
    }
    let center = apply_to(&before, turn.center, true);
    let axis = apply_to(&before, &axis, false);
    let coords = (other.coords.iter().map(canonical)).collect::<Result<Vec<_>, _>>()?;
    let coords: [Poly; 3] = std::array::from_fn(|r| coords[r].clone());
    let meets = apply_to(&in_world(ctx, limbs, &other.frame.value)?, &coords, true);
    let gap: [Poly; 3] = std::array::from_fn(|r| meets[r].sub(&center[r]));
    Ok(Poly::dot(gap.iter().zip(&axis)).sub(&height).is_zero())
}

/// `m` applied to a point (`moved`: with its translation) or to a direction.
fn apply_to(m: &Matrix, v: &[Poly; 3], moved: bool) -> [Poly; 3] {
    std::array::from_fn(|r| {
        let start = if moved {
            m.get(r, 3).clone()
        } else {
            Poly::zero()
        };
        (0..3).fold(start, |acc, k| acc.add(&m.get(r, k).mul(&v[k])))
    })
}

/// The transform of a frame in the world where a point in it is placed: of the chain (after
/// its base, and its tool for the last frame, as `points` are placed) or of a limb (after
/// the frame it starts from, which a limb takes before the tool).
fn in_world(ctx: &Closing, limbs: &[LimbDecl], frame: &str) -> Result<Matrix, CasError> {
    frame_in_world(ctx, limbs, frame, true)
}

fn frame_in_world(
    ctx: &Closing,
    limbs: &[LimbDecl],
    frame: &str,
    tool: bool,
) -> Result<Matrix, CasError> {
    if let Some((k, i)) = on_limb(limbs, frame) {
        let l = &limbs[k];
        let mut m = frame_in_world(ctx, limbs, &l.from.value, false)?;
        if let Some(b) = &l.base {
            m = m.mul(&Matrix::from_exprs(4, 4, b)?)?;
        }
        for e in row_elements(ctx.convention, &l.rows[..i])? {
            m = m.mul(&e)?;
        }
        return Ok(m);
    }
    let chain = &ctx.chain;
    let stop = match frame {
        "base" => return Ok(Matrix::identity(4)),
        "end" => chain.rows.len(),
        f => (chain.frames.iter().find(|(n, _)| n.value == f)).map_or(0, |(_, k)| *k),
    };
    let mut m = match chain.base {
        Some(b) => Matrix::from_exprs(4, 4, b)?,
        None => Matrix::identity(4),
    };
    for e in row_elements(ctx.convention, &chain.rows[..stop])? {
        m = m.mul(&e)?;
    }
    if let (Some(t), true) = (chain.tool, tool && stop == chain.rows.len()) {
        m = m.mul(&Matrix::from_exprs(4, 4, t)?)?;
    }
    Ok(m)
}

/// The translation of a transform.
fn origin(m: &Matrix) -> [Poly; 3] {
    std::array::from_fn(|r| m.get(r, 3).clone())
}

/// The rank of the closing point's derivatives in the passive joints at a generic
/// configuration: 2 where they turn it over a sphere about the centre, 1 about one axis.
fn turning_rank(
    ctx: &Closing,
    local: &[Poly; 3],
    passive: &[Symbol],
    joints: &[Symbol],
) -> Result<usize, CasError> {
    let value = |s: &Symbol| -> Option<f64> {
        if let Some(k) = joints.iter().position(|j| j == s) {
            return Some(0.3 + 0.7548776662466927 * (k + 1) as f64);
        }
        let k = ctx.parameters.iter().position(|p| &p.symbol == s)?;
        Some(
            ctx.parameters[k]
                .default
                .unwrap_or(1.1 + 0.5698402909980532 * k as f64),
        )
    };
    let mut rows = Vec::with_capacity(3);
    for x in local {
        let row = (passive.iter())
            .map(|p| x.diff(p)?.eval(&value))
            .collect::<Result<Vec<f64>, CasError>>()?;
        rows.push(row);
    }
    Ok(numeric_rank(rows))
}

/// `sqrt(p)` as an expression where `p` is a square: each factor of even multiplicity and
/// the rational unit a square, or a square times an integer whose root is a radical.
fn square_root(p: &Poly) -> Option<Expr> {
    let f = factor_trig(p).ok()?;
    if f.unit.is_negative() || f.factors.iter().any(|(_, m)| m % 2 != 0) {
        return None;
    }
    let (n, d) = f.unit.small_parts()?;
    let unit = Expr::sqrt_int(n.checked_mul(d)?) * Expr::rational(1, d);
    let root =
        (f.factors.iter()).fold(unit, |acc, (g, m)| acc * g.to_expr().pow(i64::from(*m / 2)));
    canonical(&root).ok().map(|r| r.to_expr())
}

/// The parts rewritten: each closing limb cut before its first passive joint (or removed),
/// its closing point removed, its centre a new point and its distance a rod or a leg.
fn apply(ctx: &Closing, parts: &mut Rewritten, mut reductions: Vec<Reduction>) {
    let mut fresh: Vec<String> = Vec::new();
    let mut name = |wanted: String, parts: &Rewritten| {
        let mut n = wanted;
        let used = |n: &str, parts: &Rewritten| {
            (ctx.taken)(n)
                || fresh.iter().any(|f| f == n)
                || parts.points.iter().any(|p| p.name.value == n)
        };
        while used(&n, parts) {
            n.push('_');
        }
        fresh.push(n.clone());
        n
    };
    reductions.sort_by_key(|r| r.limb);
    for r in &reductions {
        let limb = parts.limbs[r.limb].clone();
        let first_passive = limb.rows[r.keep..]
            .iter()
            .find_map(|row| limb.joints.iter().find(|j| involves(row, &j.symbol)))
            .map_or_else(|| "center".to_string(), |j| j.symbol.name().to_string());
        let center = name(format!("{}_{first_passive}", limb.name.value), parts);
        let spanned = |value: String| Spanned {
            value,
            offset: limb.name.offset,
        };
        parts.points.retain(|p| p.name.value != r.ends[0]);
        parts.points.push(PointDecl {
            name: spanned(center.clone()),
            frame: spanned(r.frame.clone()),
            coords: r.center.clone(),
        });
        let to = spanned(r.ends[1].clone());
        let what = match &r.distance {
            Distance::Fixed(length) => {
                let rod = match r.keep {
                    0 => limb.name.value.clone(),
                    _ => name(format!("{}_rod", limb.name.value), parts),
                };
                parts.rods.push(RodDecl {
                    name: spanned(rod.clone()),
                    to,
                    from: spanned(center.clone()),
                    length: length.clone(),
                });
                let length = crate::cas::print::sympy(length);
                format!("rod `{rod}: {} - {center} = {length}`", r.ends[1])
            }
            Distance::Active(l) => {
                parts.legs.push(LegDecl {
                    length: l.clone(),
                    to,
                    from: spanned(center.clone()),
                    offset: limb.name.offset,
                });
                format!("leg `{l} = {} - {center}`", r.ends[1])
            }
        };
        parts.notes.push(format!(
            "limb `{}` closed at `{}` through its passive joints: {what}, its centre `{center}` \
             in `{}`",
            limb.name.value, r.ends[1], r.frame
        ));
    }
    for r in reductions.iter().rev() {
        let limb = &mut parts.limbs[r.limb];
        if r.keep == 0 {
            parts.limbs.remove(r.limb);
            continue;
        }
        limb.rows.truncate(r.keep);
        limb.frames.retain(|(_, k)| *k <= r.keep);
        let kept = limb.rows.clone();
        limb.joints
            .retain(|j| kept.iter().any(|row| involves(row, &j.symbol)));
    }
}
