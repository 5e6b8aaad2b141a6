// SDF (Appendix A, eqs. 6.40-6.44) against a brute-force 3D distance to the terrain columns.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "../common/malloc_counter.h"  // defines `allocations` (counting malloc)
#include "pmpc_perception/map_filters.h"
#include "pmpc_perception/signed_distance_field.h"

namespace {

using namespace pmpc::perception;

/// Exact signed distance from p to the union of columns "cell square x (-inf, h]": positive
/// outside (distance to the nearest column), negative inside (minus the distance to free space,
/// i.e. to the union of "cell square x (h, inf)" over the map's cells).
double bruteForceSignedDistance(const GridGeometry& grid, const Layer& h,
                                const Eigen::Vector3d& p) {
  double toSolid = std::numeric_limits<double>::infinity();
  double toFree = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (int i = 0; i < grid.rows; ++i) {
    for (int j = 0; j < grid.cols; ++j) {
      const Eigen::Vector2d c = grid.cellCenter(i, j);
      const double dx = std::max(0.0, std::abs(p.x() - c.x()) - 0.5 * grid.resolution);
      const double dy = std::max(0.0, std::abs(p.y() - c.y()) - 0.5 * grid.resolution);
      const double dzSolid = std::max(0.0, p.z() - h(i, j));
      const double dzFree = std::max(0.0, h(i, j) - p.z());
      toSolid = std::min(toSolid, std::sqrt(dx * dx + dy * dy + dzSolid * dzSolid));
      toFree = std::min(toFree, std::sqrt(dx * dx + dy * dy + dzFree * dzFree));
      if (dx == 0.0 && dy == 0.0 && p.z() < h(i, j)) {
        inside = true;
      }
    }
  }
  return inside ? -toFree : toSolid;
}

Layer randomHeights(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 0.5);
  Layer h(rows, cols);
  for (Eigen::Index k = 0; k < h.size(); ++k) {
    h.data()[k] = static_cast<float>(u(rng));
  }
  return h;
}

struct BruteForceComparison {
  double worst = 0.0;  ///< max |voxel value - brute-force distance|
  int negative = 0;    ///< voxels inside the terrain
};

/// Every voxel of `sdf` against the brute-force signed distance to the columns of (grid, h).
BruteForceComparison compareWithBruteForce(const SignedDistanceField& sdf, const GridGeometry& grid,
                                           const Layer& h) {
  BruteForceComparison c;
  for (int k = 0; k < sdf.sizeZ(); ++k) {
    for (int i = 0; i < sdf.sizeX(); ++i) {
      for (int j = 0; j < sdf.sizeY(); ++j) {
        const double expected = bruteForceSignedDistance(grid, h, sdf.voxelCenter(i, j, k));
        c.worst = std::max(c.worst, std::abs(sdf.voxelValue(i, j, k) - expected));
        c.negative += expected < 0 ? 1 : 0;
      }
    }
  }
  return c;
}

TEST(SignedDistanceField, MatchesBruteForceOnSmallRandomMaps) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 6; ++trial) {
    GridGeometry grid;
    grid.resolution = 0.05;
    grid.rows = 5 + trial;
    grid.cols = 9 - trial / 2;
    grid.origin = Eigen::Vector2d(-0.3, 0.1 * trial);
    const Layer h = randomHeights(grid.rows, grid.cols, rng);
    SignedDistanceField sdf;
    sdf.build(grid, h, Eigen::Vector3d(-1, -1, -0.2), Eigen::Vector3d(5, 5, 0.8));
    ASSERT_EQ(sdf.sizeX(), grid.rows);
    ASSERT_EQ(sdf.sizeY(), grid.cols);
    const BruteForceComparison c = compareWithBruteForce(sdf, grid, h);
    EXPECT_LE(c.worst, 1e-6) << "trial " << trial;
    EXPECT_GT(c.negative, 0);
  }
}

