// Costs (6.15)-(6.16) and constraints (6.20)-(6.22), (6.25 ff.) vs central finite differences,
// with references from a trot schedule so that stance and swing rows are both exercised;
// swing splines vs their boundary conditions; standing MPC vs m g / 4 per foot.
#include <gtest/gtest.h>

#include "ocs2_core/constraint/soft_inequality.h"
#include "ocs2_core/cost/quadratic_cost.h"
#include "ocs2_core/loopshaping/loopshaping.h"
#include "perceptive_mpc/locomotion/collision_constraint.h"
#include "perceptive_mpc/locomotion/diagonal_least_squares_cost.h"
#include "perceptive_mpc/locomotion/joint_limit_barrier_cost.h"
#include "perceptive_mpc/locomotion/locomotion_constraints.h"
#include "perceptive_mpc/locomotion/locomotion_costs.h"
#include "perceptive_mpc/locomotion/locomotion_problem.h"
#include "perceptive_mpc/locomotion/loopshaped_barrier_cost.h"
#include "perceptive_mpc/locomotion/torque_limit_constraint.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/kinematics.h"

using namespace pmpc::locomotion;
using S = SwitchedModelState;

namespace {
std::shared_ptr<const LocomotionModel> robot() {
  static const auto m = std::make_shared<const LocomotionModel>(makeLocomotionModel());
  return m;
}

struct Fixture {
  std::shared_ptr<ReferenceHolder> holder = std::make_shared<ReferenceHolder>();
  ocs2::TargetTrajectories targets;
  ocs2::ModeSchedule modes;
  Eigen::VectorXd x, u;
  Fixture() {
    x = Eigen::VectorXd::Zero(24);
    x[S::kPosition + 2] = robot()->description.nominalBaseHeight;
    x.segment<12>(S::kJoints) = robot()->description.nominalJointAngles;
    GaitSchedule gaits(0.0, makeGait("trot"));
    modes = gaits.modeSchedule(0.0, 2.0);
    ReferenceGenerator gen(robot(), ReferenceSettings{});
    TerrainInterface terrain;
    auto out = gen.update(0.0, 1.0, x, TwistCommand{0.4, 0.1, 0.2}, modes, terrain);
    targets = out.targets;
    holder->feet = out.feet;
    std::srand(3);
    x += 0.1 * Eigen::VectorXd::Random(24);
    u = Eigen::VectorXd::Random(24);
    for (int l = 0; l < 4; ++l)
      u[3 * l + 2] += 100.0;
  }
};

template <class Fn>
void expectJacobians(Fn f, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                     const Eigen::MatrixXd& dfdx, const Eigen::MatrixXd& dfdu, double tol) {
  const double h = 1e-6;
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const Eigen::VectorXd fd = (f(xp, u) - f(xm, u)) / (2 * h);
    EXPECT_LT((dfdx.col(i) - fd).cwiseAbs().maxCoeff(), tol * (1 + fd.cwiseAbs().maxCoeff()))
        << "x column " << i;
  }
  for (int i = 0; i < u.size(); ++i) {
    Eigen::VectorXd up = u, um = u;
    up[i] += h;
    um[i] -= h;
    const Eigen::VectorXd fd = (f(x, up) - f(x, um)) / (2 * h);
    EXPECT_LT((dfdu.col(i) - fd).cwiseAbs().maxCoeff(), tol * (1 + fd.cwiseAbs().maxCoeff()))
        << "u column " << i;
  }
}

