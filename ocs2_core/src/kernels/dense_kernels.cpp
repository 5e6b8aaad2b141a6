#include "dense_kernels.h"

#include <cmath>

#ifdef __AVX512F__
// GCC 12 reports its own _mm512_undefined_pd idiom (`__Y = __Y`) in the intrinsics headers as
// uninitialized once inlined: a known false positive, silenced for the header only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif

namespace ocs2::kernels {

namespace {

// Block sizes: 24 rows (3 AVX-512 or 6 AVX2 vectors) x kNb columns of accumulators stay in
// registers; 72 = 3 x 24 and 48 = 2 x 24 cover the locomotion sizes without remainders.
constexpr int kMb = 24;
#ifdef __AVX512F__
constexpr int kNb = 8;  // 24 x 8 accumulators: 24 of the 32 zmm registers
/// Lower-triangular updates start at the diagonal block (every column of the aligned workspaces
/// starts on a cache line, so any multiple of 8 rows is an aligned start).
constexpr bool kStartAtDiagonal = true;
#else
constexpr int kNb = 4;  // 16 ymm registers: a wider block spills
/// Lower-triangular updates start at the 24-row block holding the diagonal (fewer, full blocks).
constexpr bool kStartAtDiagonal = false;
#endif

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

#ifdef __AVX512F__
/// microKernel for MB = 8, 16, 24 rows with the accumulators as AVX-512 registers (GCC keeps a
/// scalar accumulator array on the stack when the lower-triangular prologue is present, and then
/// clears it with memset and spills it around every loop).
template <int MB, int NB>
inline void microKernelAvx512(int p0, int p1, double alpha, const double* A, int lda,
                              const double* B, long bsj, long bsp, double* C, int ldc, bool lowerB,
                              bool overwrite) {
  constexpr int MV = MB / 8;
  __m512d acc[NB][MV];
#pragma GCC unroll 8
  for (int j = 0; j < NB; ++j) {
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) {
      acc[j][v] = _mm512_setzero_pd();
    }
  }
  if (lowerB) {
    // b(j, p) = 0 for p < p0 + j (see microKernel); unrolled, the condition is compile-time.
#pragma GCC unroll 8
    for (int d = 0; d < NB; ++d) {
      if (p0 + d < p1) {
        const double* a = A + static_cast<long>(p0 + d) * lda;
        __m512d av[MV];
#pragma GCC unroll 4
        for (int v = 0; v < MV; ++v) {
          av[v] = _mm512_loadu_pd(a + 8 * v);
        }
#pragma GCC unroll 8
        for (int j = 0; j <= d; ++j) {
          const __m512d b = _mm512_set1_pd(B[j * bsj + (p0 + d) * bsp]);
#pragma GCC unroll 4
          for (int v = 0; v < MV; ++v) {
            acc[j][v] = _mm512_fmadd_pd(av[v], b, acc[j][v]);
          }
        }
      }
    }
    p0 += NB;
  }
  for (int p = p0; p < p1; ++p) {
    const double* a = A + static_cast<long>(p) * lda;
    __m512d av[MV];
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) {
      av[v] = _mm512_loadu_pd(a + 8 * v);
    }
#pragma GCC unroll 8
    for (int j = 0; j < NB; ++j) {
      const __m512d b = _mm512_set1_pd(B[j * bsj + p * bsp]);
#pragma GCC unroll 4
      for (int v = 0; v < MV; ++v) {
        acc[j][v] = _mm512_fmadd_pd(av[v], b, acc[j][v]);
      }
    }
  }
  const __m512d alphaV = _mm512_set1_pd(alpha);
#pragma GCC unroll 8
  for (int j = 0; j < NB; ++j) {
    double* c = C + static_cast<long>(j) * ldc;
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) {
      const __m512d r = overwrite ? _mm512_mul_pd(alphaV, acc[j][v])
                                  : _mm512_fmadd_pd(alphaV, acc[j][v], _mm512_loadu_pd(c + 8 * v));
      _mm512_storeu_pd(c + 8 * v, r);
    }
  }
}
#define OCS2_KERNEL_WIDE microKernelAvx512
#else
#define OCS2_KERNEL_WIDE microKernel
#endif

