#pragma once
/// Eigen versions of the serial N_Vector operations CVODE spends its bookkeeping in (weighted
/// RMS norms, linear sums and combinations, the error weights): the library's element loops are
/// not vectorised.
/// CVODE clones all its work vectors from the initial state vector, and a clone copies the
/// operation table, so setting the operations on that one vector is enough. The length is a
/// template argument, so every operation is a fixed-size loop.

#include <nvector/nvector_serial.h>

#include <Eigen/Core>
#include <cmath>

#include "../dispatch.hpp"

namespace saltus::detail {

template <int Size>
Eigen::Map<Eigen::Matrix<double, Size, 1>> vec(N_Vector v) {
  return Eigen::Map<Eigen::Matrix<double, Size, 1>>(NV_DATA_S(v));
}

/// The operations at a fixed length, each compiled for the CPU it runs on (SALTUS_DISPATCH).
template <int Size>
struct EigenVectorOps {
  SALTUS_DISPATCH static realtype wrmsnorm(N_Vector x, N_Vector w) {
    return std::sqrt(vec<Size>(x).cwiseProduct(vec<Size>(w)).squaredNorm() / Size);
  }
  /// z = a x + b y, coefficient-wise (z may be x or y). As in SUNDIALS' serial vector, b = -a
  /// is a (x - y) and b = a is a (x + y): CVODE's difference quotients, (f(y + h e_j) - f(y)) / h,
  /// must be exactly zero where f did not change. a x + b y is not when the compiler fuses it
  /// into one multiply-add (x86-64-v3 or native flags): it leaves the rounding error of a x,
  /// which for CVODE's small increments h is large.
  SALTUS_DISPATCH static void linearsum(realtype a, N_Vector x, realtype b, N_Vector y,
                                        N_Vector z) {
    if (a == 1.0 && b == 1.0) {  // CVODE's prediction: q (q + 1) / 2 sums a step at order q
      vec<Size>(z) = vec<Size>(x) + vec<Size>(y);
    } else if (b == -a) {
      vec<Size>(z) = a * (vec<Size>(x) - vec<Size>(y));
    } else if (b == a) {
      vec<Size>(z) = a * (vec<Size>(x) + vec<Size>(y));
    } else {
      vec<Size>(z) = a * vec<Size>(x) + b * vec<Size>(y);
    }
  }
  SALTUS_DISPATCH static void scale(realtype c, N_Vector x, N_Vector z) {
    vec<Size>(z) = c * vec<Size>(x);
  }
  // The error weights at every step: 1 / (rtol |y| + atol).
  SALTUS_DISPATCH static void constant(realtype c, N_Vector z) { vec<Size>(z).setConstant(c); }
  SALTUS_DISPATCH static void abs(N_Vector x, N_Vector z) {
    vec<Size>(z) = vec<Size>(x).cwiseAbs();
  }
  SALTUS_DISPATCH static void addconst(N_Vector x, realtype b, N_Vector z) {
    vec<Size>(z) = vec<Size>(x).array() + b;
  }
  SALTUS_DISPATCH static void inv(N_Vector x, N_Vector z) {
    vec<Size>(z) = vec<Size>(x).cwiseInverse();
  }
  SALTUS_DISPATCH static void prod(N_Vector x, N_Vector y, N_Vector z) {
    vec<Size>(z) = vec<Size>(x).cwiseProduct(vec<Size>(y));
  }
  /// z = sum_i c_i X_i (z may be X_0).
  SALTUS_DISPATCH static int linearcombination(int nvec, realtype* c, N_Vector* X, N_Vector z) {
    if (nvec < 1) return -1;
    if (nvec == 2) {  // as SUNDIALS does: the linear sum, with its exact cancellation
      linearsum(c[0], X[0], c[1], X[1], z);
      return 0;
    }
    auto out = vec<Size>(z);
    if (X[0] == z) {
      out *= c[0];
    } else {
      out = c[0] * vec<Size>(X[0]);
    }
    for (int i = 1; i < nvec; ++i) out += c[i] * vec<Size>(X[i]);
    return 0;
  }
  /// Z_i = a_i x + Y_i (Z_i may be Y_i).
  SALTUS_DISPATCH static int scaleaddmulti(int nvec, realtype* a, N_Vector x, N_Vector* Y,
                                           N_Vector* Z) {
    for (int i = 0; i < nvec; ++i) vec<Size>(Z[i]) = a[i] * vec<Size>(x) + vec<Size>(Y[i]);
    return 0;
  }
};

/// Replaces the operations of a serial vector of length Size (and of every later clone of it);
/// false, changing nothing, if its length is not Size.
template <int Size>
bool use_eigen_vector_ops(N_Vector v) {
  if (NV_LENGTH_S(v) != Size) return false;
  using Ops = EigenVectorOps<Size>;
  auto* ops = v->ops;
  ops->nvwrmsnorm = Ops::wrmsnorm;
  ops->nvlinearsum = Ops::linearsum;
  ops->nvscale = Ops::scale;
  ops->nvconst = Ops::constant;
  ops->nvabs = Ops::abs;
  ops->nvaddconst = Ops::addconst;
  ops->nvinv = Ops::inv;
  ops->nvprod = Ops::prod;
  ops->nvlinearcombination = Ops::linearcombination;
  ops->nvscaleaddmulti = Ops::scaleaddmulti;
  return true;
}

}  // namespace saltus::detail
