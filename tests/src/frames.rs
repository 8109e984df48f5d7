//! Numeric rigid transforms and D-H rows in nalgebra: the independent references the
//! generated transforms are checked against.

use dh_runtime::nalgebra::Matrix4;

/// A rotation about z.
pub fn rz(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(c, -s, 0., 0., s, c, 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.)
}
/// A rotation about x.
pub fn rx(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(1., 0., 0., 0., 0., c, -s, 0., 0., s, c, 0., 0., 0., 0., 1.)
}
/// A rotation about y.
pub fn ry(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(c, 0., s, 0., 0., 1., 0., 0., -s, 0., c, 0., 0., 0., 0., 1.)
}
/// A translation.
pub fn tr(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m[(0, 3)] = x;
    m[(1, 3)] = y;
    m[(2, 3)] = z;
    m
}
/// A distal row (b, theta, a, alpha).
pub fn distal(b: f64, theta: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    rz(theta) * tr(0., 0., b) * tr(a, 0., 0.) * rx(alpha)
}
/// A proximal row (alpha, a, theta, d).
pub fn proximal(alpha: f64, a: f64, theta: f64, d: f64) -> Matrix4<f64> {
    rx(alpha) * tr(a, 0., 0.) * rz(theta) * tr(0., 0., d)
}
