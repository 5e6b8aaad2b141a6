#include "pmpc_sim/sim_world.h"

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "contact_generator.h"
#include "ode_context.h"
#include "ode_ray.h"
#include "ode_terrain.h"
#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/state_layout.h"
#include "robot_collision_shapes.h"

namespace pmpc::sim {

namespace {

using model::StateLayout;

Eigen::Matrix3d toEigen(const dReal* r) {  // ODE: 3x4 row-major
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

void toOde(const Eigen::Matrix3d& m, dMatrix3 r) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r[4 * i + j] = m(i, j);
    }
    r[4 * i + 3] = 0.0;
  }
}

Eigen::Vector3d toEigen3(const dReal* v) {
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// Small random rotation exp([sigma * n]x) for orientation noise.
Eigen::Matrix3d randomRotation(double sigma, Rng& rng) {
  const Eigen::Vector3d w(sigma * rng.gaussian(), sigma * rng.gaussian(), sigma * rng.gaussian());
  const double angle = w.norm();
  if (angle == 0.0) {
    return Eigen::Matrix3d::Identity();
  }
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

struct SimWorld::Impl : public RayCaster {
  Impl(const model::Model& robotModel, const std::string& urdfPath,
       const std::vector<std::string>& footFrameNames, const TerrainScene& terrainScene,
       const SimConfig& simConfig)
      : robot(robotModel),
        data(robotModel),
        scene(terrainScene),
        config(simConfig),
        terrain(terrainScene),
        contacts({simConfig.ground, simConfig.friction, simConfig.physicsDt()}),
        rng(simConfig.seed) {
    validateSimConfig(config);
    if (robot.numJoints() != 12 || robot.numBodies() != 13) {
      throw std::invalid_argument("simulation: expected a 12-joint, 13-body quadruped model, got " +
                                  std::to_string(robot.numJoints()) + " joints and " +
                                  std::to_string(robot.numBodies()) + " bodies");
    }
    for (const auto& name : footFrameNames) {
      footFrames.push_back(robot.frameIndex(name));  // throws naming an unknown frame
    }
    for (const auto& sensor : config.depthSensors) {
      depthSensors.emplace_back(sensor);
    }
    world = dWorldCreate();
    dWorldSetGravity(world, robot.gravity.x(), robot.gravity.y(), robot.gravity.z());
    robotSpace = dSimpleSpaceCreate(nullptr);
    dSpaceSetCleanup(robotSpace, 1);
    contactGroup = dJointGroupCreate(0);
    buildBodies();
    buildGeoms(urdfPath, footFrameNames);
    const int nj = robot.numJoints();
    obs.jointPositions.setZero(nj);
    obs.jointVelocities.setZero(nj);
    obs.jointTorques.setZero(nj);
    appliedTorques.setZero(nj);
    unwrappedAngles.setZero(nj);
    // Until the first reset: zero joint angles, base 1 m up (unit vector along q_z).
    reset(Eigen::VectorXd::Unit(robot.nq(), 2), Eigen::VectorXd::Zero(robot.nv()));
  }

  ~Impl() override {
    dJointGroupDestroy(contactGroup);
    dSpaceDestroy(robotSpace);
    dWorldDestroy(world);
  }

  /// Bodies at zero joint angles, then hinges: ODE takes the current relative pose as angle 0.
  void buildBodies() {
    const Eigen::VectorXd q0 = Eigen::VectorXd::Unit(robot.nq(), 2);  // base 1 m up, joints 0
    model::forwardKinematics(robot, data, q0);
    for (int k = 0; k < robot.numBodies(); ++k) {
      const model::RigidInertia& inertia = robot.bodies[static_cast<std::size_t>(k)].inertia;
      if (!(inertia.mass > 0.0)) {
        throw std::invalid_argument("simulation: body '" +
                                    robot.bodies[static_cast<std::size_t>(k)].name +
                                    "' has no mass; ODE needs a positive mass per body");
      }
      const Eigen::Vector3d com = inertia.centreOfMass();
      // Inertia about the centre of mass (parallel axis theorem), in the body axes.
      const Eigen::Matrix3d inertiaAtCom =
          inertia.rotationalInertia -
          inertia.mass * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());
      dBodyID body = dBodyCreate(world);
      dMass mass;
      dMassSetParameters(&mass, inertia.mass, 0.0, 0.0, 0.0, inertiaAtCom(0, 0), inertiaAtCom(1, 1),
                         inertiaAtCom(2, 2), inertiaAtCom(0, 1), inertiaAtCom(0, 2),
                         inertiaAtCom(1, 2));
      dBodySetMass(body, &mass);
      // No auto-disable and no ODE damping: the bodies follow the rigid-body equations only.
      dBodySetAutoDisableFlag(body, 0);
      bodies.push_back(body);
      comInBody.push_back(com);
    }
    placeBodies(q0, Eigen::VectorXd::Zero(robot.nv()));
    for (int j = 0; j < robot.numJoints(); ++j) {
      const model::Body& child = robot.bodies[static_cast<std::size_t>(j + 1)];
      const model::Pose jointInWorld =
          data.worldFromBody[static_cast<std::size_t>(child.parent)] * child.jointPlacement;
      const Eigen::Vector3d anchor = jointInWorld.translation;
      const Eigen::Vector3d axis = jointInWorld.rotation * child.axis;
      dJointID hinge = dJointCreateHinge(world, nullptr);
      // attach(child, parent): ODE's angle and rate are then those of the child relative to the
      // parent about +axis (the model's joint angle), and dJointAddHingeTorque(+tau) turns the
      // child positively.
      dJointAttach(hinge, bodies[static_cast<std::size_t>(j + 1)],
                   bodies[static_cast<std::size_t>(child.parent)]);
      dJointSetHingeAnchor(hinge, anchor.x(), anchor.y(), anchor.z());
      dJointSetHingeAxis(hinge, axis.x(), axis.y(), axis.z());
      if (config.jointFriction > 0.0) {  // Coulomb friction as a zero-velocity motor
        dJointSetHingeParam(hinge, dParamVel, 0.0);
        dJointSetHingeParam(hinge, dParamFMax, config.jointFriction);
      }
      hinges.push_back(hinge);
      effortLimits.push_back(robot.jointLimits[static_cast<std::size_t>(j)].effort);
    }
  }

  void buildGeoms(const std::string& urdfPath, const std::vector<std::string>& footFrameNames) {
    const auto shapes = detail::loadCollisionShapes(robot, urdfPath, footFrameNames);
    geomTags.reserve(shapes.size());  // tags are pointed to by the geoms: no reallocation
    shapeCount.assign(static_cast<std::size_t>(robot.numBodies()), 0);
    for (const auto& shape : shapes) {
      dGeomID geom = nullptr;
      switch (shape.type) {
        case detail::CollisionShape::Type::Box:
          geom = dCreateBox(robotSpace, shape.size.x(), shape.size.y(), shape.size.z());
          break;
        case detail::CollisionShape::Type::Cylinder:
          geom = dCreateCylinder(robotSpace, shape.radius, shape.length);
          break;
        case detail::CollisionShape::Type::Sphere:
          geom = dCreateSphere(robotSpace, shape.radius);
          break;
      }
      const std::size_t b = static_cast<std::size_t>(shape.body);
      dGeomSetBody(geom, bodies[b]);
      // ODE bodies sit at the centre of mass: offsets are relative to it.
      const Eigen::Vector3d offset = shape.translationInBody - comInBody[b];
      dGeomSetOffsetPosition(geom, offset.x(), offset.y(), offset.z());
      dMatrix3 rotation;
      toOde(shape.rotationInBody, rotation);
      dGeomSetOffsetRotation(geom, rotation);
      detail::GeomTag& tag = geomTags.emplace_back();
      tag.kind = detail::GeomTag::Kind::Robot;
      tag.body = shape.body;
      tag.foot = shape.foot;
      dGeomSetData(geom, &tag);
      ++shapeCount[b];
    }
  }

  /// Bodies at the model's placements for q and its velocities for v.
  void placeBodies(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    model::forwardKinematics(robot, data, q, v);
    for (int k = 0; k < robot.numBodies(); ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      const model::Pose& pose = data.worldFromBody[i];
      const Eigen::Vector3d comWorld = pose.act(comInBody[i]);
      dMatrix3 rotation;
      toOde(pose.rotation, rotation);
      dBodySetPosition(bodies[i], comWorld.x(), comWorld.y(), comWorld.z());
      dBodySetRotation(bodies[i], rotation);
      const model::Vector6d& twist = data.bodyVelocity[i];  // body frame [linear; angular]
      const Eigen::Vector3d omega = twist.tail<3>();
      const Eigen::Vector3d comVelocity =
          pose.rotation * (twist.head<3>() + omega.cross(comInBody[i]));
      const Eigen::Vector3d omegaWorld = pose.rotation * omega;
      dBodySetLinearVel(bodies[i], comVelocity.x(), comVelocity.y(), comVelocity.z());
      dBodySetAngularVel(bodies[i], omegaWorld.x(), omegaWorld.y(), omegaWorld.z());
      dBodySetForce(bodies[i], 0.0, 0.0, 0.0);
      dBodySetTorque(bodies[i], 0.0, 0.0, 0.0);
    }
  }

  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    robot.checkState(q, v);
    if (!q.allFinite() || !v.allFinite()) {
      throw std::invalid_argument("simulation reset: q and v must be finite");
    }
    placeBodies(q, v);
    time = 0.0;
    nextScanTime.assign(depthSensors.size(), 0.0);
    unwrappedAngles = q.tail(robot.numJoints());
    appliedTorques.setZero();
    previousBaseVelocity.reset();
    dJointGroupEmpty(contactGroup);
    contacts.generate(world, contactGroup, robotSpace, terrain.space());
    readObservation(0.0);
  }

  void checkTorques(const Eigen::VectorXd& torques) const {
    if (torques.size() != robot.numJoints()) {
      throw std::invalid_argument("simulation step: expected " + std::to_string(robot.numJoints()) +
                                  " joint torques, got " + std::to_string(torques.size()));
    }
    for (int j = 0; j < torques.size(); ++j) {
      if (!std::isfinite(torques[j])) {
        throw std::invalid_argument(
            "simulation step: torque of joint " + robot.jointNames[static_cast<std::size_t>(j)] +
            " is not finite (" + std::to_string(torques[j]) + "); nothing was applied");
      }
    }
  }

  void saturate(const Eigen::VectorXd& torques) {
    for (int j = 0; j < torques.size(); ++j) {
      const double limit = effortLimits[static_cast<std::size_t>(j)];
      appliedTorques[j] = limit > 0.0 ? std::clamp(torques[j], -limit, limit) : torques[j];
    }
  }

  void physicsStep(double dt) {
    contacts.generate(world, contactGroup, robotSpace, terrain.space());
    for (std::size_t j = 0; j < hinges.size(); ++j) {
      double tau = appliedTorques[static_cast<Eigen::Index>(j)];
      if (config.jointDamping > 0.0) {
        tau -= config.jointDamping * dJointGetHingeAngleRate(hinges[j]);
      }
      dJointAddHingeTorque(hinges[j], tau);
    }
    // ODE bodies sit at their centre of mass: the push acts there, without a torque.
    if (!externalBaseForce.isZero()) {
      dBodyAddForce(bodies[0], externalBaseForce.x(), externalBaseForce.y(), externalBaseForce.z());
    }
    dWorldStep(world, dt);
    const dReal* p = dBodyGetPosition(bodies[0]);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      throw std::runtime_error("simulation diverged (non-finite base position) at t = " +
                               std::to_string(time));
    }
  }

  void step(const Eigen::VectorXd& torques) {
    checkTorques(torques);
    saturate(torques);
    const double dt = config.physicsDt();
    if (contacts.model().dt != dt) {
      contacts.setModel({config.ground, config.friction, dt});
    }
    for (int s = 0; s < config.substeps; ++s) {
      physicsStep(dt);
    }
    time += config.controlPeriod;
    readObservation(config.controlPeriod);
  }

  void stepPhysics(const Eigen::VectorXd& torques, double dt) {
    checkTorques(torques);
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      throw std::invalid_argument("simulation: physics step must be > 0");
    }
    saturate(torques);
    if (contacts.model().dt != dt) {
      contacts.setModel({config.ground, config.friction, dt});
    }
    physicsStep(dt);
    time += dt;
    readObservation(dt);
  }

  /// Joint angle continuous across ODE's [-pi, pi] wrap.
  double unwrap(double previous, double raw) const {
    constexpr double kTwoPi = 2.0 * M_PI;
    return raw + kTwoPi * std::round((previous - raw) / kTwoPi);
  }

  void readObservation(double elapsed) {
    const int nj = robot.numJoints();
    obs.time = time;
    obs.q.resize(robot.nq());
    obs.v.resize(robot.nv());
    for (int j = 0; j < nj; ++j) {
      unwrappedAngles[j] =
          unwrap(unwrappedAngles[j], dJointGetHingeAngle(hinges[static_cast<std::size_t>(j)]));
      obs.q[StateLayout::kFirstJoint + j] = unwrappedAngles[j];
      obs.v[StateLayout::kFirstJoint + j] =
          dJointGetHingeAngleRate(hinges[static_cast<std::size_t>(j)]);
    }
    const Eigen::Matrix3d rotation = toEigen(dBodyGetRotation(bodies[0]));
    const Eigen::Vector3d omegaWorld = toEigen3(dBodyGetAngularVel(bodies[0]));
    const Eigen::Vector3d basePosition =
        toEigen3(dBodyGetPosition(bodies[0])) - rotation * comInBody[0];
    const Eigen::Vector3d baseVelocity =
        toEigen3(dBodyGetLinearVel(bodies[0])) - omegaWorld.cross(rotation * comInBody[0]);
    obs.q.segment<3>(StateLayout::kBasePosition) = basePosition;
    obs.q.segment<3>(StateLayout::kBaseOrientation) = model::eulerZyxFromRotation(rotation);
    obs.v.segment<3>(StateLayout::kBaseLinearVelocity) = rotation.transpose() * baseVelocity;
    obs.v.segment<3>(StateLayout::kBaseAngularVelocity) = rotation.transpose() * omegaWorld;

    // Measured fields (with optional noise).
    const SensorNoise& noise = config.noise;
    auto noisy3 = [this](double sigma) {
      return sigma > 0.0 ? Eigen::Vector3d(sigma * rng.gaussian(), sigma * rng.gaussian(),
                                           sigma * rng.gaussian())
                         : Eigen::Vector3d::Zero();
    };
    for (int j = 0; j < nj; ++j) {
      obs.jointPositions[j] =
          obs.q[StateLayout::kFirstJoint + j] +
          (noise.jointPosition > 0.0 ? noise.jointPosition * rng.gaussian() : 0.0);
      obs.jointVelocities[j] =
          obs.v[StateLayout::kFirstJoint + j] +
          (noise.jointVelocity > 0.0 ? noise.jointVelocity * rng.gaussian() : 0.0);
    }
    obs.jointTorques = appliedTorques;
    obs.basePosition = basePosition + noisy3(noise.basePosition);
    obs.baseRotation = noise.baseOrientation > 0.0
                           ? Eigen::Matrix3d(randomRotation(noise.baseOrientation, rng) * rotation)
                           : rotation;
    obs.baseLinearVelocity = baseVelocity + noisy3(noise.baseLinearVelocity);
    obs.baseAngularVelocity = omegaWorld + noisy3(noise.baseAngularVelocity);
    obs.imuAngularVelocity = rotation.transpose() * omegaWorld + noisy3(noise.gyroscope);
    // Specific force at the base origin: R^T (a - g), a by differencing over the last period.
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
    if (previousBaseVelocity && elapsed > 0.0) {
      acceleration = (baseVelocity - *previousBaseVelocity) / elapsed;
    }
    previousBaseVelocity = baseVelocity;
    obs.imuSpecificForce =
        rotation.transpose() * (acceleration - robot.gravity) + noisy3(noise.accelerometer);

    for (auto& foot : obs.feet) {
      foot = FootContact{};
    }
    for (const auto& record : contacts.records()) {
      if (record.foot < 0) {
        continue;
      }
      FootContact& foot = obs.feet[static_cast<std::size_t>(record.foot)];
      foot.inContact = true;
      foot.force += toEigen3(record.feedback.f1);
      foot.sinkDepth = std::max(foot.sinkDepth, record.depth);
    }
    for (std::size_t i = 0; i < footFrames.size(); ++i) {
      const model::Frame& frame = robot.frames[static_cast<std::size_t>(footFrames[i])];
      const std::size_t b = static_cast<std::size_t>(frame.body);
      const Eigen::Matrix3d r = toEigen(dBodyGetRotation(bodies[b]));
      const Eigen::Vector3d origin = toEigen3(dBodyGetPosition(bodies[b])) - r * comInBody[b];
      obs.feet[i].position = origin + r * frame.placement.translation;
    }

    obs.depthClouds.clear();
    for (std::size_t s = 0; s < depthSensors.size(); ++s) {
      if (time + 1e-12 >= nextScanTime[s]) {
        Eigen::Isometry3d baseInWorld = Eigen::Isometry3d::Identity();
        baseInWorld.linear() = rotation;
        baseInWorld.translation() = basePosition;
        obs.depthClouds.push_back(depthSensors[s].scan(
            *this, baseInWorld * depthSensors[s].config().poseInBase, time, rng));
        nextScanTime[s] += 1.0 / depthSensors[s].config().rate;
      }
    }
  }

  RayHit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
              double maxRange) const override {
    return ray.cast(origin, direction, maxRange, terrain.space(), robotSpace);
  }

  model::Model robot;
  model::Data data;
  TerrainScene scene;
  SimConfig config;
  detail::OdeTerrain terrain;
  detail::ContactGenerator contacts;
  detail::OdeRay ray;
  Rng rng;
  std::vector<int> footFrames;
  std::vector<DepthSensor> depthSensors;
  std::vector<double> nextScanTime;

  dWorldID world = nullptr;
  dSpaceID robotSpace = nullptr;
  dJointGroupID contactGroup = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<Eigen::Vector3d> comInBody;
  Eigen::Vector3d externalBaseForce = Eigen::Vector3d::Zero();  ///< world frame [N]
  double basePayload = 0.0;                                     ///< [kg] at the base CoM
  std::vector<dJointID> hinges;
  std::vector<double> effortLimits;
  std::vector<detail::GeomTag> geomTags;
  std::vector<int> shapeCount;

  double time = 0.0;
  Eigen::VectorXd appliedTorques;
  Eigen::VectorXd unwrappedAngles;
  std::optional<Eigen::Vector3d> previousBaseVelocity;
  Observation obs;
};

