#include "ocs2_core/qp/node_lq_model.h"

namespace ocs2 {

void assembleQpStage(NodeLqModel& node, bool isTerminal, OcpQpStage& stage) {
  if (isTerminal) {
    stage.Q = node.cost.dfdxx;
    stage.q = node.cost.dfdx;
    const int nx = static_cast<int>(node.cost.dfdx.size());
    stage.R.resize(0, 0);
    stage.S.resize(0, nx);
    stage.r.resize(0);
    stage.Cx.resize(0, nx);
    stage.Cu.resize(0, 0);
    stage.c.resize(0);
    return;
  }
  const bool projected = node.equalities.f.size() > 0;
  const ScalarFunctionQuadraticApproximation* cost = &node.cost;
  const VectorFunctionLinearApproximation* dyn = &node.dynamics;
  if (projected) {
    projectQuadraticCost(node.cost, node.projection, node.projectedCost);
    projectLinearDynamics(node.dynamics, node.projection, node.projectedDynamics);
    cost = &node.projectedCost;
    dyn = &node.projectedDynamics;
  }
  stage.Q = cost->dfdxx;
  stage.R = cost->dfduu;
  stage.S = cost->dfdux;
  stage.q = cost->dfdx;
  stage.r = cost->dfdu;
  stage.A = dyn->dfdx;
  stage.B = dyn->dfdu;
  stage.b = dyn->f;
  const auto& ineq = node.inequalities;
  if (projected && ineq.f.size() > 0) {
    const EqualityProjection& P = node.projection;
    stage.c = ineq.f;
    stage.c.noalias() += ineq.dfdu * P.p;
    stage.Cx = ineq.dfdx;
    stage.Cx.noalias() += ineq.dfdu * P.Px;
    stage.Cu.noalias() = ineq.dfdu * P.Pu;
  } else {
    stage.c = ineq.f;
    stage.Cx = ineq.dfdx;
    stage.Cu = ineq.dfdu;
  }
}

void expandProjectedInput(const NodeLqModel& node, const vector_t& dx, const vector_t& dv,
                          vector_t& du) {
  if (node.equalities.f.size() == 0) {
    du = dv;
    return;
  }
  const EqualityProjection& P = node.projection;
  du = P.p;
  du.noalias() += P.Px * dx;
  du.noalias() += P.Pu * dv;
}

void expandProjectedGain(const NodeLqModel& node, const matrix_t& projectedGain, matrix_t& gain) {
  if (node.equalities.f.size() == 0) {
    gain = projectedGain;
    return;
  }
  gain = node.projection.Px;
  gain.noalias() += node.projection.Pu * projectedGain;
}

}  // namespace ocs2
