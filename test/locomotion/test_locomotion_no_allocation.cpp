// The terms of the 48-state problem (dynamics, costs, soft inequalities, equalities, terminal
// cost) must not allocate once their scratch is sized: counted by interposing malloc (glibc),
// never timed. Also checks that the shared kinematics cache gives bit-identical results.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "../common/malloc_counter.h"  // defines `allocations` (counting malloc)
#include "ocs2_core/dynamics/discretization.h"
#include "perceptive_mpc/locomotion/foot_kinematics.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"

using namespace pmpc::locomotion;

namespace {
std::shared_ptr<const LocomotionModel> robot() {
  static const auto m = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  return m;
}

struct TrotSnapshot {
  std::unique_ptr<LocomotionMpc> mpc;
  TrotSnapshot() {
    LocomotionSettings settings;
    settings.threads = 1;
    mpc = std::make_unique<LocomotionMpc>(robot(), settings, 0.0, makeGait("trot"));
    const Eigen::VectorXd X = nominalStandingState(mpc->problem());
    for (int k = 0; k < 3; ++k)
      mpc->update(0.0, X, TwistCommand{0.5, 0.0, 0.0});
  }
};

/// Every term of the shaped problem at (info, X, nu), results into preallocated outputs; the
/// heap allocations of each term are recorded under its name.
struct NodeEvaluation {
  ocs2::ScalarFunctionQuadraticApproximation cost;
  ocs2::VectorFunctionLinearApproximation dyn;
  // One output per term: a buffer shared by terms of different row counts would be resized
  // (allocate) by the test itself.
  std::array<ocs2::VectorFunctionLinearApproximation, 16> lin;
  std::array<Eigen::VectorXd, 16> value;
  double sum = 0.0;
  std::vector<std::pair<std::string, long>> allocationsPerTerm;
  long barrierWrapperAllocations = 0;

  template <class Fn>
  void record(const std::string& name, Fn&& fn) {
    const long before = allocations.load();
    fn();
    allocationsPerTerm.emplace_back(name, allocations.load() - before);
  }
  void run(const ocs2::OptimalControlProblem& p, const ocs2::StageInfo& info,
           const Eigen::VectorXd& X, const Eigen::VectorXd& nu) {
    allocationsPerTerm.clear();
    barrierWrapperAllocations = 0;
    allocationsPerTerm.reserve(32);
    cost.setZero(p.stateDim(), p.inputDim());
    record("dynamics", [&] { p.dynamics->flowMapLinearization(info, X, nu, dyn); });
    for (std::size_t i = 0; i < p.stageCosts.size(); ++i) {
      record("stage cost " + std::to_string(i), [&] {
        p.stageCosts[i]->addQuadraticApproximation(info, X, nu, cost);
        sum += p.stageCosts[i]->value(info, X, nu);
      });
    }
    for (std::size_t i = 0; i < p.softInequalities.size(); ++i) {
      // Our constraint h(x, u) itself ...
      record("soft inequality constraint " + std::to_string(i), [&] {
        p.softInequalities[i]->constraint().linearization(info, X, nu, lin[i]);
        p.softInequalities[i]->constraint().value(info, X, nu, value[i]);
      });
      // ... and ocs2_core's relaxed-barrier wrapper around it (reported, not asserted here).
      const long before = allocations.load();
      p.softInequalities[i]->addQuadraticApproximation(info, X, nu, cost);
      sum += p.softInequalities[i]->value(info, X, nu) +
             p.softInequalities[i]->minimumValue(info, X, nu);
      barrierWrapperAllocations += allocations.load() - before;
    }
    for (std::size_t i = 0; i < p.equalityConstraints.size(); ++i) {
      record("equality " + std::to_string(i), [&] {
        p.equalityConstraints[i]->linearization(info, X, nu, lin[8 + i]);
        p.equalityConstraints[i]->value(info, X, nu, value[8 + i]);
      });
    }
    for (std::size_t i = 0; i < p.terminalCosts.size(); ++i) {
      record("terminal cost " + std::to_string(i),
             [&] { sum += p.terminalCosts[i]->value(info, X); });
    }
  }
};
}  // namespace

