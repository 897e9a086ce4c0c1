#pragma once
/// Small 3-D helpers shared by the rigid-body core: skew matrices, sines and cosines.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>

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

namespace detail {
/// s[k] = sin(x[k]), c[k] = cos(x[k]) for k < n, double, in one pass that the compiler can
/// vectorise: the argument is reduced by pi/2 in three parts (Cody-Waite, exact for
/// |x| <= kSinCosBatchLimit) and sine and cosine on [-pi/4, pi/4] come from fdlibm's kernel
/// polynomials, so both are within about one ulp of the correctly rounded values. If any |x|
/// exceeds the limit or is not finite, every value comes from std::sin and std::cos instead.
/// The kinematics take every double angle's sine and cosine from it, in every build; the loop
/// vectorises where the compiler targets AVX2.
inline constexpr double kSinCosBatchLimit = 1e5;

template <int n>
EIGEN_STRONG_INLINE void sin_cos_batch(const double* x, double* s, double* c) {
  bool in_range = true;
  for (int k = 0; k < n; ++k) in_range = in_range && std::abs(x[k]) <= kSinCosBatchLimit;
  if (!in_range) {
    for (int k = 0; k < n; ++k) {
      s[k] = std::sin(x[k]);
      c[k] = std::cos(x[k]);
    }
    return;
  }
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double pio2_2 = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double pio2_3 = 2.02226624871116645580e-21;  // next 33 bits
  constexpr double round = 0x1.8p52;  // adding it rounds to an integer held in the low bits
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  for (int k = 0; k < n; ++k) {
    const double t = x[k] * two_over_pi + round;
    const double q = t - round;  // nearest integer to x / (pi/2)
    std::int64_t bits;
    std::memcpy(&bits, &t, sizeof bits);
    const std::int64_t quadrant = bits & 3;
    const double r = ((x[k] - q * pio2_1) - q * pio2_2) - q * pio2_3;  // in [-pi/4, pi/4]
    const double z = r * r;
    const double sr = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    const double hz = 0.5 * z, w = 1.0 - hz;
    const double cr =
        w + (((1.0 - w) - hz) + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6))))));
    const bool swap = (quadrant & 1) != 0;
    const double sv = swap ? cr : sr, cv = swap ? sr : cr;
    s[k] = (quadrant & 2) != 0 ? -sv : sv;
    c[k] = ((quadrant + 1) & 2) != 0 ? -cv : cv;
  }
}
}  // namespace detail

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

}  // namespace saltus
