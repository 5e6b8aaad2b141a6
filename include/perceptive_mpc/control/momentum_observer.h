#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/model.h"

namespace pmpc::control {

/// Generalized-momentum disturbance observer (De Luca; contact detection as in Bledt et al.
/// 2018, thesis 6.6): with p = M(q) v and M v_dot + h = S^T tau + tau_ext,
///     p_dot = S^T tau + tau_ext - h + M_dot v        (M_dot = C + C^T),
///     r(t)  = K_o ( p(t) - p(0) - int_0^t (S^T tau - h + M_dot v + r) ds )   ->  tau_ext
/// as a first-order filter of bandwidth K_o. M_dot v is the backward difference of M over the
/// tick. The foot forces follow from each leg's joint rows, tau_ext,leg = J_leg^T lambda_i
/// (contacts only at the feet), and a foot is in contact when lambda_i . z exceeds a threshold.
class MomentumObserver {
 public:
  MomentumObserver(const model::Model& model, const std::vector<std::string>& footFrames,
                   double gain, double contactForceThreshold);

  /// Starts the observer at (q, v) with zero estimate.
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  /// One tick: measured q, v at the END of the tick, joint torques applied DURING it, dt [s].
  void update(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
              const Eigen::VectorXd& jointTorques, double dt);

  const Eigen::VectorXd& externalTorque() const { return residual_; }  ///< tau_ext estimate
  const std::array<Eigen::Vector3d, 4>& footForces() const { return footForces_; }
  const std::array<bool, 4>& contacts() const { return contacts_; }

 private:
  const model::Model& model_;
  model::Data data_;
  std::array<int, 4> footFrames_{};
  double gain_, threshold_;
  Eigen::VectorXd initialMomentum_, integral_, residual_, momentum_, rate_;
  Eigen::MatrixXd previousMass_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
  std::array<Eigen::Vector3d, 4> footForces_{};
  std::array<bool, 4> contacts_{};
  bool initialized_ = false;
};

}  // namespace pmpc::control
