//! The declaration's syntax tree: what a `chain` item lowers into, and the error every stage
//! reports.

use crate::cas::{Expr, Symbol};
use crate::kinematics::Convention;
use std::fmt;

/// The names of the rows of the twist `[omega; v]`, as `task { ... }` and `DET_ROWS` say them.
pub const TWIST_ROWS: [&str; 6] = ["wx", "wy", "wz", "vx", "vy", "vz"];

/// The task item `direction` of a serial chain: the end frame's z axis, two degrees of
/// freedom (the rows of the end frame's angular velocity about its own x and y axes), which no
/// row of the base frame's twist says.
pub const TASK_DIRECTION: usize = 6;

/// The names of the rows a determinant is taken over: the twist's, then the end frame's
/// angular velocity about its own x and y axes (a `direction` task).
pub const DET_ROW_NAMES: [&str; 8] = ["wx", "wy", "wz", "vx", "vy", "vz", "wx_end", "wy_end"];

/// The row of the twist `[omega; v]` a task component names, or [`TASK_DIRECTION`].
pub fn task_row(name: &str) -> Option<usize> {
    (TWIST_ROWS.iter().position(|r| *r == name)).or((name == "direction").then_some(TASK_DIRECTION))
}

/// The rows a named task form stands for: `position` (`vx, vy, vz`), `orientation`
/// (`wx, wy, wz`), `yaw` (`wz`) and `direction` (the end frame's z axis).
pub fn task_form(name: &str) -> Option<&'static [&'static str]> {
    match name {
        "position" => Some(&["vx", "vy", "vz"]),
        "orientation" => Some(&["wx", "wy", "wz"]),
        "yaw" => Some(&["wz"]),
        "direction" => Some(&["direction"]),
        _ => None,
    }
}

/// A value with the byte offset where it was declared.
#[derive(Clone, Debug)]
pub struct Spanned<T> {
    /// The value.
    pub value: T,
    /// Byte offset in the declaration text.
    pub offset: usize,
}

/// A D-H column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    /// Offset along z (`b` in the article, `d` elsewhere).
    B,
    /// Rotation about z.
    Theta,
    /// Length along x.
    A,
    /// Twist about x.
    Alpha,
}

/// A design parameter, supplied at run time.
#[derive(Clone, Debug)]
pub struct Param {
    /// Its symbol.
    pub symbol: Symbol,
    /// Its declared default, if any.
    pub default: Option<f64>,
    /// Where it is declared.
    pub offset: usize,
}

/// A joint variable.
#[derive(Clone, Debug)]
pub struct Joint {
    /// Its symbol (revolute or prismatic).
    pub symbol: Symbol,
    /// Where it is declared.
    pub offset: usize,
}

/// One `chain` item.
#[derive(Clone, Debug)]
pub struct ChainDecl {
    /// The chain's name.
    pub name: Spanned<String>,
    /// Distal or proximal D-H.
    pub convention: Convention,
    /// The order of the table's columns.
    pub columns: [Column; 4],
    /// The design parameters.
    pub parameters: Vec<Param>,
    /// The joints, in declaration order.
    pub joints: Vec<Joint>,
    /// D-H rows (cells in `b, theta, a, alpha` order, constants substituted) and fixed
    /// transforms between them.
    pub rows: Vec<Row>,
    /// A fixed transform before the first row (row-major 4x4).
    pub base: Option<Vec<Expr>>,
    /// A fixed transform after the last row.
    pub tool: Option<Vec<Expr>>,
    /// A point in the last frame whose velocity the Jacobian gives.
    pub tool_point: Option<[Expr; 3]>,
    /// The tool point's name (`tool_point NAME: [...]`).
    pub tool_point_name: Option<String>,
    /// Named frames: `frame NAME;` in the table names the frame after the elements before it.
    pub frames: Vec<(Spanned<String>, usize)>,
    /// Points fixed in frames (closed-loop mechanisms).
    pub points: Vec<PointDecl>,
    /// Legs: a distance between two points with its actuated length.
    pub legs: Vec<LegDecl>,
    /// Limbs: serial chains of their own from the base (or a frame of the table) whose
    /// joints drive the mechanism (a Delta robot's shoulders).
    pub limbs: Vec<LimbDecl>,
    /// Rods: distances of fixed length between two points, actuated by nobody.
    pub rods: Vec<RodDecl>,
    /// What each limb closed at a point through passive joints was reduced to (a rod or a
    /// leg), one line each.
    pub closures: Vec<String>,
    /// The active joints (chain joints or leg lengths), in the order of the active vector.
    pub active: Vec<Spanned<Symbol>>,
    /// The rows of the end body's twist `[wx, wy, wz, vx, vy, vz]` the mechanism or the arm
    /// controls (`task { wx, wy, wz }`, `task { position + yaw }`), when declared; else the
    /// rows that do not vanish identically. A serial chain's may hold [`TASK_DIRECTION`].
    pub task: Option<Vec<Spanned<usize>>>,
    /// The declared order of the forward solution: each unknown from a sum or difference of
    /// leg constraints.
    pub forward: Vec<SolveStep>,
    /// The declared order of the inverse solution.
    pub inverse: Vec<InverseStepDecl>,
    /// `solve inverse;`: the closed-form inverse found from the table, an error where the
    /// table does not decouple (without it, a six-joint arm gets it where it exists).
    pub inverse_requested: bool,
    /// `solve forward;`: the forward kinematics found (eliminated to one polynomial) rather
    /// than declared step by step.
    pub forward_requested: bool,
    /// `solve inverse { free q7; }`: the joints whose values the caller gives to the found
    /// inverse (a seven-joint arm's redundant one), which solves for the others.
    pub free_joints: Vec<Spanned<Symbol>>,
    /// Each joint's range, where the declaration gives them (a URDF's limits).
    pub limits: Option<Vec<(f64, f64)>>,
    /// Where the chain came from a URDF file: the file and the angles snapped.
    pub urdf: Option<UrdfOrigin>,
}

