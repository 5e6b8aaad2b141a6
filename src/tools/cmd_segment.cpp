// `pmpc segment`: the perception pipeline of section 6.3 on a PNG terrain; region count,
// steppable fraction and per-stage timings; optionally every region as JSON.

#include <fstream>
#include <string>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perceptive_mpc/config/config_node.h"
#include "perceptive_mpc/pmpc_paths.h"
#include "pmpc_perception/png_terrain.h"
#include "pmpc_perception/terrain_model.h"

namespace {

using namespace pmpc::perception;

nlohmann::json ringToWorld(const PlanarRegion& region, const Polygon2d& ring) {
  nlohmann::json points = nlohmann::json::array();
  for (const Eigen::Vector2d& p : ring) {
    const Eigen::Vector3d w = region.toWorld(p);
    points.push_back({w.x(), w.y(), w.z()});
  }
  return points;
}

nlohmann::json boundaryToJson(const PlanarRegion& region, const PolygonWithHoles& boundary) {
  nlohmann::json holes = nlohmann::json::array();
  for (const Polygon2d& hole : boundary.holes) {
    holes.push_back(ringToWorld(region, hole));
  }
  return {{"outer", ringToWorld(region, boundary.outer)}, {"holes", holes}};
}

void writeRegions(const std::string& path, const TerrainModel& model) {
  nlohmann::json regions = nlohmann::json::array();
  for (const PlanarRegion& r : model.regions) {
    regions.push_back({{"normal", {r.normal.x(), r.normal.y(), r.normal.z()}},
                       {"offset", r.offset},
                       {"normal_std_m", r.normalStdDev},
                       {"cell_count", r.cellCount},
                       {"boundary", boundaryToJson(r, r.boundary)},
                       {"shrunk_boundary", boundaryToJson(r, r.shrunkBoundary)},
                       {"margin_applied", r.marginApplied}});
  }
  const nlohmann::json document = {
      {"frame", "world; plane: normal . p = offset; polygons [x, y, z] in metres"},
      {"resolution", model.grid.resolution},
      {"regions", regions}};
  std::ofstream out(path);
  if (!out) {
    throw std::runtime_error("segment: cannot write '" + path + "'");
  }
  out << document.dump(1) << "\n";
}

int runSegment(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser(
      "segment",
      "Runs the perception pipeline (inpaint, median, steppability, plane segmentation, torso "
      "layer) on a PNG terrain (rows = x, alpha < 50% = no data) and reports region count, "
      "steppable fraction and per-stage timings over the repeats.");
  parser.addString("terrain",
                   std::string(pmpc::paths::kSourceDir) + "/test/perception/data/terrain.png",
                   "PNG height map (8/16-bit grey or RGBA)");
  parser.addDouble("resolution", 0.04, "m/px", "cell size of the PNG");
  parser.addDouble("height-scale", 1.0, "m", "height of full-scale grey");
  parser.addVector("submap", "", "m", "cx,cy,w,h: only this box of the map (default: whole map)");
  parser.addDouble("noise-std", 0.0, "m", "Gaussian height noise added before processing");
  parser.addInt("seed", 1, "", "seed of the height noise");
  parser.addInt("repeats", 20, "", "timed pipeline runs");
  parser.addString("config", pmpc::config::configPath("perception.yaml"),
                   "perception parameters (YAML)");
  parser.addString("out", "", "write every region to this JSON file (default: none)");
  if (!parser.parse(args)) {
    return 0;
  }
  const double resolution = parser.getDouble("resolution");
  if (!(resolution > 0.0)) {
    throw pmpc::cli::UsageError("--resolution must be > 0 [m/px]");
  }
  const int repeats = parser.getInt("repeats");
  if (repeats < 1) {
    throw pmpc::cli::UsageError("--repeats must be >= 1");
  }
  const PerceptionParams params = loadPerceptionParams(parser.getString("config"));
  ElevationMap map = loadElevationMapFromPng(parser.getString("terrain"), resolution,
                                             parser.getDouble("height-scale"));
  if (parser.given("submap")) {
    const Eigen::VectorXd box = parser.getVector("submap", 4);
    if (box(2) <= 0.0 || box(3) <= 0.0) {
      throw pmpc::cli::UsageError("--submap width and height must be > 0 [m]");
    }
    try {
      map = extractSubmap(map, box.head<2>(), box.tail<2>());
    } catch (const std::invalid_argument& e) {
      throw pmpc::cli::UsageError(std::string("--submap: ") + e.what());
    }
  }
  addHeightNoise(map, parser.getDouble("noise-std"), static_cast<unsigned>(parser.getInt("seed")));
  pmpc::cli::progress("segment", std::to_string(map.geometry.rows) + " x " +
                                     std::to_string(map.geometry.cols) + " cells, " +
                                     std::to_string(repeats) + " runs");
  PipelineTimingSeries series;
  TerrainModelPtr model;
  for (int run = 0; run < repeats; ++run) {
    PipelineTimings timings;
    model = buildTerrainModel(map, params, std::nullopt, &timings);
    series.add(timings);
  }
  nlohmann::json stages;
  for (const auto& [name, times] : series.stages) {
    if (name != "sdf") {  // no SDF box here
      stages[name] = pmpc::cli::toJson(pmpc::cli::summarizeTimings(times));
    }
  }
  int steppable = 0;
  int withData = 0;
  for (Eigen::Index k = 0; k < model->steppability.size(); ++k) {
    steppable += model->steppability.data()[k] > 0.5F ? 1 : 0;
    withData += std::isfinite(map.height.data()[k]) ? 1 : 0;
  }
  int holes = 0;
  int margins = 0;
  for (const PlanarRegion& r : model->regions) {
    holes += static_cast<int>(r.boundary.holes.size());
    margins += r.marginApplied ? 1 : 0;
  }
  nlohmann::json result = {
      {"terrain", parser.getString("terrain")},
      {"rows", map.geometry.rows},
      {"cols", map.geometry.cols},
      {"cells_with_data", withData},
      {"regions", model->regions.size()},
      {"holes", holes},
      {"regions_with_margin", margins},
      {"steppable_fraction", model->steppability.size() > 0
                                 ? double(steppable) / double(model->steppability.size())
                                 : 0.0},
      {"stages", stages},
      {"median_ms", stages["total"]["median_ms"]}};
  if (!parser.getString("out").empty()) {
    writeRegions(parser.getString("out"), *model);
    result["regions_file"] = parser.getString("out");
  }
  pmpc::cli::printResult(result);
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("segment", "perception pipeline on a PNG terrain: planar regions + timings",
                      runSegment);