TEST(SignedDistanceField, PlateausAtLayerHeightsMatchBruteForce) {
  // Flat plateaus whose heights are exactly voxel layers (binary fractions: z == h holds exactly)
  // next to off-layer heights: surface voxels (z == h) split the 1D transforms into runs of the
  // solid part (below z) and the free part (above z); long flat runs and short ones alternate.
  std::mt19937 rng(23);
  std::uniform_int_distribution<int> level(0, 4);
  std::uniform_real_distribution<double> offLayer(0.01, 0.3);
  GridGeometry grid;
  grid.resolution = 0.0625;
  grid.rows = 23;
  grid.cols = 17;
  Layer h(grid.rows, grid.cols);
  for (int i = 0; i < grid.rows; ++i) {
    for (int j = 0; j < grid.cols; ++j) {
      h(i, j) = static_cast<float>(0.0625 * (2 * ((i / 5 + j / 4) % 3)));  // 0, 0.125, 0.25
    }
  }
  for (int n = 0; n < 40; ++n) {
    const int i = static_cast<int>(rng() % grid.rows);
    const int j = static_cast<int>(rng() % grid.cols);
    h(i, j) = static_cast<float>(n % 2 == 0 ? 0.0625 * level(rng) : offLayer(rng));
  }
  SignedDistanceField sdf;
  sdf.build(grid, h, Eigen::Vector3d(-1, -1, 0.0), Eigen::Vector3d(5, 5, 0.45));
  ASSERT_DOUBLE_EQ(sdf.voxelCenter(0, 0, 2).z(), 0.125);
  int onSurface = 0;
  for (int k = 0; k < sdf.sizeZ(); ++k) {
    for (int i = 0; i < sdf.sizeX(); ++i) {
      for (int j = 0; j < sdf.sizeY(); ++j) {
        if (sdf.voxelCenter(i, j, k).z() == static_cast<double>(h(i, j))) {
          ++onSurface;
          EXPECT_EQ(sdf.voxelValue(i, j, k), 0.0F);
        }
      }
    }
  }
  EXPECT_GT(onSurface, grid.rows * grid.cols / 2);
  const BruteForceComparison c = compareWithBruteForce(sdf, grid, h);
  EXPECT_LE(c.worst, 1e-6);
  EXPECT_GT(c.negative, 0);
}

TEST(SignedDistanceField, OneCellWideBoxesMatchBruteForce) {
  // Lines of one cell (no envelope beyond the cell itself) in either pass, and a single column.
  std::mt19937 rng(31);
  GridGeometry grid;
  grid.resolution = 0.05;
  grid.rows = grid.cols = 9;
  const Layer h = randomHeights(grid.rows, grid.cols, rng);
  const double x = grid.cellCenter(4, 4).x();
  const double y = grid.cellCenter(4, 4).y();
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes = {
      {{x - 0.01, -1.0, -0.2}, {x + 0.01, 1.0, 0.7}},  // 1 x 9
      {{-1.0, y - 0.01, -0.2}, {1.0, y + 0.01, 0.7}},  // 9 x 1
      {{x - 0.01, y - 0.01, -0.2}, {x + 0.01, y + 0.01, 0.7}}};
  for (const auto& [boxMin, boxMax] : boxes) {
    SignedDistanceField sdf;
    sdf.build(grid, h, boxMin, boxMax);
    ASSERT_TRUE(sdf.sizeX() == 1 || sdf.sizeY() == 1);
    for (int k = 0; k < sdf.sizeZ(); ++k) {
      for (int i = 0; i < sdf.sizeX(); ++i) {
        for (int j = 0; j < sdf.sizeY(); ++j) {
          // Only the columns inside the box count (build's contract).
          const int row0 = sdf.sizeX() == 1 ? 4 : 0;
          const int col0 = sdf.sizeY() == 1 ? 4 : 0;
          GridGeometry sub = grid;
          sub.rows = sdf.sizeX();
          sub.cols = sdf.sizeY();
          sub.origin = grid.origin + grid.resolution * Eigen::Vector2d(row0, col0);
          const Layer subHeights = h.block(row0, col0, sub.rows, sub.cols);
          EXPECT_NEAR(sdf.voxelValue(i, j, k),
                      bruteForceSignedDistance(sub, subHeights, sdf.voxelCenter(i, j, k)), 1e-6)
              << sdf.sizeX() << " x " << sdf.sizeY() << " voxel " << i << " " << j << " " << k;
        }
      }
    }
  }
}

