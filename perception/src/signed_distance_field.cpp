#include "pmpc_perception/signed_distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pmpc::perception {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// 1D distance transform with the cell-border metric (6.44), in cell units (f already divided by
/// r^2):  out[p] = min_q f[q] + d(p, q),  d(p, q) = (|p - q| - 1/2)^2 for p != q, 0 for p = q.
/// For q < p the cost is the parabola centred at q evaluated at p - 1/2, for q > p evaluated at
/// p + 1/2; evaluating the lower envelope of ALL parabolas at p -/+ 1/2 only over-estimates the
/// wrong-side terms, so out[p] = min(f[p], E(p - 1/2), E(p + 1/2)) is exact. E is evaluated once
/// at the n + 1 half-integer points. `halfInverse[d]` = 1 / (2 d) replaces the division.
void distanceTransform1d(const double* f, int n, double* out, DistanceTransformScratch& s) {
  int* v = s.index.data();
  double* z = s.bound.data();
  double* g = s.offset.data();
  double* e = s.envelope.data();
  const double* halfInverse = s.halfInverse.data();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!(f[q] < kInfinity)) {
      continue;
    }
    const double gq = f[q] + static_cast<double>(q) * q;
    double bound = -kInfinity;
    while (k >= 0) {
      bound = (gq - g[k]) * halfInverse[q - v[k]];
      if (bound > z[k]) {
        break;
      }
      --k;
    }
    ++k;
    v[k] = q;
    g[k] = gq;
    z[k] = k == 0 ? -kInfinity : bound;
  }
  if (k < 0) {
    std::fill(out, out + n, kInfinity);
    return;
  }
  z[k + 1] = kInfinity;
  int j = 0;
  for (int m = 0; m <= n; ++m) {
    const double x = m - 0.5;
    while (z[j + 1] < x) {
      ++j;
    }
    const double d = x - v[j];
    e[m] = f[v[j]] + d * d;
  }
  for (int p = 0; p < n; ++p) {
    out[p] = std::min({f[p], e[p], e[p + 1]});
  }
}

}  // namespace

