// The native dense kernels of the Riccati recursion against plain Eigen products, for the sizes
// of the bench problem and for remainders of every register block (rows 1..3 below 8, column
// blocks 1..7 below 8) and leading dimensions with padding.

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "../../ocs2_core/src/kernels/dense_kernels.h"

namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

/// A random m x n matrix inside storage with `pad` extra rows (leading dimension m + pad).
struct Padded {
  Matrix storage;
  int rows, cols;
  Padded(int m, int n, int pad, std::mt19937& rng)
      : storage(m + pad, n > 0 ? n : 1), rows(m), cols(n) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < storage.size(); ++i) {
      storage.data()[i] = u(rng);
    }
  }
  double* data() { return storage.data(); }
  int ld() const { return static_cast<int>(storage.rows()); }
  Matrix value() const { return storage.topLeftCorner(rows, cols); }
};

const int kSizes[] = {1, 3, 7, 8, 12, 13, 24, 29, 48, 60, 72};

Vector randomVector(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector v(n);
  for (int i = 0; i < n; ++i) {
    v[i] = u(rng);
  }
  return v;
}

}  // namespace

TEST(DenseKernels, TransposeAndCopyMatchEigen) {
  std::mt19937 rng(11);
  for (int m : kSizes) {
    for (int n : kSizes) {
      Padded a(m, n, 5, rng);
      Padded t(n, m, 3, rng);
      ocs2::kernels::transposeCopy(m, n, a.data(), a.ld(), t.data(), t.ld());
      EXPECT_EQ((t.value() - a.value().transpose()).cwiseAbs().maxCoeff(), 0.0) << m << "x" << n;
      Padded c(m, n, 1, rng);
      ocs2::kernels::copyMatrix(m, n, a.data(), a.ld(), c.data(), c.ld());
      EXPECT_EQ((c.value() - a.value()).cwiseAbs().maxCoeff(), 0.0) << m << "x" << n;
    }
  }
}

TEST(DenseKernels, MatrixVectorProductsMatchEigen) {
  std::mt19937 rng(12);
  for (int m : kSizes) {
    for (int n : kSizes) {
      Padded a(m, n, 2, rng);
      const Vector xn = randomVector(n, rng);
      const Vector xm = randomVector(m, rng);
      Vector y = randomVector(n, rng);
      const Vector y0 = y;
      ocs2::kernels::gemvT(m, n, -0.5, a.data(), a.ld(), xm.data(), y.data(), false);
      EXPECT_LT((y - (y0 - 0.5 * a.value().transpose() * xm)).cwiseAbs().maxCoeff(), 1e-13);
      ocs2::kernels::gemvT(m, n, 2.0, a.data(), a.ld(), xm.data(), y.data(), true);
      EXPECT_LT((y - 2.0 * a.value().transpose() * xm).cwiseAbs().maxCoeff(), 1e-13);
      Vector z = randomVector(m, rng);
      const Vector z0 = z;
      ocs2::kernels::gemvN(m, n, 1.5, a.data(), a.ld(), xn.data(), z.data(), false);
      EXPECT_LT((z - (z0 + 1.5 * a.value() * xn)).cwiseAbs().maxCoeff(), 1e-13);
    }
  }
}