TEST(SignedDistanceField, SubBoxMatchesBruteForceOverTheCellsInTheBox) {
  std::mt19937 rng(7);
  GridGeometry grid;
  grid.resolution = 0.04;
  grid.rows = 20;
  grid.cols = 16;
  const Layer h = randomHeights(grid.rows, grid.cols, rng);
  SignedDistanceField sdf;
  // Box covering cell centres of rows 5..12, cols 3..9.
  sdf.build(grid, h, Eigen::Vector3d(0.2, 0.12, 0.0), Eigen::Vector3d(0.52, 0.39, 0.6));
  ASSERT_EQ(sdf.sizeX(), 8);
  ASSERT_EQ(sdf.sizeY(), 7);
  GridGeometry sub = grid;
  sub.rows = 8;
  sub.cols = 7;
  sub.origin = grid.origin + grid.resolution * Eigen::Vector2d(5, 3);
  const Layer subHeights = h.block(5, 3, 8, 7);
  for (int k = 0; k < sdf.sizeZ(); ++k) {
    for (int i = 0; i < sdf.sizeX(); ++i) {
      for (int j = 0; j < sdf.sizeY(); ++j) {
        EXPECT_NEAR(sdf.voxelValue(i, j, k),
                    bruteForceSignedDistance(sub, subHeights, sdf.voxelCenter(i, j, k)), 1e-6);
      }
    }
  }
}

TEST(SignedDistanceField, GradientMatchesFiniteDifferencesAndVoxelsMatchCentralDifferences) {
  std::mt19937 rng(9);
  GridGeometry grid;
  grid.resolution = 0.04;
  grid.rows = 12;
  grid.cols = 10;
  const Layer h = randomHeights(grid.rows, grid.cols, rng);
  SignedDistanceField sdf;
  sdf.build(grid, h, Eigen::Vector3d(-1, -1, -0.1), Eigen::Vector3d(1, 1, 0.7));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double eps = 1e-6;
  for (int sample = 0; sample < 2000; ++sample) {
    // Random point away from voxel faces (where the trilinear gradient jumps).
    Eigen::Vector3d cell(u(rng) * (sdf.sizeX() - 1), u(rng) * (sdf.sizeY() - 1),
                         u(rng) * (sdf.sizeZ() - 1));
    for (int a = 0; a < 3; ++a) {
      const double frac = cell[a] - std::floor(cell[a]);
      cell[a] = std::floor(cell[a]) + 0.01 + 0.98 * frac;
    }
    const Eigen::Vector3d p = sdf.voxelCenter(0, 0, 0) + sdf.resolution() * cell;
    Eigen::Vector3d gradient;
    const double value = sdf.valueAndGradient(p, gradient);
    EXPECT_DOUBLE_EQ(value, sdf.value(p));
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step[a] = eps;
      const double fd = (sdf.value(p + step) - sdf.value(p - step)) / (2 * eps);
      EXPECT_NEAR(gradient[a], fd, 1e-6) << "axis " << a;
    }
  }
  // Stored voxel gradients: central differences of the brute-force distance.
  const auto reference = [&](int i, int j, int k) {
    return bruteForceSignedDistance(grid, h, sdf.voxelCenter(i, j, k));
  };
  for (int k = 1; k + 1 < sdf.sizeZ(); k += 3) {
    for (int i = 1; i + 1 < sdf.sizeX(); ++i) {
      for (int j = 1; j + 1 < sdf.sizeY(); ++j) {
        const Eigen::Vector3f g = sdf.voxelGradient(i, j, k);
        const double r2 = 2 * sdf.resolution();
        EXPECT_NEAR(g.x(), (reference(i + 1, j, k) - reference(i - 1, j, k)) / r2, 1e-4);
        EXPECT_NEAR(g.y(), (reference(i, j + 1, k) - reference(i, j - 1, k)) / r2, 1e-4);
        EXPECT_NEAR(g.z(), (reference(i, j, k + 1) - reference(i, j, k - 1)) / r2, 1e-4);
      }
    }
  }
}