/// A chain read from a URDF file: which, and what was snapped.
#[derive(Clone, Debug)]
pub struct UrdfOrigin {
    /// The file as the declaration names it, with the base and tip links.
    pub file: String,
    /// `base` and `tip` links.
    pub links: (String, String),
    /// Each angle snapped to a multiple of `pi/12`, one line each.
    pub snaps: Vec<String>,
}

/// What an inverse step reads from the given end transform.
#[derive(Clone, Debug)]
pub enum InverseSource {
    /// The rotation part of the end transform.
    Orientation,
    /// The translation of the end frame seen from the named frame.
    Translation(Spanned<String>),
}

/// `theta2, theta3 from orientation;`, `theta1 from orientation;` or
/// `theta4, theta5, L4 from translation F4u;`.
#[derive(Clone, Debug)]
pub struct InverseStepDecl {
    /// The joints the step yields.
    pub unknowns: Vec<Spanned<Symbol>>,
    /// What it reads from the given transform.
    pub source: InverseSource,
    /// Where the step starts (for errors found while deriving it).
    pub offset: usize,
}

/// `UNKNOWN from L5 + L6;`: solve the sum of those legs' constraints for `UNKNOWN`.
#[derive(Clone, Debug)]
pub struct SolveStep {
    pub unknown: Spanned<Symbol>,
    /// `(sign, leg length)` of each constraint in the combination.
    pub legs: Vec<(i64, Spanned<Symbol>)>,
}

/// `NAME in FRAME = [x, y, z];`
#[derive(Clone, Debug)]
pub struct PointDecl {
    pub name: Spanned<String>,
    /// `base`, `end` or a frame named in the table.
    pub frame: Spanned<String>,
    pub coords: [Expr; 3],
}

/// `LENGTH = TO - FROM;`: the leg vector from point `from` to point `to`, of length `length`.
#[derive(Clone, Debug)]
pub struct LegDecl {
    pub length: Symbol,
    pub to: Spanned<String>,
    pub from: Spanned<String>,
    pub offset: usize,
}

/// `limb NAME [from FRAME] { joints { ... } base: ...; table { ... } }`: a serial chain of
/// its own, in the chain's convention and columns, whose end frame is `NAME`.
#[derive(Clone, Debug)]
pub struct LimbDecl {
    /// Its name, which is also the name of its end frame.
    pub name: Spanned<String>,
    /// The frame of the reference chain it starts from (`base` unless declared).
    pub from: Spanned<String>,
    /// Its joints.
    pub joints: Vec<Joint>,
    /// Its rows and fixed transforms, cells in `b, theta, a, alpha` order.
    pub rows: Vec<Row>,
    /// A fixed transform before its first row.
    pub base: Option<Vec<Expr>>,
    /// Its named frames (`frame NAME;` in its table).
    pub frames: Vec<(Spanned<String>, usize)>,
    /// Where its joints and rows were read from a URDF file: the file, links and snaps, and
    /// the file's range of each joint (kept for the descriptions written out; the
    /// mechanism's solvers do not bound limb joints).
    pub urdf: Option<(UrdfOrigin, Vec<(f64, f64)>)>,
}

/// `rods { NAME: TO - FROM = LENGTH; }`: a distance of fixed length between two points.
#[derive(Clone, Debug)]
pub struct RodDecl {
    /// The rod's name.
    pub name: Spanned<String>,
    /// The point it ends at.
    pub to: Spanned<String>,
    /// The point it starts from.
    pub from: Spanned<String>,
    /// Its length, in the parameters.
    pub length: Expr,
}

/// A row of a table.
#[derive(Clone, Debug)]
pub enum Row {
    /// A D-H row, cells in `b, theta, a, alpha` order.
    Dh(Spanned<[Expr; 4]>),
    /// `fixed: roty(-pi/3);`, a constant transform (row-major 4x4).
    Fixed(Vec<Expr>),
}

/// A whole declaration (a model file or a macro invocation).
#[derive(Clone, Debug)]
pub struct Declaration {
    /// The chains, in order.
    pub chains: Vec<ChainDecl>,
}

/// A declaration error: where and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeclError {
    /// Byte offset of the offending text.
    pub offset: usize,
    /// Byte length of the offending text (at least 1).
    pub len: usize,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for DeclError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

impl std::error::Error for DeclError {}
