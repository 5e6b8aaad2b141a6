#pragma once

#include <array>
#include <string>
#include <vector>

#include "perceptive_mpc/model/model.h"
#include "pmpc_wbc/task_resolution.h"
#include "pmpc_wbc/wbc_reference.h"
#include "pmpc_wbc/wbc_settings.h"
#include "pmpc_wbc/wbc_tasks.h"

namespace pmpc::wbc {

/// 400 Hz whole-body controller (thesis 6.6.2): builds the tasks at the measured state, resolves
/// them (weighted or hierarchical, see TaskResolver) and turns the result into joint torques
///
///   swing leg i:  tau_i = tau_wbc,i - K int_{t0_sw}^t (qdd_i - qdd_wbc,i) dt           (6.39)
///                 (int qdd dt = qd_i(t) - qd_i(t0_sw), the measured velocity change)
///   stance leg i: tau_i = tau_wbc,i + kp (q*_i - q_i) + kd (qd_cc,i - qd_i)
///                 qd_cc: joint velocities that keep the foot still at the measured base twist.
///
/// Owns all scratch; update() does not allocate. If the QP fails the result carries
/// success = false and the equality-only solution (the caller decides on a fallback).
class WholeBodyController {
 public:
  WholeBodyController(const model::Model& robot, const std::vector<std::string>& footFrames,
                      const WbcSettings& settings);

  /// One control tick at measured (q, v); dt [s] is the tick period for the integral (6.39).
  const WbcSolution& update(const Vector18d& q, const Vector18d& v, const WbcReference& reference,
                            double dt);

  /// Clears the swing integrals (e.g. after a fallback).
  void reset();

  const WbcSolution& solution() const { return solution_; }
  const WbcTasks& tasks() const { return data_.tasks; }
  const WbcModel& model() const { return model_; }
  const TaskResolver& resolver() const { return resolver_; }
  const WbcSettings& settings() const { return model_.settings; }

 private:
  WbcModel model_;
  WbcTaskData data_;
  TaskResolver resolver_;
  WbcSolution solution_;
  Eigen::Matrix<double, kNumVariables, 1> x_;
  std::array<bool, 4> inSwing_{{false, false, false, false}};
  Vector12d swingStartVelocity_ = Vector12d::Zero();
  Vector12d integratedWbcAcceleration_ = Vector12d::Zero();
};

}  // namespace pmpc::wbc
