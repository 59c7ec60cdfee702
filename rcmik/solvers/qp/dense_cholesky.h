// Small dense Cholesky kernels of the QP backend (column-major, plain loops):
// at n ~ 10-40 Eigen's dynamic-size factorisation and triangular solvers
// spend more on dispatch and blocking than on the arithmetic. Up to 12 x 12
// (without column ends), fully unrolled kernels of compile-time size. Used
// by GoldfarbIdnaniSolver, EqualityQpShortcut and HierarchicalQpSolver's
// row-space systems.
#pragma once

#include "rcmik/kinematics/types.h"

namespace rcmik {

// In place: the lower triangle of the leading k x k block of M becomes L with
// L L^T = M (right-looking: each update is an axpy on a contiguous column,
// skipped for a zero multiplier and cut at the column's last nonzero, so a
// block-diagonal M costs its blocks only). Reads only the lower triangle.
// False if a pivot L_jj^2 is not above min_pivot (a non-finite entry makes a
// pivot fail too); M is then partly overwritten. With column_end (k
// entries), rows column_end[j].. of column j of L are zero on success.
bool CholeskyInPlace(MatrixX& M, int k, double min_pivot, int* column_end = nullptr);

// v <- L^-1 v and v <- L^-T v for the k x k lower factor L in M.
void ForwardSubstitute(const MatrixX& L, int k, double* v);
void BackSubstitute(const MatrixX& L, int k, double* v);

}  // namespace rcmik
