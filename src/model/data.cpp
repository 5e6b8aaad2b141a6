#include "perceptive_mpc/model/data.h"

namespace pmpc::model {

Data::Data(const Model& model)
    : parentFromBody(model.bodies.size()),
      worldFromBody(model.bodies.size()),
      bodyVelocity(model.bodies.size(), Vector6d::Zero()),
      bodyBiasAcceleration(model.bodies.size(), Vector6d::Zero()),
      bodyAcceleration(model.bodies.size(), Vector6d::Zero()),
      bodyForce(model.bodies.size(), Vector6d::Zero()),
      compositeInertia(model.bodies.size(), Matrix6d::Zero()),
      jointMotion(model.bodies.size(), Vector6d::Zero()),
      massMatrix(Eigen::MatrixXd::Zero(model.nv(), model.nv())),
      generalizedForce(Eigen::VectorXd::Zero(model.nv())),
      zeroVelocity(Eigen::VectorXd::Zero(model.nv())) {
  for (std::size_t k = 1; k < model.bodies.size(); ++k) {
    jointMotion[k].tail<3>() = model.bodies[k].axis;
  }
}

}  // namespace pmpc::model
