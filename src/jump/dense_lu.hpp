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
#include <new>

namespace saltus::detail {

template <int Size>
struct DenseLuContent {
  Eigen::PartialPivLU<Eigen::Matrix<double, Size, Size>> lu{Size};
  sunindextype last_flag = 0;
};

template <int Size>
DenseLuContent<Size>& dense_lu_content(SUNLinearSolver S) {
  return *static_cast<DenseLuContent<Size>*>(S->content);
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

/// A new solver for Size x Size systems, or nullptr when out of memory. Free with SUNLinSolFree.
template <int Size>
SUNLinearSolver make_dense_lu(SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->content = new (std::nothrow) DenseLuContent<Size>();
  if (!S->content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->initialize = [](SUNLinearSolver s) {
    dense_lu_content<Size>(s).last_flag = 0;
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->setup = [](SUNLinearSolver s, SUNMatrix A) {
    auto& c = dense_lu_content<Size>(s);
    if (SUNDenseMatrix_Rows(A) != Size || SUNDenseMatrix_Columns(A) != Size) {
      c.last_flag = SUNLS_ILL_INPUT;
      return static_cast<int>(SUNLS_ILL_INPUT);
    }
    c.lu.compute(Eigen::Map<const Eigen::Matrix<double, Size, Size>>(SUNDenseMatrix_Data(A)));
    // A zero pivot: singular for this gamma; CVODE recovers with a smaller step.
    const auto pivots = c.lu.matrixLU().diagonal();
    c.last_flag = (pivots.array() == 0.0).any() || !pivots.allFinite() ? SUNLS_LUFACT_FAIL : 0;
    return static_cast<int>(c.last_flag);
  };
  S->ops->solve = [](SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto& c = dense_lu_content<Size>(s);
    Eigen::Map<Eigen::Matrix<double, Size, 1>>(N_VGetArrayPointer(x)) =
        c.lu.solve(Eigen::Map<const Eigen::Matrix<double, Size, 1>>(N_VGetArrayPointer(b)));
    c.last_flag = SUNLS_SUCCESS;
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->lastflag = [](SUNLinearSolver s) { return dense_lu_content<Size>(s).last_flag; };
  S->ops->free = [](SUNLinearSolver s) {
    if (!s) return static_cast<int>(SUNLS_SUCCESS);
    delete static_cast<DenseLuContent<Size>*>(s->content);
    s->content = nullptr;
    SUNLinSolFreeEmpty(s);
    return static_cast<int>(SUNLS_SUCCESS);
  };
  return S;
}

}  // namespace saltus::detail
