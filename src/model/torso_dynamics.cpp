#include "perceptive_mpc/model/torso_dynamics.h"

#include <Eigen/Cholesky>

#include "dual.h"
#include "leg_chain.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/model_error.h"
#include "spatial_ops.h"

namespace pmpc::model {
namespace {

using ad::Dual;
using JointDual = Dual<3>;   // directions: the leg's 3 joint angles
using StateDual = Dual<12>;  // directions: 3 joint angles, 3 joint velocities, 6 base twist
constexpr int kVelocityOffset = 3;
constexpr int kTwistOffset = 6;

Eigen::Vector3d toEigen(const ad::Vec3<double>& v) {
  return {v[0], v[1], v[2]};
}

RigidInertia compositeOf(const ad::LegTerms<double, double>& leg) {
  RigidInertia out;
  out.mass = leg.mass;
  out.firstMoment = toEigen(leg.firstMoment);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out.rotationalInertia(i, j) = leg.rotationalInertia(i, j);
    }
  }
  return out;
}

Vector6d toVector(const ad::Spatial<double>& s) {
  Vector6d out;
  out << s.linear[0], s.linear[1], s.linear[2], s.angular[0], s.angular[1], s.angular[2];
  return out;
}

/// Value-only evaluation of every leg at joint angles `q` and velocities (qd, twist).
void evaluateLegs(const TorsoModel& torso, const Vector18d& q, const Vector18d& v,
                  RigidInertia& composite, Vector6d& biasForce,
                  std::array<Eigen::Vector3d, 4>& feet) {
  ad::Spatial<double> twist{{{v[0], v[1], v[2]}}, {{v[3], v[4], v[5]}}};
  composite = torso.baseInertia;
  biasForce =
      spatial::crossForce(v.head<6>(), spatial::inertiaTimes(torso.baseInertia, v.head<6>()));
  for (int l = 0; l < 4; ++l) {
    const double qLeg[3] = {q[6 + 3 * l], q[7 + 3 * l], q[8 + 3 * l]};
    const double qdLeg[3] = {v[6 + 3 * l], v[7 + 3 * l], v[8 + 3 * l]};
    ad::LegTerms<double, double> terms;
    ad::legTerms(torso.legs[static_cast<std::size_t>(l)], qLeg, qdLeg, twist, terms);
    composite += compositeOf(terms);
    biasForce += toVector(terms.biasForce);
    feet[static_cast<std::size_t>(l)] = toEigen(terms.poses.foot);
  }
}

/// sum_i J_B,i^T lambda_i: each world force as a base-frame wrench at the base origin.
Vector6d contactWrench(const Eigen::Matrix3d& baseRotation,
                       const std::array<Eigen::Vector3d, 4>& feet, const Vector12d& forces) {
  Vector6d wrench = Vector6d::Zero();
  for (int l = 0; l < 4; ++l) {
    const Eigen::Vector3d force = baseRotation.transpose() * forces.segment<3>(3 * l);
    wrench.head<3>() += force;
    wrench.tail<3>() += feet[static_cast<std::size_t>(l)].cross(force);
  }
  return wrench;
}

Vector6d gravityAcceleration(const TorsoModel& torso, const Eigen::Matrix3d& baseRotation) {
  Vector6d out = Vector6d::Zero();
  out.head<3>() = baseRotation.transpose() * torso.gravity;
  return out;
}

/// d/dV of V x* (I V) for a constant 6x6 inertia I: column i = e_i x* (I V) + V x* (I e_i).
Matrix6d rigidBiasByTwist(const Matrix6d& inertia, const Vector6d& twist) {
  const Vector6d momentum = inertia * twist;
  Matrix6d out;
  for (int i = 0; i < 6; ++i) {
    const Vector6d direction = Vector6d::Unit(i);
    out.col(i) =
        spatial::crossForce(direction, momentum) + spatial::crossForce(twist, inertia.col(i));
  }
  return out;
}

/// Columns for the orientation, contact forces and disturbance (shared by both variants),
/// written into the right-hand side before the solve with M_B.
using RightHandSide = Eigen::Matrix<double, 6, 51>;
constexpr int kColEuler = 0;
constexpr int kColJointAngles = 3;
constexpr int kColTwist = 15;
constexpr int kColJointVelocities = 21;
constexpr int kColForces = 33;
constexpr int kColDisturbance = 45;