void checkConstraint(const ocs2::StateInputConstraint& c, const Fixture& fx, double t) {
  ocs2::StageInfo info;
  info.time = t;
  info.mode = fx.modes.modeAt(t);
  info.targets = &fx.targets;
  ocs2::VectorFunctionLinearApproximation lin;
  c.linearization(info, fx.x, fx.u, lin);
  ASSERT_EQ(lin.f.size(), c.numConstraints(info));
  if (lin.f.size() == 0)
    return;
  Eigen::VectorXd v;
  c.value(info, fx.x, fx.u, v);
  EXPECT_LT((v - lin.f).cwiseAbs().maxCoeff(), 1e-12);
  auto f = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& uu) {
    Eigen::VectorXd out;
    c.value(info, xx, uu, out);
    return out;
  };
  expectJacobians(f, fx.x, fx.u, lin.dfdx, lin.dfdu, 1e-5);
}
}  // namespace

TEST(SwingTrajectory, MeetsItsBoundaryConditions) {
  const Eigen::Vector3d a(0.1, 0.2, 0.0), b(0.4, 0.1, 0.05);
  const SwingTrajectory s(1.0, 1.4, a, b, 0.2, 0.2, 0.4);
  EXPECT_LT((s.position(1.0) - a).norm(), 1e-12);
  EXPECT_LT((s.position(1.4) - b).norm(), 1e-12);
  EXPECT_NEAR(s.position(1.2).z(), 0.2, 1e-12);
  EXPECT_NEAR(s.velocity(1.0).z(), 0.2, 1e-12);
  EXPECT_NEAR(s.velocity(1.4 - 1e-12).z(), -0.4, 1e-9);
  EXPECT_NEAR(s.velocity(1.2).z(), 0.0, 1e-9);
  // Velocity is the derivative of position.
  for (double t = 1.01; t < 1.39; t += 0.05) {
    const Eigen::Vector3d fd = (s.position(t + 1e-6) - s.position(t - 1e-6)) / 2e-6;
    EXPECT_LT((fd - s.velocity(t)).norm(), 1e-6);
  }
}

TEST(TrackingResidual, LogMapAndJacobiansMatchFiniteDifferences) {
  Fixture fx;
  TrackingResidual residual(robot(), fx.holder);
  for (double t : {0.05, 0.2, 0.5}) {
    ocs2::StageInfo info;
    info.time = t;
    info.mode = fx.modes.modeAt(t);
    info.targets = &fx.targets;
    ocs2::VectorFunctionLinearApproximation lin;
    residual.residualLinearization(info, fx.x, fx.u, lin);
    auto f = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& uu) {
      Eigen::VectorXd e;
      residual.residual(info, xx, uu, e);
      return e;
    };
    expectJacobians(f, fx.x, fx.u, lin.dfdx, lin.dfdu, 1e-5);
    // The orientation error is the rotation angle between R and R_ref.
    const Eigen::Matrix3d R = pmpc::model::rotationFromEulerZyx(fx.x.head<3>());
    const Eigen::Matrix3d Rr = pmpc::model::rotationFromEulerZyx(fx.targets.stateAt(t).head<3>());
    const double angle = std::acos(std::clamp(((R * Rr.transpose()).trace() - 1) / 2, -1.0, 1.0));
    EXPECT_NEAR(lin.f.head<3>().norm(), angle, 1e-9);
  }
}

TEST(Constraints, JacobiansMatchFiniteDifferencesInStanceAndSwing) {
  Fixture fx;
  ContactEqualityConstraint contact(robot(), fx.holder, 3.0);
  FrictionConeConstraint friction(fx.holder, 0.7, 5.0);
  JointLimitConstraint limits(robot());
  FootholdConstraint foothold(robot(), fx.holder);
  for (double t : {0.1, 0.5}) {
    checkConstraint(contact, fx, t);
    checkConstraint(friction, fx, t);
    checkConstraint(limits, fx, t);
    checkConstraint(foothold, fx, t);
  }
  // Trot mode at 0.1: LF + RH in stance -> 3 + 4 + 4 + 3 equality rows.
  ocs2::StageInfo info;
  info.mode = fx.modes.modeAt(0.1);
  EXPECT_EQ(info.mode, 1 | 8);
  EXPECT_EQ(contact.numConstraints(info), 14);
}

