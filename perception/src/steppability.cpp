#include "pmpc_perception/steppability.h"

#include <algorithm>
#include <cmath>

#include "pmpc_perception/plane_fit.h"

namespace pmpc::perception {

namespace {

bool hasDropOff(const Layer& height, int i, int j, float hc, double dropHeight) {
  for (int di = -1; di <= 1; ++di) {
    for (int dj = -1; dj <= 1; ++dj) {
      if (height(i + di, j + dj) < hc - dropHeight) {
        return true;
      }
    }
  }
  return false;
}

/// (6.1)-(6.2) on the window cells that are not a drop-off below the cell (general eigen solve:
/// the window is no longer symmetric).
bool steppableWithoutDropOffs(const GridGeometry& grid, const Layer& height, int i, int j,
                              const SteppabilityParams& params) {
  const float hc = height(i, j);
  MomentAccumulator moments;
  for (int di = -1; di <= 1; ++di) {
    for (int dj = -1; dj <= 1; ++dj) {
      const float h = height(i + di, j + dj);
      if (h >= hc - params.dropHeight) {
        // Relative coordinates: no cancellation in the moments.
        moments.add(Eigen::Vector3d(di * grid.resolution, dj * grid.resolution,
                                    static_cast<double>(h) - hc));
      }
    }
  }
  if (moments.count() < std::max(3, params.minWindowCells)) {
    return false;
  }
  const PlaneFit fit = moments.fit();
  return fit.normalStdDev <= params.maxNormalStdDev && fit.normal.z() >= params.minNormalZ;
}

}  // namespace

void computeSteppability(const GridGeometry& grid, const Layer& height,
                         const SteppabilityParams& params, Layer& steppability) {
  const int rows = static_cast<int>(height.rows());
  const int cols = static_cast<int>(height.cols());
  steppability.setZero(rows, cols);
  const double r = grid.resolution;
  const double maxVariance = params.maxNormalStdDev * params.maxNormalStdDev;
  // Full 3x3 window of cell centres (x, y in {-r, 0, r}): the x-y block of the covariance (6.1)
  // is a I with a = 2 r^2 / 3 and E[x] = E[y] = 0. With c = cov(x, z), d = cov(y, z),
  // e = var(z), the horizontal direction orthogonal to (c, d) is an eigenvector (eigenvalue a);
  // the other two live in span{(c, d, 0), e_z}: [[a, rho], [rho, e]], rho = |(c, d)|. Its smaller
  // eigenvalue lambda <= a is the smallest of Sigma, with eigenvector ~ (-c, -d, a - lambda).
  const double a = 2.0 * r * r / 3.0;
  for (int i = 1; i + 1 < rows; ++i) {
    for (int j = 1; j + 1 < cols; ++j) {
      const float hc = height(i, j);
      double sumZ = 0.0;
      double sumZ2 = 0.0;
      double sumXZ = 0.0;
      double sumYZ = 0.0;
      bool complete = std::isfinite(hc);
      for (int di = -1; di <= 1 && complete; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const float h = height(i + di, j + dj);
          if (!std::isfinite(h)) {
            complete = false;  // (6.2) uses the full N = 9 neighbourhood
            break;
          }
          const double z = static_cast<double>(h) - hc;  // relative: no cancellation
          sumZ += z;
          sumZ2 += z * z;
          sumXZ += di * r * z;
          sumYZ += dj * r * z;
        }
      }
      if (!complete) {
        continue;
      }
      if (params.dropHeight > 0.0 && hasDropOff(height, i, j, hc, params.dropHeight)) {
        steppability(i, j) = steppableWithoutDropOffs(grid, height, i, j, params) ? 1.0F : 0.0F;
        continue;
      }
      const double meanZ = sumZ / 9.0;
      const double c = sumXZ / 9.0;
      const double d = sumYZ / 9.0;
      const double e = std::max(0.0, sumZ2 / 9.0 - meanZ * meanZ);
      const double rho2 = c * c + d * d;
      const double half = 0.5 * (a - e);
      const double lambda = 0.5 * (a + e) - std::sqrt(half * half + rho2);
      double normalZ = 1.0;
      if (rho2 > 0.0) {
        const double nz = a - lambda;
        normalZ = nz / std::sqrt(rho2 + nz * nz);
      } else if (e > a) {
        normalZ = 0.0;  // vertical structure: the smallest-variance direction is horizontal
      }
      const bool steppable = std::max(0.0, lambda) <= maxVariance && normalZ >= params.minNormalZ;
      steppability(i, j) = steppable ? 1.0F : 0.0F;
    }
  }
}

}  // namespace pmpc::perception
