#pragma once

#include <Eigen/Core>

#include "pmpc_sim/observation.h"

namespace pmpc::sim {

/// Joint-space PD towards a fixed stance (tests and `pmpc scenario stand`):
/// tau = kp (q_nominal - q) - kd q_dot, per joint.
class StandController {
 public:
  /// Throws std::invalid_argument for negative/non-finite gains or non-finite angles.
  StandController(const Eigen::VectorXd& nominalJointAngles, double kp, double kd);

  Eigen::VectorXd torques(const Observation& observation) const;
  const Eigen::VectorXd& nominal() const { return nominal_; }

 private:
  Eigen::VectorXd nominal_;
  double kp_;
  double kd_;
};

}  // namespace pmpc::sim