void fillForceColumns(const Eigen::Vector3d& eulerAngles, const Eigen::Matrix3d& baseRotation,
                      const std::array<Eigen::Vector3d, 4>& feet, const Vector12d& forces,
                      RightHandSide& rhs) {
  const std::array<Eigen::Matrix3d, 3> dR = rotationDerivativesEulerZyx(eulerAngles);
  rhs.block<6, 3>(0, kColEuler).setZero();
  for (int l = 0; l < 4; ++l) {
    const Eigen::Vector3d& foot = feet[static_cast<std::size_t>(l)];
    const Eigen::Vector3d worldForce = forces.segment<3>(3 * l);
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d dForce = dR[static_cast<std::size_t>(e)].transpose() * worldForce;
      rhs.block<3, 1>(0, kColEuler + e) += dForce;
      rhs.block<3, 1>(3, kColEuler + e) += foot.cross(dForce);
    }
    rhs.block<3, 3>(0, kColForces + 3 * l) = baseRotation.transpose();
    rhs.block<3, 3>(3, kColForces + 3 * l) = spatial::skew(foot) * baseRotation.transpose();
  }
  rhs.block<6, 6>(0, kColDisturbance).setIdentity();
}

/// Solves M_B X = rhs and adds the analytic gravity derivative w.r.t. the Euler angles.
void finish(const Eigen::LLT<Matrix6d>& llt, const Vector6d& acceleration,
            const Eigen::Vector3d& eulerAngles, const TorsoModel& torso, RightHandSide& rhs,
            TorsoDynamicsDerivatives& out) {
  llt.solveInPlace(rhs);
  out.acceleration = acceleration;
  out.byEulerAngles = rhs.block<6, 3>(0, kColEuler);
  const std::array<Eigen::Matrix3d, 3> dR = rotationDerivativesEulerZyx(eulerAngles);
  for (int e = 0; e < 3; ++e) {
    out.byEulerAngles.block<3, 1>(0, e) +=
        dR[static_cast<std::size_t>(e)].transpose() * torso.gravity;
  }
  out.byJointAngles = rhs.block<6, 12>(0, kColJointAngles);
  out.byBaseTwist = rhs.block<6, 6>(0, kColTwist);
  out.byJointVelocities = rhs.block<6, 12>(0, kColJointVelocities);
  out.byContactForces = rhs.block<6, 12>(0, kColForces);
  out.byDisturbance = rhs.block<6, 6>(0, kColDisturbance);
}

Eigen::LLT<Matrix6d> factorize(const Matrix6d& inertia) {
  Eigen::LLT<Matrix6d> llt(inertia);
  if (llt.info() != Eigen::Success) {
    throw ModelError("torso dynamics: composite inertia M_B is not positive definite");
  }
  return llt;
}

}  // namespace

TorsoModel makeTorsoModel(const Model& model, const std::vector<std::string>& footFrames,
                          const Eigen::VectorXd& nominalJointAngles) {
  if (model.numJoints() != 12 || footFrames.size() != 4) {
    throw ModelError("torso dynamics need 4 legs of 3 joints (model of " + model.sourceFile +
                     " has " + std::to_string(model.numJoints()) + " joints, " +
                     std::to_string(footFrames.size()) + " foot frames given)");
  }
  if (nominalJointAngles.size() != 12) {
    throw ModelError("torso dynamics: nominal joint angles need 12 entries, got " +
                     std::to_string(nominalJointAngles.size()));
  }
  TorsoModel torso;
  torso.baseInertia = model.bodies[0].inertia;
  torso.gravity = model.gravity;
  for (int l = 0; l < 4; ++l) {
    const Frame& foot = model.frames[static_cast<std::size_t>(
        model.frameIndex(footFrames[static_cast<std::size_t>(l)]))];
    const int shank = 3 * l + 3;
    const bool chain = foot.body == shank &&
                       model.bodies[static_cast<std::size_t>(shank)].parent == shank - 1 &&
                       model.bodies[static_cast<std::size_t>(shank - 1)].parent == shank - 2 &&
                       model.bodies[static_cast<std::size_t>(shank - 2)].parent == 0;
    if (!chain) {
      throw ModelError("torso dynamics: foot frame '" + foot.name +
                       "' must sit on a 3-joint chain from the base moved by joints " +
                       model.jointNames[static_cast<std::size_t>(3 * l)] + ".." +
                       model.jointNames[static_cast<std::size_t>(3 * l + 2)]);
    }
    TorsoModel::Leg& leg = torso.legs[static_cast<std::size_t>(l)];
    for (int k = 0; k < 3; ++k) {
      const Body& body = model.bodies[static_cast<std::size_t>(3 * l + 1 + k)];
      leg.bodies[static_cast<std::size_t>(k)] = {body.jointPlacement, body.axis, body.inertia};
    }
    leg.footPlacement = foot.placement;
  }
  Vector18d q = Vector18d::Zero();
  q.tail<12>() = nominalJointAngles;
  RigidInertia composite;
  Vector6d bias;
  std::array<Eigen::Vector3d, 4> feet;
  evaluateLegs(torso, q, Vector18d::Zero(), composite, bias, feet);
  torso.nominalCompositeInertia = composite.matrix();
  return torso;
}

