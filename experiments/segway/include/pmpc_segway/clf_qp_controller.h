#pragma once

#include "pmpc_segway/segway_clf.h"

namespace pmpc::segway {

/// Exact l1-l2 slack penalty phi(s) = z s + 1/2 Z s^2 (4.11, Sokaert and Rawlings).
struct SlackPenalty {
  double linear = 1e4;     ///< z
  double quadratic = 1e4;  ///< Z
};

struct ClfQpResult {
  double input = 0.0;
  double slack = 0.0;
};

/// CLF-QP (4.24): min_{u in [-uMax, uMax], s >= 0} 1/2 u^2 + z s + 1/2 Z s^2
///                s.t. h_CLF(x, u) = a(x) + b(x) u <= s.
/// Solved exactly: the optimal slack is s(u) = max(0, a + b u), so the problem is a convex
/// piecewise-quadratic function of u on an interval; its minimum is among the stationary points
/// of the two pieces, the kink u = -a/b and the bounds.
ClfQpResult solveClfQp(double a, double b, double uMax, const SlackPenalty& penalty);

class ClfQpController {
 public:
  ClfQpController(const SegwayClf& clf, double uMax, SlackPenalty penalty = {})
      : clf_(clf), uMax_(uMax), penalty_(penalty) {}
  ClfQpResult compute(const Vector4& x, double thetaDesired) const;

 private:
  SegwayClf clf_;
  double uMax_;
  SlackPenalty penalty_;
};

}  // namespace pmpc::segway
