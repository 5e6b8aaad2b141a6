#include "pmpc_wbc/wbc_tasks.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/kinematics.h"

namespace pmpc::wbc {

WbcModel::WbcModel(const model::Model& robotModel, const std::vector<std::string>& feet,
                   const WbcSettings& wbcSettings)
    : robot(robotModel), settings(wbcSettings) {
  if (robot.numJoints() != 12 || feet.size() != 4) {
    throw std::invalid_argument("WbcModel: needs a quadruped with 12 joints and 4 foot frames");
  }
  for (int i = 0; i < 4; ++i) {
    footFrames[static_cast<size_t>(i)] = robot.frameIndex(feet[static_cast<size_t>(i)]);
  }
  for (int j = 0; j < 12; ++j) {
    const model::JointLimits& limits = robot.jointLimits[static_cast<size_t>(j)];
    lowerLimits[j] = limits.lower + settings.jointLimitMargin;
    upperLimits[j] = limits.upper - settings.jointLimitMargin;
    torqueLimits[j] = settings.torqueLimit > 0.0 ? settings.torqueLimit : limits.effort;
    if (!(lowerLimits[j] < upperLimits[j]) || !(torqueLimits[j] > 0.0)) {
      throw std::invalid_argument("WbcModel: joint " + robot.jointNames[static_cast<size_t>(j)] +
                                  " has an empty position range (margin too large) or no torque");
    }
  }
}

WbcTaskData::WbcTaskData(const WbcModel& model)
    : robot(model.robot), jacobian(6, model.robot.nv()), q(18), v(18) {
  tasks.equality.setZero();
  tasks.inequality.setZero();
}

namespace {
/// Two unit tangents orthogonal to the unit normal n.
void tangents(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  const Eigen::Vector3d seed =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  t1 = (seed - seed.dot(n) * n).normalized();
  t2 = n.cross(t1);
}
}  // namespace

void buildWbcTasks(const WbcModel& model, WbcTaskData& data, const Vector18d& q, const Vector18d& v,
                   const WbcReference& reference) {
  const model::Model& robot = model.robot;
  const WbcSettings& settings = model.settings;
  WbcTasks& t = data.tasks;
  data.q = q;
  data.v = v;
  // Foot Jacobians and Jdot v first: crba / rnea below reuse the kinematic scratch.
  model::forwardKinematics(robot, data.robot, data.q, data.v);
  for (int i = 0; i < 4; ++i) {
    const int frame = model.footFrames[static_cast<size_t>(i)];
    model::frameJacobian(robot, data.robot, frame, data.jacobian);
    data.footJacobians[static_cast<size_t>(i)] = data.jacobian.topRows<3>();
    data.footBiasAccelerations[static_cast<size_t>(i)] =
        model::frameJacobianTimeDerivativeTimesVelocity(robot, data.robot, frame).head<3>();
  }
  const Eigen::MatrixXd& mass = model::crba(robot, data.robot, data.q);  // both triangles
  const Eigen::VectorXd& bias = model::nonlinearEffects(robot, data.robot, data.q, data.v);

  // Equations of motion (6.6): M qdd + h = S^T tau + tau_dist + J^T lambda.
  t.equality.setZero();
  t.equality.topLeftCorner<6, 18>() = mass.topRows<6>();
  t.equalityRhs.head<6>() = reference.disturbance.head<6>() - bias.head<6>();
  t.torqueMap.setZero();
  t.torqueMap.leftCols<18>() = mass.bottomRows<12>();
  t.torqueOffset = bias.tail<12>() - reference.disturbance.tail<12>();
  for (int i = 0; i < 4; ++i) {
    const int rows = 6 + 3 * i;
    const int forceColumn = 18 + 3 * i;
    const auto& jacobian = data.footJacobians[static_cast<size_t>(i)];
    if (reference.contact[static_cast<size_t>(i)]) {
      t.equality.block<6, 3>(0, forceColumn) = -jacobian.leftCols<6>().transpose();
      t.torqueMap.block<12, 3>(0, forceColumn) = -jacobian.rightCols<12>().transpose();
      // No motion of the stance foot: J qdd + Jdot v = 0.
      t.equality.block<3, 18>(rows, 0) = jacobian;
      t.equalityRhs.segment<3>(rows) = -data.footBiasAccelerations[static_cast<size_t>(i)];
    } else {
      t.equality.block<3, 3>(rows, forceColumn).setIdentity();
      t.equalityRhs.segment<3>(rows).setZero();
    }
  }

  // Inequalities D x >= f.
  t.inequality.setZero();
  int row = 0;
  t.inequality.middleRows<12>(row) = t.torqueMap;  // T x + t0 >= -tau_max
  t.inequalityRhs.segment<12>(row) = -model.torqueLimits - t.torqueOffset;
  row += 12;
  t.inequality.middleRows<12>(row) = -t.torqueMap;  // -(T x + t0) >= -tau_max
  t.inequalityRhs.segment<12>(row) = -model.torqueLimits + t.torqueOffset;
  row += 12;
  const double faceSlope = settings.frictionCoefficient / std::sqrt(2.0);
  for (int i = 0; i < 4; ++i) {
    if (!reference.contact[static_cast<size_t>(i)]) {
      continue;
    }
    const Eigen::Vector3d n = reference.contactNormals[static_cast<size_t>(i)].normalized();
    Eigen::Vector3d t1, t2;
    tangents(n, t1, t2);
    const int column = 18 + 3 * i;
    t.inequality.block<1, 3>(row + 0, column) = (faceSlope * n - t1).transpose();
    t.inequality.block<1, 3>(row + 1, column) = (faceSlope * n + t1).transpose();
    t.inequality.block<1, 3>(row + 2, column) = (faceSlope * n - t2).transpose();
    t.inequality.block<1, 3>(row + 3, column) = (faceSlope * n + t2).transpose();
    t.inequality.block<1, 3>(row + 4, column) = n.transpose();
    t.inequalityRhs.segment<4>(row).setZero();
    t.inequalityRhs[row + 4] = settings.minNormalForce;
    row += kFrictionRowsPerFoot;
  }
  if (settings.jointLimitBarrier) {
    // (6.37): qdd + (g1 + g2) qd + g1 g2 (q - q_min) >= 0; (6.38): mirrored at q_max.
    const double damping = settings.cbfGamma1 + settings.cbfGamma2;
    const double stiffness = settings.cbfGamma1 * settings.cbfGamma2;
    for (int j = 0; j < 12; ++j) {
      const double qj = q[6 + j];
      const double qdj = v[6 + j];
      t.inequality(row, 6 + j) = 1.0;
      t.inequalityRhs[row] = -damping * qdj - stiffness * (qj - model.lowerLimits[j]);
      ++row;
      t.inequality(row, 6 + j) = -1.0;
      t.inequalityRhs[row] = damping * qdj - stiffness * (model.upperLimits[j] - qj);
      ++row;
    }
  }
  t.numInequalities = row;

  // Least-squares tasks.
  t.torso.setZero();
  t.torso.leftCols<6>().setIdentity();
  t.torsoTarget = reference.torsoAcceleration;
  t.swing.setZero();
  t.force.setZero();
  t.numSwingRows = 0;
  t.numForceRows = 0;
  t.restingPoint.setZero();
  for (int i = 0; i < 4; ++i) {
    if (reference.contact[static_cast<size_t>(i)]) {
      t.force.block<3, 3>(t.numForceRows, 18 + 3 * i).setIdentity();
      t.forceTarget.segment<3>(t.numForceRows) = reference.contactForces.segment<3>(3 * i);
      t.restingPoint.segment<3>(18 + 3 * i) = reference.contactForces.segment<3>(3 * i);
      t.numForceRows += 3;
    } else {
      t.swing.block<3, 3>(t.numSwingRows, 6 + 3 * i).setIdentity();
      for (int k = 0; k < 3; ++k) {
        const int j = 3 * i + k;
        t.swingTarget[t.numSwingRows + k] =
            reference.jointAccelerations[j] +
            settings.swingKp * (reference.jointPositions[j] - q[6 + j]) +
            settings.swingKd * (reference.jointVelocities[j] - v[6 + j]);
      }
      t.numSwingRows += 3;
    }
  }
}

}  // namespace pmpc::wbc
