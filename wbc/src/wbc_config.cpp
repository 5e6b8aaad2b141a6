#include "pmpc_wbc/wbc_config.h"

#include "perceptive_mpc/config/config_node.h"

namespace pmpc::wbc {

WbcSettings loadWbcSettings(const std::string& yamlPath) {
  const config::ConfigNode root = config::loadConfigFile(yamlPath);
  constexpr double kBig = 1e6;
  WbcSettings s;
  s.resolution = parseWbcResolution(root.getChoice("resolution", {"weighted", "hierarchical"}));
  s.swingWeight = root.getDouble("swing_weight", {1e-6, kBig});
  s.torsoWeight = root.getDouble("torso_weight", {1e-6, kBig});
  s.forceWeight = root.getDouble("force_weight", {1e-6, kBig});
  s.frictionCoefficient = root.getDouble("friction_coefficient", {0.05, 2.0});
  s.minNormalForce = root.getDouble("min_normal_force", {0.0, 1000.0});
  s.torqueLimit = root.getDouble("torque_limit", {0.0, 1000.0});
  s.jointLimitBarrier = root.getBool("joint_limit_barrier");
  s.cbfGamma1 = root.getDouble("cbf_gamma1", {1e-3, 1000.0});
  s.cbfGamma2 = root.getDouble("cbf_gamma2", {1e-3, 1000.0});
  s.jointLimitMargin = root.getDouble("joint_limit_margin", {0.0, 0.5});
  s.swingKp = root.getDouble("swing_kp", {0.0, 1e5});
  s.swingKd = root.getDouble("swing_kd", {0.0, 1e4});
  s.stanceKp = root.getDouble("stance_kp", {0.0, 1e4});
  s.stanceKd = root.getDouble("stance_kd", {0.0, 1e3});
  s.swingIntegralGain = root.getDouble("swing_integral_gain", {0.0, 1e3});
  s.regularization = root.getDouble("regularization", {0.0, 1e-3});
  root.finish();
  return s;
}

WbcSettings loadWbcSettings() {
  return loadWbcSettings(config::configPath("wbc.yaml"));
}

}  // namespace pmpc::wbc