void SignedDistanceField::build(const GridGeometry& grid, const Layer& elevation,
                                const Eigen::Vector3d& boxMin, const Eigen::Vector3d& boxMax) {
  grid.validate();
  if (elevation.rows() != grid.rows || elevation.cols() != grid.cols) {
    throw std::invalid_argument("SDF: elevation layer does not match the grid");
  }
  if (!boxMin.allFinite() || !boxMax.allFinite() || (boxMax - boxMin).minCoeff() <= 0.0) {
    throw std::invalid_argument("SDF: box must be finite with max > min in x, y and z");
  }
  const double r = grid.resolution;
  // Cells whose centre lies in the box (at least one).
  const int row0 =
      std::max(0, static_cast<int>(std::ceil((boxMin.x() - grid.origin.x()) / r - 0.5)));
  const int col0 =
      std::max(0, static_cast<int>(std::ceil((boxMin.y() - grid.origin.y()) / r - 0.5)));
  const int row1 = std::min(grid.rows - 1,
                            static_cast<int>(std::floor((boxMax.x() - grid.origin.x()) / r - 0.5)));
  const int col1 = std::min(grid.cols - 1,
                            static_cast<int>(std::floor((boxMax.y() - grid.origin.y()) / r - 0.5)));
  if (row1 < row0 || col1 < col0) {
    throw std::invalid_argument("SDF: box does not overlap the map");
  }
  sizeX_ = row1 - row0 + 1;
  sizeY_ = col1 - col0 + 1;
  sizeZ_ = std::max(2, static_cast<int>(std::floor((boxMax.z() - boxMin.z()) / r)) + 1);
  resolution_ = r;
  const Eigen::Vector2d c0 = grid.cellCenter(row0, col0);
  origin_ = Eigen::Vector3d(c0.x(), c0.y(), boxMin.z());

  const std::size_t layerSize = static_cast<std::size_t>(sizeX_) * sizeY_;
  heights_.resize(layerSize);
  double minHeight = kInfinity;
  double maxHeight = -kInfinity;
  for (int i = 0; i < sizeX_; ++i) {
    for (int j = 0; j < sizeY_; ++j) {
      const double h = elevation(row0 + i, col0 + j);
      heights_[static_cast<std::size_t>(i) * sizeY_ + j] = h;
      if (std::isfinite(h)) {
        minHeight = std::min(minHeight, h);
        maxHeight = std::max(maxHeight, h);
      }
    }
  }
  if (!std::isfinite(minHeight)) {
    throw std::invalid_argument("SDF: no cell with data inside the box");
  }
  for (double& h : heights_) {
    h = std::isfinite(h) ? h : minHeight;
  }

  values_.resize(layerSize * sizeZ_);
  gradients_.resize(values_.size());
  layerCost_.resize(layerSize);
  const auto longest = static_cast<std::size_t>(std::max(sizeX_, sizeY_));
  lineIn_.resize(longest);
  lineOut_.resize(longest);
  scratch_.index.resize(longest);
  scratch_.bound.resize(longest + 1);
  scratch_.offset.resize(longest);
  scratch_.envelope.resize(longest + 1);
  if (scratch_.halfInverse.size() < longest) {
    scratch_.halfInverse.resize(longest);
    scratch_.halfInverse[0] = 0.0;
    for (std::size_t d = 1; d < longest; ++d) {
      scratch_.halfInverse[d] = 0.5 / static_cast<double>(d);
    }
  }
  // Costs in cell units (divided by r^2): the transforms then need no scaling.
  const double inverseR2 = 1.0 / (r * r);

  // 2D transform (6.43) of layerCost_ in place: along y (contiguous rows), then along x.
  // distanceTransform1d may run in place (it reads f[p] before writing out[p]); lines without any
  // positive cost stay zero and are skipped.
  auto transform2d = [&]() {
    for (int i = 0; i < sizeX_; ++i) {
      double* row = layerCost_.data() + static_cast<std::size_t>(i) * sizeY_;
      if (std::any_of(row, row + sizeY_, [](double c) { return c > 0.0; })) {
        distanceTransform1d(row, sizeY_, row, scratch_);
      }
    }
    for (int j = 0; j < sizeY_; ++j) {
      bool positive = false;
      for (int i = 0; i < sizeX_; ++i) {
        const double value = layerCost_[static_cast<std::size_t>(i) * sizeY_ + j];
        lineIn_[static_cast<std::size_t>(i)] = value;
        positive = positive || value > 0.0;
      }
      if (!positive) {
        continue;
      }
      distanceTransform1d(lineIn_.data(), sizeX_, lineOut_.data(), scratch_);
      for (int i = 0; i < sizeX_; ++i) {
        layerCost_[static_cast<std::size_t>(i) * sizeY_ + j] =
            lineOut_[static_cast<std::size_t>(i)];
      }
    }
  };

  for (int k = 0; k < sizeZ_; ++k) {
    const double z = origin_.z() + k * r;
    float* layer = values_.data() + layerSize * k;
    // Distance to the terrain (6.42): zero below a column's top, (z - h)^2 above.
    // Above all columns only this part is non-zero; below all columns only the free part.
    if (z > minHeight) {
      for (std::size_t c = 0; c < layerSize; ++c) {
        const double dz = std::max(0.0, z - heights_[c]);
        layerCost_[c] = dz * dz * inverseR2;
      }
      transform2d();
      for (std::size_t c = 0; c < layerSize; ++c) {
        layer[c] = static_cast<float>(r * std::sqrt(layerCost_[c]));
      }
    } else {
      std::fill(layer, layer + layerSize, 0.0F);
    }
    // Distance to free space (negative part): zero above a column's top, (h - z)^2 below.
    if (z < maxHeight) {
      for (std::size_t c = 0; c < layerSize; ++c) {
        const double dz = std::max(0.0, heights_[c] - z);
        layerCost_[c] = dz * dz * inverseR2;
      }
      transform2d();
      for (std::size_t c = 0; c < layerSize; ++c) {
        layer[c] -= static_cast<float>(r * std::sqrt(layerCost_[c]));
      }
    }
  }
  computeGradients();
}

