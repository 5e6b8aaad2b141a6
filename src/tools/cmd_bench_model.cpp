// `pmpc bench model`: timings of the rigid-body model at one state (Release figures go in notes).

#include <random>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/robot_description.h"
#include "perceptive_mpc/model/torso_dynamics.h"

namespace {

using namespace pmpc::model;

int runBenchModel(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser(
      "bench model",
      "Times pmpc_model at one state (nominal stance perturbed by a fixed random offset): "
      "(a) forward kinematics + 4 foot and 4 knee Jacobians, (b) CRBA + RNEA, (c) torso "
      "dynamics of thesis eq. (6.7) with all its derivatives, (d) its single-rigid-body "
      "variant with derivatives; for comparison (c) by central differences. Prints median_ms and "
      "p99_ms per part; the top-level median_ms/p99_ms are those of (c).");
  parser.addString("urdf", "", "URDF file (default: config/robot.yaml 'urdf')");
  parser.addInt("repeats", 20000, "", "timed calls per part");
  parser.addInt("warmup", 1000, "", "untimed calls per part before timing");
  if (!parser.parse(args)) {
    return 0;
  }
  const int repeats = parser.getInt("repeats");
  const int warmup = parser.getInt("warmup");
  if (repeats < 1 || warmup < 0) {
    throw pmpc::cli::UsageError("--repeats must be >= 1 and --warmup >= 0");
  }
  const RobotDescription description = loadRobotDescription();
  const Model model = buildRobotModel(description, parser.getString("urdf"));
  Data data(model);
  const TorsoModel torso =
      makeTorsoModel(model, description.footFrames, description.nominalJointAngles);

  std::mt19937 engine(7);
  std::normal_distribution<double> noise(0.0, 0.2);
  Vector18d q = description.nominalConfiguration();
  Vector18d v;
  for (int i = 0; i < 18; ++i) {
    q[i] += noise(engine);
    v[i] = 5.0 * noise(engine);
  }
  const Eigen::VectorXd qDynamic = q;
  const Eigen::VectorXd vDynamic = v;
  Vector12d forces;
  for (int leg = 0; leg < 4; ++leg) {
    forces.segment<3>(3 * leg) << 10.0 * noise(engine), 10.0 * noise(engine), 130.0;
  }
  const Vector6d disturbance = Vector6d::Constant(1.0);

  std::vector<int> frames;
  for (const auto* list : {&description.footFrames, &description.kneeFrames}) {
    for (const auto& name : *list) {
      frames.push_back(model.frameIndex(name));
    }
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.nv());
  double sink = 0.0;
  pmpc::cli::progress("bench model", "kinematics + Jacobians");
  const auto kinematics = pmpc::cli::timeRepeated(warmup, repeats, [&] {
    forwardKinematics(model, data, qDynamic);
    for (int frame : frames) {
      frameJacobian(model, data, frame, jacobian);
      sink += jacobian(0, 0);
    }
  });
  pmpc::cli::progress("bench model", "CRBA + RNEA");
  const auto dynamics = pmpc::cli::timeRepeated(warmup, repeats, [&] {
    sink += crba(model, data, qDynamic)(0, 0);
    sink += nonlinearEffects(model, data, qDynamic, vDynamic)[0];
  });
  TorsoDynamicsDerivatives derivatives;
  pmpc::cli::progress("bench model", "torso dynamics with derivatives");
  const auto torsoTiming = pmpc::cli::timeRepeated(warmup, repeats, [&] {
    torsoDynamicsDerivatives(torso, q, v, forces, disturbance, derivatives);
    sink += derivatives.byJointAngles(0, 0);
  });
  pmpc::cli::progress("bench model", "torso dynamics, value only");
  const auto torsoValue = pmpc::cli::timeRepeated(
      warmup, repeats, [&] { sink += torsoAcceleration(torso, q, v, forces, disturbance)[0]; });
  // Reference for the choice of forward-mode AD: the same Jacobian by central differences of the
  // value-only function over its 51 inputs (3 Euler, 12 joints, 6 twist, 12 qd, 12 forces, 6 dist).
  pmpc::cli::progress("bench model", "torso dynamics derivatives by central differences");
  const double step = 1e-6;
  const auto finiteDifferences = pmpc::cli::timeRepeated(warmup / 10, repeats / 10, [&] {
    Vector18d qPerturbed = q;
    Vector18d vPerturbed = v;
    Vector12d forcesPerturbed = forces;
    Vector6d disturbancePerturbed = disturbance;
    auto difference = [&](double& x) {
      const double x0 = x;
      x = x0 + step;
      const Vector6d plus =
          torsoAcceleration(torso, qPerturbed, vPerturbed, forcesPerturbed, disturbancePerturbed);
      x = x0 - step;
      const Vector6d minus =
          torsoAcceleration(torso, qPerturbed, vPerturbed, forcesPerturbed, disturbancePerturbed);
      x = x0;
      sink += (plus[0] - minus[0]) / (2.0 * step);
    };
    for (int i = 3; i < 18; ++i) {
      difference(qPerturbed[i]);
    }
    for (int i = 0; i < 18; ++i) {
      difference(vPerturbed[i]);
    }
    for (int i = 0; i < 12; ++i) {
      difference(forcesPerturbed[i]);
    }
    for (int i = 0; i < 6; ++i) {
      difference(disturbancePerturbed[i]);
    }
  });
  pmpc::cli::progress("bench model", "single rigid body with derivatives");
  const auto rigidTiming = pmpc::cli::timeRepeated(warmup, repeats, [&] {
    singleRigidBodyDerivatives(torso, q, v, forces, disturbance, derivatives);
    sink += derivatives.byJointAngles(0, 0);
  });
  pmpc::cli::progress("bench model", "checksum " + std::to_string(sink));

  nlohmann::json result;
  result["command"] = "bench model";
  result["kinematics_jacobians"] = pmpc::cli::toJson(kinematics);
  result["crba_rnea"] = pmpc::cli::toJson(dynamics);
  result["torso_dynamics_derivatives"] = pmpc::cli::toJson(torsoTiming);
  result["torso_dynamics_value"] = pmpc::cli::toJson(torsoValue);
  result["single_rigid_body_derivatives"] = pmpc::cli::toJson(rigidTiming);
  result["torso_dynamics_central_differences"] = pmpc::cli::toJson(finiteDifferences);
  result["median_ms"] = torsoTiming.medianMs;
  result["p99_ms"] = torsoTiming.p99Ms;
  result["goal_torso_dynamics_median_ms"] = 0.025;
  pmpc::cli::printResult(result);
  return 0;
}

PMPC_REGISTER_COMMAND("bench model",
                      "rigid-body model timings: kinematics, CRBA+RNEA, torso dynamics derivatives",
                      runBenchModel);

}  // namespace
