// `pmpc model`: builds the rigid-body model and prints its key quantities at one state.

#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"
#include "cli/timing.h"
#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/robot_description.h"

namespace {

using namespace pmpc::model;

nlohmann::json matrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      row.push_back(m(i, j));
    }
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json vectorJson(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

std::string formatted(const Eigen::VectorXd& v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out << (i == 0 ? "" : " ") << v[i];
  }
  return out.str();
}

int runModel(const std::vector<std::string>& args) {
  pmpc::cli::ArgParser parser(
      "model",
      "Builds the floating-base model of a URDF (fixed links merged, joints in the canonical "
      "order of config/robot.yaml: LF, RF, LH, RH x HAA, HFE, KFE) and evaluates it at one "
      "state. Summary on stderr; last stdout line JSON with total_mass [kg], body_count, "
      "joint_names, mass_matrix, nonlinear_effects, gravity_vector, center_of_mass [m], "
      "foot_positions [m] and world-aligned foot_jacobians (rows: linear, angular) at (q, v).");
  parser.addString("urdf", "",
                   "URDF file (default: config/robot.yaml 'urdf', i.e. the ANYmal C of "
                   "example-robot-data 6.0.0 fetched by scripts/setup.sh)");
  parser.addVector("q", "", "m, rad",
                   "18 numbers: base position x y z in world [m], base orientation as ZYX "
                   "Euler angles yaw pitch roll (R = Rz(yaw) Ry(pitch) Rx(roll)) [rad], 12 "
                   "joint angles in canonical order [rad] (default: nominal stance of "
                   "config/robot.yaml)");
  parser.addVector("v", "", "m/s, rad/s",
                   "18 numbers: base linear velocity in the BASE frame [m/s], base angular "
                   "velocity in the BASE frame [rad/s], 12 joint velocities in canonical order "
                   "[rad/s] (default: zero)");
  if (!parser.parse(args)) {
    return 0;
  }
  const RobotDescription description = loadRobotDescription();
  const Model model = buildRobotModel(description, parser.getString("urdf"));
  const Eigen::VectorXd q =
      parser.given("q") ? parser.getVector("q", model.nq()) : description.nominalConfiguration();
  const Eigen::VectorXd v =
      parser.given("v") ? parser.getVector("v", model.nv()) : Eigen::VectorXd::Zero(model.nv());
  if (!q.allFinite() || !v.allFinite()) {
    throw pmpc::cli::UsageError("--q and --v must be finite numbers");
  }

  Data data(model);
  const Eigen::MatrixXd M = crba(model, data, q);
  const Eigen::VectorXd h = nonlinearEffects(model, data, q, v);
  const Eigen::VectorXd g = gravityVector(model, data, q);
  forwardKinematics(model, data, q, v);
  const Eigen::Vector3d com = centerOfMass(model, data);
  nlohmann::json feet = nlohmann::json::array();
  nlohmann::json jacobians = nlohmann::json::array();
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.nv());

  std::cerr << "model of " << model.sourceFile << "\n"
            << "  bodies " << model.numBodies() << " (fixed links merged), frames "
            << model.frames.size() << ", total mass " << model.totalMass() << " kg\n"
            << "  joints (canonical order):";
  for (const auto& name : model.jointNames) {
    std::cerr << " " << name;
  }
  std::cerr << "\n  q = " << formatted(q) << "\n  v = " << formatted(v) << "\n";
  for (const auto& name : description.footFrames) {
    const int frame = model.frameIndex(name);
    const Eigen::Vector3d position = framePlacement(model, data, frame).translation;
    frameJacobian(model, data, frame, jacobian);
    feet.push_back(vectorJson(position));
    jacobians.push_back(matrixJson(jacobian));
    std::cerr << "  " << name << " at " << formatted(position) << " m\n";
  }
  std::cerr << "  centre of mass " << formatted(com) << " m, M(0,0) " << M(0, 0)
            << ", gravity force on base " << formatted(g.head<6>()) << "\n";

  nlohmann::json result;
  result["command"] = "model";
  result["urdf"] =
      parser.getString("urdf").empty() ? description.urdfPath : parser.getString("urdf");
  result["total_mass"] = model.totalMass();
  result["body_count"] = model.numBodies();
  result["joint_names"] = model.jointNames;
  result["conventions"] =
      "q: base position world (3), ZYX Euler yaw pitch roll (3), joints; v: base linear and "
      "angular velocity in base frame (6), joints; spatial vectors [linear; angular]";
  result["q"] = vectorJson(q);
  result["v"] = vectorJson(v);
  result["mass_matrix"] = matrixJson(M);
  result["nonlinear_effects"] = vectorJson(h);
  result["gravity_vector"] = vectorJson(g);
  result["center_of_mass"] = vectorJson(com);
  result["foot_frames"] = description.footFrames;
  result["foot_positions"] = feet;
  result["foot_jacobians"] = jacobians;
  pmpc::cli::printResult(result);
  return 0;
}

PMPC_REGISTER_COMMAND("model", "rigid-body model summary: mass, M, h, feet and Jacobians at q, v",
                      runModel);

}  // namespace
