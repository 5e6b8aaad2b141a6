// The hot-path algorithms must not allocate after Model/Data construction (counted, not timed).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "../common/malloc_counter.h"  // defines `allocations` (counting malloc)
#include "model_test_utils.h"
#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/frame_derivatives.h"
#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/torso_dynamics.h"

namespace pmpc::model {
namespace {

// The counter itself must see allocations, or every "allocates nothing" test would pass vacuously.
TEST(NoAllocation, CounterSeesHeapAllocations) {
  void* (*volatile allocate)(std::size_t) = std::malloc;  // volatile: the call cannot be elided
  const long before = allocations.load();
  void* block = allocate(64);
  std::free(block);
  EXPECT_EQ(allocations.load() - before, 1);
}

TEST(NoAllocation, AlgorithmsAllocateNothingAfterSetup) {
  const Model& model = test::anymalModel();
  const auto& description = test::anymalDescription();
  const TorsoModel& torso = test::anymalTorso();
  Data data(model);
  FrameStateDerivatives frameDerivatives(model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.nv());
  test::RandomState random(21);
  const Eigen::VectorXd q = random.configuration(model.nq());
  const Eigen::VectorXd v = random.vector(model.nv(), 1.0);
  const Eigen::VectorXd a = random.vector(model.nv(), 1.0);
  const Vector18d qFixed = q;
  const Vector18d vFixed = v;
  const Vector12d forces = random.vectorFixed<12>(50.0);
  const Vector6d disturbance = random.vectorFixed<6>(1.0);
  const int foot = model.frameIndex(description.footFrames[0]);
  TorsoDynamicsDerivatives derivatives;

  const long before = allocations.load();
  forwardKinematics(model, data, q, v);
  frameJacobian(model, data, foot, jacobian);
  frameJacobianTimeDerivativeTimesVelocity(model, data, foot);
  frameStateDerivatives(model, data, foot, q, v, frameDerivatives);
  centerOfMass(model, data);
  crba(model, data, q);
  rnea(model, data, q, v, a);
  nonlinearEffects(model, data, q, v);
  gravityVector(model, data, q);
  torsoAcceleration(torso, qFixed, vFixed, forces, disturbance);
  torsoDynamicsDerivatives(torso, qFixed, vFixed, forces, disturbance, derivatives);
  singleRigidBodyAcceleration(torso, qFixed, vFixed, forces, disturbance);
  singleRigidBodyDerivatives(torso, qFixed, vFixed, forces, disturbance, derivatives);
  EXPECT_EQ(allocations.load() - before, 0);

  // The counter works: a heap vector is seen.
  const long check = allocations.load();
  const Eigen::VectorXd heap = Eigen::VectorXd::Zero(100);
  EXPECT_GT(allocations.load() - check, 0) << heap.size();
}

}  // namespace
}  // namespace pmpc::model
