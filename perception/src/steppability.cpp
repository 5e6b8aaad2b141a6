#include "pmpc_perception/steppability.h"

#include <algorithm>
#include <cmath>

#include "pmpc_perception/plane_fit.h"

namespace pmpc::perception {

void computeSteppability(const GridGeometry& grid, const Layer& height,
                         const SteppabilityParams& params, Layer& steppability) {
  const int rows = static_cast<int>(height.rows());
  const int cols = static_cast<int>(height.cols());
  steppability.setZero(rows, cols);
  const double r = grid.resolution;
  const double maxVariance = params.maxNormalStdDev * params.maxNormalStdDev;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const float hc = height(i, j);
      if (!std::isfinite(hc)) {
        continue;
      }
      // Moments (6.1) of the 3x3 neighbourhood, relative to the centre cell.
      int n = 0;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      Eigen::Matrix3d sumOuter = Eigen::Matrix3d::Zero();
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const int ni = i + di;
          const int nj = j + dj;
          if (ni < 0 || ni >= rows || nj < 0 || nj >= cols) {
            continue;
          }
          const float h = height(ni, nj);
          if (!std::isfinite(h)) {
            continue;
          }
          const Eigen::Vector3d c(di * r, dj * r, static_cast<double>(h) - hc);
          sum += c;
          sumOuter.noalias() += c * c.transpose();
          ++n;
        }
      }
      if (n < 9) {
        continue;  // (6.2) uses the full N = 9 neighbourhood: map edges and NaN neighbours fail
      }
      const Eigen::Vector3d mu = sum / n;
      const Eigen::Matrix3d covariance = sumOuter / n - mu * mu.transpose();
      const PlaneFit fit = planeFromCovariance(mu, covariance, n);
      const bool steppable =
          fit.normalStdDev * fit.normalStdDev <= maxVariance && fit.normal.z() >= params.minNormalZ;
      steppability(i, j) = steppable ? 1.0F : 0.0F;
    }
  }
}

}  // namespace pmpc::perception
