#pragma once

#include <ode/ode.h>

#include <array>
#include <vector>

#include <Eigen/Core>

#include "pmpc_sim/soft_contact.h"

namespace pmpc::sim::detail {

/// Contact model: soft spring-damper normal (ERP/CFM from kp, kd and the physics step) and
/// Coulomb friction with a pyramid approximation (dContactApprox1).
struct ContactModel {
  SoftContact ground;
  double mu = 0.7;
  double dt = 1e-3;
};

/// One contact joint created in the last collision pass, with the force ODE applied through it.
struct ContactRecord {
  dJointID joint = nullptr;
  dJointFeedback feedback{};
  dBodyID body = nullptr;  ///< the dynamic body (first joint body)
  int foot = -1;           ///< 0..3 if the robot geom is a foot sphere
  double depth = 0.0;      ///< penetration [m]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< from terrain towards the body
};

/// Collides dynamic geoms against terrain geoms and creates contact joints.
///
/// Stiffness is per contact point, so a foot sphere gets exactly one contact per terrain geom
/// (face), the deepest; other geoms (shanks, thighs, base, boxes) keep up to kMaxPerPair points
/// so that flat parts rest stably. Capacity is fixed up front: the dJointFeedback addresses
/// handed to ODE must stay valid until after the step, and the hot loop must not allocate.
class ContactGenerator {
 public:
  static constexpr int kMaxPerPair = 4;
  static constexpr std::size_t kCapacity = 512;

  explicit ContactGenerator(const ContactModel& model);

  void setModel(const ContactModel& model);
  const ContactModel& model() const { return model_; }

  /// Empties `group`, then creates the contacts between `dynamicSpace` and `terrainSpace`.
  void generate(dWorldID world, dJointGroupID group, dSpaceID dynamicSpace, dSpaceID terrainSpace);

  const std::vector<ContactRecord>& records() const { return records_; }
  /// Contacts dropped because kCapacity was reached (should stay 0).
  int overflowCount() const { return overflow_; }

 private:
  static void nearCallback(void* data, dGeomID a, dGeomID b);
  void addContacts(dGeomID dynamicGeom, dGeomID terrainGeom);

  ContactModel model_;
  dSurfaceParameters surface_{};
  std::vector<ContactRecord> records_;
  dWorldID world_ = nullptr;
  dJointGroupID group_ = nullptr;
  int overflow_ = 0;
};

}  // namespace pmpc::sim::detail
