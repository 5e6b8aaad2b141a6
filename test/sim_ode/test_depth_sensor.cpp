// Depth sensor: exact hits on flat ground and on a box's top face, self-hit removal,
// deterministic noise/dropouts, configuration validation.
#include <gtest/gtest.h>

#include <cmath>

#include "pmpc_sim/depth_sensor.h"
#include "pmpc_sim/terrain_generators.h"

namespace {

using namespace pmpc::sim;

Eigen::Isometry3d lookingDown(const Eigen::Vector3d& position, double pitchDown) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = position;
  pose.linear() = Eigen::AngleAxisd(pitchDown, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return pose;
}

TEST(DepthSensor, PointsOnFlatGroundLieOnThePlane) {
  const TerrainScene flat = makeFlat();
  const TerrainRayCaster caster(flat);
  for (const std::string pattern : {"camera", "dome"}) {
    DepthSensorConfig config;
    config.pattern = pattern;
    config.maxRange = 10.0;
    const DepthSensor sensor(config);
    Rng rng(1);
    const Eigen::Isometry3d pose = lookingDown(Eigen::Vector3d(0.3, -0.2, 0.6), 0.6);
    const PointCloud cloud = sensor.scan(caster, pose, 0.0, rng);
    // Expected count by geometry: a ray hits iff it points down and the hit is within range.
    std::size_t expected = 0;
    for (const auto& d : sensor.directions()) {
      const Eigen::Vector3d world = pose.linear() * d;
      expected += world.z() < 0.0 && 0.6 / -world.z() <= config.maxRange &&
                  0.6 / -world.z() >= config.minRange;
    }
    EXPECT_EQ(cloud.points.size(), expected) << pattern;
    ASSERT_GT(cloud.points.size(), 10U);
    for (const auto& point : cloud.points) {
      EXPECT_NEAR((cloud.sensorInWorld * point).z(), 0.0, 1e-3) << pattern;
    }
  }
}

TEST(DepthSensor, HitsOnTheBoxTopLandAtItsHeight) {
  const TerrainScene scene = makeTerrain("box", 0);
  const TerrainRayCaster caster(scene);
  DepthSensorConfig config;
  config.horizontalRays = 40;
  config.verticalRays = 40;
  const DepthSensor sensor(config);
  Rng rng(1);
  const PointCloud cloud =
      sensor.scan(caster, lookingDown(Eigen::Vector3d(0.8, 0.0, 1.0), 0.9), 0.0, rng);
  const BoxParams box;
  int onTop = 0;
  for (const auto& point : cloud.points) {
    const Eigen::Vector3d world = cloud.sensorInWorld * point;
    const bool insideTop = world.x() > box.distance + 1e-3 &&
                           world.x() < box.distance + box.length - 1e-3 &&
                           std::abs(world.y()) < 0.5 * box.width - 1e-3;
    if (insideTop && world.z() > 0.01) {
      EXPECT_NEAR(world.z(), box.height, 1e-3);
      ++onTop;
    } else if (world.x() < box.distance - 1e-3) {
      EXPECT_NEAR(world.z(), 0.0, 1e-3);  // ground in front of the box
    }
  }
  EXPECT_GT(onTop, 50);
}

/// Every other ray "hits the robot" at 0.5 m; the rest hit terrain at 2 m.
class FakeWorld final : public RayCaster {
 public:
  RayHit cast(const Eigen::Vector3d&, const Eigen::Vector3d&, double) const override {
    RayHit hit;
    hit.hit = true;
    hit.hitRobot = (count_++ % 2) == 0;
    hit.distance = hit.hitRobot ? 0.5 : 2.0;
    return hit;
  }

 private:
  mutable int count_ = 0;
};

TEST(DepthSensor, SelfHitsAreRemovedAndNoiseIsDeterministic) {
  DepthSensorConfig config;
  config.horizontalRays = 10;
  config.verticalRays = 10;
  const DepthSensor sensor(config);
  Rng rng(5);
  const PointCloud clean = sensor.scan(FakeWorld(), Eigen::Isometry3d::Identity(), 0.0, rng);
  ASSERT_EQ(clean.points.size(), 50U);
  for (const auto& p : clean.points) {
    EXPECT_NEAR(p.norm(), 2.0, 1e-12);
  }
  config.rangeNoiseStdDev = 0.01;
  config.dropoutProbability = 0.3;
  const DepthSensor noisy(config);
  Rng rngA(9);
  Rng rngB(9);
  const PointCloud a = noisy.scan(FakeWorld(), Eigen::Isometry3d::Identity(), 0.0, rngA);
  const PointCloud b = noisy.scan(FakeWorld(), Eigen::Isometry3d::Identity(), 0.0, rngB);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_LT(a.points.size(), 50U);
  EXPECT_GT(a.points.size(), 20U);
  double spread = 0.0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i], b.points[i]);
    spread += std::pow(a.points[i].norm() - 2.0, 2);
  }
  spread = std::sqrt(spread / a.points.size());
  EXPECT_GT(spread, 0.003);
  EXPECT_LT(spread, 0.03);
}

TEST(DepthSensor, ConfigurationIsValidated) {
  DepthSensorConfig config;
  config.pattern = "sonar";
  EXPECT_THROW(DepthSensor{config}, std::invalid_argument);
  config = {};
  config.maxRange = -1.0;
  EXPECT_THROW(DepthSensor{config}, std::invalid_argument);
  config = {};
  config.dropoutProbability = 1.5;
  EXPECT_THROW(DepthSensor{config}, std::invalid_argument);
}

}  // namespace
