// CVODE's linear solver for the 18-state model: the Newton matrix M = I - gamma J factored by
// Eigen's partial-pivoting LU on a fixed-size 18 x 18 matrix. SUNDIALS' dense solver
// (SUNDlsMat_denseGETRF/GETRS) is written for any size through an array of column pointers;
// on the walking loop its factorisations and back-substitutions were a quarter of a CVODE
// run (bench/bench_simulate.cpp prints the breakdown). Same algorithm (LU with row pivoting),
// so the same numbers to round-off.
#pragma once

#include "flexgait/model/types.hpp"

#include <Eigen/LU>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <new>

namespace flexgait::detail {

struct FixedLuContent {
  Eigen::PartialPivLU<Mat18> lu{kNx};
  int last_flag = 0;
};

inline FixedLuContent* fixed_lu_content(SUNLinearSolver S) { return static_cast<FixedLuContent*>(S->content); }

inline SUNLinearSolver_Type fixed_lu_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
inline SUNLinearSolver_ID fixed_lu_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

// A is CVODE's dense matrix holding M (column-major, like Mat18).
inline int fixed_lu_setup(SUNLinearSolver S, SUNMatrix A) {
  FixedLuContent* c = fixed_lu_content(S);
  if (SUNDenseMatrix_Rows(A) != kNx || SUNDenseMatrix_Columns(A) != kNx) return c->last_flag = SUNLS_ILL_INPUT;
  c->lu.compute(Eigen::Map<const Mat18>(SM_DATA_D(A)));
  // A zero pivot: CVODE treats a positive flag as recoverable and retries with a smaller step,
  // as it does with the dense solver's SUNLS_LUFACT_FAIL.
  const auto& u = c->lu.matrixLU();
  for (int i = 0; i < kNx; ++i)
    if (u(i, i) == 0.0) return c->last_flag = SUNLS_LUFACT_FAIL;
  return c->last_flag = SUNLS_SUCCESS;
}

inline int fixed_lu_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  FixedLuContent* c = fixed_lu_content(S);
  const Vec18 rhs = Eigen::Map<const Vec18>(N_VGetArrayPointer(b));  // x and b may be the same vector
  Eigen::Map<Vec18>(N_VGetArrayPointer(x)) = c->lu.solve(rhs);
  return c->last_flag = SUNLS_SUCCESS;
}

inline sunindextype fixed_lu_last_flag(SUNLinearSolver S) { return fixed_lu_content(S)->last_flag; }

inline int fixed_lu_free(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete fixed_lu_content(S);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

// Returns nullptr when SUNDIALS cannot allocate the solver object.
inline SUNLinearSolver fixed_lu_solver(SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->content = new (std::nothrow) FixedLuContent;
  if (!S->content) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->ops->gettype = fixed_lu_type;
  S->ops->getid = fixed_lu_id;
  S->ops->setup = fixed_lu_setup;
  S->ops->solve = fixed_lu_solve;
  S->ops->lastflag = fixed_lu_last_flag;
  S->ops->free = fixed_lu_free;
  return S;
}

}  // namespace flexgait::detail
