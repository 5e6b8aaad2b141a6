#pragma once

#include <Eigen/Core>

namespace pmpc::locomotion {

/// Orthonormal basis (columns) of the controllable subspace of x' = A x + B u: the Krylov space
/// span{B, AB, A^2 B, ...}, built by the staircase iteration (orthogonalize each new block
/// against the basis, keep directions whose singular value exceeds `relativeTolerance` times
/// the scale of A resp. B).
Eigen::MatrixXd controllableSubspace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     double relativeTolerance = 1e-9);

/// S_LQR of (6.24) when the linearized model has uncontrollable directions that the stage cost
/// still weights (the stance foot positions of the projected ANYmal model: fixed by the
/// zero-velocity equalities, yet tracked), which leaves the infinite-horizon LQR without a
/// finite solution. The LQR is solved on the controllable subspace V (z = V'x, A_c = V'AV,
/// B_c = V'B, Q_c = V'QV, P_c = PV, transcription as ocs2::lqrCostToGo with step dt) and lifted
/// back as S = V S_c V': the terminal cost weighs exactly the directions the MPC can steer,
/// the uncontrollable ones (constant over the tail) are not charged.
struct ControllableLqr {
  Eigen::MatrixXd S;      ///< n x n, p.s.d., zero on the uncontrollable complement
  Eigen::MatrixXd basis;  ///< V (n x r)
  Eigen::MatrixXd K;      ///< u = K x (m x n), the reduced LQR gain lifted: K_c V'
  double residual = 0.0;  ///< of the reduced discrete Riccati equation
};
/// Throws std::runtime_error if the reduced LQR has no solution.
ControllableLqr controllableSubspaceLqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                        const Eigen::MatrixXd& P, double dt,
                                        double relativeTolerance = 1e-9);

}  // namespace pmpc::locomotion
