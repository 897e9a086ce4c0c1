#pragma once
/// CVODE's Newton matrix M = I - gamma J at a compile-time size, in SUNDIALS' dense storage but
/// with Eigen doing the work: a direct linear solver by partial-pivoting LU, and the matrix
/// operations CVODE calls at every setup (copy, M = c M + I, clone). Vectorised, and no
/// allocation after construction. These take the place of SUNLinSol_Dense and the dense
/// SUNMatrix's generic element loops, which cost more than the right-hand side on the jump's
/// 34-state system.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <array>
#include <new>

namespace saltus::detail {

/// The solver's state. When the states split into a core c, on which everything depends, and
/// passive states p that nothing depends on (here X_1 and V_1 in contact, which the pin
/// replaces, and the two integrals), M's block M_cp is zero and
///   M_cc x_c = b_c,   M_pp x_p = b_p - M_pc x_c
/// needs the LU of M_cc and M_pp only. Setup checks that M_cp is exactly zero (the zero columns
/// of J are structural) and otherwise factors the whole matrix.
template <int Size, int Core = Size>
struct DenseLuContent {
  static constexpr int kPassive = Size - Core;
  static constexpr int kP = kPassive > 0 ? kPassive : 1;  ///< storage size of the passive blocks
  using Full = Eigen::Matrix<double, Size, Size>;
  Eigen::PartialPivLU<Full> lu{Size};
  std::array<int, Core> core{};
  std::array<int, kPassive> passive{};
  bool split = false;  ///< the last setup found M_cp = 0
  Eigen::PartialPivLU<Eigen::Matrix<double, Core, Core>> lu_cc{Core};
  Eigen::PartialPivLU<Eigen::Matrix<double, kP, kP>> lu_pp{kP};
  Eigen::Matrix<double, kP, Core> M_pc;
  sunindextype last_flag = 0;

  /// Factors M; 0, or SUNLS_LUFACT_FAIL for a zero or non-finite pivot.
  sunindextype factor(const double* data) {
    const Eigen::Map<const Full> M(data);
    split = Core < Size;
    for (int j : passive)
      for (int i : core) split = split && M(i, j) == 0.0;
    auto bad = [](const auto& lu) {
      const auto d = lu.matrixLU().diagonal();
      return (d.array() == 0.0).any() || !d.allFinite();
    };
    if constexpr (kPassive > 0) {
      if (split) {
        Eigen::Matrix<double, Core, Core> M_cc;
        Eigen::Matrix<double, kPassive, kPassive> M_pp;
        for (int b = 0; b < Core; ++b) {
          for (int a = 0; a < Core; ++a) M_cc(a, b) = M(core[a], core[b]);
          for (int a = 0; a < kPassive; ++a) M_pc(a, b) = M(passive[a], core[b]);
        }
        for (int b = 0; b < kPassive; ++b)
          for (int a = 0; a < kPassive; ++a) M_pp(a, b) = M(passive[a], passive[b]);
        lu_cc.compute(M_cc);
        lu_pp.compute(M_pp);
        return bad(lu_cc) || bad(lu_pp) ? SUNLS_LUFACT_FAIL : 0;
      }
    }
    lu.compute(M);
    return bad(lu) ? SUNLS_LUFACT_FAIL : 0;
  }

