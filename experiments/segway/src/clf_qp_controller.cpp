#include "pmpc_segway/clf_qp_controller.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pmpc::segway {

ClfQpResult solveClfQp(double a, double b, double uMax, const SlackPenalty& penalty) {
  if (!std::isfinite(a) || !std::isfinite(b) || !(uMax > 0.0)) {
    throw std::invalid_argument("solveClfQp: non-finite CLF data or uMax <= 0");
  }
  const double z = penalty.linear, Z = penalty.quadratic;
  auto slackOf = [&](double u) { return std::max(0.0, a + b * u); };
  auto objective = [&](double u) {
    const double s = slackOf(u);
    return 0.5 * u * u + z * s + 0.5 * Z * s * s;
  };
  // Stationary points: piece s = 0 -> u = 0; piece s = a + b u -> u + z b + Z b (a + b u) = 0.
  std::array<double, 5> candidates = {0.0, -(z * b + Z * a * b) / (1.0 + Z * b * b), -uMax, uMax,
                                      0.0};
  int count = 4;
  if (b != 0.0) {
    candidates[4] = -a / b;
    count = 5;
  }
  double best = std::numeric_limits<double>::infinity();
  ClfQpResult result;
  for (int i = 0; i < count; ++i) {
    const double u = std::clamp(candidates[static_cast<std::size_t>(i)], -uMax, uMax);
    const double value = objective(u);
    if (value < best) {
      best = value;
      result.input = u;
      result.slack = slackOf(u);
    }
  }
  return result;
}

ClfQpResult ClfQpController::compute(const Vector4& x, double thetaDesired) const {
  double a = 0.0, b = 0.0;
  clf_.clfConstraintAffine(x, thetaDesired, a, b);
  return solveClfQp(a, b, uMax_, penalty_);
}

}  // namespace pmpc::segway