TEST(DenseKernels, TriangularKernelsReadOnlyTheLowerTriangle) {
  std::mt19937 rng(13);
  for (int n : kSizes) {
    Padded l(n, n, 4, rng);  // the strict upper part holds garbage, which must be ignored
    for (int i = 0; i < n; ++i) {
      l.storage(i, i) = 2.0 + std::abs(l.storage(i, i));
    }
    const Matrix lower = l.value().triangularView<Eigen::Lower>();
    const Vector x = randomVector(n, rng);
    Vector y = randomVector(n, rng);
    const Vector y0 = y;
    ocs2::kernels::trmvLowerT(n, l.data(), l.ld(), x.data(), y.data(), false);
    EXPECT_LT((y - (y0 + lower.transpose() * x)).cwiseAbs().maxCoeff(), 1e-13) << n;
    ocs2::kernels::trmvLowerN(n, l.data(), l.ld(), x.data(), y.data(), true);
    EXPECT_LT((y - lower * x).cwiseAbs().maxCoeff(), 1e-13) << n;
    Vector s = x;
    ocs2::kernels::trsvLowerT(n, l.data(), l.ld(), s.data());
    EXPECT_LT((lower.transpose() * s - x).cwiseAbs().maxCoeff(), 1e-12) << n;
    s = x;
    ocs2::kernels::trsvLowerN(n, l.data(), l.ld(), s.data());
    EXPECT_LT((lower * s - x).cwiseAbs().maxCoeff(), 1e-12) << n;
  }
}

TEST(DenseKernels, ProductsAndRankUpdateMatchEigen) {
  std::mt19937 rng(14);
  for (int m : kSizes) {
    for (int k : {1, 5, 8, 24, 48}) {
      // C = A L with a lower-triangular L whose strict upper storage holds garbage.
      Padded a(m, k, 3, rng);
      Padded l(k, k, 2, rng);
      const Matrix lower = l.value().triangularView<Eigen::Lower>();
      Padded c(m, k, 1, rng);
      ocs2::kernels::gemmNN(m, k, k, 1.0, a.data(), a.ld(), l.data(), l.ld(), c.data(), c.ld(),
                            true, true);
      EXPECT_LT((c.value() - a.value() * lower).cwiseAbs().maxCoeff(), 1e-12) << m << " " << k;
      // Lower triangle of C += A A'.
      Padded h(m, m, 2, rng);
      const Matrix h0 = h.value();
      ocs2::kernels::syrkLowerNT(m, k, 1.0, a.data(), a.ld(), h.data(), h.ld());
      const Matrix expected = h0 + a.value() * a.value().transpose();
      const Matrix difference = (h.value() - expected).triangularView<Eigen::Lower>();
      EXPECT_LT(difference.cwiseAbs().maxCoeff(), 1e-12) << m << " " << k;
    }
  }
}

TEST(DenseKernels, CholeskyMatchesEigenAndKeepsSemidefiniteColumnsZero) {
  std::mt19937 rng(15);
  for (int n : kSizes) {
    Padded m(n, n, 3, rng);
    const Matrix spd = m.value() * m.value().transpose() + Matrix::Identity(n, n);
    Padded f(n, n, 3, rng);
    f.storage.topLeftCorner(n, n) = spd;
    ASSERT_EQ(ocs2::kernels::choleskyLower(n, f.data(), f.ld(), 0), -1) << n;
    const Matrix lower = f.value().triangularView<Eigen::Lower>();
    const Matrix reference = Eigen::LLT<Matrix>(spd).matrixL();
    EXPECT_LT((lower - reference).cwiseAbs().maxCoeff(), 1e-11) << n;
    // Not positive definite: the first failing column is reported.
    f.storage.topLeftCorner(n, n) = spd;
    f.storage(n - 1, n - 1) = -1e3;
    EXPECT_EQ(ocs2::kernels::choleskyLower(n, f.data(), f.ld(), 0), n - 1) << n;
  }
  // A p.s.d. matrix of rank 5 behind a p.d. block of 9: zero columns, L L' reproduces it.
  for (int n : {12, 20, 33}) {
    Padded g(n, 5, 0, rng);
    Matrix psd = g.value() * g.value().transpose();
    psd.topLeftCorner(9, 9) += Matrix::Identity(9, 9);
    Padded f(n, n, 1, rng);
    f.storage.topLeftCorner(n, n) = psd;
    ASSERT_EQ(ocs2::kernels::choleskyLower(n, f.data(), f.ld(), 9), -1) << n;
    const Matrix lower = f.value().triangularView<Eigen::Lower>();
    EXPECT_LT((lower * lower.transpose() - psd).cwiseAbs().maxCoeff(), 1e-10) << n;
  }
}
