//! The article's designs and worked examples, each defined once: the nominal design (Eq. 68,
//! the defaults of `models/hybrid.dh`), the worked example's actives (Eq. 69), the
//! mid-platform pose of Section 5.3 (Eq. 72) and the optimal design (Eq. 102).

use dh_runtime::nalgebra::Matrix4;
use generated::hybrid::HybridParams;

/// Eq. 68: the nominal design (cm), the declared defaults of `models/hybrid.dh`.
pub fn eq68() -> HybridParams {
    HybridParams::default()
}

/// Eq. 69: the worked example's actives `[theta2, L2, L3, L4, L5, L6]` (rad, cm).
pub const EQ69_ACTIVE: [f64; 6] = [std::f64::consts::FRAC_PI_3, 49.0, 81.0, 60.0, 59.0, 70.0];

/// Eq. 72: the mid-platform pose of Section 5.3's example, row-major, as printed (4 digits,
/// so about 1e-4 from a rotation).
#[rustfmt::skip]
pub const EQ72_ROWS: [f64; 16] = [
    -0.125, 0.6495, 0.75, 30.0,
    -0.6495, -0.625, 0.4330, -51.961,
    0.75, -0.4330, 0.5, 0.0,
    0.0, 0.0, 0.0, 1.0,
];

/// Eq. 72 as a matrix.
pub fn eq72() -> Matrix4<f64> {
    Matrix4::from_row_slice(&EQ72_ROWS)
}

/// Eq. 102: the article's optimal design (cm).
pub const EQ102: HybridParams = HybridParams {
    L1: 51.90,
    b2: 65.90,
    b3x: 20.00,
    b3z: 62.70,
    h1: 42.40,
    h2: 34.80,
};
