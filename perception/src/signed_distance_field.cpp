#include "pmpc_perception/signed_distance_field.h"

#include "pmpc_perception/fork_join_workers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

namespace pmpc::perception {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// 1D distance transform with the cell-border metric (6.44), in cell units (f already divided by
/// r^2), over one RUN of a line:  out[p] = min_q f[q] + d(p, q),  d(p, q) = (|p - q| - 1/2)^2 for
/// p != q, 0 for p = q.
///
/// Both parts of the SDF have costs (6.42) that are zero on a set of cells (the columns reaching
/// z for the distance to the solid, the columns below z for the distance to free space). A zero
/// cost cell a between p and every cell beyond it dominates them: d(p, q) > d(p, a) for such q and
/// f >= 0. So the transform of a line splits into independent runs of cells with non-zero cost,
/// each closed by its zero neighbours (anchors, cost 0) where the line does not end there. The
/// runs of the two parts are complementary, so one pass over a line transforms both.
///
/// The run starts at cell 0 of (h, f) and extends over the following cells on the same side of
/// `layerZ` (above it for kInside, below it otherwise), at most `available` cells; its length m
/// is returned. `leftAnchor`: cell -1 is a zero-cost neighbour; the right anchor is cell m if
/// m < available. out[p * outStride] receives the result of cell p (out may be f, stride 1: each
/// f[p] is last read before out[p] is written).
///
/// For q < p the cost is the parabola centred at q evaluated at p - 1/2, for q > p evaluated at
/// p + 1/2; evaluating the lower envelope E of ALL parabolas at p -/+ 1/2 only over-estimates the
/// wrong-side terms, so out[p] = min(f[p], E(p - 1/2), E(p + 1/2)) is exact. E is evaluated once
/// at the m + 1 half-integer points. Centres are numbered from the left anchor (0; run cell p is
/// centre p + 1), which keeps c^2 small and exact. `halfInverse[d]` = 1 / (2 d) replaces the
/// division. f must be finite.
template <bool kInside>
int transformRun(const double* h, double layerZ, const double* f, double* out,
                 std::ptrdiff_t outStride, int available, bool leftAnchor,
                 const double* halfInverse, SdfLayerScratch& s) {
  std::ptrdiff_t* v = s.index.data();
  double* z = s.bound.data();
  double* g = s.offset.data();
  double* fv = s.centreCost.data();
  const auto inRun = [layerZ](double height) {
    return kInside ? height > layerZ : height < layerZ;
  };
  // Lower envelope of the parabolas f[c] + (x - c)^2 (Felzenszwalb & Huttenlocher). The top of
  // the stack stays in registers.
  std::ptrdiff_t k = 0;
  std::ptrdiff_t c = 1;
  double cc = 1.0;    // c^2, exact in double
  double step = 3.0;  // (c + 1)^2 - c^2
  if (leftAnchor) {
    v[0] = 0;
    g[0] = 0.0;
    fv[0] = 0.0;
  } else {
    v[0] = 1;
    g[0] = f[0] + 1.0;
    fv[0] = f[0];
    c = 2;
    cc = 4.0;
    step = 5.0;
  }
  z[0] = -kInfinity;
  std::ptrdiff_t topCentre = v[0];
  double topOffset = g[0];
  double topBound = -kInfinity;
  const auto push = [&](std::ptrdiff_t centre, double cost, double offset) {
    double bound = (offset - topOffset) * halfInverse[centre - topCentre];
    if (__builtin_expect(bound <= topBound, 0)) {  // a pop: rarer than a plain push
      do {
        --k;
        topCentre = v[k];
        topOffset = g[k];
        topBound = z[k];
        bound = (offset - topOffset) * halfInverse[centre - topCentre];
      } while (bound <= topBound);
    }
    ++k;
    v[k] = centre;
    g[k] = offset;
    fv[k] = cost;
    z[k] = bound;
    topCentre = centre;
    topOffset = offset;
    topBound = bound;
  };
  // Run cell c - 1 has centre c; the run's cell 0 is in it by the caller's choice.
  for (; c <= available && inRun(h[c - 1]); ++c) {
    const double cost = f[c - 1];
    push(c, cost, cost + cc);
    cc += step;
    step += 2.0;
  }
  const std::ptrdiff_t m = c - 1;
  if (m < available) {
    push(m + 1, 0.0, cc);
  }
  z[k + 1] = kInfinity;
  // Envelope at the half-integer points x = p + 1/2 (between centres p and p + 1), fused with
  // the three-way minimum; the current parabola stays in registers.
  std::ptrdiff_t j = 0;
  double x = 0.5;
  double nextBound = z[1];
  while (nextBound < x) {
    ++j;
    nextBound = z[j + 1];
  }
  double centre = static_cast<double>(v[j]);
  double centreCost = fv[j];
  double d = x - centre;
  double previous = centreCost + d * d;  // E at the left border of run cell 0
  for (std::ptrdiff_t p = 0; p < m; ++p) {
    x += 1.0;
    if (nextBound < x) {
      do {
        ++j;
        nextBound = z[j + 1];
      } while (nextBound < x);
      centre = static_cast<double>(v[j]);
      centreCost = fv[j];
    }
    d = x - centre;
    const double current = centreCost + d * d;
    out[p * outStride] = std::min({f[p], previous, current});
    previous = current;
  }
  return static_cast<int>(m);
}

/// Transforms one line of a z-layer (n cells, heights h, costs f = ((z - h) / r)^2, results to
/// out[p * outStride]): every maximal run of cells below z (distance to the solid) or above z
/// (distance to free space) with its anchors. Cells with h == z are on the surface: 0 for both.
void transformLine(const double* h, double layerZ, const double* f, double* out,
                   std::ptrdiff_t outStride, int n, const double* halfInverse, SdfLayerScratch& s) {
  int p = 0;
  while (p < n) {
    double* outP = out + p * outStride;
    if (h[p] > layerZ) {
      p += transformRun<true>(h + p, layerZ, f + p, outP, outStride, n - p, p > 0, halfInverse, s);
    } else if (h[p] < layerZ) {
      p += transformRun<false>(h + p, layerZ, f + p, outP, outStride, n - p, p > 0, halfInverse, s);
    } else {
      *outP = 0.0;
      ++p;
    }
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

void SdfBuildWorkers::startBuild(int layers) {
  if (layers > doneCapacity_) {
    done_ = std::make_unique<std::atomic<std::uint64_t>[]>(static_cast<std::size_t>(layers));
    for (int k = 0; k < layers; ++k) {
      done_[static_cast<std::size_t>(k)].store(0, std::memory_order_relaxed);
    }
    doneCapacity_ = layers;
  }
  ++build_;  // marks of earlier builds no longer count
}

void SdfBuildWorkers::markDone(int k) {
  done_[static_cast<std::size_t>(k)].store(build_, std::memory_order_release);
}

void SdfBuildWorkers::waitUntilDone(int k) const {
  // Short waits only: layer k was handed out before any gradient item, so a running thread has it.
  while (done_[static_cast<std::size_t>(k)].load(std::memory_order_acquire) != build_) {
    std::this_thread::yield();
  }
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
  for (int i = 0; i < sizeX; ++i) {
    for (int j = 0; j < sizeY; ++j) {
      const double h = elevation(row0 + i, col0 + j);
      heights_[static_cast<std::size_t>(i) * sizeY + j] = h;
      if (std::isfinite(h)) {
        minHeight = std::min(minHeight, h);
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

  for (double& h : heights_) {
    h = std::isfinite(h) ? h : minHeight;
  }

  heightsTransposed_.resize(layerSize);
  for (int i = 0; i < sizeX; ++i) {
    for (int j = 0; j < sizeY; ++j) {
      heightsTransposed_[static_cast<std::size_t>(j) * sizeX + i] =
          heights_[static_cast<std::size_t>(i) * sizeY + j];
    }
  }

  values_.resize(layerSize * sizeZ_);
  gradientX_.resize(values_.size());
  gradientY_.resize(values_.size());
  gradientZ_.resize(values_.size());
  const auto longest = static_cast<std::size_t>(std::max(sizeX, sizeY));
  // A run of m <= longest cells has up to m + 2 envelope parabolas (the anchors included), m + 1
  // apart at most.
  const std::size_t parabolas = longest + 2;
  if (halfInverse_.size() < parabolas) {
    halfInverse_.resize(parabolas);
    halfInverse_[0] = 0.0;
    for (std::size_t d = 1; d < parabolas; ++d) {
      halfInverse_[d] = 0.5 / static_cast<double>(d);
    }
  }
  const int threads = std::min(buildThreads_, sizeZ_);
  if (scratch_.size() < static_cast<std::size_t>(threads)) {
    scratch_.resize(static_cast<std::size_t>(threads));
  }
  for (SdfLayerScratch& s : scratch_) {
    s.rows.resize(layerSize);
    s.row.resize(longest);
    s.index.resize(parabolas);
    s.bound.resize(parabolas + 1);
    s.offset.resize(parabolas);
    s.centreCost.resize(parabolas);
  }
  if (threads > 1) {
    // One fork-join run: items [0, nz) are the layer values, items [nz, 2 nz) the gradients of
    // layer item - nz. Items are handed out in increasing order, so every value item is taken
    // (and being computed) before the first gradient item waits for its neighbour layers.
    ForkJoinWorkers& workers = workers_.get(threads);
    workers_.startBuild(sizeZ_);
    auto layer = [this](int item, int worker) {
      if (item < sizeZ_) {
        buildLayer(item, scratch_[static_cast<std::size_t>(worker)]);
        workers_.markDone(item);
        return;
      }
      const int k = item - sizeZ_;
      for (int n = std::max(0, k - 1); n <= std::min(sizeZ_ - 1, k + 1); ++n) {
        workers_.waitUntilDone(n);
      }
      layerGradients(k);
    };
    workers.run(2 * sizeZ_, layer);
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
  const double r = resolution_;
  // Costs in cell units (divided by r^2): the transforms then need no scaling.
  const double inverseR2 = 1.0 / (r * r);
  const double z = origin_.z() + k * r;
  const double* halfInverse = halfInverse_.data();

  // Pass 1, along x on the contiguous lines of the transposed heights [j][i]: the costs (6.42) of
  // both parts are ((z - h) / r)^2, each on its own cells (below z: to the solid, above: to free
  // space), so one transform per line serves both. Results go straight into the rows [i][j] of
  // pass 2 (strided stores instead of a transpose).
  double* rows = s.rows.data();
  double* line = s.row.data();
  for (int j = 0; j < ny; ++j) {
    const double* hc = heightsTransposed_.data() + static_cast<std::size_t>(j) * nx;
    for (int i = 0; i < nx; ++i) {
      const double dz = z - hc[i];
      line[i] = dz * dz * inverseR2;
    }
    transformLine(hc, z, line, rows + j, ny, nx, halfInverse, s);
  }

  // Pass 2, along y on rows [i][j] in place, then the final value: a voxel inside a column
  // (z < h) takes minus its distance to free space, any other voxel its distance to the solid. Run
  // by run the cells of a row are exactly those whose pass-1 result belongs to the same part.
  float* layer = values_.data() + static_cast<std::size_t>(nx) * ny * k;
  for (int i = 0; i < nx; ++i) {
    double* row = rows + static_cast<std::size_t>(i) * ny;
    const double* h = heights_.data() + static_cast<std::size_t>(i) * ny;
    transformLine(h, z, row, row, 1, ny, halfInverse, s);
    float* values = layer + static_cast<std::size_t>(i) * ny;
    // (-r) * d rounds to exactly minus r * d: inside voxels get minus their distance.
    for (int j = 0; j < ny; ++j) {
      values[j] = static_cast<float>((h[j] > z ? -r : r) * std::sqrt(row[j]));
    }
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
  float* gz = gradientZ_.data() + layerSize * k;
  for (std::size_t c = 0; c < layerSize; ++c) {
    gz[c] = (above[c] - below[c]) * factorZ;
  }
  const float centralY = inverse / 2.0F;
  for (int i = 0; i < nx; ++i) {
    const int iLo = i > 0 ? i - 1 : i;
    const int iHi = i + 1 < nx ? i + 1 : i;
    const float factorX = iHi == iLo ? 0.0F : inverse / static_cast<float>(iHi - iLo);
    const std::size_t row = static_cast<std::size_t>(i) * ny;
    const float* v = layer + row;
    const float* vxLo = layer + static_cast<std::size_t>(iLo) * ny;
    const float* vxHi = layer + static_cast<std::size_t>(iHi) * ny;
    float* gx = gradientX_.data() + layerSize * k + row;
    float* gy = gradientY_.data() + layerSize * k + row;
    for (int j = 0; j < ny; ++j) {
      gx[j] = (vxHi[j] - vxLo[j]) * factorX;
    }
    if (ny < 2) {
      gy[0] = 0.0F;
      continue;
    }
    // One-sided at j = 0 and j = ny - 1, central in between (no per-voxel border tests).
    gy[0] = (v[1] - v[0]) * inverse;
    for (int j = 1; j + 1 < ny; ++j) {
      gy[j] = (v[j + 1] - v[j - 1]) * centralY;
    }
    gy[ny - 1] = (v[ny - 1] - v[ny - 2]) * inverse;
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
