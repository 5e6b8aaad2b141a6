#include "ocs2_core/loopshaping/loopshaping_policy.h"

#include <stdexcept>
#include <string>

namespace ocs2 {

Policy loopshapingSystemPolicy(const FilterRealization& s, LoopshapingPattern pattern,
                               int originalStateDim, const Policy& augmented) {
  if (pattern == LoopshapingPattern::Output) {
    return augmented;
  }
  const int nu = static_cast<int>(s.D.size());
  const int nx = originalStateDim;
  Policy out;
  out.times = augmented.times;
  out.states = augmented.states;
  out.modeSchedule = augmented.modeSchedule;
  out.inputs.resize(augmented.inputs.size());
  out.gains.resize(augmented.gains.size());
  for (std::size_t k = 0; k < augmented.times.size(); ++k) {
    const vector_t& X = augmented.states[k];
    const vector_t& nuStar = augmented.inputs[k];
    const matrix_t& K = augmented.gains[k];
    if (X.size() != nx + nu || nuStar.size() != nu || K.rows() != nu || K.cols() != nx + nu) {
      throw std::invalid_argument("loopshapingSystemPolicy: node " + std::to_string(k) +
                                  " has state/input/gain sizes " + std::to_string(X.size()) + "/" +
                                  std::to_string(nuStar.size()) + "/" + std::to_string(K.rows()) +
                                  "x" + std::to_string(K.cols()) + ", expected " +
                                  std::to_string(nx + nu) + "/" + std::to_string(nu) + "/" +
                                  std::to_string(nu) + "x" + std::to_string(nx + nu));
    }
    // u* = C_s x_s* + D_s nu*   (3.19, feedforward)
    out.inputs[k] = s.C.cwiseProduct(X.tail(nu)) + s.D.cwiseProduct(nuStar);
    // K_u = D_s [K_nu,x  K_nu,xs] + [0  C_s]   (3.19, first block row)
    out.gains[k] = s.D.asDiagonal() * K;
    out.gains[k].rightCols(nu).diagonal() += s.C;
  }
  return out;
}

}  // namespace ocs2
