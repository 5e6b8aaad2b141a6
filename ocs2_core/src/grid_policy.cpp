#include "ocs2_core/policy/grid_policy.h"

namespace ocs2 {

void fillPolicyFromGrid(const std::vector<GridNode>& grid, const std::vector<vector_t>& states,
                        const std::vector<vector_t>& inputs, const std::vector<matrix_t>& gains,
                        Policy& policy) {
  const int N = static_cast<int>(grid.size()) - 1;
  policy.times.resize(N + 1);
  policy.states.resize(N + 1);
  policy.inputs.resize(N + 1);
  policy.gains.resize(N + 1);
  int lastRegular = 0;
  for (int k = 0; k <= N; ++k) {
    policy.times[k] = grid[k].time;
    policy.states[k] = states[k];
    if (k < N && !grid[k].preEvent) {
      lastRegular = k;
    }
    policy.inputs[k] = inputs[lastRegular];
    policy.gains[k] = gains[lastRegular];
  }
}

}  // namespace ocs2
