#pragma once

#include <vector>

#include "ocs2_core/core/target_trajectories.h"
#include "ocs2_core/core/time_grid.h"
#include "ocs2_core/core/types.h"

namespace ocs2 {

/// Where the solver's initial guess of a node comes from (SqpSolver's warm start).
enum class GuessOrigin : char {
  Shifted,      ///< interpolated from the previous solution, which planned the same mode there
  ModeChanged,  ///< interpolated from the previous solution, which planned another mode there
  Extended,     ///< after the previous solution's end: its inputs are held, its states integrated
  Cold,         ///< no previous solution: the initial state and the target input (or zero)
};

struct NodeGuess {
  GuessOrigin origin = GuessOrigin::Cold;
  /// Mode the guess was planned for (the previous solution's mode on the node's interval; for
  /// Extended nodes its last mode). Equal to the grid mode for Shifted, undefined for Cold.
  int guessMode = 0;
};

/// Problem-specific part of the warm start. Real-time iteration shifts the previous solution
/// onto the new grid (thesis 6.5), which cannot supply nodes that enter the horizon or whose
/// mode changed (an event entered or moved): a held input there violates the new mode's
/// equality constraints (e.g. a loaded leg now in swing). The initializer rewrites such nodes
/// with a guess consistent with their mode.
///
/// Called once per solve, before the first LQ approximation, with the shifted guess of every
/// node: u[k] is empty at pre-event nodes and at the terminal node. It may rewrite any node but
/// x[0]. Afterwards the solver integrates the states of Extended nodes from their predecessor
/// with its (rewritten) input, so for those nodes the inputs are what counts.
/// Terms are shared by solvers and threads: implementations are const and thread-safe, and
/// should not allocate once their scratch is sized.
class Initializer {
 public:
  virtual ~Initializer() = default;
  virtual void initialize(const std::vector<GridNode>& grid, const std::vector<NodeGuess>& guesses,
                          const TargetTrajectories& targets, std::vector<vector_t>& x,
                          std::vector<vector_t>& u) const = 0;
};

}  // namespace ocs2
