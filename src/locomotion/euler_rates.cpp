#include "perceptive_mpc/locomotion/euler_rates.h"

#include <cmath>

namespace pmpc::locomotion {

// omega_body = Rx(roll)' Ry(pitch)' [0 0 yaw_dot]' + Rx(roll)' [0 pitch_dot 0]' + [roll_dot 0 0]'.
Eigen::Matrix3d bodyRatesFromEulerRates(const Eigen::Vector3d& ypr) {
  const double sp = std::sin(ypr[1]), cp = std::cos(ypr[1]);
  const double sr = std::sin(ypr[2]), cr = std::cos(ypr[2]);
  Eigen::Matrix3d E;
  E << -sp, 0.0, 1.0,    //
      sr * cp, cr, 0.0,  //
      cr * cp, -sr, 0.0;
  return E;
}

Eigen::Matrix3d eulerRatesFromBodyRates(const Eigen::Vector3d& ypr) {
  const double cp = std::cos(ypr[1]), tp = std::tan(ypr[1]);
  const double sr = std::sin(ypr[2]), cr = std::cos(ypr[2]);
  Eigen::Matrix3d T;
  T << 0.0, sr / cp, cr / cp,  //
      0.0, cr, -sr,            //
      1.0, sr * tp, cr * tp;
  return T;
}

Eigen::Matrix3d eulerRatesDerivative(const Eigen::Vector3d& ypr, const Eigen::Vector3d& w) {
  const double sp = std::sin(ypr[1]), cp = std::cos(ypr[1]), tp = std::tan(ypr[1]);
  const double sr = std::sin(ypr[2]), cr = std::cos(ypr[2]);
  const double a = sr * w[1] + cr * w[2];  // appears in the yaw and roll rates
  const double b = cr * w[1] - sr * w[2];  // its derivative w.r.t. roll
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
  D(0, 1) = a * sp / (cp * cp);
  D(0, 2) = b / cp;
  D(1, 2) = -a;
  D(2, 1) = a / (cp * cp);
  D(2, 2) = tp * b;
  return D;
}

}  // namespace pmpc::locomotion
