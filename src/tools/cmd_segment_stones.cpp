// `pmpc segment stones`: the perception oracle of the stepping stones (issue 9). The simulated
// depth sensors are carried along the walking path of `pmpc scenario stepping_stones` (or along
// the base poses of a recorded scenario log) through the closed loop's perception pipeline, and
// the terrain model is compared with the scene's true stone faces: is every stone near the robot
// its own region, with a foothold polygon inside its top face, and does no region bridge a gap?

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perception_walk/stones_perception_walk.h"
#include "perceptive_mpc/config/config_node.h"
#include "pmpc_sim/sim_config_loader.h"
#include "pmpc_sim/terrain_generators.h"
#include "scenario/scenario_definition.h"

namespace {

using namespace pmpc;
using perception_walk::WalkReport;

std::vector<int> parseSeeds(const std::string& text) {
  std::vector<int> seeds;
  std::size_t pos = 0;
  try {
    while (pos < text.size()) {
      const std::size_t comma = std::min(text.find(',', pos), text.size());
      const std::string item = text.substr(pos, comma - pos);
      const std::size_t dash = item.find('-', 1);
      const int first = std::stoi(item.substr(0, dash));
      const int last = dash == std::string::npos ? first : std::stoi(item.substr(dash + 1));
      if (first < 0 || last < first || last - first > 1000) {
        throw std::invalid_argument(item);
      }
      for (int s = first; s <= last; ++s) {
        seeds.push_back(s);
      }
      pos = comma + 1;
    }
  } catch (const std::exception&) {
    throw cli::UsageError("--seeds: expected seeds like 1, 0-9 or 0,3,5; got '" + text + "'");
  }
  if (seeds.empty()) {
    throw cli::UsageError("--seeds: no seed given");
  }
  return seeds;
}

nlohmann::json faceJson(const perception::TrueFace& face, int index) {
  const Eigen::Vector2d c = face.center();
  return {{"face", index}, {"center_m", {c.x(), c.y()}}, {"height_m", face.height}};
}

nlohmann::json layerJson(const perception::Layer& layer) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < layer.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < layer.cols(); ++c) {
      const float v = layer(r, c);
      row.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
    }
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json ringJson(const perception::PlanarRegion& region, const perception::Polygon2d& ring) {
  nlohmann::json points = nlohmann::json::array();
  for (const Eigen::Vector2d& p : ring) {
    const Eigen::Vector3d w = region.toWorld(p);
    points.push_back({w.x(), w.y(), w.z()});
  }
  return points;
}

/// Debug view of one terrain model: grid, layers (row = x), regions in world coordinates.
void writeModel(const std::string& path, double time, const perception::ElevationMap& map,
                const perception::TerrainModel& model,
                const std::vector<perception::TrueFace>& faces) {
  nlohmann::json regions = nlohmann::json::array();
  for (const perception::PlanarRegion& r : model.regions) {
    regions.push_back({{"normal", {r.normal.x(), r.normal.y(), r.normal.z()}},
                       {"cells", r.cellCount},
                       {"outer", ringJson(r, r.boundary.outer)},
                       {"shrunk_outer", ringJson(r, r.shrunkBoundary.outer)},
                       {"margin_applied", r.marginApplied}});
  }
  nlohmann::json trueFaces = nlohmann::json::array();
  for (const perception::TrueFace& f : faces) {
    trueFaces.push_back(
        {{"min", {f.min.x(), f.min.y()}}, {"max", {f.max.x(), f.max.y()}}, {"height", f.height}});
  }
  const nlohmann::json document = {{"time_s", time},
                                   {"origin", {model.grid.origin.x(), model.grid.origin.y()}},
                                   {"resolution", model.grid.resolution},
                                   {"fused", layerJson(map.height)},
                                   {"elevation", layerJson(model.elevation)},
                                   {"steppability", layerJson(model.steppability)},
                                   {"labels", layerJson(model.regionLabels)},
                                   {"regions", regions},
                                   {"faces", trueFaces}};
  std::ofstream out(path);
  if (!out) {
    throw std::runtime_error("segment stones: cannot write '" + path + "'");
  }
  out << document.dump() << "\n";
}