  void solve(const double* b, double* x) const {
    if constexpr (kPassive > 0) {
      if (split) {
        Eigen::Matrix<double, Core, 1> bc;
        Eigen::Matrix<double, kPassive, 1> bp;
        for (int a = 0; a < Core; ++a) bc(a) = b[core[a]];
        for (int a = 0; a < kPassive; ++a) bp(a) = b[passive[a]];
        const Eigen::Matrix<double, Core, 1> xc = lu_cc.solve(bc);
        bp.noalias() -= M_pc * xc;
        const Eigen::Matrix<double, kPassive, 1> xp = lu_pp.solve(bp);
        for (int a = 0; a < Core; ++a) x[core[a]] = xc(a);
        for (int a = 0; a < kPassive; ++a) x[passive[a]] = xp(a);
        return;
      }
    }
    Eigen::Map<Eigen::Matrix<double, Size, 1>> xv(x);
    xv = lu.solve(Eigen::Map<const Eigen::Matrix<double, Size, 1>>(b));
  }
};

template <int Size, int Core>
DenseLuContent<Size, Core>& dense_lu_content(SUNLinearSolver S) {
  return *static_cast<DenseLuContent<Size, Core>*>(S->content);
}

template <int Size>
using DenseMap = Eigen::Map<Eigen::Matrix<double, Size, Size>>;

/// A Size x Size dense SUNMatrix whose copy, scale-add-identity, zero and clone run in Eigen;
/// nullptr when out of memory. Destroy with SUNMatDestroy.
template <int Size>
SUNMatrix make_dense_matrix(SUNContext ctx) {
  SUNMatrix A = SUNDenseMatrix(Size, Size, ctx);
  if (!A) return nullptr;
  A->ops->clone = [](SUNMatrix a) { return make_dense_matrix<Size>(a->sunctx); };
  A->ops->zero = [](SUNMatrix a) {
    DenseMap<Size>(SUNDenseMatrix_Data(a)).setZero();
    return 0;
  };
  A->ops->copy = [](SUNMatrix a, SUNMatrix b) {  // b = a
    if (SUNDenseMatrix_Rows(b) != Size || SUNDenseMatrix_Columns(b) != Size) return 1;
    DenseMap<Size>(SUNDenseMatrix_Data(b)) = DenseMap<Size>(SUNDenseMatrix_Data(a));
    return 0;
  };
  A->ops->scaleaddi = [](realtype c, SUNMatrix a) {  // a = c a + I
    DenseMap<Size> m(SUNDenseMatrix_Data(a));
    m *= c;
    m.diagonal().array() += 1.0;
    return 0;
  };
  return A;
}

/// A new solver for Size x Size systems whose states `core` (sorted, Core of them) may be the
/// only ones anything depends on (see DenseLuContent); with Core = Size, a plain dense LU.
/// nullptr when out of memory. Free with SUNLinSolFree.
template <int Size, int Core = Size>
SUNLinearSolver make_dense_lu(SUNContext ctx, const std::array<int, Core>& core = {}) {
  using Content = DenseLuContent<Size, Core>;
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  auto* content = new (std::nothrow) Content();
  if (!content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  if constexpr (Core < Size) {
    content->core = core;
    std::array<bool, Size> is_core{};
    for (int i : core) is_core[i] = true;
    int k = 0;
    for (int i = 0; i < Size; ++i)
      if (!is_core[i] && k < Content::kPassive) content->passive[k++] = i;
  }
  S->content = content;
  S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->initialize = [](SUNLinearSolver s) {
    dense_lu_content<Size, Core>(s).last_flag = 0;
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->setup = [](SUNLinearSolver s, SUNMatrix A) {
    auto& c = dense_lu_content<Size, Core>(s);
    if (SUNDenseMatrix_Rows(A) != Size || SUNDenseMatrix_Columns(A) != Size) {
      c.last_flag = SUNLS_ILL_INPUT;
      return static_cast<int>(SUNLS_ILL_INPUT);
    }
    // A zero pivot: singular for this gamma; CVODE recovers with a smaller step.
    c.last_flag = c.factor(SUNDenseMatrix_Data(A));
    return static_cast<int>(c.last_flag);
  };
  S->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto& c = dense_lu_content<Size, Core>(s);
    c.solve(N_VGetArrayPointer(b), N_VGetArrayPointer(x));
    c.last_flag = SUNLS_SUCCESS;
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->lastflag = [](SUNLinearSolver s) { return dense_lu_content<Size, Core>(s).last_flag; };
  S->ops->free = [](SUNLinearSolver s) {
    if (!s) return static_cast<int>(SUNLS_SUCCESS);
    delete static_cast<Content*>(s->content);
    s->content = nullptr;
    SUNLinSolFreeEmpty(s);
    return static_cast<int>(SUNLS_SUCCESS);
  };
  return S;
}

}  // namespace saltus::detail