Vector6d torsoAcceleration(const TorsoModel& torso, const Vector18d& q, const Vector18d& v,
                           const Vector12d& contactForces, const Vector6d& disturbance) {
  RigidInertia composite;
  Vector6d bias;
  std::array<Eigen::Vector3d, 4> feet;
  evaluateLegs(torso, q, v, composite, bias, feet);
  const Eigen::Matrix3d rotation = rotationFromEulerZyx(q.segment<3>(3));
  const Vector6d rhs = disturbance + contactWrench(rotation, feet, contactForces) - bias;
  return factorize(composite.matrix()).solve(rhs) + gravityAcceleration(torso, rotation);
}

void torsoDynamicsDerivatives(const TorsoModel& torso, const Vector18d& q, const Vector18d& v,
                              const Vector12d& contactForces, const Vector6d& disturbance,
                              TorsoDynamicsDerivatives& out) {
  const Eigen::Matrix3d rotation = rotationFromEulerZyx(q.segment<3>(3));
  ad::Spatial<StateDual> twist;
  for (int i = 0; i < 3; ++i) {
    twist.linear[i] = StateDual::variable(v[i], kTwistOffset + i);
    twist.angular[i] = StateDual::variable(v[3 + i], kTwistOffset + 3 + i);
  }
  RigidInertia composite = torso.baseInertia;
  const Matrix6d baseInertia = torso.baseInertia.matrix();
  Vector6d bias = spatial::crossForce(v.head<6>(), baseInertia * v.head<6>());
  RightHandSide rhs;
  rhs.block<6, 6>(0, kColTwist) = -rigidBiasByTwist(baseInertia, v.head<6>());
  std::array<Eigen::Vector3d, 4> feet;
  // Per leg: d(composite inertia)/dq (3 directions) and d(bias)/d(q, qd, twist) (12 directions).
  std::array<std::array<RigidInertia, 3>, 4> compositeByAngle;
  std::array<Eigen::Matrix3d, 4> footJacobian;
  for (int l = 0; l < 4; ++l) {
    const JointDual qLeg[3] = {JointDual::variable(q[6 + 3 * l], 0),
                               JointDual::variable(q[7 + 3 * l], 1),
                               JointDual::variable(q[8 + 3 * l], 2)};
    const StateDual qdLeg[3] = {StateDual::variable(v[6 + 3 * l], kVelocityOffset),
                                StateDual::variable(v[7 + 3 * l], kVelocityOffset + 1),
                                StateDual::variable(v[8 + 3 * l], kVelocityOffset + 2)};
    ad::LegTerms<JointDual, StateDual> terms;
    ad::legTerms(torso.legs[static_cast<std::size_t>(l)], qLeg, qdLeg, twist, terms);
    RigidInertia legComposite;
    legComposite.mass = terms.mass;
    for (int i = 0; i < 3; ++i) {
      legComposite.firstMoment[i] = terms.firstMoment[i].value;
      feet[static_cast<std::size_t>(l)][i] = terms.poses.foot[i].value;
      for (int j = 0; j < 3; ++j) {
        legComposite.rotationalInertia(i, j) = terms.rotationalInertia(i, j).value;
      }
    }
    for (int k = 0; k < 3; ++k) {
      RigidInertia& d = compositeByAngle[static_cast<std::size_t>(l)][static_cast<std::size_t>(k)];
      d.mass = 0.0;
      for (int i = 0; i < 3; ++i) {
        d.firstMoment[i] = terms.firstMoment[i].grad[k];
        footJacobian[static_cast<std::size_t>(l)](i, k) = terms.poses.foot[i].grad[k];
        for (int j = 0; j < 3; ++j) {
          d.rotationalInertia(i, j) = terms.rotationalInertia(i, j).grad[k];
        }
      }
    }
    composite += legComposite;
    for (int i = 0; i < 3; ++i) {
      const StateDual& f = terms.biasForce.linear[i];
      const StateDual& n = terms.biasForce.angular[i];
      bias[i] += f.value;
      bias[3 + i] += n.value;
      rhs.block<1, 3>(i, kColJointAngles + 3 * l) = -f.grad.head<3>().transpose();
      rhs.block<1, 3>(3 + i, kColJointAngles + 3 * l) = -n.grad.head<3>().transpose();
      rhs.block<1, 3>(i, kColJointVelocities + 3 * l) = -f.grad.segment<3>(3).transpose();
      rhs.block<1, 3>(3 + i, kColJointVelocities + 3 * l) = -n.grad.segment<3>(3).transpose();
      rhs.block<1, 6>(i, kColTwist) -= f.grad.tail<6>().transpose();
      rhs.block<1, 6>(3 + i, kColTwist) -= n.grad.tail<6>().transpose();
    }
  }
  const Vector6d b = disturbance + contactWrench(rotation, feet, contactForces) - bias;
  const Eigen::LLT<Matrix6d> llt = factorize(composite.matrix());
  const Vector6d relative = llt.solve(b);
  // d/dq (M_B^-1 b) = M_B^-1 (db/dq - dM_B/dq M_B^-1 b); lever arms of the contact forces move too.
  for (int l = 0; l < 4; ++l) {
    const Eigen::Vector3d force = rotation.transpose() * contactForces.segment<3>(3 * l);
    for (int k = 0; k < 3; ++k) {
      const int column = kColJointAngles + 3 * l + k;
      rhs.col(column) -= spatial::inertiaTimes(
          compositeByAngle[static_cast<std::size_t>(l)][static_cast<std::size_t>(k)], relative);
      rhs.block<3, 1>(3, column) += footJacobian[static_cast<std::size_t>(l)].col(k).cross(force);
    }
  }
  fillForceColumns(q.segment<3>(3), rotation, feet, contactForces, rhs);
  finish(llt, relative + gravityAcceleration(torso, rotation), q.segment<3>(3), torso, rhs, out);
}

