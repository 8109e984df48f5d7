//! Matrices of canonical polynomials. The determinant permutes to block-triangular form from
//! the sparsity pattern first, so that the block structure is most of the factorization.

use crate::cas::core::canon::canonical;
use crate::cas::core::expr::Expr;
use crate::cas::core::number::Q;
use crate::cas::core::poly::Poly;
use crate::cas::core::symbol::Symbol;
use crate::cas::factoring::factor::Factorization;
use crate::cas::factoring::trig_factor::factor_trig;
use crate::cas::{limits, CasError};

/// A dense matrix of canonical polynomials, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<Poly>,
}

/// The block-triangular structure of a square matrix: `det = sign * product(det(block))`,
/// each block given by its rows and columns in the original matrix.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BlockStructure {
    /// The sign of the row and column permutation.
    pub sign: i8,
    /// The diagonal blocks: their rows and columns in the original matrix.
    pub blocks: Vec<(Vec<usize>, Vec<usize>)>,
}

impl Matrix {
    /// A matrix from its entries, row-major; an error when their number is not `rows * cols`.
    pub fn new(rows: usize, cols: usize, data: Vec<Poly>) -> Result<Matrix, CasError> {
        if data.len() != rows * cols {
            return Err(CasError::Shape(format!(
                "{} entries do not fill a {rows}x{cols} matrix",
                data.len()
            )));
        }
        Ok(Matrix { rows, cols, data })
    }
    /// The matrix whose entry `(r, c)` is `f(r, c)`.
    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(usize, usize) -> Poly) -> Matrix {
        let mut data = Vec::with_capacity(rows * cols);
        for r in 0..rows {
            for c in 0..cols {
                data.push(f(r, c));
            }
        }
        Matrix { rows, cols, data }
    }
    /// Canonicalizes each expression (row-major).
    pub fn from_exprs(rows: usize, cols: usize, exprs: &[Expr]) -> Result<Matrix, CasError> {
        let data = exprs.iter().map(canonical).collect::<Result<Vec<_>, _>>()?;
        Matrix::new(rows, cols, data)
    }
    /// The zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Matrix {
        Matrix::from_fn(rows, cols, |_, _| Poly::zero())
    }
    /// The identity matrix.
    pub fn identity(n: usize) -> Matrix {
        Matrix::from_fn(n, n, |r, c| if r == c { Poly::one() } else { Poly::zero() })
    }
    /// The number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }
    /// The number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }
    /// Entry `(r, c)`.
    pub fn get(&self, r: usize, c: usize) -> &Poly {
        &self.data[r * self.cols + c]
    }
    /// Sets entry `(r, c)`.
    pub fn set(&mut self, r: usize, c: usize, p: Poly) {
        self.data[r * self.cols + c] = p;
    }
    /// The entries, row-major.
    pub fn entries(&self) -> &[Poly] {
        &self.data
    }

    /// The product (reduced); an error when the shapes do not match.
    pub fn mul(&self, other: &Matrix) -> Result<Matrix, CasError> {
        if self.cols != other.rows {
            return Err(CasError::Shape(format!(
                "cannot multiply {}x{} by {}x{}",
                self.rows, self.cols, other.rows, other.cols
            )));
        }
        Ok(Matrix::from_fn(self.rows, other.cols, |r, c| {
            Poly::dot((0..self.cols).map(|k| (self.get(r, k), other.get(k, c))))
        }))
    }
    /// The sum; an error when the shapes do not match.
    pub fn add(&self, other: &Matrix) -> Result<Matrix, CasError> {
        if (self.rows, self.cols) != (other.rows, other.cols) {
            return Err(CasError::Shape(
                "cannot add matrices of different shapes".into(),
            ));
        }
        Ok(Matrix::from_fn(self.rows, self.cols, |r, c| {
            self.get(r, c).add(other.get(r, c))
        }))
    }
    /// The transpose.
    pub fn transpose(&self) -> Matrix {
        Matrix::from_fn(self.cols, self.rows, |r, c| self.get(c, r).clone())
    }
    /// The `nr x nc` block starting at `(r0, c0)`.
    pub fn block(&self, r0: usize, c0: usize, nr: usize, nc: usize) -> Result<Matrix, CasError> {
        if r0 + nr > self.rows || c0 + nc > self.cols {
            return Err(CasError::Shape(format!(
                "block ({r0}, {c0}) of size {nr}x{nc} lies outside a {}x{} matrix",
                self.rows, self.cols
            )));
        }
        Ok(Matrix::from_fn(nr, nc, |r, c| {
            self.get(r0 + r, c0 + c).clone()
        }))
    }
    /// The matrix of `f` of every entry.
    pub fn map(&self, f: impl Fn(&Poly) -> Poly) -> Matrix {
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(f).collect(),
        }
    }
    /// The matrix of `f` of every entry, or the first error.
    pub fn try_map(&self, f: impl Fn(&Poly) -> Result<Poly, CasError>) -> Result<Matrix, CasError> {
        Ok(Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(f).collect::<Result<_, _>>()?,
        })
    }
    /// The entry-wise partial derivative.
    pub fn diff(&self, s: &Symbol) -> Result<Matrix, CasError> {
        self.try_map(|p| p.diff(s))
    }
    /// Evaluates every entry (row-major).
    pub fn eval(&self, value: &dyn Fn(&Symbol) -> Option<f64>) -> Result<Vec<f64>, CasError> {
        // the entries share their atoms: each is evaluated once
        let mut cache = rustc_hash::FxHashMap::default();
        self.data
            .iter()
            .map(|p| p.eval_with(value, &mut cache))
            .collect()
    }

    fn square(&self) -> Result<usize, CasError> {
        if self.rows != self.cols {
            return Err(CasError::Shape(format!(
                "the determinant needs a square matrix, not {}x{}",
                self.rows, self.cols
            )));
        }
        Ok(self.rows)
    }

    /// The block-triangular structure from the sparsity pattern, or `None` when the pattern
    /// admits no nonzero diagonal (the determinant is then identically zero).
    pub fn block_structure(&self) -> Result<Option<BlockStructure>, CasError> {
        let n = self.square()?;
        let nz = |r: usize, c: usize| !self.get(r, c).is_zero();
        // A perfect matching of rows to columns through nonzero entries (augmenting paths).
        let mut col_of_row = vec![usize::MAX; n];
        let mut row_of_col = vec![usize::MAX; n];
        for r in 0..n {
            let mut seen = vec![false; n];
            if !augment(r, &nz, n, &mut seen, &mut col_of_row, &mut row_of_col) {
                return Ok(None);
            }
        }
        // Row i depends on row k when A[i][col_of_row[k]] != 0; the strongly connected
        // components of that graph are the diagonal blocks.
        let adj: Vec<Vec<usize>> = (0..n)
            .map(|i| (0..n).filter(|&k| k != i && nz(i, col_of_row[k])).collect())
            .collect();
        let comps = tarjan(&adj);
        let blocks = comps
            .into_iter()
            .map(|mut rows| {
                rows.sort_unstable();
                let cols = rows.iter().map(|&r| col_of_row[r]).collect();
                (rows, cols)
            })
            .collect();
        Ok(Some(BlockStructure {
            sign: permutation_sign(&col_of_row),
            blocks,
        }))
    }

    /// `(sign, block determinants)` with `det = sign * product`.
    pub fn det_blocks(&self) -> Result<(i8, Vec<Poly>), CasError> {
        let Some(bs) = self.block_structure()? else {
            return Ok((1, vec![Poly::zero()]));
        };
        let mut dets = Vec::with_capacity(bs.blocks.len());
        for (rows, cols) in &bs.blocks {
            dets.push(self.expand_det(rows, cols)?);
        }
        Ok((bs.sign, dets))
    }

    /// The determinant in canonical form.
    pub fn det(&self) -> Result<Poly, CasError> {
        let (sign, dets) = self.det_blocks()?;
        let init = Poly::int(i64::from(sign));
        Ok(dets.iter().fold(init, |acc, d| acc.mul(d)))
    }

    /// The determinant as a list of factors: the blocks' determinants, each factored.
    pub fn det_factors(&self) -> Result<Factorization, CasError> {
        let (sign, dets) = self.det_blocks()?;
        let mut unit = Q::from_integer(i64::from(sign).into());
        let mut factors: Vec<(Poly, u32)> = Vec::new();
        let mut proved = true;
        for d in &dets {
            let f = factor_trig(d)?;
            unit *= &f.unit;
            proved &= f.proved;
            for (p, e) in f.factors {
                match factors.iter_mut().find(|(g, _)| *g == p) {
                    Some(slot) => slot.1 += e,
                    None => factors.push((p, e)),
                }
            }
        }
        if unit == Q::from_integer(0.into()) {
            factors.clear();
        }
        let mut out = Factorization {
            unit,
            factors,
            proved,
        };
        out.factors.sort_by_cached_key(|(f, _)| {
            let first = f.atoms().into_iter().map(|a| a.display_key()).min();
            (first, crate::cas::core::print::text(&f.to_expr()))
        });
        Ok(out)
    }

    /// Laplace expansion over column subsets (fraction free, memoized minors).
    fn expand_det(&self, rows: &[usize], cols: &[usize]) -> Result<Poly, CasError> {
        let m = rows.len();
        if m > limits::MAX_DET_BLOCK {
            return Err(CasError::TooLarge(format!(
                "a {m}x{m} determinant block exceeds the limit of {}",
                limits::MAX_DET_BLOCK
            )));
        }
        if m == 1 {
            return Ok(self.get(rows[0], cols[0]).clone());
        }
        // minors[mask]: det of rows 0..popcount(mask) against the columns in mask.
        let mut minors: Vec<Option<Poly>> = vec![None; 1 << m];
        minors[0] = Some(Poly::one());
        for mask in 1usize..(1 << m) {
            let r = mask.count_ones() as usize - 1;
            let mut acc = Poly::zero();
            let mut pos = 0;
            for j in 0..m {
                if mask & (1 << j) == 0 {
                    continue;
                }
                let entry = self.get(rows[r], cols[j]);
                if !entry.is_zero() {
                    if let Some(minor) = &minors[mask & !(1 << j)] {
                        if !minor.is_zero() {
                            let t = entry.mul(minor);
                            // sign of the entry at (r, pos) in the r+1 square minor
                            acc = if (r + pos).is_multiple_of(2) {
                                acc.add(&t)
                            } else {
                                acc.sub(&t)
                            };
                        }
                    }
                }
                pos += 1;
            }
            acc.check_size()?;
            minors[mask] = Some(acc);
        }
        Ok(minors[(1 << m) - 1].take().unwrap_or_default())
    }
}

fn augment(
    r: usize,
    nz: &dyn Fn(usize, usize) -> bool,
    n: usize,
    seen: &mut [bool],
    col_of_row: &mut [usize],
    row_of_col: &mut [usize],
) -> bool {
    for c in 0..n {
        if nz(r, c) && !seen[c] {
            seen[c] = true;
            if row_of_col[c] == usize::MAX
                || augment(row_of_col[c], nz, n, seen, col_of_row, row_of_col)
            {
                row_of_col[c] = r;
                col_of_row[r] = c;
                return true;
            }
        }
    }
    false
}

/// Strongly connected components (Tarjan).
fn tarjan(adj: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        adj: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for i in 0..s.adj[v].len() {
            let w = s.adj[v][i];
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            s.out.push(comp);
        }
    }
    let n = adj.len();
    let mut s = State {
        adj,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

fn permutation_sign(p: &[usize]) -> i8 {
    let mut seen = vec![false; p.len()];
    let mut sign = 1i8;
    for start in 0..p.len() {
        let mut len = 0;
        let mut i = start;
        while !seen[i] {
            seen[i] = true;
            i = p[i];
            len += 1;
        }
        if len > 0 && len % 2 == 0 {
            sign = -sign;
        }
    }
    sign
}
