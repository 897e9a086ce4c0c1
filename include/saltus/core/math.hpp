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

/// v~ : the skew (cross-product) matrix, skew(a) * b == a.cross(b).
template <typename Derived>
Matrix3<typename Derived::Scalar> skew(const Eigen::MatrixBase<Derived>& v) {
  using S = typename Derived::Scalar;
  Matrix3<S> m;
  m << S(0), -v(2), v(1), v(2), S(0), -v(0), -v(1), v(0), S(0);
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
