#include "ocs2_core/cost/lqr_terminal_weight.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace ocs2 {

LqrCostToGo discreteLqrCostToGo(const matrix_t& Ad, const matrix_t& Bd, const matrix_t& Qd,
                                const matrix_t& Rd, const matrix_t& Pd) {
  const int nx = static_cast<int>(Ad.rows());
  const int nu = static_cast<int>(Bd.cols());
  if (Ad.cols() != nx || Bd.rows() != nx || Qd.rows() != nx || Qd.cols() != nx || Rd.rows() != nu ||
      Rd.cols() != nu || (Pd.size() != 0 && (Pd.rows() != nu || Pd.cols() != nx))) {
    throw std::invalid_argument("lqrCostToGo: inconsistent sizes of A, B, Q, R, P");
  }
  const matrix_t P = Pd.size() == 0 ? matrix_t::Zero(nu, nx) : Pd;
  Eigen::LLT<matrix_t> Rllt(Rd);
  if (Rllt.info() != Eigen::Success) {
    throw std::runtime_error("lqrCostToGo: R is not positive definite");
  }
  // Remove the cross term: u = v - R^{-1} P x.
  matrix_t Ak = Ad - Bd * Rllt.solve(P);
  matrix_t Hk = Qd - P.transpose() * Rllt.solve(P);
  matrix_t Gk = Bd * Rllt.solve(Bd.transpose());
  const matrix_t I = matrix_t::Identity(nx, nx);
  LqrCostToGo result;
  // Structure-preserving doubling (Chu et al. 2004): H_k -> X, the stabilizing DARE solution.
  for (int it = 1; it <= 100; ++it) {
    const Eigen::PartialPivLU<matrix_t> W(I + Gk * Hk);
    const matrix_t WA = W.solve(Ak);  // (I + G H)^{-1} A
    const matrix_t WG = W.solve(Gk);  // (I + G H)^{-1} G
    const matrix_t Hnext = Hk + Ak.transpose() * Hk * WA;
    Gk = Gk + Ak * WG * Ak.transpose();
    Ak = Ak * WA;
    const scalar_t change = (Hnext - Hk).lpNorm<Eigen::Infinity>();
    Hk = 0.5 * (Hnext + Hnext.transpose());
    result.iterations = it;
    if (!Hk.allFinite()) {
      break;
    }
    if (change <= 1e-13 * std::max(1.0, Hk.lpNorm<Eigen::Infinity>())) {
      break;
    }
  }
  result.S = Hk;
  const matrix_t Huu = Rd + Bd.transpose() * Hk * Bd;
  result.K = -Huu.llt().solve(Bd.transpose() * Hk * Ad + P);
  // DARE residual: X = Q + A'XA - (A'XB + P')(R + B'XB)^{-1}(B'XA + P).
  const matrix_t Hux = Bd.transpose() * Hk * Ad + P;
  const matrix_t residual =
      Qd + Ad.transpose() * Hk * Ad - Hux.transpose() * Huu.llt().solve(Hux) - Hk;
  result.residual = residual.lpNorm<Eigen::Infinity>();
  if (!Hk.allFinite() || !(result.residual <= 1e-6 * std::max(1.0, Hk.lpNorm<Eigen::Infinity>()))) {
    throw std::runtime_error(
        "lqrCostToGo: the Riccati equation did not converge ((A, B) not stabilizable or (A, Q) "
        "not detectable?)");
  }
  return result;
}

LqrCostToGo lqrCostToGo(const matrix_t& A, const matrix_t& B, const matrix_t& Q, const matrix_t& R,
                        const matrix_t& P, scalar_t dt) {
  if (!(dt > 0.0)) {
    throw std::invalid_argument("lqrCostToGo: dt must be > 0");
  }
  const int nx = static_cast<int>(A.rows());
  if (A.cols() != nx || B.rows() != nx) {
    throw std::invalid_argument("lqrCostToGo: inconsistent sizes of A and B");
  }
  // One RK4 step of x' = A x + B u with zero-order hold, as the transcription computes it.
  const matrix_t I = matrix_t::Identity(nx, nx);
  const matrix_t Ah = A * dt;
  const matrix_t Phi = I + Ah + Ah * Ah / 2.0 + Ah * Ah * Ah / 6.0 + Ah * Ah * Ah * Ah / 24.0;
  const matrix_t Gam = (I + Ah / 2.0 + Ah * Ah / 6.0 + Ah * Ah * Ah / 24.0) * B * dt;
  const matrix_t Pcross = P.size() == 0 ? matrix_t::Zero(B.cols(), nx) : P;
  return discreteLqrCostToGo(Phi, Gam, Q * dt, R * dt, Pcross * dt);
}

}  // namespace ocs2
