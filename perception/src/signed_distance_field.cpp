#include "pmpc_perception/signed_distance_field.h"

#include "pmpc_perception/fork_join_workers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pmpc::perception {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// 1D distance transform with the cell-border metric (6.44), in cell units (f already divided by
/// r^2):  out[p] = min_q f[q] + d(p, q),  d(p, q) = (|p - q| - 1/2)^2 for p != q, 0 for p = q.
/// For q < p the cost is the parabola centred at q evaluated at p - 1/2, for q > p evaluated at
/// p + 1/2; evaluating the lower envelope of ALL parabolas at p -/+ 1/2 only over-estimates the
/// wrong-side terms, so out[p] = min(f[p], E(p - 1/2), E(p + 1/2)) is exact. E is evaluated once
/// at the n + 1 half-integer points. `halfInverse[d]` = 1 / (2 d) replaces the division.
/// f must be finite (the SDF's costs are) and n >= 1. Runs in place (out = f): the envelope
/// keeps its own copy of the costs it uses.
void distanceTransform1d(const double* f, int n, double* out, const double* halfInverse,
                         SdfLayerScratch& s) {
  int* v = s.index.data();
  double* z = s.bound.data();
  double* g = s.offset.data();
  double* fv = s.centreCost.data();
  // Lower envelope of the parabolas f[q] + (x - q)^2 (Felzenszwalb & Huttenlocher).
  v[0] = 0;
  g[0] = f[0];
  fv[0] = f[0];
  z[0] = -kInfinity;
  int k = 0;
  double qq = 0.0;
  for (int q = 1; q < n; ++q) {
    qq += 2.0 * q - 1.0;  // q^2, exact in double
    const double gq = f[q] + qq;
    double bound = (gq - g[k]) * halfInverse[q - v[k]];
    while (bound <= z[k]) {
      --k;
      bound = (gq - g[k]) * halfInverse[q - v[k]];
    }
    ++k;
    v[k] = q;
    g[k] = gq;
    fv[k] = f[q];
    z[k] = bound;
  }
  z[k + 1] = kInfinity;
  // Envelope at the half-integer points m - 1/2, fused with the three-way minimum.
  int j = 0;
  while (z[j + 1] < -0.5) {
    ++j;
  }
  const double d0 = -0.5 - v[j];
  double previous = fv[j] + d0 * d0;  // E(-1/2)
  for (int m = 1; m <= n; ++m) {
    const double x = m - 0.5;
    while (z[j + 1] < x) {
      ++j;
    }
    const double d = x - v[j];
    const double current = fv[j] + d * d;
    out[m - 1] = std::min({f[m - 1], previous, current});
    previous = current;
  }
}

/// Worker count when the caller asks for "as many as useful": the SDF has few layers per build.
constexpr int kMaxBuildThreads = 8;

}  // namespace

SdfBuildWorkers::SdfBuildWorkers() = default;
SdfBuildWorkers::~SdfBuildWorkers() = default;
SdfBuildWorkers::SdfBuildWorkers(const SdfBuildWorkers&) {}
SdfBuildWorkers& SdfBuildWorkers::operator=(const SdfBuildWorkers&) {
  return *this;
}

ForkJoinWorkers& SdfBuildWorkers::get(int threads) {
  if (!workers_ || workers_->threads() != threads) {
    workers_.reset();  // join the old threads before starting new ones
    workers_ = std::make_unique<ForkJoinWorkers>(threads);
  }
  return *workers_;
}

