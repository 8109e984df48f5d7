//! Numeric rigid transforms and D-H rows in nalgebra: the independent references the
//! generated transforms are checked against.

use dh_runtime::nalgebra::{Matrix3, Matrix4, SMatrix, Vector3};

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

/// The Jacobian `[omega; v]` of the point `local` of the end frame by central differences
/// (`omega` from `dR R^T`).
pub fn fd_jacobian<const N: usize>(
    t: impl Fn(&[f64; N]) -> Matrix4<f64>,
    q: &[f64; N],
    local: Vector3<f64>,
) -> SMatrix<f64, 6, N> {
    let h = 1e-6;
    let mut j = SMatrix::<f64, 6, N>::zeros();
    let r0: Matrix3<f64> = t(q).fixed_view::<3, 3>(0, 0).into();
    for k in 0..N {
        let (mut qp, mut qm) = (*q, *q);
        qp[k] += h;
        qm[k] -= h;
        let (tp, tm) = (t(&qp), t(&qm));
        let dr: Matrix3<f64> =
            (tp.fixed_view::<3, 3>(0, 0) - tm.fixed_view::<3, 3>(0, 0)) / (2. * h);
        let w = dr * r0.transpose();
        let point =
            |m: &Matrix4<f64>| m.fixed_view::<3, 3>(0, 0) * local + m.fixed_view::<3, 1>(0, 3);
        let v = (point(&tp) - point(&tm)) / (2. * h);
        j[(0, k)] = w[(2, 1)];
        j[(1, k)] = w[(0, 2)];
        j[(2, k)] = w[(1, 0)];
        for i in 0..3 {
            j[(3 + i, k)] = v[i];
        }
    }
    j
}
