#include "scenario/scenario_definition.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "perceptive_mpc/locomotion/gait.h"
#include "pmpc_sim/terrain_generators.h"

namespace pmpc::scenario {

namespace {

struct Entry {
  const char* name;
  const char* summary;
};

// Order of `pmpc help`, `make scenarios` and scenarioNames().
const Entry kScenarios[] = {
    {"flat", "trot 0.5 m/s for 10 m on flat hard ground"},
    {"soft_ground", "trot 0.5 m/s for 5 m on the soft ground preset (Table 2.1)"},
    {"stepping_stones", "thesis 5.5 stones (seeded displacements), trot 0.25 m/s, stop at the end"},
    {"stairs", "18.5 cm rise, 24 cm run, up and down, trot 0.25 m/s (any --gait)"},
    {"gaps", "gaps of 10, 20 and 30 cm between platforms over a void"},
    {"box", "35 cm box: step up, cross, step down"},
    {"obstacle_course", "stairs, gaps, stepping stones and a box chained; flying trot 0.8 m/s"},
    {"push", "trot 0.5 m/s on flat ground with lateral pushes (--push-N, --push-at)"},
    {"mass_error", "trot 0.5 m/s with the MPC's model 10 % lighter than the simulated robot"},
    {"png", "any heightmap PNG (--terrain-png, grid_map convention), start pose + command"},
    {"stand", "stand with the joint-PD stand controller (sink and forces)"},
};

void require(bool condition, const std::string& message) {
  if (!condition) {
    throw std::invalid_argument(message);
  }
}

double orDefault(double value, double fallback) {
  return std::isnan(value) ? fallback : value;
}

/// Distance from the start to the scene's goal along +x.
double courseLength(const sim::TerrainScene& scene) {
  return scene.goal.x() - scene.start.x();
}

}  // namespace

const std::vector<std::string>& scenarioNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const Entry& entry : kScenarios) {
      list.emplace_back(entry.name);
    }
    return list;
  }();
  return names;
}

std::string scenarioSummary(const std::string& name) {
  for (const Entry& entry : kScenarios) {
    if (name == entry.name) {
      return entry.summary;
    }
  }
  return "";
}

ScenarioCommand ScenarioSpec::commandAt(double t, double goalReachedAt) const {
  ScenarioCommand command;
  if (!walking || t < settleTime) {
    return command;  // stance, zero twist
  }
  command.gait = gait;
  if (t < settleTime + inPlaceTime) {
    return command;  // stepping in place first
  }
  if (t < goalReachedAt) {
    command.forwardSpeed = speed;
  } else if (t >= goalReachedAt + 0.5 * stopTime) {
    command.gait = "stance";  // stopped: back to standing on all four feet
  }
  return command;
}

ScenarioCommand ScenarioSpec::steered(const ScenarioCommand& command, const Eigen::Vector2d& baseXY,
                                      double yaw) const {
  if (!holdCourse || command.forwardSpeed == 0.0) {
    return command;  // standing, stepping in place or stopping: no steering on the spot
  }
  // Gains of a critically damped line follower at walking pace: heading error back in ~1 s,
  // lateral offset in ~2 s; limits well inside the trot's turning and side-stepping.
  constexpr double kYawGain = 1.0;                                        // [1/s]
  constexpr double kLateralGain = 0.5;                                    // [1/s]
  constexpr double kMaxYawRate = 0.2;                                     // [rad/s]
  constexpr double kMaxLateral = 0.08;                                    // [m/s]
  const Eigen::Vector2d normal(-std::sin(startYaw), std::cos(startYaw));  // left of the course
  const double offset = normal.dot(baseXY - startXY);
  const double headingError = std::remainder(yaw - startYaw, 2.0 * M_PI);
  ScenarioCommand out = command;
  out.yawRate += std::clamp(-kYawGain * headingError, -kMaxYawRate, kMaxYawRate);
  // Back towards the line, in the heading frame (the base faces the course within the error).
  const double towardsLine = std::clamp(-kLateralGain * offset, -kMaxLateral, kMaxLateral);
  out.lateralSpeed += std::cos(headingError) * towardsLine;
  out.forwardSpeed += std::sin(headingError) * towardsLine;
  return out;
}