TEST(SignedDistanceField, FlatGroundIsHeightAboveIt) {
  GridGeometry grid;
  grid.resolution = 0.05;
  grid.rows = grid.cols = 10;
  const Layer h = Layer::Constant(10, 10, 0.3F);
  SignedDistanceField sdf;
  sdf.build(grid, h, Eigen::Vector3d(0, 0, 0.0), Eigen::Vector3d(0.5, 0.5, 1.0));
  Eigen::Vector3d g;
  EXPECT_NEAR(sdf.valueAndGradient(Eigen::Vector3d(0.23, 0.27, 0.71), g), 0.41, 1e-6);
  EXPECT_NEAR((g - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-6);
  EXPECT_NEAR(sdf.value(Eigen::Vector3d(0.23, 0.27, 0.1)), -0.2, 1e-6);
}

TEST(SignedDistanceField, BadInputIsAClearError) {
  GridGeometry grid;
  grid.resolution = 0.05;
  grid.rows = grid.cols = 4;
  SignedDistanceField sdf;
  EXPECT_THROW(sdf.value(Eigen::Vector3d::Zero()), std::logic_error);
  const Layer nan = Layer::Constant(4, 4, std::numeric_limits<float>::quiet_NaN());
  EXPECT_THROW(sdf.build(grid, nan, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)),
               std::invalid_argument);
  const Layer h = Layer::Zero(4, 4);
  EXPECT_THROW(sdf.build(grid, h, Eigen::Vector3d(5, 5, 0), Eigen::Vector3d(6, 6, 1)),
               std::invalid_argument);
  EXPECT_THROW(sdf.build(grid, h, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 1, 0)),
               std::invalid_argument);
  grid.resolution = 0.0;
  EXPECT_THROW(sdf.build(grid, h, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)),
               std::invalid_argument);
}

/// Terrain-like heights: steps, a ramp, noise and a few cells without data (NaN).
Layer steppedHeights(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
  std::uniform_int_distribution<int> pick(0, rows * cols - 1);
  Layer h(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const double step = 0.15 * ((i / 6 + j / 9) % 4);
      const double ramp = j > cols / 2 ? 0.02 * (j - cols / 2) : 0.0;
      h(i, j) = static_cast<float>(step + ramp + noise(rng));
    }
  }
  for (int n = 0; n < 12; ++n) {
    h.data()[pick(rng)] = std::numeric_limits<float>::quiet_NaN();
  }
  return h;
}

bool sameBits(float a, float b) {
  return std::memcmp(&a, &b, sizeof(float)) == 0;
}

/// Number of voxels whose value or gradient differs in any bit between a and b.
int differingVoxels(const SignedDistanceField& a, const SignedDistanceField& b) {
  int differing = 0;
  for (int k = 0; k < a.sizeZ(); ++k) {
    for (int i = 0; i < a.sizeX(); ++i) {
      for (int j = 0; j < a.sizeY(); ++j) {
        const Eigen::Vector3f ga = a.voxelGradient(i, j, k);
        const Eigen::Vector3f gb = b.voxelGradient(i, j, k);
        const bool same = sameBits(a.voxelValue(i, j, k), b.voxelValue(i, j, k)) &&
                          sameBits(ga.x(), gb.x()) && sameBits(ga.y(), gb.y()) &&
                          sameBits(ga.z(), gb.z());
        differing += same ? 0 : 1;
      }
    }
  }
  return differing;
}

TEST(SignedDistanceField, ParallelBuildEqualsSerialBuildBitForBit) {
  std::mt19937 rng(3);
  GridGeometry grid;
  grid.resolution = 0.04;
  grid.rows = 47;
  grid.cols = 53;
  SignedDistanceField serial;
  serial.setBuildThreads(1);
  SignedDistanceField twoThreads;  // default: 2
  SignedDistanceField threeThreads;
  threeThreads.setBuildThreads(3);
  ASSERT_EQ(twoThreads.buildThreads(), 2);
  // Several maps and boxes through the same objects: kept workers and scratch are reused.
  for (int trial = 0; trial < 3; ++trial) {
    const Layer h = steppedHeights(grid.rows, grid.cols, rng);
    const Eigen::Vector3d boxMin(0.1 + 0.2 * trial, 0.05, -0.3 + 0.1 * trial);
    const Eigen::Vector3d boxMax(1.8, 2.0 - 0.3 * trial, 1.1);
    serial.build(grid, h, boxMin, boxMax);
    twoThreads.build(grid, h, boxMin, boxMax);
    threeThreads.build(grid, h, boxMin, boxMax);
    ASSERT_GT(serial.voxelCount(), 10000);
    ASSERT_EQ(twoThreads.voxelCount(), serial.voxelCount());
    ASSERT_EQ(threeThreads.voxelCount(), serial.voxelCount());
    EXPECT_EQ(differingVoxels(serial, twoThreads), 0) << "trial " << trial;
    EXPECT_EQ(differingVoxels(serial, threeThreads), 0) << "trial " << trial;
  }
}