/// Per-seed summary: stones checked, stones ok at every evaluation, failures by kind, the
/// failing stones with their first failure.
nlohmann::json summarize(const WalkReport& report, int seed, bool allSamples,
                         const perception::RegionAccuracyParams& accuracy) {
  const double minCoverage = accuracy.minCoverage;
  const double maxGapArea = accuracy.maxGapArea;
  const double maxOutside = accuracy.maxFootholdOutside;
  struct StoneStats {
    int samples = 0;
    int failed = 0;
    double minCoverage = 1.0;
    double maxFootholdOutside = -1.0;
    std::string firstFailure;
    double firstFailureTime = 0.0;
  };
  std::map<int, StoneStats> stones;
  std::map<std::string, int> failureKinds;
  // Every check on its own (failureKinds counts only the first failed check of a sample).
  std::map<std::string, int> checks = {{"no_region", 0},       {"coverage", 0},
                                       {"bridge", 0},          {"gap", 0},
                                       {"foothold_region", 0}, {"foothold_outside", 0}};
  double maxFootholdOutside = -1.0;
  nlohmann::json samples = nlohmann::json::array();
  for (const auto& sample : report.samples) {
    const perception::FaceAccuracy& a = sample.accuracy;
    StoneStats& s = stones[a.face];
    ++s.samples;
    s.minCoverage = std::min(s.minCoverage, a.coverage);
    if (std::isfinite(a.footholdOutside)) {
      s.maxFootholdOutside = std::max(s.maxFootholdOutside, a.footholdOutside);
      maxFootholdOutside = std::max(maxFootholdOutside, a.footholdOutside);
    }
    checks["no_region"] += a.dominantRegion < 0 ? 1 : 0;
    checks["coverage"] += a.dominantRegion >= 0 && a.coverage < minCoverage ? 1 : 0;
    checks["bridge"] += a.dominantTouchesOther ? 1 : 0;
    checks["gap"] += a.dominantGapArea > maxGapArea ? 1 : 0;
    checks["foothold_region"] += a.footholdRegion != a.dominantRegion ? 1 : 0;
    checks["foothold_outside"] += a.footholdOutside > maxOutside ? 1 : 0;
    if (!a.ok()) {
      ++s.failed;
      ++failureKinds[a.failure];
      if (s.firstFailure.empty()) {
        s.firstFailure = a.failure + (a.detail.empty() ? "" : ": " + a.detail);
        s.firstFailureTime = sample.time;
      }
    }
    if (allSamples) {
      samples.push_back({{"time_s", sample.time},
                         {"base_x_m", sample.baseX},
                         {"face", a.face},
                         {"coverage", a.coverage},
                         {"dominant_coverage", a.dominantCoverage},
                         {"regions_covering", a.regionsCovering},
                         {"foothold_outside_m", a.footholdOutside},
                         {"failure", a.failure},
                         {"detail", a.detail}});
    }
  }
  int ok = 0;
  int okSamples = 0;
  nlohmann::json failing = nlohmann::json::array();
  for (const auto& [face, s] : stones) {
    okSamples += s.samples - s.failed;
    if (s.failed == 0) {
      ++ok;
      continue;
    }
    nlohmann::json entry = faceJson(report.faces[static_cast<std::size_t>(face)], face);
    entry["samples"] = s.samples;
    entry["failed"] = s.failed;
    entry["min_coverage"] = s.minCoverage;
    entry["max_foothold_outside_cm"] = 100.0 * s.maxFootholdOutside;
    entry["first_failure"] = s.firstFailure;
    entry["first_failure_time_s"] = s.firstFailureTime;
    failing.push_back(entry);
  }
  std::set<int> bridgingFaces;
  for (const auto& bridge : report.bridges) {
    bridgingFaces.insert(bridge.region.mainFace);
  }
  nlohmann::json out = {{"seed", seed},
                        {"evaluations", report.evaluations},
                        {"stones_checked", stones.size()},
                        {"stones_ok", ok},
                        {"stone_samples", report.samples.size()},
                        {"ok_samples", okSamples},
                        {"first_failures", failureKinds},
                        {"checks_failed", checks},
                        {"bridge_samples", report.bridges.size()},
                        {"max_foothold_outside_cm", 100.0 * maxFootholdOutside},
                        {"failing_stones", failing}};
  if (allSamples) {
    out["samples"] = samples;
  }
  return out;
}

