//! The entries of a parallel robot declared as limbs: `limb NAME [from FRAME] { ... }` (a
//! serial chain of its own, in the chain's convention and columns) and `rods { ... }`
//! (distances of fixed length between two points).

use super::ast::{
    Column, Joint, LegDecl, LimbDecl, Param, PointDecl, RodDecl, Row, Spanned, UrdfOrigin,
};
use super::lex::Tok;
use super::lower::in_column_order;
use super::parse::{Parser, RawChain, RawInverse, RawLimb, RawStep, Role, UrdfLimbRows};
use super::{limits, DeclError};

impl Parser<'_> {
    /// `limb NAME [from FRAME] { joints { ... } base: ...; table { ... } }`. The limb's names
    /// share the chain's: its joints and frames are declared once across both.
    pub(super) fn limb_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        let name = self.ident("the limb's name")?;
        self.declare(&mut raw.roles, &name, Role::Limb)?;
        let taken =
            |n: &str| n == "base" || n == "end" || raw.limbs.iter().any(|l| l.name.value == n);
        if taken(&name.value) {
            return Err(self.err_on(
                &name,
                format!(
                    "frame `{}` is named twice (`base` and `end` are predefined)",
                    name.value
                ),
            ));
        }
        let from = if self.peek() == &Tok::Ident("from".into()) {
            self.bump();
            self.ident("the frame of the chain the limb starts from")?
        } else {
            Spanned {
                value: "base".into(),
                offset: name.offset,
            }
        };
        // the limb's own entries, parsed by the chain's parsers against the chain's names
        let mut sub = RawChain {
            table: std::mem::take(&mut raw.table),
            roles: std::mem::take(&mut raw.roles),
            consts: std::mem::take(&mut raw.consts),
            ..RawChain::default()
        };
        let urdf = self.limb_body(&mut sub)?;
        let rows = match (sub.rows.take(), &urdf) {
            (Some(rows), None) => rows,
            (None, Some(_)) => Vec::new(),
            (Some(_), Some(u)) => {
                return Err(self.err_on(
                    &u.file,
                    format!(
                        "limb `{}` has both a `table` and a URDF: its table is the file's",
                        name.value
                    ),
                ))
            }
            (None, None) => {
                return Err(self.err_on(&name, format!("limb `{}` has no `table`", name.value)))
            }
        };
        let urdf = match urdf {
            Some(u) => Some(self.read_limb_urdf(u, &name, &mut sub)?),
            None => None,
        };
        raw.table = std::mem::take(&mut sub.table);
        raw.roles = std::mem::take(&mut sub.roles);
        raw.consts = std::mem::take(&mut sub.consts);
        if sub.joints.is_empty() {
            return Err(self.err_on(
                &name,
                format!(
                    "limb `{}` has no joints: a rigid limb is a frame; declare its points in \
                     the frame it starts from",
                    name.value
                ),
            ));
        }
        raw.limbs.push(RawLimb {
            name,
            from,
            joints: sub.joints,
            rows,
            base: sub.base,
            frames: sub.frames,
            urdf,
        });
        Ok(())
    }

    /// The entries of a limb: `joints`, `base` and `table`, or `urdf: "FILE", base: "LINK",
    /// tip: "LINK";` (and `snap: TOL;`) for joints and table read from a URDF file, in any
    /// order.
    fn limb_body(&mut self, sub: &mut RawChain) -> Result<Option<LimbUrdf>, DeclError> {
        self.punct('{')?;
        let mut urdf: Option<LimbUrdf> = None;
        let mut snap: Option<(Spanned<String>, f64)> = None;
        while self.peek() != &Tok::Punct('}') {
            let key = self.ident("a limb's entry (`joints`, `base`, `table` or `urdf`) or `}`")?;
            match key.value.as_str() {
                "joints" | "base" | "table" => self.entry(&key, sub)?,
                "urdf" => {
                    self.dup(&key, urdf.is_some())?;
                    self.punct(':')?;
                    let file = self.string("the URDF file as a string (`\"...\"`)")?;
                    self.punct(',')?;
                    let base = self.string_entry("base")?;
                    self.punct(',')?;
                    let tip = self.string_entry("tip")?;
                    self.punct(';')?;
                    urdf = Some(LimbUrdf {
                        file,
                        links: (base.value, tip.value),
                        snap: None,
                    });
                }
                "snap" => {
                    self.dup(&key, snap.is_some())?;
                    snap = Some((key.clone(), self.snap_tolerance()?));
                }
                other => {
                    return Err(self.err_on(
                        &key,
                        format!(
                            "`{other}` is not an entry of a limb: a limb has `joints`, `base` \
                             and `table` (or `urdf` and `snap`); points, rods and actives \
                             belong to the chain"
                        ),
                    ))
                }
            }
        }
        self.punct('}')?;
        match (&mut urdf, snap) {
            (Some(u), Some((_, tol))) => u.snap = Some(tol),
            (None, Some((key, _))) => {
                return Err(self.err_on(&key, "`snap` applies to a limb read from a URDF".into()))
            }
            _ => {}
        }
        Ok(urdf)
    }

    /// A limb's joints and rows from its URDF file (read by the declaration's loader, as a
    /// chain's), each joint declared among the chain's names; its transform to the tip link
    /// a last fixed row.
    fn read_limb_urdf(
        &self,
        u: LimbUrdf,
        name: &Spanned<String>,
        sub: &mut RawChain,
    ) -> Result<UrdfLimbRows, DeclError> {
        let at_file = |message: String| self.err_at(u.file.offset, u.file.value.len() + 2, message);
        if !sub.joints.is_empty() {
            return Err(at_file(format!(
                "limb `{}` declares `joints` and a URDF: its joints are the file's",
                name.value
            )));
        }
        let text = (self.load)(&u.file.value)
            .map_err(|e| at_file(format!("cannot read the URDF file: {e}")))?;
        let (base, tip) = (&u.links.0, &u.links.1);
        let chain = super::urdf::urdf_chain(&text, base, tip, u.snap, u.file.offset)
            .map_err(|e| at_file(format!("{}: {e}", u.file.value)))?;
        for j in &chain.joints {
            let n = Spanned {
                value: j.symbol.name().to_string(),
                offset: u.file.offset,
            };
            self.declare(&mut sub.roles, &n, Role::Joint)
                .map_err(|e| at_file(format!("{}: {}", u.file.value, e.message)))?;
            sub.table.insert(j.symbol.clone());
        }
        sub.joints = chain.joints;
        let mut rows = chain.rows;
        if let Some(t) = chain.tool {
            rows.push(Row::Fixed(t));
        }
        Ok(UrdfLimbRows {
            rows,
            origin: UrdfOrigin {
                file: u.file.value,
                links: u.links,
                snaps: chain.snaps,
            },
            limits: chain.limits,
        })
    }

    /// `rods { NAME: TO - FROM = LENGTH; }`.
    pub(super) fn rods_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let name = self.ident("a rod name")?;
            self.declare(&mut raw.roles, &name, Role::Rod)?;
            self.punct(':')?;
            let to = self.ident("a point")?;
            self.punct('-')?;
            let from = self.ident("a point")?;
            self.punct('=')?;
            let length = self.expr(&raw.table, &raw.consts, "the rod's length")?;
            self.punct(';')?;
            raw.rods.push(RodDecl {
                name,
                to,
                from,
                length,
            });
        }
        self.punct('}')
    }
}

