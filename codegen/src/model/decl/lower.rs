//! The checks that need the whole chain, one per concern, and the lowering of a [`RawChain`]
//! into a [`ChainDecl`].

use super::ast::{
    task_row, ChainDecl, Column, InverseSource, InverseStepDecl, Joint, LegDecl, LimbDecl,
    PointDecl, Row, SolveStep, Spanned,
};
use super::parse::{error, Parser, RawChain, RawInverse, RawRow, RawStep};
use super::{limits, DeclError};
use crate::cas::{Expr, Symbol};
use crate::kinematics::Convention;

/// Every name the chain declares, where it is declared: parameters, joints, leg lengths, limb
/// joints and constants.
fn declared_names(
    parameters: &[super::ast::Param],
    joints: &[Joint],
    legs: &[LegDecl],
    limbs: &[super::parse::RawLimb],
    constants: Vec<Spanned<String>>,
) -> Vec<Spanned<String>> {
    parameters
        .iter()
        .map(|p| (p.symbol.name(), p.offset))
        .chain(joints.iter().map(|j| (j.symbol.name(), j.offset)))
        .chain(legs.iter().map(|l| (l.length.name(), l.offset)))
        .chain(
            limbs
                .iter()
                .flat_map(|l| &l.joints)
                .map(|j| (j.symbol.name(), j.offset)),
        )
        .map(|(value, offset)| Spanned {
            value: value.to_string(),
            offset,
        })
        .chain(constants)
        .collect()
}

/// The entries every chain must have.
struct Required {
    convention: Convention,
    columns: [Column; 4],
    rows: Vec<RawRow>,
}