Eigen::Vector3d ScenarioSpec::pushForceAt(double t) const {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  for (const Push& push : pushes) {
    if (t >= push.start && t < push.start + push.duration) {
      force += push.force;
    }
  }
  return force;
}

ScenarioSpec makeScenario(const ScenarioOptions& options) {
  const std::string& name = options.name;
  if (scenarioSummary(name).empty()) {
    std::string known;
    for (const auto& n : scenarioNames()) {
      known += (known.empty() ? "" : ", ") + n;
    }
    throw std::invalid_argument("unknown scenario '" + name + "' (known: " + known + ")");
  }
  ScenarioSpec spec;
  spec.name = name;
  spec.seed = options.seed;
  double defaultSpeed = 0.5;
  std::string defaultGait = "trot";
  std::string defaultGround = "hard";
  double defaultGoal = 0.0;
  double massError = 0.0;

  if (name == "flat" || name == "push" || name == "mass_error" || name == "stand") {
    spec.scene = sim::makeFlat();
    defaultGoal = name == "flat" ? 10.0 : 5.0;
  } else if (name == "soft_ground") {
    spec.scene = sim::makeFlat();
    defaultGround = "soft";
    defaultGoal = 5.0;
  } else if (name == "stepping_stones") {
    // Thesis 5.5 stones after a 2 m start platform (the generator's default is 1 m): the front
    // camera (30 deg down, 1 rad vertical field of view, config/sim.yaml) sees the ground only
    // from 0.86 m ahead of the base, so from the middle of a 1 m platform the first row
    // (0.5..0.8 m) was never observed (the map keeps what it saw, and that row left the view
    // before it entered it): inpainting put the floor there and the plan leapt 60 cm onto row 2.
    sim::SteppingStonesParams stones;
    stones.platformLength = kSteppingStonesPlatformLength;
    spec.scene = sim::makeSteppingStones(stones, options.seed);
    spec.groundPlaneSteppable = false;
    spec.holdCourse = true;
    defaultSpeed = 0.25;
    defaultGoal = courseLength(spec.scene);
  } else if (name == "stairs" || name == "gaps" || name == "obstacle_course") {
    spec.scene = sim::makeTerrain(name, options.seed);
    spec.groundPlaneSteppable = name == "stairs";
    defaultGoal = courseLength(spec.scene);
    if (name == "stairs") {
      // Thesis 6.7.2.4: stairs at 0.25 m/s. At 0.5 the front feet climbed two treads per swing,
      // pitch -0.6 and roll 0.3-0.5 rad before the fall (5.56 s, 1.84 m); at 0.25 all six treads
      // are climbed (the yaw drifts to 0.4 rad on the way up, and the robot walks off the side
      // of the landing at 16.02 s, 3.32 m). Holding the course as on the stones did not help
      // (fell 5.64 s, 1.10 m: RH's touch-down jumped a tread in mid-swing and hit the nose).
      defaultSpeed = 0.25;
    }
    if (name == "obstacle_course") {
      // Trot with a flight phase at 0.8 m/s; pace at 0.4 m/s.
      const bool pace = options.gait == "pace";
      defaultGait = pace ? "pace" : "flying_trot";
      defaultSpeed = pace ? 0.4 : 0.8;
    }
  } else if (name == "box") {
    sim::BoxParams box;  // 35 cm high, 1 m long, 1 m from the start
    spec.scene = sim::makeBox(box);
    // Up, across and down again: the goal lies 1 m past the box's far edge.
    defaultGoal = box.distance + box.length + 1.0 - spec.scene.start.x();
  } else if (name == "png") {
    require(!options.terrainPng.empty(), "scenario png needs --terrain-png FILE");
    require(options.resolution > 0.0, "--resolution must be > 0 [m/px]");
    require(options.heightScale > 0.0, "--height-scale must be > 0 [m]");
    sim::HeightmapParams heightmap;
    heightmap.pngPath = options.terrainPng;
    heightmap.resolution = options.resolution;
    heightmap.heightScale = options.heightScale;
    spec.scene = sim::makeHeightmap(heightmap);
    defaultGoal = 2.0;
  }

  if (name == "mass_error") {
    massError = 0.1;
  }
  spec.walking = name != "stand";
  spec.gait = options.gait.empty() ? defaultGait : options.gait;
  if (spec.gait == "static_walk") {
    // The thesis walks the static walk at 0.2 m/s (6.7.2.4, stairs). At the scenarios' 0.5 m/s its
    // 1.28 s stance carries each foot 0.64 m past its hip and its 0.32 s swings must cover 0.8 m
    // (2.5 m/s on average): the swing feet fell 0.2 m behind their references and the robot fell
    // after 1.5 m.
    defaultSpeed = std::min(defaultSpeed, kStaticWalkSpeed);
  }
  spec.speed = orDefault(options.speed, spec.walking ? defaultSpeed : 0.0);
  spec.ground = options.ground.empty() ? defaultGround : options.ground;
  spec.goalDistance = orDefault(options.goalDistance, defaultGoal);
  spec.massError = orDefault(options.massError, massError);
  spec.startXY = spec.scene.start;
  if (!spec.walking) {
    spec.goalDistance = 0.0;
  }
  if (!options.start.empty()) {
    require(name == "png", "--start is only for the png scenario");
    require(options.start.size() == 3, "--start needs x,y,yaw [m, m, rad]");
    spec.startXY = Eigen::Vector2d(options.start[0], options.start[1]);
    spec.startYaw = options.start[2];
  }

  locomotion::makeGait(spec.gait);  // unknown gait: invalid_argument listing the known ones
  require(spec.ground == "hard" || spec.ground == "medium" || spec.ground == "soft",
          "--ground must be hard, medium or soft, got '" + spec.ground + "'");
  require(std::isfinite(spec.speed) && std::abs(spec.speed) <= 2.0,
          "--speed must be within [-2, 2] m/s");
  require(!spec.walking || std::abs(spec.speed) > 0.0 || spec.goalDistance == 0.0,
          "--speed 0 never reaches a distance goal");
  require(std::isfinite(spec.goalDistance) && spec.goalDistance >= 0.0,
          "--distance must be >= 0 m");
  require(spec.massError >= 0.0 && spec.massError <= 0.5, "--mass-error must be in [0, 0.5]");

  const double walkTime = spec.goalDistance > 0.0 ? spec.goalDistance / std::abs(spec.speed) : 8.0;
  spec.duration = options.duration > 0.0 ? options.duration
                                         : (spec.walking ? spec.settleTime + spec.inPlaceTime +
                                                               1.5 * walkTime + 2.0 + spec.stopTime
                                                         : 5.0);
  require(std::isfinite(spec.duration) && spec.duration <= 3600.0,
          "--duration must be in (0, 3600] s");

  if (name == "push" || !options.pushTimes.empty() || !std::isnan(options.pushForce)) {
    const double force = orDefault(options.pushForce, 150.0);
    require(std::isfinite(force) && std::abs(force) <= 5000.0, "--push-N must be within 5000 N");
    require(options.pushDuration > 0.0 && options.pushDuration <= 5.0,
            "--push-duration must be in (0, 5] s");
    std::vector<double> times = options.pushTimes;
    if (times.empty()) {
      times = {2.5, 4.5, 6.5};
    }
    double sign = 1.0;  // alternately to the left and to the right of the start heading
    for (const double t : times) {
      require(std::isfinite(t) && t >= 0.0, "--push-at times must be >= 0 s");
      Push push;
      push.start = t;
      push.duration = options.pushDuration;
      push.force =
          sign * force * Eigen::Vector3d(-std::sin(spec.startYaw), std::cos(spec.startYaw), 0.0);
      spec.pushes.push_back(push);
      sign = -sign;
    }
  }
  return spec;
}

}  // namespace pmpc::scenario
