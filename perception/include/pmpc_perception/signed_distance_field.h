#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "pmpc_perception/grid_geometry.h"

namespace pmpc::perception {

/// Work arrays of one worker of the SDF build (sized to the box on the first build).
struct SdfLayerScratch {
  std::vector<double> row;   ///< costs (6.42) of one pass-1 line [i] (squared, cell units)
  std::vector<double> rows;  ///< pass-1 results [i][j], transformed along y in place
  /// Parabola centres of the 1D lower envelope (pointer-width: they index without sign extension).
  std::vector<std::ptrdiff_t> index;
  std::vector<double> bound;       ///< envelope breakpoints
  std::vector<double> offset;      ///< f[q] + q^2 of each envelope parabola
  std::vector<double> centreCost;  ///< f[q] of each envelope parabola
};

class ForkJoinWorkers;

/// Owns the build workers of one SDF and the per-layer completion marks of a parallel build; a
/// copy of the field starts without either.
class SdfBuildWorkers {
 public:
  SdfBuildWorkers();
  ~SdfBuildWorkers();
  SdfBuildWorkers(const SdfBuildWorkers&);
  SdfBuildWorkers& operator=(const SdfBuildWorkers&);
  /// Workers for `threads` threads (started on the first call, restarted if the count changes).
  ForkJoinWorkers& get(int threads);
  /// Starts a build of `layers` z-layers (marks kept, only grown): no layer is done yet.
  void startBuild(int layers);
  /// Marks the values of layer k as written (release: their writes are visible to a waiter).
  void markDone(int k);
  /// Returns once layer k is marked done in the current build.
  void waitUntilDone(int k) const;

 private:
  std::unique_ptr<ForkJoinWorkers> workers_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> done_;  ///< build number that finished layer k
  int doneCapacity_ = 0;
  std::uint64_t build_ = 0;
};

/// Dense signed distance field of a 2.5D elevation map (Appendix A, eqs. 6.40-6.44).
///
/// Voxel centres: x, y at the centres of the map cells inside the requested box, z every
/// `resolution` from the box's lower z. Each map cell is the column "cell square x (-inf, h]";
/// a voxel's value is the Euclidean distance to the nearest column (positive outside) or minus the
/// distance to free space (inside), computed per z-layer with separable 1D distance transforms
/// (Felzenszwalb & Huttenlocher) using the cell-border metric (6.44). Columns outside the box are
/// not considered. Values and per-voxel gradients (central differences, as in the thesis) are
/// stored; queries interpolate the value trilinearly and return the exact gradient of that
/// interpolant. Points outside the grid are clamped onto it.
///
/// The z-layers are independent: build() spreads them over `buildThreads()` threads (the caller
/// plus persistent workers started on the first build); the result does not depend on the thread
/// count. Build once per map; scratch memory and workers are kept, so rebuilding a grid of the
/// same size allocates nothing.
class SignedDistanceField {
 public:
  /// Builds over the box [boxMin, boxMax] (world). `elevation` must match `grid`; NaN cells are
  /// treated as the lowest height in the box. Throws std::invalid_argument if the box does not
  /// overlap the map, is not finite, or if no cell in it has data.
  void build(const GridGeometry& grid, const Layer& elevation, const Eigen::Vector3d& boxMin,
             const Eigen::Vector3d& boxMax);

  /// Threads used by build() (default 2, the caller included); 1 builds on the caller only.
  void setBuildThreads(int threads);
  int buildThreads() const { return buildThreads_; }

  double value(const Eigen::Vector3d& p) const;
  /// Value and its gradient (d value / d p) at p.
  double valueAndGradient(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const;

  bool empty() const { return values_.empty(); }
  int sizeX() const { return sizeX_; }
  int sizeY() const { return sizeY_; }
  int sizeZ() const { return sizeZ_; }
  int voxelCount() const { return sizeX_ * sizeY_ * sizeZ_; }
  double resolution() const { return resolution_; }
  /// World position of voxel (i, j, k).
  Eigen::Vector3d voxelCenter(int i, int j, int k) const {
    return origin_ + resolution_ * Eigen::Vector3d(i, j, k);
  }
  float voxelValue(int i, int j, int k) const { return values_[index(i, j, k)]; }
  Eigen::Vector3f voxelGradient(int i, int j, int k) const {
    const std::size_t c = index(i, j, k);
    return Eigen::Vector3f(gradientX_[c], gradientY_[c], gradientZ_[c]);
  }

 private:
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * sizeX_ + i) * sizeY_ + j;
  }
  /// Values of z-layer k (positive and negative parts, eqs. 6.42-6.44) with worker scratch s.
  void buildLayer(int k, SdfLayerScratch& s);
  /// Central-difference gradients of z-layer k (needs the values of layers k - 1..k + 1).
  void layerGradients(int k);

  int sizeX_ = 0;
  int sizeY_ = 0;
  int sizeZ_ = 0;
  double resolution_ = 0.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  ///< centre of voxel (0, 0, 0)
  std::vector<float> values_;
  // Per-voxel gradient components (separate arrays: the difference loops vectorise).
  std::vector<float> gradientX_, gradientY_, gradientZ_;
  // Per-build data shared by all layers.
  std::vector<double> heights_;            ///< [i][j], NaN replaced by the lowest height
  std::vector<double> heightsTransposed_;  ///< [j][i]
  std::vector<double> halfInverse_;        ///< 1 / (2 d) of the envelope breakpoints
  std::vector<SdfLayerScratch> scratch_;   ///< one per thread
  int buildThreads_ = 2;
  SdfBuildWorkers workers_;
};

}  // namespace pmpc::perception
