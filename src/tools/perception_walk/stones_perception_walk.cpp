#include "perception_walk/stones_perception_walk.h"

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pmpc_sim/observation.h"
#include "pmpc_sim/random.h"
#include "pmpc_sim/ray_caster.h"
#include "scenario/perception_loop.h"

namespace pmpc::perception_walk {

std::vector<BasePoseSample> straightWalk(const sim::TerrainScene& scene,
                                         const WalkSettings& settings) {
  if (!(settings.speed > 0.0) || !(settings.controlPeriod > 0.0) || !(settings.standTime >= 0.0) ||
      !(settings.distance >= 0.0)) {
    throw std::invalid_argument(
        "straightWalk: speed and control period must be > 0, stand time and distance >= 0");
  }
  const double distance =
      settings.distance > 0.0 ? settings.distance : scene.goal.x() - scene.start.x();
  const double duration = settings.standTime + distance / settings.speed;
  const double z = scene.heightAt(scene.start.x(), scene.start.y()) + settings.baseHeight;
  std::vector<BasePoseSample> path;
  const long ticks = std::lround(duration / settings.controlPeriod);
  path.reserve(static_cast<std::size_t>(ticks + 1));
  for (long k = 0; k <= ticks; ++k) {
    BasePoseSample sample;
    sample.time = k * settings.controlPeriod;
    const double walked = std::max(0.0, sample.time - settings.standTime) * settings.speed;
    sample.pose.translation() = Eigen::Vector3d(scene.start.x() + walked, scene.start.y(), z);
    path.push_back(sample);
  }
  return path;
}

std::vector<BasePoseSample> readScenarioLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("scenario log '" + path + "' cannot be read");
  }
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> wanted = {"time_s",   "x_m",       "y_m",    "z_m",
                                           "roll_rad", "pitch_rad", "yaw_rad"};
  std::vector<int> column(wanted.size(), -1);
  {
    std::stringstream header(line);
    std::string name;
    for (int index = 0; std::getline(header, name, ','); ++index) {
      for (std::size_t w = 0; w < wanted.size(); ++w) {
        column[w] = name == wanted[w] ? index : column[w];
      }
    }
  }
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    if (column[w] < 0) {
      throw std::runtime_error("scenario log '" + path + "' has no column " + wanted[w]);
    }
  }
  std::vector<BasePoseSample> samples;
  std::vector<std::string> fields;
  while (std::getline(in, line)) {
    fields.clear();
    std::stringstream row(line);
    std::string field;
    while (std::getline(row, field, ',')) {
      fields.push_back(field);
    }
    double v[7];
    for (std::size_t w = 0; w < wanted.size(); ++w) {
      const auto c = static_cast<std::size_t>(column[w]);
      if (c >= fields.size()) {
        throw std::runtime_error("scenario log '" + path + "': short row '" + line + "'");
      }
      v[w] = std::stod(fields[c]);
    }
    BasePoseSample s;
    s.time = v[0];
    s.pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    s.pose.linear() = (Eigen::AngleAxisd(v[6], Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
    samples.push_back(s);
  }
  if (samples.empty()) {
    throw std::runtime_error("scenario log '" + path + "' has no rows");
  }
  return samples;
}

std::vector<perception::TrueFace> trueFaces(const sim::TerrainScene& scene) {
  std::vector<perception::TrueFace> faces;
  for (const sim::TerrainBox& box : scene.boxes) {
    if (!box.steppableTop) {
      continue;
    }
    perception::TrueFace face;
    face.min = box.center.head<2>() - 0.5 * box.size.head<2>();
    face.max = box.center.head<2>() + 0.5 * box.size.head<2>();
    face.height = box.topHeight();
    faces.push_back(face);
  }
  return faces;
}

std::vector<int> stoneFaces(const std::vector<perception::TrueFace>& faces, double maxStoneArea) {
  std::vector<int> stones;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (faces[f].area() < maxStoneArea) {
      stones.push_back(static_cast<int>(f));
    }
  }
  return stones;
}

