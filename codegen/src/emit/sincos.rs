//! The `sin_cos` primitive that emitted code calls: one range reduction and two polynomials
//! for both values, with no branch (the quadrant selects by index).
//!
//! Range reduction is Cody-Waite with three parts of pi/2 (exact for |x| < 2^20 pi/2); the
//! kernels are fdlibm's minimax polynomials on [-pi/4, pi/4]. The result is within a few units
//! in the last place of `f64::sin` and `f64::cos` for |x| < 10^6 (tested), stays finite
//! beyond, and is NaN for NaN or infinite input.

use proc_macro2::TokenStream;
use quote::quote;

/// The Rust source of the primitive, emitted into each generated type as `sin_cos`.
pub fn tokens() -> TokenStream {
    quote! {
        /// `(sin x, cos x)` with one range reduction; see the generator's `emit::sincos`.
        #[inline(always)]
        #[allow(clippy::excessive_precision, clippy::approx_constant)]
        fn sin_cos(x: f64) -> (f64, f64) {
            const INV_PIO2: f64 = 6.36619772367581382433e-01;
            const PIO2_1: f64 = 1.57079632673412561417e+00;
            const PIO2_2: f64 = 6.07710050630396597660e-11;
            const PIO2_3: f64 = 2.02226624871116645580e-21;
            // Round to nearest by the 1.5 * 2^52 shift: no call, no branch.
            const SHIFT: f64 = 6755399441055744.0;
            let k = (x * INV_PIO2 + SHIFT) - SHIFT;
            let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
            // Estrin's scheme: the same polynomials with a shorter dependency chain.
            let z = r * r;
            let z2 = z * z;
            let z4 = z2 * z2;
            let ps = (-1.66666666666666324348e-01 + z * 8.33333333332248946124e-03)
                + z2 * (-1.98412698298579493134e-04 + z * 2.75573137070700676789e-06)
                + z4 * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10);
            let pc = (4.16666666666666019037e-02 + z * -1.38888888888741095749e-03)
                + z2 * (2.48015872894767294178e-05 + z * -2.75573143513906633035e-07)
                + z4 * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11);
            let s = r + (r * z) * ps;
            let c = (1.0 - 0.5 * z) + z2 * pc;
            let q = (k as i64 & 3) as usize;
            let table = [s, c, -s, -c];
            // NaN and infinite x give a NaN r, so both values are NaN.
            (table[q], table[(q + 1) & 3])
        }
    }
}