/// One register block of C at (rest rows, nb <= kNb columns): the largest of 24/16/8/4 rows that
/// fits, with nb = 4, 3, 2 or 1 columns (a projected input of 12 gives nu + nx = 60 = 2 x 24 + 8 +
/// 4; 13..15 equality rows give column remainders). Returns the rows done (rest > 0).
template <int NB>
inline int rowBlock(int rest, int p0, int p1, double alpha, const double* A, int lda,
                    const double* B, long bsj, long bsp, double* C, int ldc, bool lowerB,
                    bool overwrite) {
  if (rest >= kMb) {
    OCS2_KERNEL_WIDE<kMb, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    return kMb;
  }
  if (rest >= 16) {
    OCS2_KERNEL_WIDE<16, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    return 16;
  }
  if (rest >= 8) {
    OCS2_KERNEL_WIDE<8, NB>(p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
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
    case 8:
      return rowBlock<8>(rest, p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    case 7:
      return rowBlock<7>(rest, p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    case 6:
      return rowBlock<6>(rest, p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
    case 5:
      return rowBlock<5>(rest, p0, p1, alpha, A, lda, B, bsj, bsp, C, ldc, lowerB, overwrite);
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
    // Lower C: start at the diagonal block (the entries above the diagonal inside it are
    // documented as garbage).
    const int i0 = lowerC ? (kStartAtDiagonal ? j0 : (j0 / kMb) * kMb) : rowStart;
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

namespace {
/// Rows below a factored diagonal block: X := X Ld^{-T} for the rows x columns block X at P
/// (columns j0.., rows j0 + nb..), with Ld the nb x nb lower factor at D and its inverse pivots
/// (0 for a zero column of a semi-definite block, which zeroes the column below).
template <int NB>
inline void solveBelowDiagonalBlock(int rows, double* P, int lda, const double* D,
                                    const double* inversePivot) {
  int r = 0;
#ifdef __AVX512F__
  // Eight rows at a time with the whole block row in registers: one load and one store per
  // entry instead of one per elimination step.
  for (; r < rows; r += 8) {
    const int count = rows - r < 8 ? rows - r : 8;
    const __mmask8 mask = static_cast<__mmask8>((1u << count) - 1u);
    __m512d c[NB];
#pragma GCC unroll 8
    for (int q = 0; q < NB; ++q) {
      c[q] = _mm512_maskz_loadu_pd(mask, P + r + static_cast<long>(q) * lda);
#pragma GCC unroll 8
      for (int p = 0; p < q; ++p) {
        c[q] = _mm512_fnmadd_pd(c[p], _mm512_set1_pd(D[q + static_cast<long>(p) * lda]), c[q]);
      }
      c[q] = _mm512_mul_pd(c[q], _mm512_set1_pd(inversePivot[q]));
      _mm512_mask_storeu_pd(P + r + static_cast<long>(q) * lda, mask, c[q]);
    }
  }
#endif
  for (int q = 0; q < NB && r < rows; ++q) {
    double* colq = P + static_cast<long>(q) * lda;
    for (int p = 0; p < q; ++p) {
      const double* colp = P + static_cast<long>(p) * lda;
      const double lqp = D[q + static_cast<long>(p) * lda];
      for (int i = r; i < rows; ++i) {
        colq[i] -= colp[i] * lqp;
      }
    }
    for (int i = r; i < rows; ++i) {
      colq[i] *= inversePivot[q];
    }
  }
}

inline void solveBelow(int nb, int rows, double* P, int lda, const double* D,
                       const double* inversePivot) {
  switch (nb) {
    case 8:
      return solveBelowDiagonalBlock<8>(rows, P, lda, D, inversePivot);
    case 7:
      return solveBelowDiagonalBlock<7>(rows, P, lda, D, inversePivot);
    case 6:
      return solveBelowDiagonalBlock<6>(rows, P, lda, D, inversePivot);
    case 5:
      return solveBelowDiagonalBlock<5>(rows, P, lda, D, inversePivot);
    case 4:
      return solveBelowDiagonalBlock<4>(rows, P, lda, D, inversePivot);
    case 3:
      return solveBelowDiagonalBlock<3>(rows, P, lda, D, inversePivot);
    case 2:
      return solveBelowDiagonalBlock<2>(rows, P, lda, D, inversePivot);
    default:
      return solveBelowDiagonalBlock<1>(rows, P, lda, D, inversePivot);
  }
}
}  // namespace

int choleskyLower(int n, double* A, int lda, int firstSemidefinite) {
  for (int j0 = 0; j0 < n; j0 += kNb) {
    const int nb = n - j0 < kNb ? n - j0 : kNb;
    const int blockEnd = j0 + nb;
    // Diagonal entries before any elimination: the scale of the round-off in their pivots.
    double originalDiagonal[kNb];
    for (int j = 0; j < nb; ++j) {
      originalDiagonal[j] = A[(j0 + j) + static_cast<long>(j0 + j) * lda];
    }
    // Left-looking panel update: A(j0:n, j0:j0+nb) -= A(j0:n, 0:j0) A(j0:j0+nb, 0:j0)'.
    if (j0 > 0) {
      // From the diagonal block (or the 24-row block holding it); rows above j0 that this also
      // updates are in the (unused) upper triangle.
      const int i0 = kStartAtDiagonal ? j0 : (j0 / kMb) * kMb;
      double* panel = A + i0 + static_cast<long>(j0) * lda;
      const double* left = A + i0;
      for (int i = 0; i < n - i0;) {
        i += registerBlock(n - i0 - i, nb, 0, j0, -1.0, left + i, lda, A + j0, 1, lda, panel + i,
                           lda, false, false);
      }
    }
    // Unblocked factorization of the nb x nb diagonal block, then the rows below in one solve.
    double inversePivot[kNb];
    for (int j = j0; j < blockEnd; ++j) {
      double* colj = A + static_cast<long>(j) * lda;
      for (int p = j0; p < j; ++p) {
        const double* colp = A + static_cast<long>(p) * lda;
        const double ljp = colp[j];
        for (int i = j; i < blockEnd; ++i) {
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
          for (int i = j; i < blockEnd; ++i) {
            colj[i] = 0.0;
          }
          inversePivot[j - j0] = 0.0;
          continue;
        }
      }
      if (!(d > 0.0)) {
        return j;
      }
      const double l = std::sqrt(d);
      const double inv = 1.0 / l;
      colj[j] = l;
      inversePivot[j - j0] = inv;
      for (int i = j + 1; i < blockEnd; ++i) {
        colj[i] *= inv;
      }
    }
    if (blockEnd < n) {
      solveBelow(nb, n - blockEnd, A + blockEnd + static_cast<long>(j0) * lda, lda,
                 A + j0 + static_cast<long>(j0) * lda, inversePivot);
    }
  }
  return -1;
}

namespace {
#ifdef __AVX512F__
/// B(8 x 8 tile) = A(8 x 8 tile)' in registers: three rounds of 2x2 block swaps (pairs of
/// doubles, 128-bit lanes, 256-bit halves) instead of 64 scalar loads and strided stores.
inline void transposeTile8(const double* A, int lda, double* B, int ldb) {
  __m512d c[8];
  for (int j = 0; j < 8; ++j) {
    c[j] = _mm512_loadu_pd(A + static_cast<long>(j) * lda);
  }
  __m512d t[8];
  for (int j = 0; j < 8; j += 2) {
    t[j] = _mm512_unpacklo_pd(c[j], c[j + 1]);      // c_j[0] c_j+1[0] | c_j[2] c_j+1[2] | ...
    t[j + 1] = _mm512_unpackhi_pd(c[j], c[j + 1]);  // c_j[1] c_j+1[1] | ...
  }
  __m512d v[8];
  for (int h = 0; h < 8; h += 4) {
    for (int o = 0; o < 2; ++o) {
      // lanes {0, 2} and {1, 3} of the pair blocks of columns h, h+1 and h+2, h+3
      v[h + o] = _mm512_shuffle_f64x2(t[h + o], t[h + 2 + o], 0x88);
      v[h + 2 + o] = _mm512_shuffle_f64x2(t[h + o], t[h + 2 + o], 0xDD);
    }
  }
  // Row r of the tile: r = 0, 1 from v[0], v[1] with v[4], v[5] (lanes 0, 2), r = 4, 5 likewise
  // (lanes 1, 3); r = 2, 3, 6, 7 from v[2], v[3] with v[6], v[7].
  for (int r = 0; r < 4; ++r) {
    const __m512d lo = _mm512_shuffle_f64x2(v[r], v[r + 4], 0x88);
    const __m512d hi = _mm512_shuffle_f64x2(v[r], v[r + 4], 0xDD);
    _mm512_storeu_pd(B + static_cast<long>(r) * ldb, lo);
    _mm512_storeu_pd(B + static_cast<long>(r + 4) * ldb, hi);
  }
}
#endif
}  // namespace

void transposeCopy(int m, int n, const double* A, int lda, double* B, int ldb) {
  constexpr int kTile = 8;
  for (int j0 = 0; j0 < n; j0 += kTile) {
    const int jn = n - j0 < kTile ? n - j0 : kTile;
    for (int i0 = 0; i0 < m; i0 += kTile) {
      const int in = m - i0 < kTile ? m - i0 : kTile;
#ifdef __AVX512F__
      if (in == kTile && jn == kTile) {
        transposeTile8(A + i0 + static_cast<long>(j0) * lda, lda,
                       B + j0 + static_cast<long>(i0) * ldb, ldb);
        continue;
      }
#endif
      for (int j = j0; j < j0 + jn; ++j) {
        const double* a = A + static_cast<long>(j) * lda;
        for (int i = i0; i < i0 + in; ++i) {
          B[j + static_cast<long>(i) * ldb] = a[i];
        }
      }
    }
  }
}

void copyMatrix(int m, int n, const double* A, int lda, double* B, int ldb) {
  for (int j = 0; j < n; ++j) {
    const double* a = A + static_cast<long>(j) * lda;
    double* b = B + static_cast<long>(j) * ldb;
    for (int i = 0; i < m; ++i) {
      b[i] = a[i];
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
  int j = 0;
#ifdef __AVX512F__
  // Four columns per sweep over x (x loaded once per four dot products, four independent FMA
  // chains); the row remainder as one masked load.
  const int rest = m % 8;
  const __mmask8 tailMask = static_cast<__mmask8>((1u << rest) - 1u);
  for (; j + 4 <= n; j += 4) {
    const double* a0 = A + static_cast<long>(j) * lda;
    const double* a1 = a0 + lda;
    const double* a2 = a1 + lda;
    const double* a3 = a2 + lda;
    __m512d s0 = _mm512_setzero_pd();
    __m512d s1 = _mm512_setzero_pd();
    __m512d s2 = _mm512_setzero_pd();
    __m512d s3 = _mm512_setzero_pd();
    int i = 0;
    for (; i + 8 <= m; i += 8) {
      const __m512d xv = _mm512_loadu_pd(x + i);
      s0 = _mm512_fmadd_pd(_mm512_loadu_pd(a0 + i), xv, s0);
      s1 = _mm512_fmadd_pd(_mm512_loadu_pd(a1 + i), xv, s1);
      s2 = _mm512_fmadd_pd(_mm512_loadu_pd(a2 + i), xv, s2);
      s3 = _mm512_fmadd_pd(_mm512_loadu_pd(a3 + i), xv, s3);
    }
    if (rest > 0) {
      const __m512d xv = _mm512_maskz_loadu_pd(tailMask, x + i);
      s0 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(tailMask, a0 + i), xv, s0);
      s1 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(tailMask, a1 + i), xv, s1);
      s2 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(tailMask, a2 + i), xv, s2);
      s3 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(tailMask, a3 + i), xv, s3);
    }
    const double d[4] = {_mm512_reduce_add_pd(s0), _mm512_reduce_add_pd(s1),
                         _mm512_reduce_add_pd(s2), _mm512_reduce_add_pd(s3)};
    for (int c = 0; c < 4; ++c) {
      y[j + c] = overwrite ? alpha * d[c] : y[j + c] + alpha * d[c];
    }
  }
#endif
  for (; j < n; ++j) {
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
  // y_j = sum_{i >= j} L(i, j) x_i: four columns at a time, the 4 x 4 triangle at their top by
  // hand and the rows below as a blocked transposed product.
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    double d[4];
    for (int c = 0; c < 4; ++c) {
      const double* l = L + static_cast<long>(j + c) * ldl;
      double sum = 0.0;
      for (int i = j + c; i < j + 4; ++i) {
        sum += l[i] * x[i];
      }
      d[c] = sum;
    }
    double below[4];
    gemvT(n - j - 4, 4, 1.0, L + (j + 4) + static_cast<long>(j) * ldl, ldl, x + j + 4, below, true);
    for (int c = 0; c < 4; ++c) {
      y[j + c] = overwrite ? d[c] + below[c] : y[j + c] + d[c] + below[c];
    }
  }
  for (; j < n; ++j) {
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
  // Backward substitution in blocks of four columns from the bottom: the solved rows below a
  // block enter as one blocked transposed product, then the 4 x 4 triangle is solved by hand.
  int j = n;
  const int head = n % 4;
  while (j > head) {
    j -= 4;
    double below[4];
    gemvT(n - j - 4, 4, 1.0, L + (j + 4) + static_cast<long>(j) * ldl, ldl, x + j + 4, below, true);
    for (int c = 3; c >= 0; --c) {
      const double* l = L + static_cast<long>(j + c) * ldl;
      double sum = x[j + c] - below[c];
      for (int i = j + c + 1; i < j + 4; ++i) {
        sum -= l[i] * x[i];
      }
      x[j + c] = sum / l[j + c];
    }
  }
  for (j = head - 1; j >= 0; --j) {
    const double* l = L + static_cast<long>(j) * ldl;
    x[j] = (x[j] - dot(l + j + 1, x + j + 1, n - j - 1)) / l[j];
  }
}

}  // namespace ocs2::kernels