WalkReport runPerceptionWalk(const sim::TerrainScene& scene,
                             const std::vector<sim::DepthSensorConfig>& sensorConfigs,
                             const perception::PerceptionParams& params,
                             const std::vector<BasePoseSample>& path, const WalkSettings& settings,
                             const perception::RegionAccuracyParams& accuracy,
                             const Progress& progress, const ModelObserver& observer) {
  if (path.empty() || sensorConfigs.empty()) {
    throw std::invalid_argument("runPerceptionWalk: needs a base path and at least one sensor");
  }
  if (!(settings.evaluationPeriod > 0.0) || !(settings.windowBehind + settings.windowAhead > 0.0)) {
    throw std::invalid_argument("runPerceptionWalk: evaluation period and window must be > 0");
  }
  WalkReport report;
  report.faces = trueFaces(scene);
  report.stones = stoneFaces(report.faces);
  const sim::TerrainRayCaster world(scene);
  std::vector<sim::DepthSensor> sensors(sensorConfigs.begin(), sensorConfigs.end());
  std::vector<double> nextScan(sensors.size(), path.front().time);
  sim::Rng rng(0);
  scenario::PerceptionLoop loop(params, scenario::PerceptionLoop::Settings{});

  // Standing feet on the start pose (the start-up fill under the robot).
  std::array<sim::FootContact, 4> feet;
  const Eigen::Isometry3d& start = path.front().pose;
  const double signs[4][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}};  // LF, RF, LH, RH
  for (std::size_t leg = 0; leg < feet.size(); ++leg) {
    const Eigen::Vector3d xy = start * Eigen::Vector3d(signs[leg][0] * settings.footX,
                                                       signs[leg][1] * settings.footY, 0.0);
    feet[leg].inContact = true;
    feet[leg].position =
        Eigen::Vector3d(xy.x(), xy.y(), scene.heightAt(xy.x(), xy.y()) + settings.footSoleOffset);
  }

  int nextEvaluation = 0;
  std::vector<sim::PointCloud> clouds;
  for (const BasePoseSample& sample : path) {
    clouds.clear();
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      if (sample.time + 1e-12 >= nextScan[s]) {
        clouds.push_back(
            sensors[s].scan(world, sample.pose * sensors[s].config().poseInBase, sample.time, rng));
        nextScan[s] += 1.0 / sensors[s].config().rate;
      }
    }
    loop.fuse(clouds, sample.pose.translation());
    loop.initializeUnderFeet(feet);
    if (sample.time + 1e-9 < path.front().time + nextEvaluation * settings.evaluationPeriod ||
        loop.map().countCellsWithData() == 0) {
      continue;
    }
    ++nextEvaluation;
    perception::PipelineTimings timings;
    const perception::TerrainModelPtr model =
        perception::buildTerrainModel(loop.map(), params, std::nullopt, &timings);
    report.timings.add(timings);
    if (observer) {
      observer(sample.time, loop.map(), *model);
    }
    ++report.evaluations;
    const double baseX = sample.pose.translation().x();
    std::vector<int> checked;
    for (const int f : report.stones) {
      const double cx = report.faces[static_cast<std::size_t>(f)].center().x();
      if (cx >= baseX - settings.windowBehind && cx <= baseX + settings.windowAhead) {
        checked.push_back(f);
      }
    }
    const perception::TerrainAccuracy result = perception::evaluateTerrainAccuracy(
        *model, report.faces, checked, accuracy, params.convexRegion);
    int failed = 0;
    for (const perception::FaceAccuracy& face : result.faces) {
      report.samples.push_back({sample.time, baseX, face});
      failed += face.ok() ? 0 : 1;
    }
    for (const perception::RegionAccuracy& region : result.regions) {
      if (region.bridges) {
        report.bridges.push_back({sample.time, region});
      }
    }
    if (progress) {
      std::ostringstream message;
      message.precision(3);
      message << "t " << sample.time << " s, base x " << baseX << " m: " << model->regions.size()
              << " regions, " << checked.size() << " stones checked, " << failed << " failed";
      progress(message.str());
    }
  }
  report.fusedPoints = loop.fusedPoints();
  return report;
}

}  // namespace pmpc::perception_walk
