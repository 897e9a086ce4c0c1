#pragma once
/// Small 3-D helpers shared by the rigid-body core: skew matrices and elementary rotations.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace saltus {

template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

/// s = sin(a), c = cos(a).
template <typename Scalar>
EIGEN_STRONG_INLINE void sin_cos(const Scalar& a, Scalar& s, Scalar& c) {
  using std::cos;
  using std::sin;
  s = sin(a);
  c = cos(a);
}

/// v~ : the skew (cross-product) matrix, skew(a) * b == a.cross(b).
template <typename Derived>
Matrix3<typename Derived::Scalar> skew(const Eigen::MatrixBase<Derived>& v) {
  using S = typename Derived::Scalar;
  Matrix3<S> m;
  m << S(0), -v(2), v(1), v(2), S(0), -v(0), -v(1), v(0), S(0);
  return m;
}

/// Writes m = A v~ coefficient by coefficient (18 products instead of 27).
template <typename Dst, typename DA, typename S>
EIGEN_STRONG_INLINE void set_mul_skew(Dst& m, const DA& A, const S& v0, const S& v1, const S& v2) {
  for (int r = 0; r < 3; ++r) {
    m(r, 0) = v2 * A(r, 1) - v1 * A(r, 2);
    m(r, 1) = v0 * A(r, 2) - v2 * A(r, 0);
    m(r, 2) = v1 * A(r, 0) - v0 * A(r, 1);
  }
}

/// A * v~.
template <typename DA, typename DV>
EIGEN_STRONG_INLINE Matrix3<typename DA::Scalar> mul_skew(const Eigen::MatrixBase<DA>& A,
                                                          const Eigen::MatrixBase<DV>& v) {
  Matrix3<typename DA::Scalar> m;
  set_mul_skew(m, A, v(0), v(1), v(2));
  return m;
}

/// Rotation about x by angle a (body -> inertial).
template <typename Scalar>
Matrix3<Scalar> rot_x(const Scalar& a) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(a), s = sin(a);
  Matrix3<Scalar> m;
  m << Scalar(1), Scalar(0), Scalar(0), Scalar(0), c, -s, Scalar(0), s, c;
  return m;
}

/// Rotation about y by angle a: [[c,0,s],[0,1,0],[-s,0,c]].
template <typename Scalar>
Matrix3<Scalar> rot_y(const Scalar& a) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(a), s = sin(a);
  Matrix3<Scalar> m;
  m << c, Scalar(0), s, Scalar(0), Scalar(1), Scalar(0), -s, Scalar(0), c;
  return m;
}

/// Rotation about z by angle a.
template <typename Scalar>
Matrix3<Scalar> rot_z(const Scalar& a) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(a), s = sin(a);
  Matrix3<Scalar> m;
  m << c, -s, Scalar(0), s, c, Scalar(0), Scalar(0), Scalar(0), Scalar(1);
  return m;
}

}  // namespace saltus
