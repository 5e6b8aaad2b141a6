// `pmpc bench sdf`: build time of the SDF over ~1e5 voxels and time per value + gradient query.

#include <random>
#include <string>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/map_filters.h"
#include "pmpc_perception/png_terrain.h"
#include "pmpc_perception/signed_distance_field.h"

namespace {

using namespace pmpc::perception;

int runBenchSdf(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser(
      "bench sdf",
      "Times the SDF build (Appendix A) over an nxy x nxy x nz voxel box of "
      "a PNG terrain and the value + gradient query.");
  parser.addString("terrain",
                   std::string(pmpc::paths::kSourceDir) + "/test/perception/data/terrain.png",
                   "PNG height map");
  parser.addDouble("resolution", 0.04, "m/px", "cell size of the PNG (= voxel size)");
  parser.addDouble("height-scale", 1.0, "m", "height of full-scale grey");
  parser.addVector("center", "10,10", "m", "x,y of the box centre");
  parser.addInt("nxy", 50, "voxels", "box side in x and y");
  parser.addInt("nz", 40, "voxels", "box height");
  parser.addInt("repeats", 200, "", "timed builds");
  parser.addInt("queries", 1000000, "", "timed queries (batches of 10000)");
  parser.addInt("seed", 1, "", "seed of the query points");
  parser.addInt("threads", 2, "", "build threads (the caller included; z-layers in parallel)");
  if (!parser.parse(args)) {
    return 0;
  }
  const double r = parser.getDouble("resolution");
  const int nxy = parser.getInt("nxy");
  const int nz = parser.getInt("nz");
  const int repeats = parser.getInt("repeats");
  const int queries = parser.getInt("queries");
  const int threads = parser.getInt("threads");
  if (!(r > 0.0) || nxy < 1 || nz < 2 || repeats < 1 || queries < 10000 || threads < 1 ||
      threads > 8) {
    throw pmpc::cli::UsageError(
        "need --resolution > 0, --nxy >= 1, --nz >= 2, --repeats >= 1, --queries >= 10000, "
        "--threads in [1, 8]");
  }
  const ElevationMap map =
      loadElevationMapFromPng(parser.getString("terrain"), r, parser.getDouble("height-scale"));
  Layer filled = map.height;
  inpaintWithBorderMinimum(filled);
  const Eigen::VectorXd c = parser.getVector("center", 2);
  double ground = map.heightAt(c(0), c(1));
  ground = std::isfinite(ground) ? ground : 0.0;
  // Box edges on cell borders: exactly nxy x nxy cell centres inside, nz layers.
  const Eigen::Vector3d boxMin(c(0) - 0.5 * nxy * r, c(1) - 0.5 * nxy * r, ground - 0.3);
  const Eigen::Vector3d boxMax(boxMin.x() + nxy * r - 1e-6, boxMin.y() + nxy * r - 1e-6,
                               boxMin.z() + (nz - 1) * r + 1e-6);
  SignedDistanceField sdf;
  sdf.setBuildThreads(threads);
  pmpc::cli::progress("bench sdf", "timing " + std::to_string(repeats) + " builds");
  const auto build =
      pmpc::cli::timeRepeated(3, repeats, [&] { sdf.build(map.geometry, filled, boxMin, boxMax); });

  std::mt19937 rng(static_cast<unsigned>(parser.getInt("seed")));
  constexpr int kBatch = 10000;
  std::vector<Eigen::Vector3d> points(kBatch);
  const Eigen::Vector3d lo = sdf.voxelCenter(0, 0, 0);
  const Eigen::Vector3d hi = sdf.voxelCenter(sdf.sizeX() - 1, sdf.sizeY() - 1, sdf.sizeZ() - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (Eigen::Vector3d& p : points) {
    p = lo + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
  }
  double checksum = 0.0;
  pmpc::cli::progress("bench sdf", "timing " + std::to_string(queries) + " queries");
  const auto batches = pmpc::cli::timeRepeated(1, queries / kBatch, [&] {
    Eigen::Vector3d gradient;
    for (const Eigen::Vector3d& p : points) {
      checksum += sdf.valueAndGradient(p, gradient) + gradient.z();
    }
  });
  pmpc::cli::TimingStats perQuery = batches;
  for (double* v :
       {&perQuery.medianMs, &perQuery.p99Ms, &perQuery.minMs, &perQuery.maxMs, &perQuery.meanMs}) {
    *v /= kBatch;
  }
  nlohmann::json result = {{"voxels", sdf.voxelCount()},
                           {"threads", threads},
                           {"size", {sdf.sizeX(), sdf.sizeY(), sdf.sizeZ()}},
                           {"build", pmpc::cli::toJson(build)},
                           {"query_per_call", pmpc::cli::toJson(perQuery)},
                           {"median_ms", build.medianMs},
                           {"query_median_ns", perQuery.medianMs * 1e6},
                           {"checksum", checksum},
                           {"goals", {{"build_median_ms", 1.0}, {"query_median_ns", 30.0}}}};
  pmpc::cli::printResult(result);
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("bench sdf", "time the SDF build over ~1e5 voxels and its queries",
                      runBenchSdf);