void SignedDistanceField::computeGradients() {
  // Central differences between neighbouring voxels, one-sided at the grid border.
  const float inverse = static_cast<float>(1.0 / resolution_);
  const std::ptrdiff_t strideY = 1;
  const std::ptrdiff_t strideX = sizeY_;
  const std::ptrdiff_t strideZ = static_cast<std::ptrdiff_t>(sizeX_) * sizeY_;
  // Difference quotient along one axis at position `at` of `size` voxels.
  auto along = [inverse](const float* v, int at, int size, std::ptrdiff_t stride) {
    if (size < 2) {
      return 0.0F;
    }
    const int lo = at > 0 ? -1 : 0;
    const int hi = at + 1 < size ? 1 : 0;
    return (v[hi * stride] - v[lo * stride]) * inverse / static_cast<float>(hi - lo);
  };
  for (int k = 0; k < sizeZ_; ++k) {
    for (int i = 0; i < sizeX_; ++i) {
      const std::size_t base = index(i, 0, k);
      for (int j = 0; j < sizeY_; ++j) {
        const float* v = values_.data() + base + j;
        gradients_[base + j] =
            Eigen::Vector3f(along(v, i, sizeX_, strideX), along(v, j, sizeY_, strideY),
                            along(v, k, sizeZ_, strideZ));
      }
    }
  }
}

double SignedDistanceField::valueAndGradient(const Eigen::Vector3d& p,
                                             Eigen::Vector3d& gradient) const {
  if (values_.empty()) {
    throw std::logic_error("SignedDistanceField queried before build()");
  }
  // Continuous voxel coordinates, clamped into the grid; (i, j, k) the lower corner.
  const Eigen::Vector3d u = (p - origin_) / resolution_;
  const double sizes[3] = {static_cast<double>(sizeX_ - 1), static_cast<double>(sizeY_ - 1),
                           static_cast<double>(sizeZ_ - 1)};
  int lower[3];
  double t[3];
  bool inside[3];
  for (int a = 0; a < 3; ++a) {
    const double clamped = std::clamp(u[a], 0.0, sizes[a]);
    inside[a] = clamped == u[a];
    // Grids with a single voxel along an axis: stay on it.
    const int base =
        sizes[a] >= 1.0 ? std::min(static_cast<int>(clamped), static_cast<int>(sizes[a]) - 1) : 0;
    lower[a] = base;
    t[a] = sizes[a] >= 1.0 ? clamped - base : 0.0;
  }
  const int di = sizeX_ > 1 ? 1 : 0;
  const int dj = sizeY_ > 1 ? 1 : 0;
  const int i = lower[0];
  const int j = lower[1];
  const int k = lower[2];
  const double v000 = values_[index(i, j, k)];
  const double v001 = values_[index(i, j + dj, k)];
  const double v010 = values_[index(i + di, j, k)];
  const double v011 = values_[index(i + di, j + dj, k)];
  const double v100 = values_[index(i, j, k + 1)];
  const double v101 = values_[index(i, j + dj, k + 1)];
  const double v110 = values_[index(i + di, j, k + 1)];
  const double v111 = values_[index(i + di, j + dj, k + 1)];
  const double tx = t[0];
  const double ty = t[1];
  const double tz = t[2];
  // Bilinear in (x, y) on the two z layers, then linear in z.
  const double a0 = v000 + ty * (v001 - v000);
  const double a1 = v010 + ty * (v011 - v010);
  const double b0 = v100 + ty * (v101 - v100);
  const double b1 = v110 + ty * (v111 - v110);
  const double lowLayer = a0 + tx * (a1 - a0);
  const double highLayer = b0 + tx * (b1 - b0);
  const double value = lowLayer + tz * (highLayer - lowLayer);
  const double inverse = 1.0 / resolution_;
  const double dLowDx = a1 - a0;
  const double dHighDx = b1 - b0;
  const double dLowDy = (v001 - v000) + tx * ((v011 - v010) - (v001 - v000));
  const double dHighDy = (v101 - v100) + tx * ((v111 - v110) - (v101 - v100));
  // Clamped axes: the value does not change with p there.
  gradient.x() = inside[0] ? inverse * (dLowDx + tz * (dHighDx - dLowDx)) : 0.0;
  gradient.y() = inside[1] ? inverse * (dLowDy + tz * (dHighDy - dLowDy)) : 0.0;
  gradient.z() = inside[2] ? inverse * (highLayer - lowLayer) : 0.0;
  return value;
}

double SignedDistanceField::value(const Eigen::Vector3d& p) const {
  Eigen::Vector3d unused;
  return valueAndGradient(p, unused);
}

}  // namespace pmpc::perception
