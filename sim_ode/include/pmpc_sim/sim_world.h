#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/model/model.h"
#include "pmpc_sim/observation.h"
#include "pmpc_sim/ray_caster.h"
#include "pmpc_sim/sim_config.h"
#include "pmpc_sim/terrain_scene.h"

namespace pmpc::sim {

/// ODE simulation of a floating-base robot on a terrain scene, stepped in lockstep.
///
/// Bodies are exactly pmpc_model's merged bodies (origin at each body's centre of mass as ODE
/// requires, axes = model body axes), with hinges built at zero joint angle so that ODE's hinge
/// angle equals the model's joint angle. Collision shapes (boxes, cylinders, spheres) come from
/// the URDF's <collision> elements, moved into their merged body. Only robot-versus-terrain
/// contacts exist (no self-collision). Torque control: motors off, the torque of each control
/// period applied at every substep, saturated at the URDF effort limit. Stepper: dWorldStep.
class SimWorld {
 public:
  /// `footFrames`: the 4 foot frames (LF, RF, LH, RH) whose collision spheres are the feet.
  SimWorld(const model::Model& model, const std::string& urdfPath,
           const std::vector<std::string>& footFrames, const TerrainScene& scene,
           const SimConfig& config);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// Places the robot at q with velocity v (pmpc_model coordinates), time back to 0.
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  /// Applies `jointTorques` (canonical order, [N m]) for one control period and returns the new
  /// observation. Non-finite torques or a wrong size: std::invalid_argument, ODE untouched.
  const Observation& step(const Eigen::VectorXd& jointTorques);

  /// Advances exactly one physics substep (for the forward-dynamics checks).
  void stepPhysics(const Eigen::VectorXd& jointTorques, double dt);

  /// External push on the base (e.g. a lateral impulse in `pmpc scenario push`): this world-frame
  /// force [N] acts at the base's centre of mass during every physics substep until it is set
  /// again (zero: none). Kept across reset(). Non-finite: std::invalid_argument.
  void setExternalBaseForce(const Eigen::Vector3d& forceWorld);
  const Eigen::Vector3d& externalBaseForce() const;
  /// Unmodelled payload [kg], a point mass at the base's centre of mass (model-mismatch
  /// experiments: the controllers keep pmpc_model's masses). Replaces the previous payload; kept
  /// across reset(). Negative or non-finite: std::invalid_argument.
  void setBasePayload(double mass);
  double basePayload() const;

  const Observation& observation() const;
  double time() const;
  const SimConfig& config() const;
  const model::Model& model() const;
  const TerrainScene& scene() const;
  /// Rays against terrain and robot (hits on the robot are flagged).
  const RayCaster& rayCaster() const;
  /// ODE's raw hinge angles (no unwrapping), for the convention test.
  Eigen::VectorXd rawHingeAngles() const;
  /// Number of collision geoms per body (diagnostics).
  std::vector<int> collisionShapeCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pmpc::sim