void SignedDistanceField::setBuildThreads(int threads) {
  if (threads < 1 || threads > kMaxBuildThreads) {
    throw std::invalid_argument("SDF: build threads must be in [1, " +
                                std::to_string(kMaxBuildThreads) + "], got " +
                                std::to_string(threads));
  }
  buildThreads_ = threads;
}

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
  const int sizeX = row1 - row0 + 1;
  const int sizeY = col1 - col0 + 1;
  const std::size_t layerSize = static_cast<std::size_t>(sizeX) * sizeY;
  heights_.resize(layerSize);
  double minHeight = kInfinity;
  double maxHeight = -kInfinity;
  for (int i = 0; i < sizeX; ++i) {
    for (int j = 0; j < sizeY; ++j) {
      const double h = elevation(row0 + i, col0 + j);
      heights_[static_cast<std::size_t>(i) * sizeY + j] = h;
      if (std::isfinite(h)) {
        minHeight = std::min(minHeight, h);
        maxHeight = std::max(maxHeight, h);
      }
    }
  }
  if (!std::isfinite(minHeight)) {
    throw std::invalid_argument("SDF: no cell with data inside the box");
  }
  sizeX_ = sizeX;
  sizeY_ = sizeY;
  sizeZ_ = std::max(2, static_cast<int>(std::floor((boxMax.z() - boxMin.z()) / r)) + 1);
  resolution_ = r;
  const Eigen::Vector2d c0 = grid.cellCenter(row0, col0);
  origin_ = Eigen::Vector3d(c0.x(), c0.y(), boxMin.z());
  minHeight_ = minHeight;
  maxHeight_ = maxHeight;

  // Height ranges of the rows and columns, shared by all layers: a row (column) whose cells are
  // all at or below z has no cost in the negative part, all at or above z none in the positive.
  rowMin_.assign(static_cast<std::size_t>(sizeX), kInfinity);
  rowMax_.assign(static_cast<std::size_t>(sizeX), -kInfinity);
  columnMin_.assign(static_cast<std::size_t>(sizeY), kInfinity);
  columnMax_.assign(static_cast<std::size_t>(sizeY), -kInfinity);
  for (int i = 0; i < sizeX; ++i) {
    for (int j = 0; j < sizeY; ++j) {
      double& h = heights_[static_cast<std::size_t>(i) * sizeY + j];
      h = std::isfinite(h) ? h : minHeight;
      rowMin_[static_cast<std::size_t>(i)] = std::min(rowMin_[static_cast<std::size_t>(i)], h);
      rowMax_[static_cast<std::size_t>(i)] = std::max(rowMax_[static_cast<std::size_t>(i)], h);
      columnMin_[static_cast<std::size_t>(j)] =
          std::min(columnMin_[static_cast<std::size_t>(j)], h);
      columnMax_[static_cast<std::size_t>(j)] =
          std::max(columnMax_[static_cast<std::size_t>(j)], h);
    }
  }

  heightsTransposed_.resize(layerSize);
  for (int i = 0; i < sizeX; ++i) {
    for (int j = 0; j < sizeY; ++j) {
      heightsTransposed_[static_cast<std::size_t>(j) * sizeX + i] =
          heights_[static_cast<std::size_t>(i) * sizeY + j];
    }
  }

  values_.resize(layerSize * sizeZ_);
  gradients_.resize(values_.size());
  const auto longest = static_cast<std::size_t>(std::max(sizeX, sizeY));
  if (halfInverse_.size() < longest) {
    halfInverse_.resize(longest);
    halfInverse_[0] = 0.0;
    for (std::size_t d = 1; d < longest; ++d) {
      halfInverse_[d] = 0.5 / static_cast<double>(d);
    }
  }
  const int threads = std::min(buildThreads_, sizeZ_);
  if (scratch_.size() < static_cast<std::size_t>(threads)) {
    scratch_.resize(static_cast<std::size_t>(threads));
  }
  for (SdfLayerScratch& s : scratch_) {
    s.cost.resize(layerSize);
    s.toSolid.resize(layerSize);
    s.toFree.resize(layerSize);
    s.index.resize(longest);
    s.bound.resize(longest + 1);
    s.offset.resize(longest);
    s.centreCost.resize(longest);
  }
  if (threads > 1) {
    ForkJoinWorkers& workers = workers_.get(threads);
    auto values = [this](int k, int worker) {
      buildLayer(k, scratch_[static_cast<std::size_t>(worker)]);
    };
    workers.run(sizeZ_, values);
    auto gradients = [this](int k, int /*worker*/) { layerGradients(k); };
    workers.run(sizeZ_, gradients);
  } else {
    for (int k = 0; k < sizeZ_; ++k) {
      buildLayer(k, scratch_[0]);
    }
    for (int k = 0; k < sizeZ_; ++k) {
      layerGradients(k);
    }
  }
}