Vector6d singleRigidBodyAcceleration(const TorsoModel& torso, const Vector18d& q,
                                     const Vector18d& v, const Vector12d& contactForces,
                                     const Vector6d& disturbance) {
  std::array<Eigen::Vector3d, 4> feet;
  for (int l = 0; l < 4; ++l) {
    const double qLeg[3] = {q[6 + 3 * l], q[7 + 3 * l], q[8 + 3 * l]};
    ad::LegPoses<double> poses;
    ad::legPoses(torso.legs[static_cast<std::size_t>(l)], qLeg, poses);
    feet[static_cast<std::size_t>(l)] = toEigen(poses.foot);
  }
  const Eigen::Matrix3d rotation = rotationFromEulerZyx(q.segment<3>(3));
  const Matrix6d& inertia = torso.nominalCompositeInertia;
  const Vector6d bias = spatial::crossForce(v.head<6>(), inertia * v.head<6>());
  const Vector6d rhs = disturbance + contactWrench(rotation, feet, contactForces) - bias;
  return factorize(inertia).solve(rhs) + gravityAcceleration(torso, rotation);
}

void singleRigidBodyDerivatives(const TorsoModel& torso, const Vector18d& q, const Vector18d& v,
                                const Vector12d& contactForces, const Vector6d& disturbance,
                                TorsoDynamicsDerivatives& out) {
  const Eigen::Matrix3d rotation = rotationFromEulerZyx(q.segment<3>(3));
  std::array<Eigen::Vector3d, 4> feet;
  RightHandSide rhs;
  rhs.setZero();
  for (int l = 0; l < 4; ++l) {
    const JointDual qLeg[3] = {JointDual::variable(q[6 + 3 * l], 0),
                               JointDual::variable(q[7 + 3 * l], 1),
                               JointDual::variable(q[8 + 3 * l], 2)};
    ad::LegPoses<JointDual> poses;
    ad::legPoses(torso.legs[static_cast<std::size_t>(l)], qLeg, poses);
    const Eigen::Vector3d force = rotation.transpose() * contactForces.segment<3>(3 * l);
    for (int i = 0; i < 3; ++i) {
      feet[static_cast<std::size_t>(l)][i] = poses.foot[i].value;
    }
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d dFoot(poses.foot[0].grad[k], poses.foot[1].grad[k],
                                  poses.foot[2].grad[k]);
      rhs.block<3, 1>(3, kColJointAngles + 3 * l + k) = dFoot.cross(force);
    }
  }
  const Matrix6d& inertia = torso.nominalCompositeInertia;
  const Vector6d bias = spatial::crossForce(v.head<6>(), inertia * v.head<6>());
  rhs.block<6, 6>(0, kColTwist) = -rigidBiasByTwist(inertia, v.head<6>());
  const Vector6d b = disturbance + contactWrench(rotation, feet, contactForces) - bias;
  const Eigen::LLT<Matrix6d> llt = factorize(inertia);
  fillForceColumns(q.segment<3>(3), rotation, feet, contactForces, rhs);
  finish(llt, llt.solve(b) + gravityAcceleration(torso, rotation), q.segment<3>(3), torso, rhs,
         out);
}

}  // namespace pmpc::model
