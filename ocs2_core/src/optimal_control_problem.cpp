#include "ocs2_core/core/optimal_control_problem.h"

#include <stdexcept>
#include <string>

namespace ocs2 {

void OptimalControlProblem::validate() const {
  if (!dynamics) {
    throw std::invalid_argument("OptimalControlProblem: dynamics is null");
  }
  if (dynamics->stateDim() < 1 || dynamics->inputDim() < 0) {
    throw std::invalid_argument("OptimalControlProblem: need stateDim >= 1 and inputDim >= 0");
  }
  auto checkList = [](const auto& list, const char* name) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i]) {
        throw std::invalid_argument(std::string("OptimalControlProblem: ") + name + "[" +
                                    std::to_string(i) + "] is null");
      }
    }
  };
  checkList(stageCosts, "stageCosts");
  checkList(softInequalities, "softInequalities");
  checkList(terminalCosts, "terminalCosts");
  checkList(equalityConstraints, "equalityConstraints");
  checkList(hardInequalities, "hardInequalities");
}

}  // namespace ocs2
