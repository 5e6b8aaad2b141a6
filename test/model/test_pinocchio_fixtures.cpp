// pmpc_model against Pinocchio 3.9.0 (fixtures written by scripts/make_model_fixtures.py).

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "model_test_utils.h"
#include "perceptive_mpc/model/dynamics.h"
#include "perceptive_mpc/model/kinematics.h"
#include "perceptive_mpc/model/torso_dynamics.h"

namespace pmpc::model {
namespace {

constexpr double kTolerance = 1e-9;

const nlohmann::json& fixtures() {
  static const nlohmann::json json = [] {
    const std::string path =
        std::string(paths::kSourceDir) + "/test/model/fixtures/anymal_c_pinocchio.json";
    std::ifstream file(path);
    if (!file) {
      throw std::runtime_error("cannot open fixture file " + path);
    }
    return nlohmann::json::parse(file);
  }();
  return json;
}

Eigen::VectorXd toVector(const nlohmann::json& array) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(array.size()));
  for (std::size_t i = 0; i < array.size(); ++i) {
    out[static_cast<Eigen::Index>(i)] = array[i].get<double>();
  }
  return out;
}

Eigen::MatrixXd toMatrix(const nlohmann::json& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(rows[0].size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out.row(static_cast<Eigen::Index>(i)) = toVector(rows[i]).transpose();
  }
  return out;
}

TEST(PinocchioFixtures, ModelSummaryMatches) {
  const Model& model = test::anymalModel();
  const auto& json = fixtures();
  EXPECT_EQ(model.numBodies(), json["body_count"].get<int>());
  EXPECT_EQ(model.numBodies(), 13);
  EXPECT_NEAR(model.totalMass(), json["total_mass"].get<double>(), 1e-12);
  EXPECT_NEAR(model.totalMass(), 52.135, 5e-4);
  EXPECT_EQ(model.jointNames, json["joint_names"].get<std::vector<std::string>>());
  EXPECT_LE(test::relativeError(model.gravity, toVector(json["gravity"])), 1e-15);
  ASSERT_GE(json["states"].size(), 50u);
}

TEST(PinocchioFixtures, DynamicsAndKinematicsAgreeAtEveryState) {
  const Model& model = test::anymalModel();
  Data data(model);
  const auto& json = fixtures();
  const TorsoModel& torso = test::anymalTorso();
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.nv());
  double worst = 0.0;
  int index = 0;
  for (const auto& state : json["states"]) {
    SCOPED_TRACE("fixture state " + std::to_string(index++));
    const Eigen::VectorXd q = toVector(state["q"]);
    const Eigen::VectorXd v = toVector(state["v"]);
    const Eigen::VectorXd a = toVector(state["a"]);
    auto check = [&](const auto& actual, const auto& expected, const char* what) {
      const double error = test::relativeError(actual, expected);
      worst = std::max(worst, error);
      EXPECT_LE(error, kTolerance) << what;
    };
    check(crba(model, data, q), toMatrix(state["mass_matrix"]), "mass matrix");
    check(nonlinearEffects(model, data, q, v), toVector(state["nonlinear_effects"]),
          "nonlinear effects");
    check(gravityVector(model, data, q), toVector(state["gravity"]), "gravity vector");
    check(rnea(model, data, q, v, a), toVector(state["rnea"]), "rnea");

    forwardKinematics(model, data, q, v);
    check(centerOfMass(model, data), toVector(state["center_of_mass"]), "centre of mass");
    const auto& description = test::anymalDescription();
    for (std::size_t leg = 0; leg < 4; ++leg) {
      const int foot = model.frameIndex(description.footFrames[leg]);
      check(framePlacement(model, data, foot).translation, toVector(state["foot_positions"][leg]),
            "foot position");
      check(framePlacement(model, data, model.frameIndex(description.kneeFrames[leg])).translation,
            toVector(state["knee_positions"][leg]), "knee position");
      check(framePlacement(model, data, model.frameIndex(description.hipFrames[leg])).translation,
            toVector(state["hip_positions"][leg]), "hip position");
      frameJacobian(model, data, foot, jacobian);
      check(jacobian, toMatrix(state["foot_jacobians"][leg]), "foot Jacobian");
      check(frameJacobianTimeDerivativeTimesVelocity(model, data, foot),
            toVector(state["foot_jdot_v"][leg]), "foot Jdot v");
    }
    const Vector6d acceleration = torsoAcceleration(torso, q, v, toVector(state["contact_forces"]),
                                                    toVector(state["disturbance"]));
    check(acceleration, toVector(state["torso_acceleration"]), "torso acceleration");
    TorsoDynamicsDerivatives derivatives;
    torsoDynamicsDerivatives(torso, q, v, toVector(state["contact_forces"]),
                             toVector(state["disturbance"]), derivatives);
    check(derivatives.acceleration, toVector(state["torso_acceleration"]),
          "torso acceleration (derivative path)");
  }
  std::cout << "[pinocchio fixtures] max relative error " << worst << "\n";
}

}  // namespace
}  // namespace pmpc::model