void SignedDistanceField::buildLayer(int k, SdfLayerScratch& s) {
  const int nx = sizeX_;
  const int ny = sizeY_;
  const std::size_t layerSize = static_cast<std::size_t>(nx) * ny;
  const double r = resolution_;
  // Costs in cell units (divided by r^2): the transforms then need no scaling.
  const double inverseR2 = 1.0 / (r * r);
  const double z = origin_.z() + k * r;
  const double* halfInverse = halfInverse_.data();
  double* lines = s.cost.data();

  // One part of the 2D transform (6.43) into `out` [i][j]: costs (6.42) computed directly in
  // the transposed layout [j][i] from heightsTransposed_ and transformed along x on its
  // (contiguous) lines, transposed into `out` and transformed along y on its rows. Lines without
  // cost stay zero; rows whose voxels all take their value from the other part are not
  // transformed along y (their entries are never read).
  auto transformPart = [&](bool solid, double* out) {
    const std::vector<double>& columnRange = solid ? columnMin_ : columnMax_;
    const std::vector<double>& rowRange = solid ? rowMin_ : rowMax_;
    for (int j = 0; j < ny; ++j) {
      double* line = lines + static_cast<std::size_t>(j) * nx;
      const double range = columnRange[static_cast<std::size_t>(j)];
      if (solid ? !(range < z) : !(range > z)) {
        std::fill(line, line + nx, 0.0);
        continue;
      }
      const double* hc = heightsTransposed_.data() + static_cast<std::size_t>(j) * nx;
      for (int i = 0; i < nx; ++i) {
        const double dz = std::max(0.0, solid ? z - hc[i] : hc[i] - z);
        line[i] = dz * dz * inverseR2;
      }
      distanceTransform1d(line, nx, line, halfInverse, s);
    }
    for (int i = 0; i < nx; ++i) {
      double* row = out + static_cast<std::size_t>(i) * ny;
      for (int j = 0; j < ny; ++j) {
        row[j] = lines[static_cast<std::size_t>(j) * nx + i];
      }
      const double range = rowRange[static_cast<std::size_t>(i)];
      if (solid ? range < z : range > z) {
        distanceTransform1d(row, ny, row, halfInverse, s);
      }
    }
  };

  float* layer = values_.data() + layerSize * k;
  // A voxel inside a column (z < h) is at distance 0 from the solid and takes minus its distance
  // to free space; any other voxel is at distance 0 from free space and takes its distance to
  // the solid. Above all columns only the positive part exists, below all only the negative.
  const bool anySolidPart = z > minHeight_;
  const bool anyFreePart = z < maxHeight_;
  double* toSolid = s.toSolid.data();
  double* toFree = s.toFree.data();
  if (anySolidPart) {
    transformPart(true, toSolid);
  } else {
    std::fill(toSolid, toSolid + layerSize, 0.0);
  }
  if (anyFreePart) {
    transformPart(false, toFree);
  } else {
    std::fill(toFree, toFree + layerSize, 0.0);
  }
  const double* h = heights_.data();
  for (std::size_t c = 0; c < layerSize; ++c) {
    const bool inside = h[c] > z;
    const float distance = static_cast<float>(r * std::sqrt(inside ? toFree[c] : toSolid[c]));
    layer[c] = inside ? 0.0F - distance : distance;
  }
}

void SignedDistanceField::layerGradients(int k) {
  // Central differences between neighbouring voxels, one-sided at the grid border:
  // (v[hi] - v[lo]) / ((hi - lo) r). The factors 1 / (2 r) and 1 / r are exact power-of-two
  // multiples of each other, so the per-row factors below round like the quotient.
  const float inverse = static_cast<float>(1.0 / resolution_);
  const int nx = sizeX_;
  const int ny = sizeY_;
  const std::size_t layerSize = static_cast<std::size_t>(nx) * ny;
  const float* layer = values_.data() + layerSize * k;
  // Neighbour layers along z (the layer itself at the border) and the factor of their difference.
  const int kLo = k > 0 ? k - 1 : k;
  const int kHi = k + 1 < sizeZ_ ? k + 1 : k;
  const float* below = values_.data() + layerSize * kLo;
  const float* above = values_.data() + layerSize * kHi;
  const float factorZ = kHi == kLo ? 0.0F : inverse / static_cast<float>(kHi - kLo);
  for (int i = 0; i < nx; ++i) {
    const int iLo = i > 0 ? i - 1 : i;
    const int iHi = i + 1 < nx ? i + 1 : i;
    const float factorX = iHi == iLo ? 0.0F : inverse / static_cast<float>(iHi - iLo);
    const std::size_t row = static_cast<std::size_t>(i) * ny;
    const float* v = layer + row;
    const float* vxLo = layer + static_cast<std::size_t>(iLo) * ny;
    const float* vxHi = layer + static_cast<std::size_t>(iHi) * ny;
    const float* vzLo = below + row;
    const float* vzHi = above + row;
    Eigen::Vector3f* g = gradients_.data() + layerSize * k + row;
    const auto store = [&](int j, float dy) {
      g[j] = Eigen::Vector3f((vxHi[j] - vxLo[j]) * factorX, dy, (vzHi[j] - vzLo[j]) * factorZ);
    };
    if (ny < 2) {
      store(0, 0.0F);
      continue;
    }
    // One-sided at j = 0 and j = ny - 1, central in between (no per-voxel border tests).
    const float centralY = inverse / 2.0F;
    store(0, (v[1] - v[0]) * inverse);
    for (int j = 1; j + 1 < ny; ++j) {
      store(j, (v[j + 1] - v[j - 1]) * centralY);
    }
    store(ny - 1, (v[ny - 1] - v[ny - 2]) * inverse);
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
