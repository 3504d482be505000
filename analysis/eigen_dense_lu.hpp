#pragma once
// CVODE's dense linear solver through Eigen's PartialPivLU (analysis/ode.cpp uses it for every
// integration). Declared here so that its SUNDIALS contract can be tested on its own, against
// SUNDIALS's own dense solver; not part of the analysis module's interface.

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace heliwake::analysis::detail {

/// A SUNLinearSolver (type SUNLINEARSOLVER_DIRECT) for an n x n SUNDenseMatrix:
/// - setup factors the matrix with partial pivoting; an exactly zero pivot returns the
///   recoverable SUNLS_LUFACT_FAIL and sets the last flag to its 1-based column, as
///   SUNLinSol_Dense does;
/// - solve needs a successful setup since the last failed one (SUNLS_ILL_INPUT otherwise) and
///   accepts x and b aliasing.
/// nullptr if memory runs out. Free with SUNLinSolFree.
SUNLinearSolver make_eigen_dense_lu(sunindextype n, SUNContext ctx);

}  // namespace heliwake::analysis::detail
