#include "ocs2_core/qp/node_lq_model.h"

#include "kernels/eigen_kernels.h"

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
  if (projected) {
    // Written straight into the stage: no projected copy of the node in between.
    const EqualityProjection& P = node.projection;
    projectQuadraticCost(node.cost, P, stage.Q, stage.R, stage.S, stage.q, stage.r);
    projectLinearDynamics(node.dynamics, P, stage.A, stage.B, stage.b);
  } else {
    stage.Q = node.cost.dfdxx;
    stage.R = node.cost.dfduu;
    stage.S = node.cost.dfdux;
    stage.q = node.cost.dfdx;
    stage.r = node.cost.dfdu;
    stage.A = node.dynamics.dfdx;
    stage.B = node.dynamics.dfdu;
    stage.b = node.dynamics.f;
  }
  const auto& ineq = node.inequalities;
  if (projected && ineq.f.size() > 0) {
    // Cu du = (Cu Q1)(Y dx + y) + (Cu Q2) v.
    const EqualityProjection& P = node.projection;
    const int m = P.rank;
    matrix_t& CuQ = P.scratch.CuQ;
    CuQ.noalias() = ineq.dfdu * P.basis;
    stage.c = ineq.f;
    stage.c.noalias() += CuQ.leftCols(m) * P.y;
    stage.Cx = ineq.dfdx;
    stage.Cx.noalias() += CuQ.leftCols(m) * P.Y;
    stage.Cu = CuQ.rightCols(CuQ.cols() - m);
  } else {
    stage.c = ineq.f;
    stage.Cx = ineq.dfdx;
    stage.Cu = ineq.dfdu;
  }
}

void nodeModelFromStage(const OcpQpStage& st, NodeLqModel& node) {
  const int nx = static_cast<int>(st.Q.rows());
  const int nu = static_cast<int>(st.R.rows());
  node.cost.setZero(nx, nu);
  node.cost.dfdxx = st.Q;
  node.cost.dfduu = st.R;
  node.cost.dfdux = st.S;
  node.cost.dfdx = st.q;
  node.cost.dfdu = st.r;
  node.dynamics.f = st.b;
  node.dynamics.dfdx = st.A;
  node.dynamics.dfdu = st.B;
  node.inequalities.f = st.c;
  node.inequalities.dfdx = st.Cx;
  node.inequalities.dfdu = st.Cu;
  node.equalities.setZero(0, nx, nu);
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
  kernels::gemm(1.0, node.projection.Pu, projectedGain, gain, false);
}

}  // namespace ocs2