TEST(LocomotionNoAllocation, NodeTermsAllocateNothingOnceSized) {
  TrotSnapshot snapshot;
  const ocs2::Policy& policy = snapshot.mpc->policy();
  const ocs2::OptimalControlProblem& problem = *snapshot.mpc->problem().original;
  for (std::size_t node : {std::size_t{3}, policy.times.size() / 2}) {
    ocs2::StageInfo info;
    info.time = policy.times[node];
    info.mode = policy.modeSchedule.modeAt(info.time);
    info.targets = &snapshot.mpc->lastTargets().targets;
    // The terms of this library act on the unshaped model (x 24, u 24); the loopshaping
    // wrappers around them belong to ocs2_core.
    const Eigen::VectorXd X = policy.states[node].head(24);
    const Eigen::VectorXd nu =
        systemInput(snapshot.mpc->problem(), policy.states[node], policy.inputs[node]);
    NodeEvaluation evaluation;
    evaluation.run(problem, info, X, nu);  // sizes every scratch
    evaluation.run(problem, info, X, nu);
    for (const auto& [name, count] : evaluation.allocationsPerTerm)
      EXPECT_EQ(count, 0) << name << " at node " << node << " (mode " << info.mode << ")";
    if (evaluation.barrierWrapperAllocations != 0) {
      std::cout << "[ note     ] ocs2::RelaxedBarrierCost allocated "
                << evaluation.barrierWrapperAllocations << " times at node " << node << "\n";
    }
  }
}

TEST(LocomotionNoAllocation, SharedKinematicsPassIsExact) {
  // The cached foot kinematics of the terms equal a fresh, uncached evaluation bit for bit, and
  // all terms of one node share one forward-kinematics pass.
  TrotSnapshot snapshot;
  const ocs2::Policy& policy = snapshot.mpc->policy();
  const ocs2::OptimalControlProblem& problem = *snapshot.mpc->problem().shaped;
  const std::size_t node = policy.times.size() / 3;
  ocs2::StageInfo info;
  info.time = policy.times[node];
  info.mode = policy.modeSchedule.modeAt(info.time);
  info.targets = &snapshot.mpc->lastTargets().targets;
  NodeEvaluation cached, uncached;
  const pmpc::model::Model& m = *robot()->model;
  KinematicsScratch& scratch = threadScratch(m);
  scratch.invalidate();
  const long fkBefore = scratch.kinematicsEvaluations;
  cached.run(problem, info, policy.states[node], policy.inputs[node]);
  EXPECT_EQ(scratch.kinematicsEvaluations - fkBefore, 1);
  setKinematicsCaching(false);
  uncached.run(problem, info, policy.states[node], policy.inputs[node]);
  setKinematicsCaching(true);
  EXPECT_EQ(cached.sum, uncached.sum);
  EXPECT_EQ(cached.cost.f, uncached.cost.f);
  EXPECT_TRUE(cached.cost.dfdxx == uncached.cost.dfdxx);
  EXPECT_TRUE(cached.cost.dfdux == uncached.cost.dfdux);
  for (std::size_t i = 0; i < cached.lin.size(); ++i) {
    EXPECT_TRUE(cached.lin[i].dfdx == uncached.lin[i].dfdx) << "term " << i;
    EXPECT_TRUE(cached.lin[i].dfdu == uncached.lin[i].dfdu) << "term " << i;
    EXPECT_TRUE(cached.value[i] == uncached.value[i]) << "term " << i;
  }
}

// The loopshaped barrier terms of the 48-state problem (LoopshapedBarrierCost) keep one scratch
// per term and row count: once every mode was seen, no node allocates. Same for its stage costs.
TEST(LocomotionNoAllocation, LoopshapedBarrierTermsAllocateNothingOnceSized) {
  TrotSnapshot snapshot;
  const ocs2::Policy& policy = snapshot.mpc->policy();
  const ocs2::OptimalControlProblem& shaped = *snapshot.mpc->problem().shaped;
  ocs2::ScalarFunctionQuadraticApproximation cost;
  double sum = 0.0;
  auto runAll = [&] {
    for (std::size_t k = 0; k + 1 < policy.times.size(); ++k) {
      ocs2::StageInfo info;
      info.time = policy.times[k];
      info.mode = policy.modeSchedule.modeAt(info.time);
      info.targets = &snapshot.mpc->lastTargets().targets;
      cost.setZero(48, 24);
      for (const auto& term : shaped.softInequalities) {
        term->addQuadraticApproximation(info, policy.states[k], policy.inputs[k], cost);
        sum += term->value(info, policy.states[k], policy.inputs[k]);
      }
      // Tracking and joint limits mapped straight into (X, nu) (LoopshapedStageCost).
      for (const auto& term : shaped.stageCosts) {
        term->addQuadraticApproximation(info, policy.states[k], policy.inputs[k], cost);
        sum += term->value(info, policy.states[k], policy.inputs[k]);
      }
    }
  };
  runAll();  // sizes every (term, row count) scratch
  const long before = allocations.load();
  runAll();
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}