int runSegmentStones(const std::vector<std::string>& args) {
  cli::ArgParser parser(
      "segment stones",
      "Perception oracle of the stepping stones: the simulated depth sensors (config/sim.yaml) "
      "walk the path of `pmpc scenario stepping_stones` (2 m start platform) through the closed "
      "loop's perception pipeline; every --eval-period the terrain model is compared with the "
      "true top faces of the stones in the window around the base. A stone passes if exactly one "
      "region covers >= --min-coverage of it, that region reaches into no other face and does not "
      "lie over a gap, and the convex foothold polygon grown from the stone's centre stays on it "
      "within --max-outside of the face.");
  parser.addString("seeds", "1", "scene seeds: 1, 0-9 or 0,3,5");
  parser.addDouble("distance", 0.0, "m", "walked distance (0: to the end platform's middle)");
  parser.addDouble("speed", 0.25, "m/s", "walking speed");
  parser.addDouble("base-height", 0.55, "m", "base above the start platform");
  parser.addDouble("stand-time", 1.5, "s", "standing before walking");
  parser.addString("base-log", "",
                   "replay the base poses of this `pmpc scenario --log` CSV instead (one seed)");
  parser.addDouble("eval-period", 0.25, "s", "terrain model compared every this much time");
  parser.addDouble("window-behind", 0.5, "m", "stones checked from this far behind the base");
  parser.addDouble("window-ahead", 0.8, "m", "stones checked up to this far ahead of the base");
  parser.addDouble("min-coverage", 0.5, "", "fraction of a stone covered by its one region");
  parser.addDouble("edge-tolerance", 0.02, "m",
                   "boundary reaching this far into another face bridges; shrunk boundary this "
                   "far outside every face lies over a gap");
  parser.addDouble("max-outside", 0.01, "m", "foothold polygon vertices outside the true face");
  parser.addString("config", config::configPath("perception.yaml"), "perception parameters");
  parser.addString("sim-config", "", "sim.yaml with the depth sensors (default config/sim.yaml)");
  parser.addString("out", "", "write every stone sample of every seed to this JSON file");
  parser.addString("dump", "",
                   "write the terrain model of the first seed at --dump-at to this JSON file "
                   "(layers, regions, true faces)");
  parser.addDouble("dump-at", 0.0, "s",
                   "time of the dumped terrain model (first evaluation after)");
  if (!parser.parse(args)) {
    return 0;
  }
  const std::vector<int> seeds = parseSeeds(parser.getString("seeds"));
  const std::string baseLog = parser.getString("base-log");
  if (!baseLog.empty() && seeds.size() != 1) {
    throw cli::UsageError("--base-log replays one run: give exactly one seed");
  }
  perception_walk::WalkSettings walk;
  walk.speed = parser.getDouble("speed");
  walk.baseHeight = parser.getDouble("base-height");
  walk.standTime = parser.getDouble("stand-time");
  walk.distance = parser.getDouble("distance");
  walk.evaluationPeriod = parser.getDouble("eval-period");
  walk.windowBehind = parser.getDouble("window-behind");
  walk.windowAhead = parser.getDouble("window-ahead");
  if (!(walk.speed > 0.0) || !(walk.distance >= 0.0) || !(walk.standTime >= 0.0) ||
      !(walk.evaluationPeriod > 0.0)) {
    throw cli::UsageError("--speed and --eval-period must be > 0, --distance, --stand-time >= 0");
  }
  perception::RegionAccuracyParams accuracy;
  accuracy.minCoverage = parser.getDouble("min-coverage");
  accuracy.edgeTolerance = parser.getDouble("edge-tolerance");
  accuracy.maxFootholdOutside = parser.getDouble("max-outside");
  const perception::PerceptionParams params =
      perception::loadPerceptionParams(parser.getString("config"));
  const sim::SimSettings simSettings = sim::loadSimSettings(parser.getString("sim-config"));
  if (simSettings.sim.depthSensors.empty()) {
    throw std::runtime_error("segment stones: the sim config has no depth sensors");
  }

  nlohmann::json perSeed = nlohmann::json::array();
  nlohmann::json everySample = nlohmann::json::array();
  std::map<std::string, std::vector<double>> stageTimes;
  int stonesChecked = 0;
  int stonesOk = 0;
  long stoneSamples = 0;
  long okSamples = 0;
  long bridgeSamples = 0;
  for (const int seed : seeds) {
    sim::SteppingStonesParams stones;
    stones.platformLength = scenario::kSteppingStonesPlatformLength;
    const sim::TerrainScene scene = sim::makeSteppingStones(stones, static_cast<unsigned>(seed));
    const auto path = baseLog.empty() ? perception_walk::straightWalk(scene, walk)
                                      : perception_walk::readScenarioLog(baseLog);
    cli::progress("segment stones", "seed " + std::to_string(seed) + ": " +
                                        std::to_string(path.size()) + " base poses");
    bool dumped = seed != seeds.front() || parser.getString("dump").empty();
    const auto dump = [&](double time, const perception::ElevationMap& map,
                          const perception::TerrainModel& model) {
      if (!dumped && time + 1e-9 >= parser.getDouble("dump-at")) {
        writeModel(parser.getString("dump"), time, map, model, perception_walk::trueFaces(scene));
        dumped = true;
      }
    };
    const WalkReport report = perception_walk::runPerceptionWalk(
        scene, simSettings.sim.depthSensors, params, path, walk, accuracy,
        [seed](const std::string& m) {
          cli::progress("segment stones", "seed " + std::to_string(seed) + ", " + m);
        },
        dump);
    for (const auto& [name, times] : report.timings.stages) {
      stageTimes[name].insert(stageTimes[name].end(), times.begin(), times.end());
    }
    nlohmann::json summary = summarize(report, seed, !parser.getString("out").empty(), accuracy);
    if (summary.contains("samples")) {
      everySample.push_back({{"seed", seed}, {"samples", summary["samples"]}});
      summary.erase("samples");
    }
    stonesChecked += summary["stones_checked"].get<int>();
    stonesOk += summary["stones_ok"].get<int>();
    stoneSamples += summary["stone_samples"].get<long>();
    okSamples += summary["ok_samples"].get<long>();
    bridgeSamples += summary["bridge_samples"].get<long>();
    perSeed.push_back(summary);
  }
  if (!parser.getString("out").empty()) {
    std::ofstream out(parser.getString("out"));
    if (!out) {
      throw std::runtime_error("segment stones: cannot write '" + parser.getString("out") + "'");
    }
    out << everySample.dump(1) << "\n";
  }
  nlohmann::json pipeline;
  for (const auto& [name, times] : stageTimes) {
    if (name != "sdf") {  // no SDF box here
      pipeline[name] = cli::toJson(cli::summarizeTimings(times));
    }
  }
  pmpc::cli::printResult(
      {{"seeds", perSeed},
       {"stones_checked", stonesChecked},
       {"stones_ok", stonesOk},
       {"stone_samples", stoneSamples},
       {"ok_samples", okSamples},
       {"ok_fraction", stoneSamples > 0 ? double(okSamples) / stoneSamples : 0.0},
       {"bridge_samples", bridgeSamples},
       {"pipeline", pipeline}});
  return 0;
}

}  // namespace

PMPC_REGISTER_COMMAND("segment stones",
                      "perception oracle: stepping-stone regions from the simulated sensors vs the "
                      "true stone faces",
                      runSegmentStones);