impl Parser<'_> {
    /// The checks that need the whole chain, and the lowering into a [`ChainDecl`].
    pub(super) fn lower(
        &self,
        name: Spanned<String>,
        raw: RawChain,
    ) -> Result<ChainDecl, DeclError> {
        let RawChain {
            convention,
            columns,
            parameters,
            joints,
            rows,
            base,
            tool,
            tool_point,
            tool_point_name,
            frames,
            points,
            legs,
            limbs,
            rods,
            coincide,
            active,
            task,
            forward_raw,
            inverse_raw,
            inverse_requested,
            free_raw,
            forward_requested,
            constant_names,
            roles,
            ..
        } = raw;
        let declared = declared_names(&parameters, &joints, &legs, &limbs, constant_names);
        self.check_names(&name, &declared)?;
        let required = self.required(&name, convention, columns, rows, &joints)?;
        self.check_sizes(&name, &joints, &required.rows)?;
        let rows = in_column_order(required.rows, &required.columns);
        self.check_joints_used(&joints, &rows)?;
        let limbs = self.lower_limbs(limbs, &required.columns, (&joints, &rows, &frames))?;
        self.check_point_frames(&points, &frames, &limbs)?;
        // the actives before the closed limbs are reduced: their joints are among them
        let limb_joints: Vec<Joint> = limbs.iter().flat_map(|l| l.joints.clone()).collect();
        let every_joint: Vec<Joint> = joints.iter().chain(&limb_joints).cloned().collect();
        let active = self.resolve_active(active.unwrap_or_default(), &every_joint, &legs)?;
        let closing = crate::model::closure::Closing {
            convention: required.convention,
            parameters: &parameters,
            active: &active,
            taken: &|n: &str| roles.contains_key(n) || n == "base" || n == "end",
            chain: crate::model::closure::ChainFrames {
                rows: &rows,
                base: base.as_deref(),
                tool: tool.as_deref(),
                frames: &frames,
            },
        };
        let parts = (limbs, points, legs, rods);
        let closed = crate::model::closure::close_limbs(&closing, parts, &coincide)
            .map_err(|e| self.err_at(e.offset, e.len, e.message))?;
        let (limbs, points, legs, rods, closures) = closed;
        self.check_legs(&legs, &points)?;
        self.check_rods(&rods, &points, &legs, &parameters)?;
        if let Some(task) = &task {
            self.check_task(task, &joints, &legs)?;
        }
        self.check_limb_solvers((&limbs, &rods, &legs), &forward_raw, &inverse_raw)?;
        let forward = self.resolve_forward(forward_raw, &joints, &legs, &active)?;
        let inverse = self.resolve_inverse(inverse_raw, &joints, &frames)?;
        let free_joints = self.resolve_free(&free_raw, &joints, !inverse.is_empty())?;
        if let Some(at) = &forward_requested {
            if legs.is_empty() && rods.is_empty() {
                return Err(self.err_on(at, "`solve forward;` finds a mechanism's forward kinematics; a serial chain's is its transform".into()));
            }
            if !forward.is_empty() {
                return Err(self.err_on(at, "the forward steps are declared; `solve forward;` asks for them to be found instead, so give one or the other".into()));
            }
        }
        if let (Some(first), false) = (free_raw.first(), legs.is_empty() && rods.is_empty()) {
            return Err(self.err_on(
                first,
                "a mechanism's inverse takes its pose alone: `free` gives joints of a \
                 serial arm"
                    .into(),
            ));
        }
        Ok(ChainDecl {
            name,
            convention: required.convention,
            columns: required.columns,
            parameters,
            joints,
            rows,
            base,
            tool,
            tool_point,
            tool_point_name,
            frames,
            points,
            legs,
            limbs,
            rods,
            closures,
            active,
            task: task.map(lowered_task),
            forward,
            inverse,
            inverse_requested,
            free_joints,
            forward_requested: forward_requested.is_some(),
            limits: None,
            urdf: None,
        })
    }

    /// A serial chain's task: one row per joint, and of the rotation the yaw (`wz`), all of
    /// it or the end frame's z axis (`direction`), or none; a mechanism's has no `direction`
    /// (its task rows are checked against its degrees of freedom when it is derived).
    pub(super) fn check_task(
        &self,
        task: &[Spanned<String>],
        joints: &[Joint],
        legs: &[LegDecl],
    ) -> Result<(), DeclError> {
        let direction = task.iter().find(|r| r.value == "direction");
        if !legs.is_empty() {
            return match direction {
                Some(d) => Err(self.err_on(d, "`direction` is a serial chain's task (the end frame's z axis); a mechanism names the rows of its twist".into())),
                None => Ok(()),
            };
        }
        let Some(first) = task.first() else {
            return Ok(());
        };
        let rotation: Vec<&str> = (task.iter())
            .map(|r| r.value.as_str())
            .filter(|r| r.starts_with('w'))
            .collect();
        let whole = |r: &[&str]| ["wx", "wy", "wz"].iter().all(|w| r.contains(w));
        if !(rotation.is_empty() || rotation == ["wz"] || (rotation.len() == 3 && whole(&rotation)))
        {
            let at = task
                .iter()
                .find(|r| r.value.starts_with('w'))
                .unwrap_or(first);
            return Err(self.err_on(at, format!(
                "a serial chain's task controls the yaw (`wz`), the whole rotation (`wx, wy, wz`), the end frame's z axis (`direction`) or none of the rotation, not `{}`",
                rotation.join(", ")
            )));
        }
        if let (Some(d), false) = (direction, rotation.is_empty()) {
            return Err(self.err_on(d, "`direction` (the end frame's z axis) is part of the rotation; name it alone, without `wx`, `wy` or `wz`".into()));
        }
        let rows = task.len() + usize::from(direction.is_some());
        if rows != joints.len() {
            return Err(self.err_on(first, format!(
                "the task controls {rows} degrees of freedom and the chain has {} joints; name one per joint (`position + yaw` for a SCARA, `position + direction` for a five-axis arm)",
                joints.len()
            )));
        }
        Ok(())
    }

    /// No declared name is the chain's own (a `let` of it would be a pattern of the chain's
    /// type) or the name the generated code gives the sine or cosine of a joint or parameter.
    fn check_names(
        &self,
        chain: &Spanned<String>,
        declared: &[Spanned<String>],
    ) -> Result<(), DeclError> {
        let inputs: Vec<&str> = declared.iter().map(|n| n.value.as_str()).collect();
        for n in declared {
            if n.value == chain.value || n.value == format!("{}Params", chain.value) {
                return Err(self.err_on(
                    n,
                    format!(
                        "`{}` names the chain's generated type; choose another name",
                        n.value
                    ),
                ));
            }
            if let Some(why) = super::names::clashes_with_trig(&n.value, &inputs) {
                return Err(self.err_on(n, why));
            }
        }
        Ok(())
    }

    /// The convention, the columns, the table and at least one joint, or an error at the
    /// chain's name saying which is missing.
    fn required(
        &self,
        name: &Spanned<String>,
        convention: Option<Convention>,
        columns: Option<[Column; 4]>,
        rows: Option<Vec<RawRow>>,
        joints: &[Joint],
    ) -> Result<Required, DeclError> {
        let missing = |what: &str| {
            error(
                self.src,
                name.offset,
                name.value.len(),
                format!("chain `{}` has no {what}", name.value),
            )
        };
        let convention = convention
            .ok_or_else(|| missing("`convention: distal;` or `convention: proximal;`"))?;
        let columns = columns
            .ok_or_else(|| missing("`columns: b, theta, a, alpha;` (in the order of the table)"))?;
        let rows = rows.ok_or_else(|| missing("`table { ... }`"))?;
        if joints.is_empty() {
            return Err(missing("joints (`joints { revolute q1, q2; }`)"));
        }
        Ok(Required {
            convention,
            columns,
            rows,
        })
    }

    /// At most [`limits::MAX_JOINTS`] joints and [`limits::MAX_ROWS`] table rows.
    fn check_sizes(
        &self,
        name: &Spanned<String>,
        joints: &[Joint],
        rows: &[RawRow],
    ) -> Result<(), DeclError> {
        if joints.len() > limits::MAX_JOINTS {
            let j = &joints[limits::MAX_JOINTS];
            return Err(self.err_at(
                j.offset,
                j.symbol.name().len(),
                format!("more than {} joints in one chain", limits::MAX_JOINTS),
            ));
        }
        if rows.len() > limits::MAX_ROWS {
            return Err(self.err_at(
                name.offset,
                name.value.len(),
                format!(
                    "chain `{}` has {} table rows; at most {} are accepted",
                    name.value,
                    rows.len(),
                    limits::MAX_ROWS
                ),
            ));
        }
        Ok(())
    }

    /// Every joint appears in some cell of the table.
    fn check_joints_used(&self, joints: &[Joint], rows: &[Row]) -> Result<(), DeclError> {
        for j in joints {
            let used = rows.iter().any(|r| match r {
                Row::Dh(r) => r.value.iter().any(|c| c.symbols().contains(&j.symbol)),
                Row::Fixed(m) => m.iter().any(|c| c.symbols().contains(&j.symbol)),
            });
            if !used {
                return Err(self.err_at(
                    j.offset,
                    j.symbol.name().len(),
                    format!("joint `{}` does not appear in the table", j.symbol.name()),
                ));
            }
        }
        Ok(())
    }

    /// Every point sits in `base`, `end`, a frame the table names, a limb's end or a frame
    /// its table names.
    fn check_point_frames(
        &self,
        points: &[PointDecl],
        frames: &[(Spanned<String>, usize)],
        limbs: &[LimbDecl],
    ) -> Result<(), DeclError> {
        for pt in points {
            let f = &pt.frame.value;
            let of_limb = limbs
                .iter()
                .any(|l| &l.name.value == f || l.frames.iter().any(|(n, _)| &n.value == f));
            if f != "base" && f != "end" && !frames.iter().any(|(n, _)| &n.value == f) && !of_limb {
                return Err(self.err_at(
                    pt.frame.offset,
                    f.len(),
                    format!(
                        "unknown frame `{f}`: expected `base`, `end`, a frame named by \
                         `frame {f};` in the table or a limb's name"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Every leg joins two different declared points, and no two legs the same pair.
    fn check_legs(&self, legs: &[LegDecl], points: &[PointDecl]) -> Result<(), DeclError> {
        for leg in legs {
            for end in [&leg.to, &leg.from] {
                if !points.iter().any(|p| p.name.value == end.value) {
                    return Err(self.err_on(
                        end,
                        format!("unknown point `{}`; declare it under `points`", end.value),
                    ));
                }
            }
        }
        for (k, leg) in legs.iter().enumerate() {
            if leg.to.value == leg.from.value {
                return Err(self.err_on(
                    &leg.from,
                    format!(
                        "leg `{}` joins point `{}` to itself: its length is always zero",
                        leg.length.name(),
                        leg.to.value
                    ),
                ));
            }
            let same = legs[..k].iter().find(|l| {
                (l.to.value == leg.to.value && l.from.value == leg.from.value)
                    || (l.to.value == leg.from.value && l.from.value == leg.to.value)
            });
            if let Some(l) = same {
                return Err(self.err_on(
                    &leg.to,
                    format!(
                        "leg `{}` joins the same points as leg `{}`: the two constraints are \
                         one",
                        leg.length.name(),
                        l.length.name()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The `active` names as symbols: each a joint or a leg length, named once.
    fn resolve_active(
        &self,
        active: Vec<Spanned<String>>,
        joints: &[Joint],
        legs: &[LegDecl],
    ) -> Result<Vec<Spanned<Symbol>>, DeclError> {
        let mut out: Vec<Spanned<Symbol>> = Vec::new();
        for a in active {
            if out.iter().any(|s| s.value.name() == a.value) {
                return Err(self.err_on(&a, format!("`{}` is named twice in `active`", a.value)));
            }
            let sym = joints
                .iter()
                .map(|j| &j.symbol)
                .chain(legs.iter().map(|l| &l.length))
                .find(|s| s.name() == a.value)
                .cloned();
            let Some(value) = sym else {
                return Err(self.err_on(
                    &a,
                    format!("`{}` is neither a joint nor a leg length", a.value),
                ));
            };
            out.push(Spanned {
                value,
                offset: a.offset,
            });
        }
        Ok(out)
    }

    /// The forward steps with their names resolved: each unknown a passive joint solved once,
    /// from legs of the chain.
    fn resolve_forward(
        &self,
        steps: Vec<RawStep>,
        joints: &[Joint],
        legs: &[LegDecl],
        active: &[Spanned<Symbol>],
    ) -> Result<Vec<SolveStep>, DeclError> {
        let mut forward: Vec<SolveStep> = Vec::new();
        for (unknown, terms) in steps {
            let unknown = self.joint_named(joints, &unknown)?;
            let at_unknown =
                |message: String| self.err_at(unknown.offset, unknown.value.name().len(), message);
            if active.iter().any(|a| a.value == unknown.value) {
                return Err(at_unknown(format!(
                    "`{}` is active: its value is given, not solved for",
                    unknown.value.name()
                )));
            }
            if forward.iter().any(|s| s.unknown.value == unknown.value) {
                return Err(at_unknown(format!(
                    "`{}` is solved for twice",
                    unknown.value.name()
                )));
            }
            let mut list = Vec::new();
            for (sign, t) in terms {
                let Some(l) = legs.iter().find(|l| l.length.name() == t.value) else {
                    return Err(self.err_on(&t, format!("`{}` is not a leg", t.value)));
                };
                list.push((
                    sign,
                    Spanned {
                        value: l.length.clone(),
                        offset: t.offset,
                    },
                ));
            }
            forward.push(SolveStep {
                unknown,
                legs: list,
            });
        }
        Ok(forward)
    }

    /// The inverse steps with their names resolved: each unknown a joint solved once, a
    /// translation seen from `base` or a named frame.
    fn resolve_inverse(
        &self,
        steps: Vec<RawInverse>,
        joints: &[Joint],
        frames: &[(Spanned<String>, usize)],
    ) -> Result<Vec<InverseStepDecl>, DeclError> {
        let mut inverse: Vec<InverseStepDecl> = Vec::new();
        for (unknowns, source, offset) in steps {
            let list = unknowns
                .iter()
                .map(|u| self.joint_named(joints, u))
                .collect::<Result<Vec<_>, _>>()?;
            for (k, u) in list.iter().enumerate() {
                let mut earlier = inverse
                    .iter()
                    .flat_map(|s| s.unknowns.iter())
                    .chain(&list[..k]);
                if earlier.any(|e| e.value == u.value) {
                    return Err(self.err_at(
                        u.offset,
                        u.value.name().len(),
                        format!("`{}` is solved for twice", u.value.name()),
                    ));
                }
            }
            if let InverseSource::Translation(f) = &source {
                if f.value != "base" && !frames.iter().any(|(n, _)| n.value == f.value) {
                    return Err(self.err_on(
                        f,
                        format!(
                            "`{}` is neither `base` nor a frame named in the table",
                            f.value
                        ),
                    ));
                }
            }
            inverse.push(InverseStepDecl {
                unknowns: list,
                source,
                offset,
            });
        }
        Ok(inverse)
    }

    /// The joint a solve step names, or an error at the name.
    /// The joints `free` names: each a joint of the chain, once, and only for a found inverse
    /// (declared steps say themselves what they read).
    pub(super) fn resolve_free(
        &self,
        names: &[Spanned<String>],
        joints: &[Joint],
        declared_steps: bool,
    ) -> Result<Vec<Spanned<Symbol>>, DeclError> {
        let mut out: Vec<Spanned<Symbol>> = Vec::with_capacity(names.len());
        for name in names {
            if declared_steps {
                return Err(self.err_on(
                    name,
                    "`free` gives joints to the found inverse; a declared inverse lists its                      steps instead, so give one or the other"
                        .into(),
                ));
            }
            let joint = self.joint_named(joints, name)?;
            if out.iter().any(|j| j.value == joint.value) {
                return Err(self.err_on(name, format!("`{}` is given twice", name.value)));
            }
            out.push(joint);
        }
        if !names.is_empty() && out.len() >= joints.len() {
            return Err(self.err_on(
                &names[names.len() - 1],
                "every joint is given: `free` names the joints the caller fixes, and the                  inverse solves for the others"
                    .into(),
            ));
        }
        Ok(out)
    }

    pub(super) fn joint_named(
        &self,
        joints: &[Joint],
        name: &Spanned<String>,
    ) -> Result<Spanned<Symbol>, DeclError> {
        match joints.iter().find(|j| j.symbol.name() == name.value) {
            Some(j) => Ok(Spanned {
                value: j.symbol.clone(),
                offset: name.offset,
            }),
            None => Err(self.err_on(
                name,
                format!("`{}` is not a joint of the chain", name.value),
            )),
        }
    }
}

/// The table's rows with their cells in `b, theta, a, alpha` order, whatever the declared
/// order of the columns.
pub(super) fn in_column_order(rows: Vec<RawRow>, columns: &[Column; 4]) -> Vec<Row> {
    rows.into_iter()
        .map(|r| {
            let r = match r {
                Ok(r) => r,
                Err(fixed) => return Row::Fixed(fixed),
            };
            let mut cells: [Expr; 4] = std::array::from_fn(|_| Expr::zero());
            for (k, col) in columns.iter().enumerate() {
                let slot = match col {
                    Column::B => 0,
                    Column::Theta => 1,
                    Column::A => 2,
                    Column::Alpha => 3,
                };
                cells[slot] = r.value[k].clone();
            }
            Row::Dh(Spanned {
                value: cells,
                offset: r.offset,
            })
        })
        .collect()
}

/// The task's rows as indices ([`task_row`]; the parser admits no other name).
pub(super) fn lowered_task(task: Vec<Spanned<String>>) -> Vec<Spanned<usize>> {
    task.into_iter()
        .map(|r| Spanned {
            offset: r.offset,
            value: task_row(&r.value).unwrap_or(0),
        })
        .collect()
}