SimWorld::SimWorld(const model::Model& model, const std::string& urdfPath,
                   const std::vector<std::string>& footFrames, const TerrainScene& scene,
                   const SimConfig& config)
    : impl_(std::make_unique<Impl>(model, urdfPath, footFrames, scene, config)) {}

SimWorld::~SimWorld() = default;

void SimWorld::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  impl_->reset(q, v);
}

const Observation& SimWorld::step(const Eigen::VectorXd& jointTorques) {
  impl_->step(jointTorques);
  return impl_->obs;
}

void SimWorld::stepPhysics(const Eigen::VectorXd& jointTorques, double dt) {
  impl_->stepPhysics(jointTorques, dt);
}

void SimWorld::setExternalBaseForce(const Eigen::Vector3d& forceWorld) {
  if (!forceWorld.allFinite()) {
    throw std::invalid_argument("simulation: external base force must be finite");
  }
  impl_->externalBaseForce = forceWorld;
}

const Eigen::Vector3d& SimWorld::externalBaseForce() const {
  return impl_->externalBaseForce;
}

void SimWorld::setBasePayload(double mass) {
  if (!std::isfinite(mass) || mass < 0.0) {
    throw std::invalid_argument("simulation: base payload must be a finite mass >= 0 kg, got " +
                                std::to_string(mass));
  }
  dMass baseMass;
  dBodyGetMass(impl_->bodies[0], &baseMass);
  // A point mass at the base's centre of mass: adds mass, no rotational inertia about the CoM.
  baseMass.mass += mass - impl_->basePayload;
  dBodySetMass(impl_->bodies[0], &baseMass);
  impl_->basePayload = mass;
}

double SimWorld::basePayload() const {
  return impl_->basePayload;
}

const Observation& SimWorld::observation() const {
  return impl_->obs;
}
double SimWorld::time() const {
  return impl_->time;
}
const SimConfig& SimWorld::config() const {
  return impl_->config;
}
const model::Model& SimWorld::model() const {
  return impl_->robot;
}
const TerrainScene& SimWorld::scene() const {
  return impl_->scene;
}
const RayCaster& SimWorld::rayCaster() const {
  return *impl_;
}

Eigen::VectorXd SimWorld::rawHingeAngles() const {
  Eigen::VectorXd angles(static_cast<Eigen::Index>(impl_->hinges.size()));
  for (std::size_t j = 0; j < impl_->hinges.size(); ++j) {
    angles[static_cast<Eigen::Index>(j)] = dJointGetHingeAngle(impl_->hinges[j]);
  }
  return angles;
}

std::vector<int> SimWorld::collisionShapeCount() const {
  return impl_->shapeCount;
}

}  // namespace pmpc::sim
