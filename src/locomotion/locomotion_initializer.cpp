#include "perceptive_mpc/locomotion/locomotion_initializer.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

LocomotionInitializer::LocomotionInitializer(double massTimesGravity,
                                             ocs2::FilterRealization filter)
    : massTimesGravity_(massTimesGravity), filter_(std::move(filter)) {
  if (!(massTimesGravity_ >= 0.0) || filter_.A.size() != S::kInputDim ||
      filter_.B.size() != S::kInputDim || filter_.C.size() != S::kInputDim ||
      filter_.D.size() != S::kInputDim) {
    throw std::invalid_argument(
        "LocomotionInitializer: need m g >= 0 and a realization of the 24 inputs");
  }
  for (int i = 0; i < 12; ++i) {
    if (filter_.A[S::kForces + i] != 0.0 || filter_.B[S::kForces + i] == 0.0 ||
        filter_.C[S::kForces + i] == 0.0) {
      throw std::invalid_argument("LocomotionInitializer: force channel " + std::to_string(i) +
                                  " is not an integrator (A = 0, B != 0, C != 0)");
    }
  }
}

void LocomotionInitializer::initialize(const std::vector<ocs2::GridNode>& grid,
                                       const std::vector<ocs2::NodeGuess>& guesses,
                                       const ocs2::TargetTrajectories& /*targets*/,
                                       std::vector<ocs2::vector_t>& x,
                                       std::vector<ocs2::vector_t>& u) const {
  // A cold start (no previous solution, every node Cold) is left to the solver's own guess (x-hat
  // and the target input): there is no shifted plan to repair. Rewriting it (equal weight shares,
  // zero swing force) sent the first real-time iterations of the 2 s box plan into another local
  // plan (a swing collision row held at -13 mm from 0.09 s on, the base 1 cm behind at 0.2 s and
  // 17 cm at 1.5 s) whose LH knee ends up 5.1 mm inside the box; with the cold start left alone
  // the knee keeps +4.7 mm (+3.5 mm without the initializer).
  if (std::any_of(guesses.begin(), guesses.end(),
                  [](const ocs2::NodeGuess& g) { return g.origin == ocs2::GuessOrigin::Cold; })) {
    return;
  }
  const int N = static_cast<int>(grid.size()) - 1;
  auto at = [](int k) { return static_cast<std::size_t>(k); };
  // Nodes whose guess was planned for another mode: all forces are re-guessed.
  thread_local std::vector<char> modeReset, legReset;
  thread_local std::vector<Eigen::Vector3d> target;  // force filter state per node, one leg
  modeReset.assign(at(N + 1), 0);
  for (int k = 1; k <= N; ++k) {
    const ocs2::NodeGuess& g = guesses[at(k)];
    modeReset[at(k)] = !grid[at(k)].preEvent && g.origin != ocs2::GuessOrigin::Shifted &&
                       g.guessMode != grid[at(k)].mode;
  }
  legReset.resize(at(N + 1));
  target.resize(at(N + 1));
  for (int l = 0; l < kNumLegs; ++l) {
    const int channel = S::kForces + 3 * l;
    const int stateIndex = S::kStateDim + channel;
    // Targets of the force filter state. A swing leg carries no force on ANY node: a shifted
    // guess interpolates the solution's filter state, which in swing alternates in sign from
    // node to node (lambda = C s + D nu = 0 gives s_{k+1} = (1 - h C / D) s_k, -0.5 at
    // h = 15 ms) whenever the plan lifts off with s != 0, so interpolated swing nodes violate
    // (6.25) by tens of N. The first stance node after a touchdown keeps zero; the force rises
    // on its interval.
    int previousRegular = -1;
    for (int k = 0; k <= N; ++k) {
      const ocs2::GridNode& node = grid[at(k)];
      legReset[at(k)] = 0;
      if (node.preEvent) {
        continue;
      }
      Eigen::Vector3d& s = target[at(k)];
      s = x[at(k)].segment<3>(stateIndex);
      const bool stance = inContact(node.mode, l);
      const bool touchdown =
          stance && previousRegular >= 0 && !inContact(grid[at(previousRegular)].mode, l);
      previousRegular = k;
      if (k == 0 || !(modeReset[at(k)] || !stance || touchdown)) {
        continue;
      }
      legReset[at(k)] = 1;
      s.setZero();
      if (stance && !touchdown) {
        s.z() = massTimesGravity_ / numContacts(node.mode) / filter_.C[channel + 2];
      }
    }
    // A pre-event node takes the state of its post-event node (the jump keeps the filter state).
    for (int k = N - 1; k >= 1; --k) {
      if (grid[at(k)].preEvent && legReset[at(k + 1)]) {
        target[at(k)] = target[at(k + 1)];
        legReset[at(k)] = 1;
      }
    }
    // Auxiliary inputs of the intervals next to re-guessed nodes: s_{k+1} = s_k + h B nu_k on a
    // stance interval (unloading before a lift-off, loading after a touchdown), nu = 0 in swing.
    for (int k = 0; k < N; ++k) {
      const ocs2::GridNode& node = grid[at(k)];
      if (node.preEvent || !(legReset[at(k)] || legReset[at(k + 1)])) {
        continue;
      }
      const double h = grid[at(k + 1)].time - node.time;
      auto nu = u[at(k)].segment<3>(channel);
      if (inContact(node.mode, l) && h > 0.0) {
        for (int i = 0; i < 3; ++i) {
          nu[i] = (target[at(k + 1)][i] - target[at(k)][i]) / (h * filter_.B[channel + i]);
        }
      } else if (legReset[at(k)]) {
        nu.setZero();
      }
    }
    for (int k = 1; k <= N; ++k) {
      if (legReset[at(k)]) {
        x[at(k)].segment<3>(stateIndex) = target[at(k)];
      }
    }
  }
}

}  // namespace pmpc::locomotion
