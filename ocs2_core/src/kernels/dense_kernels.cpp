#include "dense_kernels.h"

#include <cmath>

namespace ocs2::kernels {

namespace {

// Block sizes: 24 rows (3 AVX-512 or 6 AVX2 vectors) x 4 columns of accumulators stay in
// registers; 72 = 3 x 24 and 48 = 2 x 24 cover the locomotion sizes without remainders.
constexpr int kMb = 24;
constexpr int kNb = 4;

/// Relative size (to the original diagonal entry) below which a pivot of a p.s.d. block counts as
/// zero: the round-off of an elimination over n <= a few hundred columns is ~n eps.
constexpr double kSemidefinitePivotTolerance = 1e-12;

/// C(MB x NB) += alpha * sum_{p in [p0, p1)} A(:, p) * b(j, p), with b(j, p) = B[j*bsj + p*bsp].
template <int MB, int NB>
inline void microKernel(int p0, int p1, double alpha, const double* A, int lda, const double* B,
                        long bsj, long bsp, double* C, int ldc, bool lowerB = false,
                        bool overwrite = false) {
  double acc[NB][MB];
  for (int j = 0; j < NB; ++j) {
    for (int i = 0; i < MB; ++i) {
      acc[j][i] = 0.0;
    }
  }
  if (lowerB) {
    // Diagonal block of a lower-triangular B (p0 = first column of the block): b(j, p) = 0 for
    // p < p0 + j, whatever the storage holds above the diagonal.
    for (int p = p0; p < p0 + NB && p < p1; ++p) {
      const double* a = A + static_cast<long>(p) * lda;
      for (int j = 0; j < NB; ++j) {
        const double b = p >= p0 + j ? B[j * bsj + p * bsp] : 0.0;
        for (int i = 0; i < MB; ++i) {
          acc[j][i] += a[i] * b;
        }
      }
    }
    p0 += NB;
  }
  for (int p = p0; p < p1; ++p) {
    const double* a = A + static_cast<long>(p) * lda;
    for (int j = 0; j < NB; ++j) {
      const double b = B[j * bsj + p * bsp];
      for (int i = 0; i < MB; ++i) {
        acc[j][i] += a[i] * b;
      }
    }
  }
  for (int j = 0; j < NB; ++j) {
    double* c = C + static_cast<long>(j) * ldc;
    if (overwrite) {
      for (int i = 0; i < MB; ++i) {
        c[i] = alpha * acc[j][i];
      }
    } else {
      for (int i = 0; i < MB; ++i) {
        c[i] += alpha * acc[j][i];
      }
    }
  }
}

/// One register block of C at (rest rows, nb <= kNb columns): the largest of 24/16/8/4 rows that
/// fits, with nb = 4, 3, 2 or 1 columns (a projected input of 12 gives nu + nx = 60 = 2 x 24 + 8 +
/// 4; 13..15 equality rows give column remainders). Returns the rows done (rest > 0).
template <int NB>
inline int rowBlock(int rest, int p0, int p1, double alpha, const double* A, int lda,
                    const double* B, long bsj, long bsp, double* C, int ldc, bool lowerB,
                    bool overwrite) {
  if (rest >= kMb) {
    microKernel<kMb, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    return kMb;
  }
  if (rest >= 16) {
    microKernel<16, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    return 16;
  }
  if (rest >= 8) {
    microKernel<8, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    return 8;
  }
  if (rest >= 4) {
    microKernel<4, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    return 4;
  }
  // 1..3 rows (e.g. nu + nx = 57..59 for 13..15 equality rows): compile-time sizes as well.
  if (rest == 3) {
    microKernel<3, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
  } else if (rest == 2) {
    microKernel<2, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
  } else {
    microKernel<1, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
  }
  return rest;
}

inline int registerBlock(int rest, int nb, int p0, int p1, double alpha, const double* A, int lda,
                         const double* B, long bsj, long bsp, double* C, int ldc, bool lowerB,
                         bool overwrite) {
  switch (nb) {
    case 4:
      return rowBlock<4>(rest, p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    case 3:
      return rowBlock<3>(rest, p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    case 2:
      return rowBlock<2>(rest, p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    default:
      return rowBlock<1>(rest, p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
  }
}

/// C(m x n) += alpha * A(m x k) * b(:, :)' over columns, with a per-column-block start p0(j0).
inline void blockLoop(int rowStart, int m, int n, int k, double alpha, const double* A, int lda,
                      const double* B, long bsj, long bsp, double* C, int ldc, bool lowerB,
                      bool lowerC, bool overwrite) {
  for (int j0 = 0; j0 < n; j0 += kNb) {
    const int nb = n - j0 < kNb ? n - j0 : kNb;
    const int p0 = lowerB ? j0 : 0;
    // Lower C: start at the row block containing the diagonal (full blocks; the few entries
    // above the diagonal that this touches are documented as garbage).
    const int i0 = lowerC ? (j0 / kMb) * kMb : rowStart;
    const double* Bj = B + j0 * bsj;
    for (int i = i0; i < m;) {
      double* Cij = C + i + static_cast<long>(j0) * ldc;
      i += registerBlock(m - i, nb, p0, k, alpha, A + i, lda, Bj, bsj, bsp, Cij, ldc, lowerB,
                         overwrite);
    }
  }
}

}  // namespace

void gemmNN(int m, int n, int k, double alpha, const double* A, int lda, const double* B, int ldb,
            double* C, int ldc, bool lowerB, bool overwrite) {
  // b(j, p) = B(p, j) = B[p + j*ldb]
  blockLoop(0, m, n, k, alpha, A, lda, B, ldb, 1, C, ldc, lowerB, false, overwrite);
}

void gemmNT(int m, int n, int k, double alpha, const double* A, int lda, const double* B, int ldb,
            double* C, int ldc, bool overwrite) {
  // b(j, p) = B(j, p) = B[j + p*ldb]
  blockLoop(0, m, n, k, alpha, A, lda, B, 1, ldb, C, ldc, false, false, overwrite);
}

void syrkLowerNT(int n, int k, double alpha, const double* A, int lda, double* C, int ldc) {
  // b(j, p) = A(j, p) = A[j + p*lda]; only row blocks at or below each column block.
  blockLoop(0, n, n, k, alpha, A, lda, A, 1, lda, C, ldc, false, true, false);
}

int choleskyLower(int n, double* A, int lda, int firstSemidefinite) {
  for (int j0 = 0; j0 < n; j0 += kNb) {
    const int nb = n - j0 < kNb ? n - j0 : kNb;
    // Diagonal entries before any elimination: the scale of the round-off in their pivots.
    double originalDiagonal[kNb];
    for (int j = 0; j < nb; ++j) {
      originalDiagonal[j] = A[(j0 + j) + static_cast<long>(j0 + j) * lda];
    }
    // Left-looking panel update: A(j0:n, j0:j0+nb) -= A(j0:n, 0:j0) A(j0:j0+nb, 0:j0)'.
    if (j0 > 0) {
      // Rows from the start of the row block holding the diagonal: full register blocks; the
      // rows above j0 it also updates are in the (unused) upper triangle.
      const int i0 = (j0 / kMb) * kMb;
      double* panel = A + i0 + static_cast<long>(j0) * lda;
      const double* left = A + i0;
      for (int i = 0; i < n - i0;) {
        i += registerBlock(n - i0 - i, nb, 0, j0, -1.0, left + i, lda, A + j0, 1, lda, panel + i,
                           lda, false, false);
      }
    }
    // Unblocked factorization of the panel.
    for (int j = j0; j < j0 + nb; ++j) {
      double* colj = A + static_cast<long>(j) * lda;
      for (int p = j0; p < j; ++p) {
        const double* colp = A + static_cast<long>(p) * lda;
        const double ljp = colp[j];
        for (int i = j; i < n; ++i) {
          colj[i] -= colp[i] * ljp;
        }
      }
      const double d = colj[j];
      if (j >= firstSemidefinite) {
        // A p.s.d. trailing block: a pivot at round-off level of its original diagonal is an
        // exact zero (a direction the value function does not see). Its column of the factor is
        // zero, so L L' is the p.s.d. matrix up to round-off and later pivots are unaffected.
        const double roundOff = kSemidefinitePivotTolerance * originalDiagonal[j - j0];
        if (d <= roundOff && d >= -roundOff) {
          for (int i = j; i < n; ++i) {
            colj[i] = 0.0;
          }
          continue;
        }
      }
      if (!(d > 0.0)) {
        return j;
      }
      const double l = std::sqrt(d);
      const double inv = 1.0 / l;
      colj[j] = l;
      for (int i = j + 1; i < n; ++i) {
        colj[i] *= inv;
      }
    }
  }
  return -1;
}

void transposeCopy(int m, int n, const double* A, int lda, double* B, int ldb) {
  constexpr int kTile = 8;
  for (int j0 = 0; j0 < n; j0 += kTile) {
    const int jn = n - j0 < kTile ? n - j0 : kTile;
    for (int i0 = 0; i0 < m; i0 += kTile) {
      const int in = m - i0 < kTile ? m - i0 : kTile;
      for (int j = j0; j < j0 + jn; ++j) {
        const double* a = A + static_cast<long>(j) * lda;
        for (int i = i0; i < i0 + in; ++i) {
          B[j + static_cast<long>(i) * ldb] = a[i];
        }
      }
    }
  }
}

void gemvN(int m, int n, double alpha, const double* A, int lda, const double* x, double* y,
           bool overwrite) {
  if (overwrite) {
    for (int i = 0; i < m; ++i) {
      y[i] = 0.0;
    }
  }
  // Four columns per sweep over y: a quarter of the loads and stores of y.
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    const double* a0 = A + static_cast<long>(j) * lda;
    const double* a1 = a0 + lda;
    const double* a2 = a1 + lda;
    const double* a3 = a2 + lda;
    const double x0 = alpha * x[j], x1 = alpha * x[j + 1], x2 = alpha * x[j + 2],
                 x3 = alpha * x[j + 3];
    for (int i = 0; i < m; ++i) {
      y[i] += a0[i] * x0 + a1[i] * x1 + a2[i] * x2 + a3[i] * x3;
    }
  }
  for (; j < n; ++j) {
    const double* a = A + static_cast<long>(j) * lda;
    const double xj = alpha * x[j];
    for (int i = 0; i < m; ++i) {
      y[i] += a[i] * xj;
    }
  }
}

namespace {
/// sum_i a[i] x[i] with eight independent partial sums: the compiler vectorizes the lanes
/// (a single running sum cannot be vectorized without reassociating floating point additions).
inline double dot(const double* a, const double* x, int n) {
  double acc[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    for (int k = 0; k < 8; ++k) {
      acc[k] += a[i + k] * x[i + k];
    }
  }
  double sum = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
  for (; i < n; ++i) {
    sum += a[i] * x[i];
  }
  return sum;
}
}  // namespace

void gemvT(int m, int n, double alpha, const double* A, int lda, const double* x, double* y,
           bool overwrite) {
  for (int j = 0; j < n; ++j) {
    const double d = alpha * dot(A + static_cast<long>(j) * lda, x, m);
    y[j] = overwrite ? d : y[j] + d;
  }
}

void trmvLowerN(int n, const double* L, int ldl, const double* x, double* y, bool overwrite) {
  if (overwrite) {
    for (int i = 0; i < n; ++i) {
      y[i] = 0.0;
    }
  }
  for (int j = 0; j < n; ++j) {
    const double* l = L + static_cast<long>(j) * ldl;
    const double xj = x[j];
    for (int i = j; i < n; ++i) {
      y[i] += l[i] * xj;
    }
  }
}

void trmvLowerT(int n, const double* L, int ldl, const double* x, double* y, bool overwrite) {
  for (int j = 0; j < n; ++j) {
    const double d = dot(L + static_cast<long>(j) * ldl + j, x + j, n - j);
    y[j] = overwrite ? d : y[j] + d;
  }
}

void trsvLowerN(int n, const double* L, int ldl, double* x) {
  for (int j = 0; j < n; ++j) {
    const double* l = L + static_cast<long>(j) * ldl;
    const double xj = x[j] / l[j];
    x[j] = xj;
    for (int i = j + 1; i < n; ++i) {
      x[i] -= l[i] * xj;
    }
  }
}

void trsvLowerT(int n, const double* L, int ldl, double* x) {
  for (int j = n - 1; j >= 0; --j) {
    const double* l = L + static_cast<long>(j) * ldl;
    x[j] = (x[j] - dot(l + j + 1, x + j + 1, n - j - 1)) / l[j];
  }
}

}  // namespace ocs2::kernels
