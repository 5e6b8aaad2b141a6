#pragma once

// Register-blocked dense kernels for the Riccati recursion on raw column-major storage.
// This translation unit is the only one compiled for the host CPU (-march=native): it includes
// no Eigen and no standard-library templates, so nothing it emits can clash (ODR) with code
// compiled for the baseline instruction set, and Eigen's ISA-dependent heap alignment is never
// involved (all memory is owned by Eigen objects of the baseline code).

namespace ocs2::kernels {

/// C(m x n) (+)= alpha * A(m x k) * B(k x n), all column-major (overwrite: C = ..., else +=).
/// If lowerB, only the lower triangle of B is read (its strict upper part may hold anything).
void gemmNN(int m, int n, int k, double alpha, const double* A, int lda, const double* B, int ldb,
            double* C, int ldc, bool lowerB, bool overwrite);

/// C(m x n) (+)= alpha * A(m x k) * B(n x k)', all column-major (overwrite: C = ..., else +=).
void gemmNT(int m, int n, int k, double alpha, const double* A, int lda, const double* B, int ldb,
            double* C, int ldc, bool overwrite);

/// Lower triangle (plus whole diagonal blocks) of C(n x n) += alpha * A(n x k) * A(n x k)'.
/// Entries strictly above the diagonal inside a diagonal block are overwritten with garbage.
void syrkLowerNT(int n, int k, double alpha, const double* A, int lda, double* C, int ldc);

/// In-place lower Cholesky of the n x n column-major matrix (lower triangle read and written;
/// entries above the diagonal may be overwritten with garbage).
/// Columns j >= firstSemidefinite may belong to a positive SEMI-definite trailing block: a pivot
/// within round-off of zero (relative to the column's original diagonal entry) gives a zero
/// column of the factor instead of a failure. Earlier columns need strictly positive pivots.
/// Returns -1 on success, else the first column whose pivot is not positive (or, in the
/// semi-definite part, clearly negative).
int choleskyLower(int n, double* A, int lda, int firstSemidefinite);

}  // namespace ocs2::kernels

namespace ocs2::kernels {

/// y(m) (+)= alpha * A(m x n) * x (overwrite: y = ..., else +=).
void gemvN(int m, int n, double alpha, const double* A, int lda, const double* x, double* y,
           bool overwrite);
/// y(n) (+)= alpha * A(m x n)' * x.
void gemvT(int m, int n, double alpha, const double* A, int lda, const double* x, double* y,
           bool overwrite);
/// y(n) (+)= L * x and y(n) (+)= L' * x for the lower triangle of L (n x n); entries above the
/// diagonal are never read. y must not alias x.
void trmvLowerN(int n, const double* L, int ldl, const double* x, double* y, bool overwrite);
void trmvLowerT(int n, const double* L, int ldl, const double* x, double* y, bool overwrite);
/// In place x := L^{-1} x and x := L^{-T} x for the lower triangle of L (n x n, non-zero diagonal).
void trsvLowerN(int n, const double* L, int ldl, double* x);
void trsvLowerT(int n, const double* L, int ldl, double* x);

/// B(n x m) = A(m x n)', column-major (8 x 8 tiles, transposed in registers with AVX-512).
void transposeCopy(int m, int n, const double* A, int lda, double* B, int ldb);
/// B(m x n) = A(m x n), column-major.
void copyMatrix(int m, int n, const double* A, int lda, double* B, int ldb);

}  // namespace ocs2::kernels
