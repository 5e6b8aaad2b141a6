#pragma once

// Eigen-facing wrappers of the native dense kernels (dense_kernels.h): the products of the LQ
// assembly and the Riccati recursion are FLOP bound, and the kernels' translation unit is the only
// one compiled for the host's vector width. Operands are column-major blocks with unit inner
// stride (Eigen::Ref without copies: never pass a transposed expression).

#include "dense_kernels.h"
#include "ocs2_core/core/types.h"

namespace ocs2::kernels {

using ConstMatrixRef = Eigen::Ref<const matrix_t>;
using MatrixRef = Eigen::Ref<matrix_t>;

inline int stride(const ConstMatrixRef& m) {
  return static_cast<int>(m.outerStride());
}

/// C = alpha A B (overwrite) or C += alpha A B.
inline void gemm(double alpha, const ConstMatrixRef& A, const ConstMatrixRef& B, MatrixRef C,
                 bool overwrite) {
  gemmNN(static_cast<int>(C.rows()), static_cast<int>(C.cols()), static_cast<int>(A.cols()), alpha,
         A.data(), stride(A), B.data(), stride(B), C.data(), static_cast<int>(C.outerStride()),
         false, overwrite);
}

/// C = alpha A B' (overwrite) or C += alpha A B'.
inline void gemmTransposedB(double alpha, const ConstMatrixRef& A, const ConstMatrixRef& B,
                            MatrixRef C, bool overwrite) {
  gemmNT(static_cast<int>(C.rows()), static_cast<int>(C.cols()), static_cast<int>(A.cols()), alpha,
         A.data(), stride(A), B.data(), stride(B), C.data(), static_cast<int>(C.outerStride()),
         overwrite);
}

/// B = A' (B sized by the caller).
inline void transpose(const ConstMatrixRef& A, MatrixRef B) {
  transposeCopy(static_cast<int>(A.rows()), static_cast<int>(A.cols()), A.data(), stride(A),
                B.data(), static_cast<int>(B.outerStride()));
}

}  // namespace ocs2::kernels