impl Parser<'_> {
    /// `coincide { A = B; }`: two points held together, one on a limb with passive joints.
    pub(super) fn coincide_entry(&mut self, raw: &mut RawChain) -> Result<(), DeclError> {
        self.punct('{')?;
        while self.peek() != &Tok::Punct('}') {
            let a = self.ident("a point")?;
            self.punct('=')?;
            let b = self.ident("a point")?;
            self.punct(';')?;
            if raw.coincide.len() >= limits::MAX_LIMBS {
                return Err(self.err_on(
                    &a,
                    format!(
                        "more than {} coincidences: each closes one limb",
                        limits::MAX_LIMBS
                    ),
                ));
            }
            raw.coincide.push((a, b));
        }
        self.punct('}')
    }
}

/// A limb's `urdf: "FILE", base: "LINK", tip: "LINK";` as parsed, with its `snap`.
pub(super) struct LimbUrdf {
    file: Spanned<String>,
    links: (String, String),
    snap: Option<f64>,
}

/// A frame named in a table, with the number of elements before it.
type NamedFrame = (Spanned<String>, usize);

impl Parser<'_> {
    /// The limbs with their rows in `b, theta, a, alpha` order, each starting from a frame
    /// of the chain, each joint in its own limb's table and nowhere else, every frame named
    /// once across the chain and its limbs.
    pub(super) fn lower_limbs(
        &self,
        limbs: Vec<RawLimb>,
        columns: &[Column; 4],
        (chain_joints, chain_rows, chain_frames): (&[Joint], &[Row], &[NamedFrame]),
    ) -> Result<Vec<LimbDecl>, DeclError> {
        let in_rows = |rows: &[Row], j: &Joint| {
            rows.iter().any(|r| match r {
                Row::Dh(r) => r.value.iter().any(|c| c.symbols().contains(&j.symbol)),
                Row::Fixed(m) => m.iter().any(|c| c.symbols().contains(&j.symbol)),
            })
        };
        if let Some(extra) = limbs.get(limits::MAX_LIMBS) {
            return Err(self.err_on(
                &extra.name,
                format!("more than {} limbs in one chain", limits::MAX_LIMBS),
            ));
        }
        let mut out: Vec<LimbDecl> = Vec::new();
        for raw in limbs {
            if let Some(j) = raw.joints.get(limits::MAX_JOINTS) {
                return Err(self.err_at(
                    j.offset,
                    j.symbol.name().len(),
                    format!("more than {} joints in one limb", limits::MAX_JOINTS),
                ));
            }
            if raw.rows.len() > limits::MAX_ROWS {
                return Err(self.err_on(
                    &raw.name,
                    format!(
                        "limb `{}` has {} table rows; at most {} are accepted",
                        raw.name.value,
                        raw.rows.len(),
                        limits::MAX_ROWS
                    ),
                ));
            }
            let (rows, urdf) = match raw.urdf {
                Some(u) => (u.rows, Some((u.origin, u.limits))),
                None => (in_column_order(raw.rows, columns), None),
            };
            let known_frame = |f: &str| {
                f == "base" || f == "end" || chain_frames.iter().any(|(n, _)| n.value == f)
            };
            if !known_frame(&raw.from.value) {
                return Err(self.err_on(
                    &raw.from,
                    format!(
                        "unknown frame `{}`: a limb starts from `base`, `end` or a frame the \
                         chain's table names",
                        raw.from.value
                    ),
                ));
            }
            for j in &raw.joints {
                if !in_rows(&rows, j) {
                    return Err(self.err_at(
                        j.offset,
                        j.symbol.name().len(),
                        format!(
                            "joint `{}` does not appear in limb `{}`'s table",
                            j.symbol.name(),
                            raw.name.value
                        ),
                    ));
                }
                if in_rows(chain_rows, j) {
                    return Err(self.err_at(
                        j.offset,
                        j.symbol.name().len(),
                        format!(
                            "joint `{}` of limb `{}` appears in the chain's table: each joint \
                             moves one limb",
                            j.symbol.name(),
                            raw.name.value
                        ),
                    ));
                }
            }
            let others = chain_joints
                .iter()
                .chain(out.iter().flat_map(|l| &l.joints));
            if let Some(j) = others.clone().find(|j| in_rows(&rows, j)) {
                return Err(self.err_on(
                    &raw.name,
                    format!(
                        "limb `{}`'s table uses joint `{}`, which is not the limb's: declare \
                         the limb `from` a frame after that joint instead",
                        raw.name.value,
                        j.symbol.name()
                    ),
                ));
            }
            for (f, _) in &raw.frames {
                let clash = chain_frames.iter().any(|(n, _)| n.value == f.value)
                    || out.iter().any(|l| {
                        l.name.value == f.value || l.frames.iter().any(|(n, _)| n.value == f.value)
                    })
                    || f.value == raw.name.value;
                if clash {
                    return Err(self.err_on(f, format!("frame `{}` is named twice", f.value)));
                }
            }
            if chain_frames.iter().any(|(n, _)| n.value == raw.name.value) {
                return Err(self.err_on(
                    &raw.name,
                    format!(
                        "frame `{}` is named twice: a limb's name is its end frame",
                        raw.name.value
                    ),
                ));
            }
            out.push(LimbDecl {
                name: raw.name,
                from: raw.from,
                joints: raw.joints,
                rows,
                base: raw.base,
                frames: raw.frames,
                urdf,
            });
        }
        Ok(out)
    }

    /// Every rod joins two different declared points, its length is in the parameters, and
    /// no two rods or legs join the same pair.
    pub(super) fn check_rods(
        &self,
        rods: &[RodDecl],
        points: &[PointDecl],
        legs: &[LegDecl],
        parameters: &[Param],
    ) -> Result<(), DeclError> {
        if let Some(extra) = rods.get(limits::MAX_RODS) {
            return Err(self.err_on(
                &extra.name,
                format!("more than {} rods in one chain", limits::MAX_RODS),
            ));
        }
        for (k, rod) in rods.iter().enumerate() {
            for end in [&rod.to, &rod.from] {
                if !points.iter().any(|p| p.name.value == end.value) {
                    return Err(self.err_on(
                        end,
                        format!("unknown point `{}`; declare it under `points`", end.value),
                    ));
                }
            }
            if rod.to.value == rod.from.value {
                return Err(self.err_on(
                    &rod.from,
                    format!(
                        "rod `{}` joins point `{}` to itself",
                        rod.name.value, rod.to.value
                    ),
                ));
            }
            if let Some(s) = (rod.length.symbols().into_iter())
                .find(|s| !parameters.iter().any(|p| &p.symbol == s))
            {
                return Err(self.err_on(
                    &rod.name,
                    format!(
                        "rod `{}`'s length involves `{}`, which is not a parameter: a rod's \
                         length is fixed by the design",
                        rod.name.value,
                        s.name()
                    ),
                ));
            }
            let same = |a: &Spanned<String>, b: &Spanned<String>| {
                (a.value == rod.to.value && b.value == rod.from.value)
                    || (b.value == rod.to.value && a.value == rod.from.value)
            };
            let twice = rods[..k].iter().any(|r| same(&r.to, &r.from))
                || legs.iter().any(|l| same(&l.to, &l.from));
            if twice {
                return Err(self.err_on(
                    &rod.to,
                    format!(
                        "rod `{}` joins points that another rod or leg joins: the two \
                         constraints are one",
                        rod.name.value
                    ),
                ));
            }
        }
        Ok(())
    }

    /// A mechanism of limbs has its solvers found (`solve forward;`, `solve inverse;`), not
    /// declared step by step, and takes rods rather than legs.
    pub(super) fn check_limb_solvers(
        &self,
        (limbs, rods, legs): (&[LimbDecl], &[RodDecl], &[LegDecl]),
        forward: &[RawStep],
        inverse: &[RawInverse],
    ) -> Result<(), DeclError> {
        if limbs.is_empty() && rods.is_empty() {
            return Ok(());
        }
        if let Some(leg) = legs.first() {
            // the word at the leg's offset: its length's name, or a closed limb's
            let word = self.src[leg.offset..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(1);
            return Err(self.err_at(
                leg.offset,
                word.max(1),
                format!(
                    "leg `{}` beside rods or limbs with actives: actuated lengths and rods are \
                     not derived in one mechanism yet; declare it with legs alone (a closed \
                     S-P-S limb is a leg) or with rods alone",
                    leg.length.name()
                ),
            ));
        }
        let name = limbs.first().map_or("its rods", |l| l.name.value.as_str());
        if let Some((unknown, _)) = forward.first() {
            return Err(self.err_on(
                unknown,
                format!(
                    "the forward steps of a mechanism of limbs (`{name}`) are found: write \
                     `solve forward;`"
                ),
            ));
        }
        if let Some((_, _, offset)) = inverse.first() {
            return Err(self.err_at(
                *offset,
                1,
                "the inverse of a mechanism of limbs is found: write `solve inverse;`".into(),
            ));
        }
        Ok(())
    }
}
