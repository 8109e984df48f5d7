//! The entry parsers of a `chain` item: `convention`, `columns`, `parameters`, `constants`,
//! `joints`, `table`, `base`, `tool`, `tool_point`, `points`, `legs`, `active`, `task` and
//! `solve`, each into the [`RawChain`] that [`Parser::lower`] checks as a whole.

use super::ast::{
    task_form, task_row, Column, InverseSource, Joint, LegDecl, Param, PointDecl, Spanned,
};
use super::lex::Tok;
use super::parse::{Parser, RawChain, RawInverse, RawStep, Role};
use super::DeclError;
use crate::cas::{canonical, Expr, Symbol, SymbolKind, SymbolTable};
use crate::kinematics::{identity, mat_mul, rotation, Convention};
use std::collections::HashMap;

impl Parser<'_> {
    /// One entry of a `chain` item (`convention: ...;`, `table { ... }`, ...) into `raw`.
    pub(super) fn entry(
        &mut self,
        key: &Spanned<String>,
        raw: &mut RawChain,
    ) -> Result<(), DeclError> {
        let RawChain {
            convention,
            table,
            consts,
            base,
            tool,
            tool_point,
            tool_point_name,
            active,
            ..
        } = raw;
        match key.value.as_str() {
            "convention" => {
                self.dup(key, convention.is_some())?;
                self.punct(':')?;
                let v = self.ident("`distal` or `proximal`")?;
                *convention = Some(match v.value.as_str() {
                    "distal" | "classical" | "standard" => Convention::Distal,
                    "proximal" | "modified" => Convention::Proximal,
                    other => {
                        return Err(self.err_at(
                            v.offset,
                            other.len(),
                            format!("unknown convention `{other}`: expected `distal` (classical) or `proximal` (modified)"),
                        ))
                    }
                });
                self.punct(';')?;
            }
            "columns" => self.columns_entry(key, raw)?,
            "parameters" | "constants" => self.values_entry(key, raw)?,
            "joints" => self.joints_entry(raw)?,
            "table" => self.table_entry(key, raw)?,
            "base" | "tool" => {
                self.dup(key, if key.value == "base" { base.is_some() } else { tool.is_some() })?;
                self.punct(':')?;
                let t = self.transform(table, consts)?;
                self.punct(';')?;
                if key.value == "base" {
                    *base = Some(t);
                } else {
                    *tool = Some(t);
                }
            }
            "points" => self.points_entry(raw)?,
            "legs" => self.legs_entry(raw)?,
            "limb" => self.limb_entry(raw)?,
            "rods" => self.rods_entry(raw)?,
            "coincide" => self.coincide_entry(raw)?,
            "active" => {
                self.dup(key, active.is_some())?;
                self.punct('{')?;
                let mut list = Vec::new();
                while self.peek() != &Tok::Punct('}') {
                    list.push(self.ident("a joint or leg length")?);
                    if self.peek() == &Tok::Punct(',') {
                        self.bump();
                    } else {
                        break;
                    }
                }
                self.punct('}')?;
                *active = Some(list);
            }
            "task" => self.task_entry(key, raw)?,
            "solve" => self.solve_entry(raw)?,
            "tool_point" => {
                self.dup(key, tool_point.is_some())?;
                // an optional name: `tool_point end_effector: [...]`
                if let Tok::Ident(_) = self.peek() {
                    *tool_point_name = Some(self.ident("a name")?.value);
                }
                self.punct(':')?;
                self.punct('[')?;
                let x = self.expr(table, consts, "a coordinate")?;
                self.punct(',')?;
                let y = self.expr(table, consts, "a coordinate")?;
                self.punct(',')?;
                let z = self.expr(table, consts, "a coordinate")?;
                self.punct(']')?;
                self.punct(';')?;
                *tool_point = Some([x, y, z]);
            }
            other => {
                return Err(self.err_at(key.offset, other.len(), format!("unknown entry `{other}`: expected `convention`, `columns`, `parameters`, `constants`, `joints`, `table`, `base`, `tool`, `tool_point`, `points`, `legs`, `limb`, `rods`, `coincide`, `active`, `task` or `solve`")))
            }
        }
        Ok(())
    }

    /// `solve forward;`, `solve forward { ... }`, `solve inverse;` or `solve inverse { ... }`.
    fn solve_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            forward_raw,
            inverse_raw,
            inverse_requested,
            free_raw,
            forward_requested,
            ..
        } = raw;
        let kind = self.ident("`forward` or `inverse`")?;
        match kind.value.as_str() {
            "forward" if self.peek() == &Tok::Punct(';') => {
                // `solve forward;`: found by the algebra, not declared
                self.dup(&kind, forward_requested.is_some())?;
                self.bump();
                *forward_requested = Some(kind);
            }
            "forward" => self.forward_block(forward_raw)?,
            "inverse" if self.peek() == &Tok::Punct(';') => {
                // `solve inverse;`: the closed-form inverse, found from the table
                self.dup(&kind, *inverse_requested)?;
                self.bump();
                *inverse_requested = true;
            }
            "inverse" => {
                let given_before = !free_raw.is_empty();
                self.inverse_block(inverse_raw, free_raw)?;
                if !free_raw.is_empty() {
                    // `solve inverse { free q7; }`: found, with those joints given
                    self.dup(&kind, *inverse_requested || given_before)?;
                    *inverse_requested = true;
                }
            }
            other => {
                return Err(self.err_on(
                    &kind,
                    format!("expected `forward` or `inverse`, found `{other}`"),
                ))
            }
        }
        Ok(())
    }

    /// An error at `key` when its entry was already given.
    pub(super) fn dup(&self, key: &Spanned<String>, seen: bool) -> Result<(), DeclError> {
        if seen {
            Err(self.err_at(
                key.offset,
                key.value.len(),
                format!("`{}` is given twice", key.value),
            ))
        } else {
            Ok(())
        }
    }

    /// `columns: b, theta, a, alpha;`.
    pub(super) fn columns_entry(
        &mut self,
        key: &Spanned<String>,
        raw: &mut RawChain,
    ) -> Result<(), DeclError> {
        let RawChain { columns, .. } = raw;
        self.dup(key, columns.is_some())?;
        self.punct(':')?;
        let mut cols = Vec::new();
        loop {
            let c = self.ident("a column name (`b`, `d`, `theta`, `a`, `alpha`)")?;
            let col = match c.value.as_str() {
                "b" | "d" => Column::B,
                "theta" => Column::Theta,
                "a" => Column::A,
                "alpha" => Column::Alpha,
                other => {
                    return Err(self.err_at(
                        c.offset,
                        other.len(),
                        format!(
                        "unknown column `{other}`: expected `b` (or `d`), `theta`, `a` or `alpha`"
                    ),
                    ))
                }
            };
            if cols.contains(&col) {
                return Err(self.err_on(&c, format!("column `{}` is named twice", c.value)));
            }
            cols.push(col);
            if self.peek() == &Tok::Punct(',') {
                self.bump();
            } else {
                break;
            }
        }
        if cols.len() != 4 {
            return Err(self.err_on(key, format!("`columns` names {} columns; a D-H table has 4 (b, theta, a, alpha in any order)", cols.len())));
        }
        *columns = Some([cols[0], cols[1], cols[2], cols[3]]);
        self.punct(';')?;
        Ok(())
    }

    /// `parameters { ... }` or `constants { ... }`.
    pub(super) fn values_entry(
        &mut self,
        key: &Spanned<String>,
        raw: &mut RawChain,
    ) -> Result<(), DeclError> {
        let RawChain {
            table,
            roles,
            consts,
            constant_names,
            parameters,
            ..
        } = raw;
        let is_param = key.value == "parameters";
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let n = self.ident("a name")?;
            self.declare(
                roles,
                &n,
                if is_param {
                    Role::Parameter
                } else {
                    Role::Constant
                },
            )?;
            let value = if self.peek() == &Tok::Punct('=') {
                self.bump();
                let e = self.expr(&SymbolTable::new(), &HashMap::new(), "a value")?;
                // exact where the canonical form is a number, else the expression's value
                // (`abs(-1)`, `sqrt(sqrt(2))`, whose canonical forms hold opaque atoms)
                let v = canonical(&e)
                    .ok()
                    .filter(|p| !p.has_opaque())
                    .and_then(|p| p.eval(&|_| None).ok())
                    .or_else(|| e.eval(&|_| None).ok())
                    .filter(|v| v.is_finite());
                match v {
                    Some(v) => Some((e, v)),
                    None => {
                        return Err(self.err_on(
                            &n,
                            format!("the value of `{}` is not a finite number", n.value),
                        ))
                    }
                }
            } else {
                None
            };
            if !is_param {
                constant_names.push(n.clone());
            }
            let sym = Symbol::constant(&n.value);
            if is_param {
                table.insert(sym.clone());
                parameters.push(Param {
                    symbol: sym,
                    default: value.map(|v| v.1),
                    offset: n.offset,
                });
            } else {
                let Some((e, _)) = value else {
                    return Err(self.err_on(&n, format!("constant `{}` needs a value (`{} = ...`); a symbol supplied at run time belongs under `parameters`", n.value, n.value)));
                };
                table.insert(sym.clone());
                consts.insert(sym, e);
            }
            if self.peek() == &Tok::Punct(',') {
                self.bump();
            } else {
                break;
            }
        }
        self.punct('}')?;
        Ok(())
    }

    /// `joints { revolute q1; prismatic d2; }`.
    pub(super) fn joints_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            table,
            roles,
            joints,
            ..
        } = raw;
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let kind = self.ident("`revolute` or `prismatic`")?;
            let k = match kind.value.as_str() {
                "revolute" => SymbolKind::Revolute,
                "prismatic" => SymbolKind::Prismatic,
                other => {
                    return Err(self.err_at(
                        kind.offset,
                        other.len(),
                        format!("unknown joint kind `{other}`: expected `revolute` or `prismatic`"),
                    ))
                }
            };
            loop {
                let n = self.ident("a joint name")?;
                self.declare(roles, &n, Role::Joint)?;
                let sym = Symbol::new(&n.value, k);
                table.insert(sym.clone());
                joints.push(Joint {
                    symbol: sym,
                    offset: n.offset,
                });
                if self.peek() == &Tok::Punct(',') {
                    self.bump();
                } else {
                    break;
                }
            }
            self.punct(';')?;
        }
        self.punct('}')?;
        Ok(())
    }

    /// `table { ... }`: D-H rows, fixed transforms and named frames.
    pub(super) fn table_entry(
        &mut self,
        key: &Spanned<String>,
        raw: &mut RawChain,
    ) -> Result<(), DeclError> {
        let RawChain {
            table,
            consts,
            rows,
            frames,
            ..
        } = raw;
        self.dup(key, rows.is_some())?;
        self.punct('{')?;
        let mut list = Vec::new();
        while self.peek() != &Tok::Punct('}') {
            if self.peek() == &Tok::Ident("frame".into()) {
                self.bump();
                let n = self.ident("a frame name")?;
                self.rust_name(&n)?;
                // a frame names functions (`frame_f4u`) and constants (`FRAME_F4U_JOINTS`)
                // by its lower and upper case: two frames must differ in both
                let same = |f: &Spanned<String>| {
                    f.value.to_lowercase() == n.value.to_lowercase()
                        || f.value.to_uppercase() == n.value.to_uppercase()
                };
                if n.value == "base" || n.value == "end" || frames.iter().any(|(f, _)| same(f)) {
                    return Err(self.err_on(
                        &n,
                        format!(
                            "frame `{}` is named twice, up to case (`base` and `end` are \
                             predefined)",
                            n.value
                        ),
                    ));
                }
                frames.push((n, list.len()));
                self.punct(';')?;
                continue;
            }
            if self.peek() == &Tok::Ident("fixed".into()) {
                self.bump();
                self.punct(':')?;
                list.push(Err(self.transform(table, consts)?));
                self.punct(';')?;
                continue;
            }
            let row_at = self.here().0;
            let mut cells = vec![self.expr(table, consts, "a cell")?];
            while self.peek() == &Tok::Punct(',') {
                self.bump();
                cells.push(self.expr(table, consts, "a cell")?);
            }
            let row_end = self.tokens[self.pos.saturating_sub(1)].end;
            if cells.len() != 4 {
                return Err(self.err_at(
                    row_at,
                    row_end - row_at,
                    format!("this row has {} cells; a D-H row has 4", cells.len()),
                ));
            }
            list.push(Ok(Spanned {
                value: cells,
                offset: row_at,
            }));
            if self.peek() != &Tok::Punct('}') {
                self.punct(';')?;
            }
        }
        self.punct('}')?;
        if !list.iter().any(Result::is_ok) {
            return Err(self.err_on(
                key,
                "the table is empty: a chain needs at least one row".into(),
            ));
        }
        *rows = Some(list);
        Ok(())
    }

    /// `points { NAME in FRAME = [x, y, z]; }`.
    pub(super) fn points_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            table,
            roles,
            consts,
            points,
            ..
        } = raw;
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let n = self.ident("a point name")?;
            self.declare(roles, &n, Role::Point)?;
            let kw = self.ident("`in`")?;
            if kw.value != "in" {
                return Err(self.err_on(&kw, format!("expected `in FRAME`, found `{}`", kw.value)));
            }
            let frame = self
                .ident("a frame name (`base`, `end` or one named by `frame NAME;` in the table)")?;
            self.punct('=')?;
            self.punct('[')?;
            let x = self.expr(table, consts, "a coordinate")?;
            self.punct(',')?;
            let y = self.expr(table, consts, "a coordinate")?;
            self.punct(',')?;
            let z = self.expr(table, consts, "a coordinate")?;
            self.punct(']')?;
            self.punct(';')?;
            points.push(PointDecl {
                name: n,
                frame,
                coords: [x, y, z],
            });
        }
        self.punct('}')?;
        Ok(())
    }

    /// `legs { LENGTH = TO - FROM; }`.
    pub(super) fn legs_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        let RawChain {
            table, roles, legs, ..
        } = raw;
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let n = self.ident("a leg length name")?;
            self.declare(roles, &n, Role::Leg)?;
            self.punct('=')?;
            let to = self.ident("a point")?;
            self.punct('-')?;
            let from = self.ident("a point")?;
            self.punct(';')?;
            let sym = Symbol::prismatic(&n.value);
            table.insert(sym.clone());
            legs.push(LegDecl {
                length: sym,
                to,
                from,
                offset: n.offset,
            });
        }
        self.punct('}')?;
        Ok(())
    }

    /// `task { wx, wy, wz }`: the rows of the twist the mechanism or the arm controls.
    pub(super) fn task_entry(
        &mut self,
        key: &Spanned<String>,
        raw: &mut RawChain,
    ) -> Result<(), DeclError> {
        let RawChain { task, .. } = raw;
        self.dup(key, task.is_some())?;
        *task = Some(self.task_list()?);
        Ok(())
    }

    /// `{ ITEM, ... }` or `{ ITEM + ... }`: each item a twist component or a named form
    /// (`position`, `orientation`, `yaw`, `direction`), the forms written out as the rows
    /// they stand for, each at the form's text.
    pub(super) fn task_list(&mut self) -> Result<Vec<Spanned<String>>, DeclError> {
        self.punct('{')?;
        let mut list: Vec<Spanned<String>> = Vec::new();
        while self.peek() != &Tok::Punct('}') {
            let item = self.ident("a twist component (`wx`, `wy`, `wz`, `vx`, `vy`, `vz`) or a named form (`position`, `orientation`, `yaw`, `direction`)")?;
            let rows: Vec<&str> = match task_form(&item.value) {
                Some(rows) => rows.to_vec(),
                None if task_row(&item.value).is_some() => vec![item.value.as_str()],
                None => return Err(self.err_on(&item, format!("unknown task component `{}`: expected `wx`, `wy`, `wz`, `vx`, `vy`, `vz`, `position`, `orientation`, `yaw` or `direction`", item.value))),
            };
            for row in rows {
                if list.iter().any(|r| r.value == row) {
                    return Err(self.err_on(&item, format!("`{row}` is named twice in the task")));
                }
                list.push(Spanned {
                    value: row.to_string(),
                    offset: item.offset,
                });
            }
            if matches!(self.peek(), Tok::Punct(',' | '+')) {
                self.bump();
            } else {
                break;
            }
        }
        self.punct('}')?;
        Ok(list)
    }

    /// `{ UNKNOWN from ±LEG ...; ... }` after `solve forward`.
    pub(super) fn forward_block(&mut self, out: &mut Vec<RawStep>) -> Result<(), DeclError> {
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let unknown = self.ident("an unknown joint")?;
            self.keyword("from")?;
            let mut terms = vec![(1, self.ident("a leg length")?)];
            loop {
                let sign = match self.peek() {
                    Tok::Punct('+') => 1,
                    Tok::Punct('-') => -1,
                    _ => break,
                };
                self.bump();
                terms.push((sign, self.ident("a leg length")?));
            }
            self.punct(';')?;
            out.push((unknown, terms));
        }
        self.punct('}')
    }

    /// `{ J, ... from orientation; J, J, L from translation FRAME; ... }` after
    /// `solve inverse`.
    pub(super) fn inverse_block(
        &mut self,
        out: &mut Vec<RawInverse>,
        free: &mut Vec<Spanned<String>>,
    ) -> Result<(), DeclError> {
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let first = self.ident("an unknown joint, or `free`")?;
            // `free q7;` (a step names its unknowns, then `,` or `from`)
            if first.value == "free" && matches!(self.peek(), Tok::Ident(n) if n != "from") {
                free.extend(self.free_list()?);
                continue;
            }
            let offset = first.offset;
            let mut unknowns = vec![first];
            while self.peek() == &Tok::Punct(',') {
                self.bump();
                unknowns.push(self.ident("an unknown joint")?);
            }
            self.keyword("from")?;
            let what = self.ident("`orientation` or `translation`")?;
            let source = match what.value.as_str() {
                "orientation" => {
                    if unknowns.len() > 2 {
                        return Err(self.err_on(&unknowns[2], "the orientation yields one joint (a rotation about the base z axis) or two (the spherical angles of a row of the rotation)".to_string()));
                    }
                    InverseSource::Orientation
                }
                "translation" => {
                    if unknowns.len() != 3 {
                        return Err(self.err_on(&what, format!("a translation yields three unknowns (two angles and a length), found {}", unknowns.len())));
                    }
                    InverseSource::Translation(
                        self.ident("the frame the translation is seen from")?,
                    )
                }
                other => {
                    return Err(self.err_on(
                        &what,
                        format!("expected `orientation` or `translation`, found `{other}`"),
                    ))
                }
            };
            self.punct(';')?;
            out.push((unknowns, source, offset));
        }
        self.punct('}')
    }

    /// The joints after `free` up to `;`: `free q7;`, `free q3, q7;`.
    pub(super) fn free_list(&mut self) -> Result<Vec<Spanned<String>>, DeclError> {
        let mut names = vec![self.ident("a joint the caller gives")?];
        while self.peek() == &Tok::Punct(',') {
            self.bump();
            names.push(self.ident("a joint the caller gives")?);
        }
        self.punct(';')?;
        Ok(names)
    }

    /// `rotx(e) * trans(x, y, z) * ...` as a row-major 4x4 list of expressions.
    pub(super) fn transform(
        &mut self,
        table: &SymbolTable,
        consts: &HashMap<Symbol, Expr>,
    ) -> Result<Vec<Expr>, DeclError> {
        let mut acc = identity();
        loop {
            let f = self.ident("`rotx`, `roty`, `rotz` or `trans`")?;
            self.punct('(')?;
            let m = match f.value.as_str() {
                "rotx" | "roty" | "rotz" => {
                    let e = self.expr(table, consts, "an angle")?;
                    rotation(&f.value, &e)
                }
                "trans" => {
                    let x = self.expr(table, consts, "a coordinate")?;
                    self.punct(',')?;
                    let y = self.expr(table, consts, "a coordinate")?;
                    self.punct(',')?;
                    let z = self.expr(table, consts, "a coordinate")?;
                    let mut m = identity();
                    m[3] = x;
                    m[7] = y;
                    m[11] = z;
                    m
                }
                other => {
                    return Err(self.err_at(
                        f.offset,
                        other.len(),
                        format!(
                        "unknown transform `{other}`: expected `rotx`, `roty`, `rotz` or `trans`"
                    ),
                    ))
                }
            };
            self.punct(')')?;
            acc = mat_mul(&acc, &m);
            if self.peek() == &Tok::Punct('*') {
                self.bump();
            } else {
                return Ok(acc);
            }
        }
    }
}
