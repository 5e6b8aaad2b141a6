#include "perceptive_mpc/locomotion/locomotion_config.h"

#include "perceptive_mpc/config/config_node.h"

namespace pmpc::locomotion {

namespace {
constexpr config::Range kPositive{1e-12, 1e12};
}  // namespace

LocomotionSettings loadLocomotionSettings(const std::string& filePath) {
  const config::ConfigNode root =
      config::loadConfigFile(filePath.empty() ? config::configPath("locomotion.yaml") : filePath);
  LocomotionSettings s;
  s.torsoModel = root.getChoice("torso_model", {"configuration_dependent", "single_rigid_body"}) ==
                         "single_rigid_body"
                     ? TorsoModelType::SingleRigidBody
                     : TorsoModelType::ConfigurationDependent;
  s.horizon = root.getDouble("horizon", {0.1, 5.0});
  s.dt = root.getDouble("dt", {0.001, 0.1});
  s.threads = root.getInt("threads", {1, 64});
  s.terminalLqr = root.getBool("terminal_lqr");
  s.terrainMaxAge = root.getDouble("terrain_max_age", {0.0, 1e9});
  {
    const config::ConfigNode n = root.child("friction");
    s.frictionCoefficient = n.getDouble("coefficient", {0.05, 2.0});
    s.frictionMu = n.getDouble("mu", kPositive);
    s.frictionDelta = n.getDouble("delta", kPositive);
    n.finish();
  }
  {
    const config::ConfigNode n = root.child("foothold");
    s.footholdMu = n.getDouble("mu", kPositive);
    s.footholdDelta = n.getDouble("delta", kPositive);
    n.finish();
  }
  {
    const config::ConfigNode n = root.child("joint_limits");
    s.jointMu = n.getDouble("mu", kPositive);
    s.jointDelta = n.getDouble("delta", kPositive);
    n.finish();
  }
  {
    const config::ConfigNode n = root.child("torque_limits");
    s.torqueLimits = n.getBool("enabled");
    s.torqueLimitScale = n.getDouble("limit_scale", {0.01, 10.0});
    s.torqueMu = n.getDouble("mu", kPositive);
    s.torqueDelta = n.getDouble("delta", kPositive);
    n.finish();
  }
  {
    const config::ConfigNode n = root.child("collision");
    s.collisions = n.getBool("enabled");
    s.collision.kneeRadius = n.getDouble("knee_radius", {0.0, 0.5});
    s.collision.footRadius = n.getDouble("foot_radius", {0.0, 0.2});
    s.collision.midSwingMargin = n.getDouble("mid_swing_margin", {0.0, 0.3});
    s.collision.swingFeet = n.getBool("swing_feet");
    s.collisionMu = n.getDouble("mu", kPositive);
    s.collisionDelta = n.getDouble("delta", kPositive);
    n.finish();
  }
  s.swingKp = root.getDouble("swing_kp", {0.0, 100.0});
  {
    const config::ConfigNode n = root.child("real_time_iteration");
    s.thetaMetric =
        ocs2::constraintMetricFromString(n.getChoice("theta_metric", {"thesis", "ocs2"}));
    s.warmStartInitializer = n.getBool("warm_start_initializer");
    n.finish();
  }
  {
    const config::ConfigNode n = root.child("tracking_weights");
    TrackingWeights& w = s.weights;
    const config::Range nonNegative{0.0, 1e9};
    w.orientation = n.getVector("orientation", 3, nonNegative);
    w.position = n.getVector("position", 3, nonNegative);
    w.angularVelocity = n.getVector("angular_velocity", 3, nonNegative);
    w.linearVelocity = n.getVector("linear_velocity", 3, nonNegative);
    w.jointPosition = n.getVector("joint_position", 3, nonNegative);
    w.jointVelocity = n.getVector("joint_velocity", 3, nonNegative);
    w.footPosition = n.getVector("foot_position", 3, nonNegative);
    w.footVelocity = n.getVector("foot_velocity", 3, nonNegative);
    w.contactForce = n.getVector("contact_force", 3, nonNegative);
    n.finish();
  }
  {
    const config::ConfigNode n = root.child("references");
    ReferenceSettings& r = s.references;
    r.nominalHeight = n.getDouble("nominal_height", {0.2, 1.0});
    r.swingHeight = n.getDouble("swing_height", {0.0, 0.5});
    r.liftoffSpeed = n.getDouble("liftoff_speed", {0.0, 5.0});
    r.touchdownSpeed = n.getDouble("touchdown_speed", {0.0, 5.0});
    r.sampleInterval = n.getDouble("sample_interval", {0.001, 0.2});
    r.maxAcceleration = n.getDouble("max_acceleration", {0.01, 20.0});
    r.kinematicWeight = n.getDouble("kinematic_weight", {0.0, 1e6});
    r.maxLegExtension = n.getDouble("max_leg_extension", {0.1, 1.5});
    r.velocityFeedbackGain = n.getDouble("velocity_feedback_gain", {0.0, 10.0});
    r.footContactOffset = n.getDouble("foot_contact_offset", {0.0, 0.1});
    r.footholdSwitchCost = n.getDouble("foothold_switch_cost", {0.0, 1.0});
    n.finish();
  }
  root.finish();
  return s;
}

}  // namespace pmpc::locomotion
