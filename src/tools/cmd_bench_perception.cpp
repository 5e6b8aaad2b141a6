// `pmpc bench perception`: per-stage timings of the perception pipeline on a 3x3 m submap and on
// the whole terrain, plus the SDF over a box of the size the MPC asks for.

#include <random>
#include <string>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/convex_region.h"
#include "pmpc_perception/png_terrain.h"
#include "pmpc_perception/terrain_model.h"

namespace {

using namespace pmpc::perception;

/// Runs the pipeline `repeats` times (after one warm-up) and returns per-stage statistics.
nlohmann::json timePipeline(const ElevationMap& map, const PerceptionParams& params,
                            const std::optional<AlignedBox>& box, int repeats,
                            std::size_t* regionCount) {
  PipelineTimingSeries series;
  for (int run = -1; run < repeats; ++run) {  // run -1: untimed warm-up
    PipelineTimings timings;
    const TerrainModelPtr model = buildTerrainModel(map, params, box, &timings);
    *regionCount = model->regions.size();
    if (run >= 0) {
      series.add(timings);
    }
  }
  nlohmann::json stages;
  for (const auto& [name, times] : series.stages) {
    stages[name] = pmpc::cli::toJson(pmpc::cli::summarizeTimings(times));
  }
  return stages;
}

int runBenchPerception(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser(
      "bench perception",
      "Times the perception pipeline (inpaint, median, steppability, segmentation, torso layer, "
      "SDF) on a submap of a PNG terrain and on the whole terrain.");
  parser.addString("terrain",
                   std::string(pmpc::paths::kSourceDir) + "/test/perception/data/terrain.png",
                   "PNG height map");
  parser.addDouble("resolution", 0.04, "m/px", "cell size of the PNG");
  parser.addDouble("height-scale", 1.0, "m", "height of full-scale grey");
  parser.addVector("submap", "10,10,3,3", "m", "cx,cy,w,h of the submap");
  parser.addVector("sdf-box", "1.5,1.5,1.0", "m", "size of the SDF box around the submap centre");
  parser.addInt("repeats", 20, "", "timed runs per map");
  parser.addString("config", pmpc::config::configPath("perception.yaml"),
                   "perception parameters (YAML)");
  if (!parser.parse(args)) {
    return 0;
  }
  const int repeats = parser.getInt("repeats");
  if (repeats < 1) {
    throw pmpc::cli::UsageError("--repeats must be >= 1");
  }
  if (!(parser.getDouble("resolution") > 0.0)) {
    throw pmpc::cli::UsageError("--resolution must be > 0 [m/px]");
  }
  const Eigen::VectorXd submapBox = parser.getVector("submap", 4);
  const Eigen::VectorXd sdfSize = parser.getVector("sdf-box", 3);
  if (submapBox.tail<2>().minCoeff() <= 0.0 || sdfSize.minCoeff() <= 0.0) {
    throw pmpc::cli::UsageError("--submap and --sdf-box sizes must be > 0 [m]");
  }
  const PerceptionParams params = loadPerceptionParams(parser.getString("config"));
  const ElevationMap full =
      loadElevationMapFromPng(parser.getString("terrain"), parser.getDouble("resolution"),
                              parser.getDouble("height-scale"));
  ElevationMap submap;
  try {
    submap = extractSubmap(full, submapBox.head<2>(), submapBox.tail<2>());
  } catch (const std::invalid_argument& e) {
    throw pmpc::cli::UsageError(std::string("--submap: ") + e.what());
  }
  // SDF box: centred on the submap, from 0.3 m below the terrain at the centre upwards.
  const Eigen::Vector2d c = submapBox.head<2>();
  double ground = submap.heightAt(c.x(), c.y());
  ground = std::isfinite(ground) ? ground : 0.0;
  AlignedBox box;
  box.min = Eigen::Vector3d(c.x() - 0.5 * sdfSize(0), c.y() - 0.5 * sdfSize(1), ground - 0.3);
  box.max = box.min + sdfSize;

  std::size_t submapRegions = 0;
  std::size_t fullRegions = 0;
  pmpc::cli::progress("bench perception", "submap " + std::to_string(submap.geometry.rows) + " x " +
                                              std::to_string(submap.geometry.cols) + " cells");
  const nlohmann::json submapStages = timePipeline(submap, params, box, repeats, &submapRegions);
  pmpc::cli::progress("bench perception", "whole map " + std::to_string(full.geometry.rows) +
                                              " x " + std::to_string(full.geometry.cols) +
                                              " cells");
  const nlohmann::json fullStages =
      timePipeline(full, params, std::nullopt, std::max(1, repeats / 4), &fullRegions);

  // Foothold queries (6.13) + (6.21) on the whole terrain: projection + convex growth each.
  const TerrainModelPtr model = buildTerrainModel(full, params);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(full.geometry.origin.x(),
                                            full.geometry.origin.x() + full.geometry.lengthX());
  std::uniform_real_distribution<double> uy(full.geometry.origin.y(),
                                            full.geometry.origin.y() + full.geometry.lengthY());
  std::uniform_real_distribution<double> uz(0.0, 1.0);
  std::vector<Eigen::Vector3d> references(1000);
  for (Eigen::Vector3d& p : references) {
    p = Eigen::Vector3d(ux(rng), uy(rng), uz(rng) * parser.getDouble("height-scale"));
  }
  std::size_t next = 0;
  pmpc::cli::progress("bench perception", "1000 convex foothold region queries");
  const auto footholds = pmpc::cli::timeRepeated(10, static_cast<int>(references.size()), [&] {
    computeConvexFootholdRegion(model->regions, references[next++ % references.size()],
                                params.convexRegion);
  });
  nlohmann::json result = {{"submap",
                            {{"rows", submap.geometry.rows},
                             {"cols", submap.geometry.cols},
                             {"regions", submapRegions},
                             {"sdf_box_m", {sdfSize(0), sdfSize(1), sdfSize(2)}},
                             {"stages", submapStages}}},
                           {"full",
                            {{"rows", full.geometry.rows},
                             {"cols", full.geometry.cols},
                             {"regions", fullRegions},
                             {"stages", fullStages}}},
                           {"convex_region_query", pmpc::cli::toJson(footholds)},
                           {"submap_median_ms", submapStages["total"]["median_ms"]},
                           {"full_median_ms", fullStages["total"]["median_ms"]},
                           {"goals_ms", {{"submap_median_ms", 10.0}, {"full_median_ms", 150.0}}}};
  pmpc::cli::printResult(result);
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("bench perception",
                      "time the perception pipeline on a 3x3 m submap and the whole terrain",
                      runBenchPerception);
