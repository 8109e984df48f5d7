//! What the benchmarks share.

/// Keeps a benchmark's result from being optimised away without copying it. Criterion 0.5's
/// `black_box`, which `Bencher::iter` also applies to what the routine returns, reads its
/// argument back with one volatile load per word: for a result of a kilobyte (an inverse's
/// eight branches) that costs more than the solver, and a peer returning a small handle (a
/// `Vec`) pays nothing. The routine returns `()` instead, its result kept behind a reference.
#[inline(always)]
pub fn keep<T>(result: T) {
    std::hint::black_box(&result);
}
