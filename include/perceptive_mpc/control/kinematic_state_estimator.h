#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/model.h"

namespace pmpc::control {

struct KinematicEstimatorSettings {
  double accelerometerNoise = 0.5;     ///< process noise of the base velocity [m/s^2]
  double positionProcessNoise = 0.01;  ///< of the base position [m/s]
  double stanceFootNoise = 0.002;      ///< drift of a stance foot [m/s]
  double swingFootNoise = 10.0;        ///< a swing foot moves freely [m/s]
  double footPositionNoise = 0.005;    ///< leg kinematics, base-to-foot vector [m]
  double footVelocityNoise = 0.05;     ///< leg kinematics, stance-foot velocity [m/s]
  double swingMeasurementScale = 1e3;  ///< noise inflation of swing-foot measurements
  /// A foot counts as a stance foot only after this long in contact [s]: at touchdown the foot
  /// still slides and bounces (its kinematic velocity is not zero), which made the velocity
  /// estimate jump by ~0.3 m/s at every trot touchdown. 0: from the first contact tick.
  double contactSettleTime = 0.01;
  /// Outlier gate on each stance foot's velocity innovation: squared Mahalanobis distance
  /// (chi-square, 3 dof; 16.27 = 99.9 %) above which the foot's velocity rows are dropped for
  /// this tick (a slipping foot). 0: no gate. The velocity covariance grows while feet are
  /// rejected, so the gate reopens by itself.
  double velocityGate = 16.27;
};

/// Linear Kalman filter on kinematics + IMU (state estimation option of issue 8; the default
/// is the simulator's ground truth). State s = [p_base, v_base (world), p_foot,1..4 (world)]
/// (18). Prediction with the accelerometer: p += v dt, v += (R f_imu + g) dt, feet constant
/// (small noise in stance, large in swing). Measurements per foot from leg kinematics with the
/// measured orientation R (taken as given, e.g. from the IMU's attitude filter):
///   p_foot,i - p_base = R r_i(q_j)                                   (3 rows)
///   v_base = -R (omega x r_i + J_i(q_j) qd_j)   for a stance foot    (3 rows)
/// Swing-foot rows get inflated noise. A contact is trusted only after contactSettleTime, and a
/// stance foot whose velocity innovation fails the chi-square gate is treated as swinging for
/// that tick (as the contact and slip handling of TSIF / ANYmal's estimator). Fixed-size
/// matrices: no allocation per tick.
class KinematicStateEstimator {
 public:
  KinematicStateEstimator(const model::Model& model, const std::vector<std::string>& footFrames,
                          const KinematicEstimatorSettings& settings = {});

  /// Initialises at a known base position and world velocity with the current joint angles.
  void reset(const Eigen::Vector3d& basePosition, const Eigen::Vector3d& baseVelocity,
             const Eigen::Matrix3d& baseRotation, const Eigen::VectorXd& jointPositions);

  /// One tick: orientation R (world from base), gyro omega and accelerometer specific force
  /// (base frame), joint positions and velocities, contact flags; dt [s].
  void update(const Eigen::Matrix3d& baseRotation, const Eigen::Vector3d& angularVelocity,
              const Eigen::Vector3d& specificForce, const Eigen::VectorXd& jointPositions,
              const Eigen::VectorXd& jointVelocities, const std::array<bool, 4>& contacts,
              double dt);

  Eigen::Vector3d basePosition() const { return state_.head<3>(); }
  Eigen::Vector3d baseVelocity() const { return state_.segment<3>(3); }  ///< world
  Eigen::Vector3d footPosition(int foot) const { return state_.segment<3>(6 + 3 * foot); }
  /// Feet used as stance feet in the last update (contact settled, velocity inside the gate).
  const std::array<bool, 4>& stanceFeet() const { return stanceFeet_; }
  /// Stance-foot velocity measurements dropped by the gate since reset().
  long rejectedVelocities() const { return rejectedVelocities_; }

 private:
  /// Base-frame foot positions r_i and base-frame foot velocities omega x r_i + J qd.
  void legKinematics(const Eigen::VectorXd& jointPositions, const Eigen::VectorXd& jointVelocities,
                     const Eigen::Vector3d& angularVelocity);

  const model::Model& model_;
  model::Data data_;
  KinematicEstimatorSettings settings_;
  std::array<int, 4> footFrames_{};
  Eigen::VectorXd qLocal_, vLocal_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
  std::array<Eigen::Vector3d, 4> footInBase_{}, footVelocityInBase_{};
  std::array<double, 4> contactDuration_{};  ///< [s] since the flag became true
  std::array<bool, 4> stanceFeet_{};
  long rejectedVelocities_ = 0;
  Eigen::Matrix<double, 18, 1> state_;
  Eigen::Matrix<double, 18, 18> covariance_;
};

}  // namespace pmpc::control