TEST(FrictionCone, MatchesTheClosedFormOnFlatAndTiltedTerrain) {
  FrictionConeConstraint cone(nullptr, 0.5, 1.0);
  ocs2::StageInfo info;
  info.mode = 1;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(24), c;
  u.head<3>() << 3.0, 4.0, 20.0;
  cone.value(info, Eigen::VectorXd::Zero(24), u, c);
  ASSERT_EQ(c.size(), 1);
  EXPECT_NEAR(c[0], 0.5 * 20.0 - std::sqrt(25.0 + 1.0), 1e-12);
  // Rotation of the terrain frame: z axis is the normal.
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const Eigen::Matrix3d R = terrainRotation(n);
  EXPECT_LT((R.col(2) - n).norm(), 1e-12);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(TorqueLimits, StaticLegTorquesAndJacobiansMatchFiniteDifferences) {
  Fixture fx;
  TorqueLimitConstraint torque(robot());
  checkConstraint(torque, fx, 0.1);
  // Reference for tau = J' lambda by virtual work: the power lambda . v_foot of a joint velocity
  // qdot_j equals tau_j qdot_j (foot velocity by central differences of the foot position).
  ocs2::StageInfo info;
  Eigen::VectorXd c;
  torque.value(info, fx.x, fx.u, c);
  const auto& m = *robot()->model;
  pmpc::model::Data data(m);
  auto footPosition = [&](const Eigen::VectorXd& x, int leg) {
    pmpc::model::forwardKinematics(m, data, toModelConfiguration(x));
    return pmpc::model::framePlacement(m, data, robot()->footFrames[static_cast<std::size_t>(leg)])
        .translation;
  };
  for (int j = 0; j < 12; ++j) {
    const int leg = j / 3;
    Eigen::VectorXd xp = fx.x, xm = fx.x;
    xp[S::kJoints + j] += 1e-6;
    xm[S::kJoints + j] -= 1e-6;
    const Eigen::Vector3d column = (footPosition(xp, leg) - footPosition(xm, leg)) / 2e-6;
    const double tau = column.dot(fx.u.segment<3>(3 * leg));
    const double limit = m.jointLimits[static_cast<std::size_t>(j)].effort;
    EXPECT_NEAR(c[j], limit - tau, 1e-5 * (1 + std::abs(tau))) << "joint " << j;
    EXPECT_NEAR(c[12 + j], tau + limit, 1e-5 * (1 + std::abs(tau))) << "joint " << j;
  }
}

namespace {
/// Terrain model with only an SDF: flat ground at z = 0, optionally a block of `blockHeight`
/// under x in [0.1, 0.5] (the robot stands around the origin).
pmpc::perception::TerrainModelPtr sdfTerrain(double blockHeight) {
  auto terrain = std::make_shared<pmpc::perception::TerrainModel>();
  terrain->grid.resolution = 0.04;
  terrain->grid.rows = 50;
  terrain->grid.cols = 50;
  terrain->grid.origin = Eigen::Vector2d(-1.0, -1.0);
  terrain->elevation = pmpc::perception::Layer::Zero(50, 50);
  for (int r = 0; r < 50; ++r) {
    for (int c = 0; c < 50; ++c) {
      const Eigen::Vector2d p = terrain->grid.cellCenter(r, c);
      if (p.x() > 0.1 && p.x() < 0.5)
        terrain->elevation(r, c) = static_cast<float>(blockHeight);
    }
  }
  terrain->sdf.build(terrain->grid, terrain->elevation, Eigen::Vector3d(-0.9, -0.9, -0.2),
                     Eigen::Vector3d(0.9, 0.9, 0.8));
  return terrain;
}
}  // namespace

TEST(CollisionConstraint, KneeAndSwingFootRowsMatchFlatGroundAndFiniteDifferences) {
  Fixture fx;
  auto feet = std::make_shared<FootReferences>(*fx.holder->feet);
  auto holder = std::make_shared<ReferenceHolder>();
  holder->feet = feet;
  CollisionConstraint collision(robot(), holder);
  ocs2::StageInfo info;
  info.time = 0.1;
  info.mode = fx.modes.modeAt(0.1);              // trot: LF + RH in stance
  EXPECT_EQ(collision.numConstraints(info), 0);  // no SDF: no rows
  // Flat ground: the SDF above the ground is the height, so h_knee = z_knee - r_c exactly
  // (reference: forward kinematics of the knee frame).
  feet->terrain = sdfTerrain(0.0);
  ASSERT_EQ(collision.numConstraints(info), 4 + 2);
  Eigen::VectorXd c;
  collision.value(info, fx.x, fx.u, c);
  const auto& m = *robot()->model;
  pmpc::model::Data data(m);
  pmpc::model::forwardKinematics(m, data, toModelConfiguration(fx.x));
  int row = 0;
  for (int l = 0; l < 4; ++l) {
    const auto li = static_cast<std::size_t>(l);
    const double kneeZ =
        pmpc::model::framePlacement(m, data, robot()->kneeFrames[li]).translation.z();
    EXPECT_NEAR(c[row++], kneeZ - 0.08, 2e-3) << "knee " << l;
    if (!inContact(info.mode, l)) {
      const FootPhase& phase = feet->phaseAt(l, info.time);
      const double footZ =
          pmpc::model::framePlacement(m, data, robot()->footFrames[li]).translation.z();
      EXPECT_NEAR(c[row++], footZ - collision.swingFootRelaxation(phase, info.time), 2e-3);
    }
  }
  // With a block next to the legs, derivatives vs central differences.
  feet->terrain = sdfTerrain(0.35);
  checkConstraint(collision, fx, 0.1);
  checkConstraint(collision, fx, 0.5);
}

TEST(CollisionConstraint, SwingRelaxationVanishesAtContactAndGuidesBackFromBelowTheMap) {
  CollisionConstraint collision(robot(), nullptr);
  FootPhase swing;
  swing.contact = false;
  swing.start = 1.0;
  swing.end = 1.4;
  EXPECT_NEAR(collision.swingFootRelaxation(swing, 1.0), 0.0, 1e-12);
  EXPECT_NEAR(collision.swingFootRelaxation(swing, 1.2), 0.04, 1e-12);  // mid-swing margin
  EXPECT_NEAR(collision.swingFootRelaxation(swing, 1.4), 0.0, 1e-12);
  swing.liftoffClearance = -0.05;  // starts 5 cm below the map
  EXPECT_NEAR(collision.swingFootRelaxation(swing, 1.0), -0.05, 1e-12);
  EXPECT_NEAR(collision.swingFootRelaxation(swing, 1.2), 0.04 - 0.025, 1e-12);
  EXPECT_NEAR(collision.swingFootRelaxation(swing, 1.4), 0.0, 1e-12);
}

// The swing-foot row h = d_SDF(p) - r - d_min(t) along the trot's own swing reference (0.35 s,
// lift-off 0.2 m/s, touch-down 0.4 m/s, apex 0.1 m, FOOT frame 7.5 mm above flat ground): the
// reference must sit in the barrier's log branch (h >= delta = 5 mm) over the whole swing, or
// every lift-off starts on the quadratic branch. Reference: the flat ground's distance is the
// height of the point. The mid-swing margin (0.04 m) must still be required at the apex.
TEST(CollisionConstraint, SwingReferenceKeepsTheFootRowsInTheLogBranch) {
  auto feet = std::make_shared<FootReferences>();
  feet->terrain = sdfTerrain(0.0);
  auto holder = std::make_shared<ReferenceHolder>();
  holder->feet = feet;
  CollisionConstraint collision(robot(), holder);
  const double offset = 0.0075, delta = 0.005;
  FootPhase swing;
  swing.contact = false;
  swing.start = 1.0;
  swing.end = 1.35;
  swing.liftoff = Eigen::Vector3d(-0.1, 0.2, offset);
  swing.touchdown = Eigen::Vector3d(0.1, 0.2, offset);
  swing.liftoffClearance = offset;
  swing.swing = SwingTrajectory(swing.start, swing.end, swing.liftoff, swing.touchdown,
                                offset + 0.1, 0.2, 0.4);
  double lowest = 1e9;
  for (int i = 0; i <= 350; ++i) {
    const double t = swing.start + 0.001 * i;
    const double h = swing.swing.position(t).z() - collision.swingFootRelaxation(swing, t);
    lowest = std::min(lowest, h);
  }
  EXPECT_GE(lowest, delta);
  EXPECT_NEAR(collision.swingFootRelaxation(swing, 1.175), 0.04, 1e-9);
  EXPECT_NEAR(collision.swingFootRelaxation(swing, 1.0), 0.0, 1e-9);
  EXPECT_NEAR(collision.swingFootRelaxation(swing, 1.35), 0.0, 1e-9);
}

namespace {
/// Two quadratic models (and the values of their terms) agree to rounding.
void expectSameModel(const ocs2::ScalarFunctionQuadraticApproximation& qa,
                     const ocs2::ScalarFunctionQuadraticApproximation& qb, double valueA,
                     double valueB) {
  const double scale = 1.0 + std::abs(qb.f) + qb.dfdxx.cwiseAbs().maxCoeff();
  EXPECT_NEAR(qa.f, qb.f, 1e-10 * scale);
  EXPECT_NEAR(valueA, valueB, 1e-10 * scale);
  EXPECT_LT((qa.dfdx - qb.dfdx).cwiseAbs().maxCoeff(), 1e-10 * scale);
  EXPECT_LT((qa.dfdu - qb.dfdu).cwiseAbs().maxCoeff(), 1e-10 * scale);
  EXPECT_LT((qa.dfdxx - qb.dfdxx).cwiseAbs().maxCoeff(), 1e-10 * scale);
  EXPECT_LT((qa.dfdux - qb.dfdux).cwiseAbs().maxCoeff(), 1e-10 * scale);
  EXPECT_LT((qa.dfduu - qb.dfduu).cwiseAbs().maxCoeff(), 1e-10 * scale);
}

/// Both costs' quadratic models at the fixture point agree to rounding.
void expectSameQuadraticModel(const ocs2::StageCost& a, const ocs2::StageCost& b, const Fixture& fx,
                              double t) {
  ocs2::StageInfo info;
  info.time = t;
  info.mode = fx.modes.modeAt(t);
  info.targets = &fx.targets;
  ocs2::ScalarFunctionQuadraticApproximation qa, qb;
  qa.setZero(24, 24);
  qb.setZero(24, 24);
  a.addQuadraticApproximation(info, fx.x, fx.u, qa);
  b.addQuadraticApproximation(info, fx.x, fx.u, qb);
  expectSameModel(qa, qb, a.value(info, fx.x, fx.u), b.value(info, fx.x, fx.u));
}
}  // namespace

// The specialised costs against ocs2's generic ones (dense W, generic relaxed barrier).
TEST(SpecialisedCosts, MatchTheGenericLeastSquaresAndBarrierCosts) {
  Fixture fx;
  auto residual = std::make_shared<TrackingResidual>(robot(), fx.holder);
  const Eigen::VectorXd w = TrackingWeights{}.diagonal();
  const DiagonalLeastSquaresCost diagonal(residual, w);
  const ocs2::LeastSquaresCost dense(residual, w.asDiagonal().toDenseMatrix());
  // Joint limits: push some joints and velocities close to / beyond their limits so that both
  // the log and the quadratic branch of (6.18) are exercised.
  Fixture limits;
  const auto& m = *robot()->model;
  limits.x[S::kJoints + 1] = m.jointLimits[1].upper - 0.003;
  limits.x[S::kJoints + 5] = m.jointLimits[5].lower + 0.2;
  limits.u[S::kJointVelocities + 2] = -(m.jointLimits[2].velocity - 0.05);
  const JointLimitBarrierCost direct(*robot(), 0.1, 0.01);
  const ocs2::RelaxedBarrierCost generic(std::make_shared<JointLimitConstraint>(robot()),
                                         Eigen::VectorXd::Constant(1, 0.1),
                                         Eigen::VectorXd::Constant(1, 0.01));
  for (double t : {0.1, 0.5}) {
    expectSameQuadraticModel(diagonal, dense, fx, t);
    expectSameQuadraticModel(direct, generic, limits, t);
  }
}

// The fixture has no segmented terrain (no foothold rows): give the stance phases a polygon.
TEST(FootholdConstraint, HalfSpaceRowsAndJacobiansMatchFiniteDifferences) {
  Fixture fx;
  auto feet = std::make_shared<FootReferences>(*fx.holder->feet);
  Eigen::Matrix<double, Eigen::Dynamic, 3> A(4, 3);
  A << 1, 0, 0, -1, 0, 0, 0, 1, 0.1, 0, -1, 0.1;
  const Eigen::Vector4d b(0.3, 0.2, 0.25, 0.15);
  for (auto& phases : feet->legs) {
    for (auto& phase : phases) {
      phase.halfSpaceA = A;
      phase.halfSpaceB = b;
    }
  }
  auto holder = std::make_shared<ReferenceHolder>();
  holder->feet = feet;
  Fixture withPolygons = fx;
  withPolygons.holder = holder;
  FootholdConstraint foothold(robot(), holder);
  ocs2::StageInfo info;
  info.time = 0.1;
  info.mode = fx.modes.modeAt(0.1);  // LF + RH in stance: 2 x 4 rows
  ASSERT_EQ(foothold.numConstraints(info), 8);
  checkConstraint(foothold, withPolygons, 0.1);
  // Values: A p + b at the stance feet (forward kinematics as the reference).
  Eigen::VectorXd c;
  foothold.value(info, fx.x, fx.u, c);
  const auto& m = *robot()->model;
  pmpc::model::Data data(m);
  pmpc::model::forwardKinematics(m, data, toModelConfiguration(fx.x));
  int row = 0;
  for (int l : {0, 3}) {
    const Eigen::Vector3d p =
        pmpc::model::framePlacement(m, data, robot()->footFrames[static_cast<std::size_t>(l)])
            .translation;
    EXPECT_LT((c.segment<4>(row) - (A * p + b)).cwiseAbs().maxCoeff(), 1e-12) << "leg " << l;
    row += 4;
  }
}

// The barrier built in the original variables and mapped through u = C s + D nu against ocs2's
// generic RelaxedBarrierCost around its LoopshapingConstraint (dense augmented products).
TEST(LoopshapedBarrierCost, MatchesTheGenericBarrierOfTheLoopshapedProblem) {
  Fixture fx;
  auto original = std::make_shared<ocs2::OptimalControlProblem>();
  original->dynamics = std::make_shared<SwitchedModelDynamics>(
      robot()->torso, TorsoModelType::ConfigurationDependent);
  original->stageCosts.push_back(std::make_shared<ocs2::QuadraticStageCost>(
      Eigen::MatrixXd::Identity(24, 24), Eigen::MatrixXd::Identity(24, 24)));
  original->terminalCosts.push_back(
      std::make_shared<ocs2::QuadraticTerminalCost>(Eigen::MatrixXd::Identity(24, 24)));
  const Eigen::VectorXd mu = Eigen::VectorXd::Constant(1, 0.7),
                        delta = Eigen::VectorXd::Constant(1, 2.0);
  original->softInequalities.push_back(std::make_shared<ocs2::RelaxedBarrierCost>(
      std::make_shared<FrictionConeConstraint>(fx.holder, 0.6), mu, delta));
  original->softInequalities.push_back(std::make_shared<ocs2::RelaxedBarrierCost>(
      std::make_shared<TorqueLimitConstraint>(robot(), 0.2), mu, delta));
  const auto filters = locomotionShapingFilters();
  const auto shaped = ocs2::makeLoopshapingProblem(
      original, filters, ocs2::LoopshapingPattern::Inverse, Eigen::MatrixXd::Identity(24, 24));
  const auto filter = ocs2::realizeInverseShaping(filters);
  Eigen::VectorXd X(48);
  X << fx.x, fx.u.cwiseQuotient(filter.C) + 0.1 * Eigen::VectorXd::Random(24);
  const Eigen::VectorXd V = Eigen::VectorXd::Random(24);
  for (std::size_t i = 0; i < shaped->softInequalities.size(); ++i) {
    const auto& generic = *shaped->softInequalities[i];
    const LoopshapedBarrierCost mine(
        generic.constraintPtr(), original->softInequalities[i]->constraintPtr(), filter, mu, delta);
    for (double t : {0.1, 0.5}) {
      ocs2::StageInfo info;
      info.time = t;
      info.mode = fx.modes.modeAt(t);
      info.targets = &fx.targets;
      ocs2::ScalarFunctionQuadraticApproximation qa, qb;
      qa.setZero(48, 24);
      qb.setZero(48, 24);
      mine.addQuadraticApproximation(info, X, V, qa);
      generic.addQuadraticApproximation(info, X, V, qb);
      EXPECT_GT(qb.dfdxx.cwiseAbs().maxCoeff(), 0.0) << "term " << i << " has no curvature";
      SCOPED_TRACE("soft term " + std::to_string(i));
      expectSameModel(qa, qb, mine.value(info, X, V), generic.value(info, X, V));
    }
  }
}

// Foot targets are FOOT frame positions, 7.5 mm above the sole (URDF: foot sphere r = 0.03 m
// centred 0.0225 m above the frame): on a terrain model of flat ground at z = 0 every upcoming
// touch-down is planned at 0.03 - 0.0225 m; on the fallback plane (taken at the measured FOOT
// frames) at the fallback height itself, without the offset on top.
TEST(ReferenceGenerator, TouchdownsAreTheFootFrameAboveTheTerrainAndAtTheFallbackPlane) {
  const double soleOffset = 0.03 - 0.0225;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
  x[S::kPosition + 2] = robot()->description.nominalBaseHeight;
  x.segment<12>(S::kJoints) = robot()->description.nominalJointAngles;
  const ocs2::ModeSchedule modes = GaitSchedule(0.0, makeGait("trot")).modeSchedule(0.0, 2.0);
  // Without a terrain the fallback plane is the lowest measured FOOT frame (forward kinematics).
  const auto& m = *robot()->model;
  pmpc::model::Data data(m);
  pmpc::model::forwardKinematics(m, data, toModelConfiguration(x));
  double lowestFoot = 1e9;
  for (int l = 0; l < 4; ++l)
    lowestFoot = std::min(lowestFoot, pmpc::model::framePlacement(
                                          m, data, robot()->footFrames[static_cast<std::size_t>(l)])
                                          .translation.z());
  for (const bool withTerrain : {true, false}) {
    ReferenceGenerator gen(robot(), ReferenceSettings{});
    TerrainInterface terrain;
    if (withTerrain)
      terrain.setTerrain(sdfTerrain(0.0));
    const auto out = gen.update(0.0, 1.0, x, TwistCommand{0.1, 0.0, 0.0}, modes, terrain);
    int touchdowns = 0;
    for (int l = 0; l < 4; ++l) {
      for (const FootPhase& p : out.feet->legs[static_cast<std::size_t>(l)]) {
        if (p.contact && p.start > 0.0 && p.start < 1.0) {
          EXPECT_NEAR(p.touchdown.z(), withTerrain ? soleOffset : lowestFoot, 1e-9) << "leg " << l;
          ++touchdowns;
        }
      }
    }
    EXPECT_GE(touchdowns, 4);
  }
}

// Tracking and joint-limit costs mapped entry by entry into the loopshaped variables
// (LoopshapedStageCost) against ocs2's generic LoopshapingStageCost around the same original
// terms (dense 24 x 24 model, dense diagonal products): the same sums in the same order, so the
// models agree to the last bit. Also the whole node model of every stage cost of the MPC problem.
TEST(LoopshapedStageCost, MatchesOcs2sLoopshapingWrapperBitForBit) {
  Fixture fx;
  LocomotionSettings settings;
  const LocomotionProblem p = makeLocomotionProblem(robot(), settings);
  p.references->feet = fx.holder->feet;
  const auto generic = ocs2::makeLoopshapingProblem(p.original, locomotionShapingFilters(),
                                                    ocs2::LoopshapingPattern::Inverse, p.Rnu);
  ASSERT_EQ(generic->stageCosts.size(), p.shaped->stageCosts.size());
  const auto filter = ocs2::realizeInverseShaping(locomotionShapingFilters());
  // Joint angles and velocities near / beyond their limits: both barrier branches.
  const auto& m = *robot()->model;
  Eigen::VectorXd x = fx.x;
  x[S::kJoints + 1] = m.jointLimits[1].upper - 0.003;
  Eigen::VectorXd u = fx.u;
  u[S::kJointVelocities + 2] = -(m.jointLimits[2].velocity - 0.05);
  Eigen::VectorXd X(48);
  X << x, u.cwiseQuotient(filter.C) + 0.1 * Eigen::VectorXd::Random(24);
  const Eigen::VectorXd V = Eigen::VectorXd::Random(24);
  int specialised = 0;
  for (double t : {0.1, 0.5}) {
    ocs2::StageInfo info;
    info.time = t;
    info.mode = fx.modes.modeAt(t);
    info.targets = &fx.targets;
    ocs2::ScalarFunctionQuadraticApproximation sumA, sumB;
    sumA.setZero(48, 24);
    sumB.setZero(48, 24);
    for (std::size_t i = 0; i < p.shaped->stageCosts.size(); ++i) {
      SCOPED_TRACE("stage cost " + std::to_string(i));
      const auto& mine = *p.shaped->stageCosts[i];
      const auto& reference = *generic->stageCosts[i];
      specialised += dynamic_cast<const LoopshapedStageCost*>(&mine) != nullptr ? 1 : 0;
      ocs2::ScalarFunctionQuadraticApproximation qa, qb;
      qa.setZero(48, 24);
      qb.setZero(48, 24);
      mine.addQuadraticApproximation(info, X, V, qa);
      reference.addQuadraticApproximation(info, X, V, qb);
      EXPECT_GT(qb.dfdxx.cwiseAbs().maxCoeff() + qb.dfduu.cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ(mine.value(info, X, V), reference.value(info, X, V));
      EXPECT_EQ(qa.f, qb.f);
      EXPECT_EQ((qa.dfdx - qb.dfdx).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((qa.dfdu - qb.dfdu).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((qa.dfdxx - qb.dfdxx).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((qa.dfdux - qb.dfdux).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((qa.dfduu - qb.dfduu).cwiseAbs().maxCoeff(), 0.0);
      // Accumulated into one node model, as the SQP does.
      mine.addQuadraticApproximation(info, X, V, sumA);
      reference.addQuadraticApproximation(info, X, V, sumB);
    }
    EXPECT_EQ(sumA.f, sumB.f);
    EXPECT_EQ((sumA.dfdxx - sumB.dfdxx).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((sumA.dfdux - sumB.dfdux).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((sumA.dfduu - sumB.dfduu).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((sumA.dfdx - sumB.dfdx).cwiseAbs().maxCoeff(), 0.0);
  }
  EXPECT_EQ(specialised, 2 * 2);  // tracking and joint limits, at both times
}
