#include "sqp_config.h"

#include "perceptive_mpc/config/config_node.h"

namespace pmpc::tools {

SqpConfig loadSqpConfig(const std::string& path) {
  using pmpc::config::Range;
  const auto root = pmpc::config::loadConfigFile(path);
  SqpConfig c;
  c.mpc.horizon = root.getDouble("horizon", Range{1e-3, 100.0});
  c.sqp.dt = root.getDouble("dt", Range{1e-5, 10.0});
  c.sqp.integrator =
      ocs2::integratorFromString(root.getChoice("integrator", {"euler", "rk2", "rk4"}));
  c.sqp.maxIterations = root.getInt("max_iterations", Range{1, 10000});
  c.sqp.stepTolerance = root.getDouble("step_tolerance", Range{0.0, 1.0});
  c.sqp.costTolerance = root.getDouble("cost_tolerance", Range{0.0, 1.0});
  c.sqp.primalTolerance = root.getDouble("primal_tolerance", Range{0.0, 1.0});
  c.sqp.dualTolerance = root.getDouble("dual_tolerance", Range{0.0, 1.0});
  c.sqp.numThreads = root.getInt("threads", Range{1, 64});
  const auto ls = root.child("line_search");
  c.sqp.lineSearch.alphaMin = ls.getDouble("alpha_min", Range{1e-12, 1.0});
  c.sqp.lineSearch.thetaMax = ls.getDouble("theta_max", Range{0.0, 1e12});
  c.sqp.lineSearch.thetaMin = ls.getDouble("theta_min", Range{0.0, 1e12});
  c.sqp.lineSearch.eta = ls.getDouble("eta", Range{0.0, 1.0});
  c.sqp.lineSearch.gammaPhi = ls.getDouble("gamma_phi", Range{0.0, 1.0});
  c.sqp.lineSearch.gammaTheta = ls.getDouble("gamma_theta", Range{0.0, 1.0});
  c.sqp.lineSearch.gammaAlpha = ls.getDouble("gamma_alpha", Range{1e-3, 0.999});
  c.sqp.constraintMetric =
      ocs2::constraintMetricFromString(ls.getChoice("theta_metric", {"thesis", "ocs2"}));
  ls.finish();
  const auto ip = root.child("interior_point");
  c.sqp.interiorPoint.maxIterations = ip.getInt("max_iterations", Range{1, 1000});
  c.sqp.interiorPoint.tolerance = ip.getDouble("tolerance", Range{1e-16, 1.0});
  c.sqp.interiorPoint.muTolerance = ip.getDouble("mu_tolerance", Range{1e-20, 1.0});
  ip.finish();
  root.finish();
  return c;
}

}  // namespace pmpc::tools
