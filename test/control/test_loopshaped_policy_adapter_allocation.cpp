// The 400 Hz tick of LoopshapedPolicyAdapter allocates nothing after construction (counted with
// a malloc interposition, as in test/model/test_no_allocation.cpp; not timed).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "../common/malloc_counter.h"  // defines `allocations` (counting malloc)
#include "perceptive_mpc/control/loopshaped_policy_adapter.h"
#include "perceptive_mpc/model/robot_description.h"

namespace pmpc::control {
namespace {

TEST(LoopshapedPolicyAdapterAllocation, TickAllocatesNothing) {
  const model::RobotDescription description = model::loadRobotDescription();
  const model::Model robot = model::buildRobotModel(description);
  auto torso = std::make_shared<const model::TorsoModel>(
      model::makeTorsoModel(robot, description.footFrames, description.nominalJointAngles));
  std::vector<ocs2::ShapingFilter> filters(12, ocs2::ShapingFilter::highPass(4.0, 100.0));
  filters.resize(24, ocs2::ShapingFilter::highPass(3.0, 50.0));
  LoopshapedPolicyAdapter adapter(ocs2::realizeInverseShaping(filters), torso);
  auto policy = std::make_shared<ocs2::Policy>();
  for (int i = 0; i < 5; ++i) {
    policy->times.push_back(0.01 * i);
    policy->states.push_back(Eigen::VectorXd::Constant(48, 0.1 * i));
    policy->inputs.push_back(Eigen::VectorXd::Constant(24, 1.0 + i));
    policy->gains.push_back(Eigen::MatrixXd::Constant(24, 48, 0.01 * i));
  }
  const std::shared_ptr<const ocs2::Policy> snapshot = policy;
  const wbc::Vector18d q = description.nominalConfiguration();
  const wbc::Vector18d v = wbc::Vector18d::Constant(0.1);
  const wbc::Vector18d disturbance = wbc::Vector18d::Zero();
  const std::array<bool, 4> contacts{{true, false, true, true}};
  const std::array<bool, 4> zeroForce{{false, true, false, false}};
  // First call sizes nothing new (all buffers made in the constructor), but warm up anyway.
  adapter.update(snapshot, 0.0, q, v, contacts, zeroForce, disturbance);
  const long before = allocations.load();
  int executed = 0;
  for (int tick = 1; tick < 16; ++tick) {
    executed += adapter.update(snapshot, 0.0025 * tick, q, v, contacts, zeroForce, disturbance) ==
                        ExecutionStatus::kPolicy
                    ? 1
                    : 0;
  }
  adapter.update(nullptr, 0.05, q, v, contacts, zeroForce, disturbance);  // fallback path too
  const long after = allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(executed, 15);
}

}  // namespace
}  // namespace pmpc::control