TEST(SignedDistanceField, SerialAndParallelBuildsMatchBruteForceOnASteppedMap) {
  std::mt19937 rng(11);
  GridGeometry grid;
  grid.resolution = 0.04;
  grid.rows = 14;
  grid.cols = 19;
  const Layer h = steppedHeights(grid.rows, grid.cols, rng);
  for (int threads : {1, 2}) {
    SignedDistanceField sdf;
    sdf.setBuildThreads(threads);
    sdf.build(grid, h, Eigen::Vector3d(-1, -1, -0.2), Eigen::Vector3d(2, 2, 0.9));
    // NaN cells are the lowest height of the box (build's contract).
    const float lowest = h.unaryExpr([](float v) { return std::isnan(v) ? 1e9F : v; }).minCoeff();
    const Layer filled = h.unaryExpr([lowest](float v) { return std::isnan(v) ? lowest : v; });
    const BruteForceComparison c = compareWithBruteForce(sdf, grid, filled);
    EXPECT_LE(c.worst, 1e-6) << threads << " thread(s)";
    EXPECT_GT(c.negative, 0);
  }
}

TEST(SignedDistanceField, RebuildOfTheSameSizeAllocatesNothing) {
  std::mt19937 rng(5);
  GridGeometry grid;
  grid.resolution = 0.04;
  grid.rows = 30;
  grid.cols = 30;
  const Layer first = steppedHeights(grid.rows, grid.cols, rng);
  const Layer second = steppedHeights(grid.rows, grid.cols, rng);
  for (int threads : {1, 2}) {
    SignedDistanceField sdf;
    sdf.setBuildThreads(threads);
    const Eigen::Vector3d boxMin(0.0, 0.0, -0.2), boxMax(1.2, 1.2, 0.8);
    sdf.build(grid, first, boxMin, boxMax);  // sizes the scratch, starts the workers
    const long before = allocations.load();
    sdf.build(grid, second, boxMin, boxMax);
    sdf.build(grid, first, boxMin, boxMax);
    EXPECT_EQ(allocations.load() - before, 0) << threads << " thread(s)";
  }
}

TEST(SignedDistanceField, CopiesBuildOnTheirOwnAndThreadCountIsChecked) {
  std::mt19937 rng(8);
  GridGeometry grid;
  grid.resolution = 0.05;
  grid.rows = grid.cols = 12;
  const Layer h = randomHeights(grid.rows, grid.cols, rng);
  SignedDistanceField original;
  original.build(grid, h, Eigen::Vector3d(0, 0, -0.1), Eigen::Vector3d(0.6, 0.6, 0.7));
  SignedDistanceField copy = original;
  EXPECT_EQ(differingVoxels(original, copy), 0);
  copy.build(grid, h, Eigen::Vector3d(0, 0, -0.1), Eigen::Vector3d(0.6, 0.6, 0.7));
  EXPECT_EQ(differingVoxels(original, copy), 0);
  EXPECT_THROW(original.setBuildThreads(0), std::invalid_argument);
  EXPECT_THROW(original.setBuildThreads(100), std::invalid_argument);
}

TEST(InflateNonSteppable, RaisesAndDilatesByOneCell) {
  Layer h = Layer::Zero(5, 5);
  Layer s = Layer::Ones(5, 5);
  h(2, 2) = 0.3F;
  s(2, 2) = 0.0F;
  Layer out;
  inflateNonSteppable(h, s, 0.02F, out);
  EXPECT_FLOAT_EQ(out(2, 2), 0.32F);
  EXPECT_FLOAT_EQ(out(1, 1), 0.32F);
  EXPECT_FLOAT_EQ(out(3, 2), 0.32F);
  EXPECT_FLOAT_EQ(out(0, 0), 0.0F);
  EXPECT_FLOAT_EQ(out(4, 2), 0.0F);
}

}  // namespace
