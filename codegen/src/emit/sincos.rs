//! The `sin_cos` primitive that emitted code calls: one range reduction and two polynomials
//! for both values, with no branch (the quadrant selects by bit masks). Several angles go through
//! `sin_cos_lanes` together so that the compiler can use packed instructions.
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
        /// `(sin x, cos x)` with one range reduction and no branch; see the generator's
        /// `emit::sincos`. The `_sc` functions take its results.
        #[inline(always)]
        #[allow(dead_code)]
        pub fn sin_cos(x: f64) -> (f64, f64) {
            let ([s], [c]) = Self::sin_cos_lanes([x]);
            (s, c)
        }

        /// `sin_cos` of several angles at once, written lane by lane so that the compiler
        /// evaluates them with packed instructions. `N` is a constant, so the loop is unrolled
        /// into straight-line code (the compiled kinematics functions contain no jump).
        #[inline(always)]
        #[allow(clippy::excessive_precision, clippy::approx_constant, clippy::needless_range_loop)]
        fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
            const INV_PIO2: f64 = 6.36619772367581382433e-01;
            const PIO2_1: f64 = 1.57079632673412561417e+00;
            const PIO2_2: f64 = 6.07710050630396597660e-11;
            const PIO2_3: f64 = 2.02226624871116645580e-21;
            // Round to nearest by the 1.5 * 2^52 shift: the low bits of the shifted value are
            // the quadrant, with no call and no branch.
            const SHIFT: f64 = 6755399441055744.0;
            let mut s = [0.0; N];
            let mut c = [0.0; N];
            for i in 0..N {
                let shifted = x[i] * INV_PIO2 + SHIFT;
                let k = shifted - SHIFT;
                let quadrant = shifted.to_bits();
                let r = ((x[i] - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
                // Estrin's scheme on fdlibm's kernels for [-pi/4, pi/4].
                let z = r * r;
                let z2 = z * z;
                let z4 = z2 * z2;
                let ps = (-1.66666666666666324348e-01 + z * 8.33333333332248946124e-03)
                    + z2 * (-1.98412698298579493134e-04 + z * 2.75573137070700676789e-06)
                    + z4 * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10);
                let pc = (4.16666666666666019037e-02 + z * -1.38888888888741095749e-03)
                    + z2 * (2.48015872894767294178e-05 + z * -2.75573143513906633035e-07)
                    + z4 * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11);
                let sr = (r + (r * z) * ps).to_bits();
                let cr = ((1.0 - 0.5 * z) + z2 * pc).to_bits();
                // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s), by bit selects.
                let swap = 0u64.wrapping_sub(quadrant & 1);
                let sin_sign = (quadrant & 2) << 62;
                let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
                s[i] = f64::from_bits(((sr & !swap) | (cr & swap)) ^ sin_sign);
                c[i] = f64::from_bits(((cr & !swap) | (sr & swap)) ^ cos_sign);
            }
            (s, c)
        }
    }
}
