#pragma once

#include "ocs2_core/constraint/equality_projection.h"
#include "ocs2_core/core/approximation.h"
#include "ocs2_core/qp/ocp_qp.h"

namespace ocs2 {

/// Linear-quadratic model of one shooting node in step coordinates (dx_k, du_k) (6.30):
///   dx_{k+1} = b + A dx + B du            (dynamics.f = b, the defect f^d(x_k, u_k) - x_{k+1})
///   cost     = quadratic model (GGN + barrier curvature, p.s.d.)
///   g + Dx dx + Du du = 0                 (equalities, eliminated by `projection`, 6.33)
///   c + Cx dx + Cu du >= 0                (hard rows for the interior-point QP)
struct NodeLqModel {
  VectorFunctionLinearApproximation dynamics;
  ScalarFunctionQuadraticApproximation cost;
  VectorFunctionLinearApproximation equalities;
  VectorFunctionLinearApproximation inequalities;
  EqualityProjection projection;
  EqualityProjectionWorkspace projectionWorkspace;
  ScalarFunctionQuadraticApproximation projectedCost;
  VectorFunctionLinearApproximation projectedDynamics;
};

/// Projects the node (if it has equalities; projection must be computed) and writes the
/// resulting stage of the OcpQp (6.35): Q, R, S, q, r, A, B, b and the hard rows mapped through
/// du = Pu dv + Px dx + p. isTerminal: only the cost's state part is used.
void assembleQpStage(NodeLqModel& node, bool isTerminal, OcpQpStage& stage);

/// Node model whose cost, dynamics and hard rows are those of an OcpQp stage (no equalities):
/// for benchmarks and tests that add equalities to a QP.
void nodeModelFromStage(const OcpQpStage& stage, NodeLqModel& node);

/// du = Pu dv + Px dx + p and the full-input gain K = Px + Pu K~ (for the feedback policy).
void expandProjectedInput(const NodeLqModel& node, const vector_t& dx, const vector_t& dv,
                          vector_t& du);
void expandProjectedGain(const NodeLqModel& node, const matrix_t& projectedGain, matrix_t& gain);

}  // namespace ocs2
