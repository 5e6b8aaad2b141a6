#pragma once

#include <Eigen/Core>

#include "pmpc_wbc/dense_qp_solver.h"
#include "pmpc_wbc/null_space_qr.h"
#include "pmpc_wbc/wbc_settings.h"
#include "pmpc_wbc/wbc_tasks.h"

namespace pmpc::wbc {

/// Solves the tasks of WbcTasks for x = [qdd; lambda] in one of two ways; both first eliminate
/// the equalities E x = e exactly, x = x0 + Z0 z with Z0 an orthonormal basis of null(E) (the
/// equations of motion and contact constraints hold to machine precision whatever the weights).
///
/// Weighted (thesis 6.6.2): one QP in z,
///     min sum_k w_k^2 |A_k x - b_k|^2 + eps |x - x_rest|^2   s.t.  D x >= f.
///
/// Hierarchical (thesis 5.4.3, Bellicoso et al. 2016): priority 0 = E, D; priority 1 = torso
/// and swing (weighted among themselves as above); priority 2 = contact forces. Level k solves
///     min |A_k (x + Z z) - b_k|^2 + eps |x + Z z - x_rest|^2   s.t.  D (x + Z z) >= f - w0,
/// then x += Z z and Z <- Z null(A_k Z): lower levels can never change what higher levels got.
/// The inequalities belong to priority 0; their slack w0 = 0 unless they are infeasible, in
/// which case w0 comes from min |w|^2 s.t. D x + w >= f (both resolutions use this fallback).
///
/// x_rest = [0; lambda_ref] and eps = regularization * mean Hessian diagonal keep each QP
/// strictly convex in directions no task constrains. All work is in pre-allocated buffers.
class TaskResolver {
 public:
  explicit TaskResolver(const WbcSettings& settings);

  /// Returns false if the QP failed (status()); x then holds x0 (equalities only).
  bool solve(const WbcTasks& tasks, WbcResolution resolution,
             Eigen::Matrix<double, kNumVariables, 1>& x);

  QpStatus status() const { return status_; }
  bool inequalitiesRelaxed() const { return relaxed_; }
  int qpIterations() const { return iterations_; }
  int numLevelsSolved() const { return levels_; }

 private:
  /// One QP in the current null space Z (k columns): rows A (nrows x 30) with target b.
  bool solveLevel(const WbcTasks& tasks, const Eigen::Ref<const Eigen::MatrixXd>& a,
                  const Eigen::Ref<const Eigen::VectorXd>& b, DenseQpSolver& solver);
  /// Z <- Z null(A Z) after a level (A Z still in az_).
  void descendNullSpace(int rows);
  /// Slack of the priority-0 inequalities at the current x over the current null space.
  bool relaxInequalities(const WbcTasks& tasks);

  WbcSettings settings_;
  NullSpaceQr equalityQr_, levelQr_;
  DenseQpSolver weightedSolver_, torsoSwingSolver_, forceSolver_, slackSolver_;
  Eigen::Matrix<double, kNumVariables, 1> x_;
  Eigen::MatrixXd basis_, basisNext_;  ///< Z (30 x k)
  int k_ = 0;
  Eigen::MatrixXd stacked_, az_, hessian_, dz_, slackHessian_, slackConstraint_;
  Eigen::VectorXd stackedTarget_, residual_, gradient_, fz_, slack_, slackGradient_, step_;
  Eigen::MatrixXd noEquality_;
  Eigen::VectorXd noEqualityRhs_;
  QpStatus status_ = QpStatus::kOptimal;
  bool relaxed_ = false;
  int iterations_ = 0;
  int levels_ = 0;
};

}  // namespace pmpc::wbc
