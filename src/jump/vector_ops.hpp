#pragma once
/// Eigen versions of the serial N_Vector operations CVODE spends its bookkeeping in (weighted
/// RMS norms, linear sums and combinations): the library's element loops are not vectorised.
/// CVODE clones all its work vectors from the initial state vector, and a clone copies the
/// operation table, so setting the operations on that one vector is enough.

#include <nvector/nvector_serial.h>

#include <Eigen/Core>
#include <cmath>

namespace saltus::detail {

inline Eigen::Map<Eigen::VectorXd> vec(N_Vector v) {
  return {NV_DATA_S(v), static_cast<Eigen::Index>(NV_LENGTH_S(v))};
}

/// Replaces the operations of a serial vector (and of every later clone of it).
inline void use_eigen_vector_ops(N_Vector v) {
  auto* ops = v->ops;
  ops->nvwrmsnorm = [](N_Vector x, N_Vector w) -> realtype {
    const auto n = static_cast<double>(NV_LENGTH_S(x));
    return std::sqrt(vec(x).cwiseProduct(vec(w)).squaredNorm() / n);
  };
  ops->nvlinearsum = [](realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
    vec(z) = a * vec(x) + b * vec(y);  // coefficient-wise: z may be x or y
  };
  ops->nvscale = [](realtype c, N_Vector x, N_Vector z) { vec(z) = c * vec(x); };
  // z = sum_i c_i X_i (z may be X_0).
  ops->nvlinearcombination = [](int nvec, realtype* c, N_Vector* X, N_Vector z) -> int {
    if (nvec < 1) return -1;
    auto out = vec(z);
    if (X[0] == z) {
      out *= c[0];
    } else {
      out = c[0] * vec(X[0]);
    }
    for (int i = 1; i < nvec; ++i) out += c[i] * vec(X[i]);
    return 0;
  };
  // Z_i = a_i x + Y_i (Z_i may be Y_i).
  ops->nvscaleaddmulti = [](int nvec, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) -> int {
    for (int i = 0; i < nvec; ++i) vec(Z[i]) = a[i] * vec(x) + vec(Y[i]);
    return 0;
  };
}

}  // namespace saltus::detail
