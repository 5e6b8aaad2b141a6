#include "perceptive_mpc/locomotion/locomotion_reference.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "perceptive_mpc/locomotion/foot_kinematics.h"
#include "perceptive_mpc/locomotion/foothold_hip_height.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"
#include "perceptive_mpc/model/euler_zyx.h"
#include "perceptive_mpc/model/kinematics.h"
#include "pmpc_perception/convex_region.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

const FootPhase& FootReferences::phaseAt(int leg, double t) const {
  const auto& phases = legs.at(static_cast<std::size_t>(leg));
  if (phases.empty())
    throw std::logic_error("FootReferences: no phases for a leg");
  for (const auto& p : phases) {
    if (t < p.end)
      return p;
  }
  return phases.back();
}

Eigen::Vector3d FootReferences::position(int leg, double t) const {
  const FootPhase& p = phaseAt(leg, t);
  return p.contact ? p.touchdown : p.swing.position(t);
}

Eigen::Vector3d FootReferences::velocity(int leg, double t) const {
  const FootPhase& p = phaseAt(leg, t);
  return p.contact ? Eigen::Vector3d::Zero() : p.swing.velocity(t);
}

Eigen::Vector3d FootReferences::normal(int leg, double t) const {
  const FootPhase& p = phaseAt(leg, t);
  if (p.contact)
    return p.touchdownNormal;
  const double s = std::clamp((t - p.start) / std::max(p.end - p.start, 1e-6), 0.0, 1.0);
  return ((1.0 - s) * p.liftoffNormal + s * p.touchdownNormal).normalized();
}

Eigen::Vector3d legInverseKinematics(const LocomotionModel& robot, int leg,
                                     const Eigen::Vector3d& euler, const Eigen::Vector3d& basePos,
                                     const Eigen::Vector3d& footWorld,
                                     const Eigen::Vector3d& initial) {
  const model::Model& m = *robot.model;
  KinematicsScratch& s = threadScratch(m);
  s.invalidate();  // its Data is reused for the IK iterations below
  Eigen::VectorXd q = robot.description.nominalConfiguration();
  q.segment<3>(0) = basePos;
  q.segment<3>(3) = euler;
  q.segment<3>(6 + 3 * leg) = initial;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.nv());
  const int frame = robot.footFrames[static_cast<std::size_t>(leg)];
  // The knee keeps the side of the nominal stance (front knees back, hind knees forward): a
  // target out of reach (a swing apex close to the hip over a box, a foothold far below it)
  // folds or stretches the leg to a singularity, where undamped steps flipped the knee or
  // wound the unbounded HFE/KFE by radians between two reference samples (joint references
  // jumping at up to 1200 rad/s on the 35 cm box, the tracking and terminal costs exploding).
  const int knee = 6 + 3 * leg + 2;
  const double kneeSide = robot.description.nominalJointAngles[3 * leg + 2] >= 0.0 ? 1.0 : -1.0;
  constexpr double kMinKneeBend = 0.05;  // [rad] off the stretched singularity
  constexpr double kMaxStep = 0.3;       // [rad] per Gauss-Newton step
  for (int it = 0; it < 12; ++it) {
    model::forwardKinematics(m, s.data, q);
    const Eigen::Vector3d error = footWorld - model::framePlacement(m, s.data, frame).translation;
    if (error.norm() < 1e-5)
      break;
    model::frameJacobian(m, s.data, frame, J);
    const Eigen::Matrix3d Jl = J.block<3, 3>(0, 6 + 3 * leg);
    const Eigen::Matrix3d H = Jl.transpose() * Jl + 1e-3 * Eigen::Matrix3d::Identity();
    Eigen::Vector3d step = H.ldlt().solve(Jl.transpose() * error);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > kMaxStep)
      step *= kMaxStep / largest;
    q.segment<3>(6 + 3 * leg) += step;
    q[knee] = kneeSide * std::clamp(kneeSide * q[knee], kMinKneeBend, 3.0);
  }
  return q.segment<3>(6 + 3 * leg);
}

ReferenceGenerator::ReferenceGenerator(std::shared_ptr<const LocomotionModel> robot,
                                       ReferenceSettings settings)
    : robot_(std::move(robot)), settings_(settings) {
  const model::Model& m = *robot_->model;
  model::Data data(m);
  Eigen::VectorXd q = robot_->description.nominalConfiguration();
  q.head<6>().setZero();
  model::forwardKinematics(m, data, q);
  for (int l = 0; l < kNumLegs; ++l) {
    const auto i = static_cast<std::size_t>(l);
    nominalFeet_[i] = model::framePlacement(m, data, robot_->footFrames[i]).translation;
    hipsInBase_[i] = model::framePlacement(m, data, robot_->hipFrames[i]).translation;
  }
}

namespace {
/// Clearance of a standing foot inside its own foothold half-spaces [m]: above the foothold
/// barrier's delta (config/locomotion.yaml: 0.005), so the barrier is in its log branch.
constexpr double kStanceFootholdMargin = 0.01;
/// A candidate foothold this far outside the previously chosen convex region (6.21) lies in
/// another region [m] (the regions of stones are >= 2.7 cm apart).
constexpr double kSameRegionTolerance = 0.02;

/// The contact phase of `phases` that starts at `touchdown` (the same gait event), if any.
const FootPhase* sameStance(const std::vector<FootPhase>& phases, double touchdown) {
  for (const FootPhase& p : phases)
    if (p.contact && std::abs(p.start - touchdown) < 1e-6)
      return &p;
  return nullptr;
}

struct BasePose {
  double x, y, yaw;
};

/// Contact segments of one leg in a mode schedule, clipped to [t0, tEnd].
std::vector<std::pair<double, bool>> contactSwitches(const ocs2::ModeSchedule& modes, int leg,
                                                     double t0, double tEnd) {
  std::vector<std::pair<double, bool>> out;  // (start time, contact)
  out.emplace_back(t0, inContact(modes.modeAt(t0), leg));
  for (std::size_t i = 0; i < modes.eventTimes.size(); ++i) {
    const double t = modes.eventTimes[i];
    if (t <= t0 || t >= tEnd)
      continue;
    const bool c = inContact(modes.modeSequence[i + 1], leg);
    if (c != out.back().second)
      out.emplace_back(t, c);
  }
  return out;
}
}  // namespace

LocomotionTargets ReferenceGenerator::update(double t0, double tf, const Eigen::VectorXd& x,
                                             const TwistCommand& command,
                                             const ocs2::ModeSchedule& modes,
                                             const TerrainInterface& terrainInterface) {
  if (x.size() < S::kStateDim || !(tf > t0)) {
    throw std::invalid_argument("ReferenceGenerator: need a 24+ state and tf > t0");
  }
  const model::Model& m = *robot_->model;
  // Rate-limited command: speed changes never jump the base reference.
  if (!initialized_) {
    filtered_ = command;
    initialized_ = true;
  } else {
    const double maxStep = settings_.maxAcceleration * std::max(t0 - lastTime_, 0.0);
    auto approach = [maxStep](double& v, double target) {
      v += std::clamp(target - v, -maxStep, maxStep);
    };
    approach(filtered_.vx, command.vx);
    approach(filtered_.vy, command.vy);
    approach(filtered_.yawRate, command.yawRate);
  }
  lastTime_ = t0;

  // Measured feet.
  KinematicsScratch& scratch = threadScratch(m);
  updateKinematics(m, x.head(S::kStateDim), Eigen::VectorXd::Zero(S::kInputDim), scratch);
  std::array<Eigen::Vector3d, 4> feetNow;
  double lowestFoot = 1e9;
  for (int l = 0; l < kNumLegs; ++l) {
    const auto i = static_cast<std::size_t>(l);
    feetNow[i] = model::framePlacement(m, scratch.data, robot_->footFrames[i]).translation;
    lowestFoot = std::min(lowestFoot, feetNow[i].z());
  }
  const perception::TerrainModelPtr snapshot = terrainInterface.snapshot(t0);
  const perception::TerrainModel* terrain = snapshot.get();
  const double fallback = terrain ? terrainInterface.fallbackHeight() : lowestFoot;
  if (!terrain)
    terrainInterface.countFallback();
  const bool hasRegions = terrain && !terrain->regions.empty();
  // Foot targets are FOOT frame positions: the terrain surface lifted by the contact offset.
  // The fallback plane is already at the measured FOOT frames (no offset on top).
  const double footOffset = settings_.footContactOffset;
  auto footHeight = [&](double fx, double fy) {
    return terrain ? terrainHeight(terrain, fallback - footOffset, fx, fy) + footOffset : fallback;
  };

  // Base pose extrapolated with the (filtered) twist from the measured pose.
  const Eigen::Vector3d euler0 = x.segment<3>(S::kEuler);
  const BasePose pose0{x[S::kPosition], x[S::kPosition + 1], euler0[0]};
  auto baseAt = [&](double t) {
    const double tau = std::max(t - t0, 0.0);
    BasePose p = pose0;
    const double w = filtered_.yawRate;
    p.yaw = pose0.yaw + w * tau;
    // Exact integration of a constant body-frame planar twist.
    if (std::abs(w) < 1e-6) {
      p.x += (std::cos(pose0.yaw) * filtered_.vx - std::sin(pose0.yaw) * filtered_.vy) * tau;
      p.y += (std::sin(pose0.yaw) * filtered_.vx + std::cos(pose0.yaw) * filtered_.vy) * tau;
    } else {
      const double s0 = std::sin(pose0.yaw), c0 = std::cos(pose0.yaw);
      const double s1 = std::sin(p.yaw), c1 = std::cos(p.yaw);
      p.x += (filtered_.vx * (s1 - s0) + filtered_.vy * (c1 - c0)) / w;
      p.y += (filtered_.vx * (c0 - c1) + filtered_.vy * (s1 - s0)) / w;
    }
    return p;
  };
  auto hipNominalFoothold = [&](int leg, double t) {
    const BasePose p = baseAt(t);
    const auto& off = nominalFeet_[static_cast<std::size_t>(leg)];
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    const double fx = p.x + c * off.x() - s * off.y();
    const double fy = p.y + s * off.x() + c * off.y();
    return Eigen::Vector3d(fx, fy, footHeight(fx, fy));
  };

  // Measured vs commanded horizontal velocity in world (6.12).
  const Eigen::Matrix3d R0 = model::rotationFromEulerZyx(euler0);
  const Eigen::Vector3d vMeasured = R0 * x.segment<3>(S::kLinearVelocity);
  const double c0 = std::cos(pose0.yaw), s0 = std::sin(pose0.yaw);
  const Eigen::Vector3d vCommand(c0 * filtered_.vx - s0 * filtered_.vy,
                                 s0 * filtered_.vx + c0 * filtered_.vy, 0.0);
  Eigen::Vector3d feedback = settings_.velocityFeedbackGain *
                             std::sqrt(settings_.nominalHeight / 9.81) * (vMeasured - vCommand);
  feedback.z() = 0.0;

  auto feet = std::make_shared<FootReferences>();
  feet->massTimesGravity = robot_->totalMass * 9.81;
  feet->terrain = snapshot;
  const double scheduleEnd =
      std::max(tf, modes.eventTimes.empty() ? tf : modes.eventTimes.back()) + 0.5;

  // Hip in world at time t: base pose extrapolated; height never below the measured base (a
  // nominal foothold on the floor of a gap must not lower the hip with it, or the 1 m deep
  // floor wins (6.13)), except over the lower side of a step down ahead of the leg
  // (foothold_hip_height.h). The leg stands above the base and above its own foot: a front foot
  // beyond the box edge, a hind foot still on the box top. A swinging foot counts where it
  // lifted off: in the air past the edge it would shut the gate in mid-swing, and the
  // touch-down flipped from the floor back onto the box top (RH on the far edge).
  const Eigen::Vector2d travel = vCommand.head<2>();
  const Eigen::Vector2d baseNow(x[S::kPosition], x[S::kPosition + 1]);
  const double terrainUnderBase = footHeight(baseNow.x(), baseNow.y());
  std::array<Eigen::Vector2d, 4> standPoint;
  std::array<double, 4> terrainUnderFoot;
  const int modeNow = modes.modeAt(t0);
  for (int l = 0; l < kNumLegs; ++l) {
    const auto i = static_cast<std::size_t>(l);
    standPoint[i] = feetNow[i].head<2>();
    if (!inContact(modeNow, l) && previous_) {
      const FootPhase& swing = previous_->phaseAt(l, t0);
      if (!swing.contact)
        standPoint[i] = swing.liftoff.head<2>();
    }
    terrainUnderFoot[i] = footHeight(standPoint[i].x(), standPoint[i].y());
  }
  auto hipWorldAt = [&](int leg, double t, const Eigen::Vector3d& nominal) {
    const BasePose p = baseAt(t);
    const auto li = static_cast<std::size_t>(leg);
    const auto& hip = hipsInBase_[li];
    const Eigen::Vector2d at = nominal.head<2>();
    const bool stepDown =
        stepDownAhead(at, nominal.z(), baseNow, terrainUnderBase, travel) ||
        stepDownAhead(at, nominal.z(), standPoint[li], terrainUnderFoot[li], travel);
    return Eigen::Vector3d(
        p.x + std::cos(p.yaw) * hip.x() - std::sin(p.yaw) * hip.y(),
        p.y + std::sin(p.yaw) * hip.x() + std::cos(p.yaw) * hip.y(),
        footholdHipHeight(nominal.z(), x[S::kPosition + 2], settings_.nominalHeight, stepDown));
  };
  // Stance [touchdown, liftoff] of the foothold to choose; `before`: the same stance as the
  // previous update placed it (null: new in the horizon).
  auto project = [&](const Eigen::Vector3d& nominal, int leg, double touchdown, double liftoff,
                     FootPhase& phase, Eigen::Vector3d& foothold, const FootPhase* before) {
    foothold = nominal;
    phase.halfSpaceA.resize(0, 3);
    phase.halfSpaceB.resize(0);
    phase.regionIndex = -1;
    if (!hasRegions)
      return;
    // f_kin of (6.13), as the thesis defines it: leg extension beyond the threshold at touch-down
    // and at lift-off (the hips of both instants), and a foothold across the body's sagittal
    // plane (the opposite side). Stepping stones: with only the mid-stance hip, a foot stayed on
    // a stone until it trailed the hip by the whole reach, and a left foot took the right stone.
    const Eigen::Vector3d hipTouchdown = hipWorldAt(leg, touchdown, nominal);
    const Eigen::Vector3d hipLiftoff = hipWorldAt(leg, liftoff, nominal);
    const BasePose mid = baseAt(0.5 * (touchdown + liftoff));
    const double side = (leg == 0 || leg == 2) ? 1.0 : -1.0;  // LF, LH left; RF, RH right
    const Eigen::Vector2d left(-std::sin(mid.yaw), std::cos(mid.yaw));
    const Eigen::Vector2d baseMid(mid.x, mid.y);
    const double wKin = settings_.kinematicWeight, maxExt = settings_.maxLegExtension;
    // Hysteresis: a candidate outside the convex region chosen before (another stone; region
    // indices change with every terrain update, the half-spaces stay comparable) pays the
    // switch cost. Without it the choice flipped between two stones whenever the nominal
    // foothold (base extrapolation, velocity feedback 6.12) wobbled around their midpoint: up to
    // 30-40 cm jumps of the touch-down target right after lift-off.
    const bool keep =
        before != nullptr && before->halfSpaceB.size() > 0 && settings_.footholdSwitchCost > 0.0;
    const Eigen::Matrix<double, Eigen::Dynamic, 3> keptA =
        keep ? before->halfSpaceA : Eigen::Matrix<double, Eigen::Dynamic, 3>();
    const Eigen::VectorXd keptB = keep ? before->halfSpaceB : Eigen::VectorXd();
    const double switchCost = settings_.footholdSwitchCost;
    perception::FootholdPenalty penalty = [=](const Eigen::Vector3d& c) {
      const double extTouchdown = std::max((c - hipTouchdown).norm() - maxExt, 0.0);
      const double extLiftoff = std::max((c - hipLiftoff).norm() - maxExt, 0.0);
      const double crossing = std::max(-side * left.dot(c.head<2>() - baseMid), 0.0);
      double cost = wKin * 100.0 *
                    (extTouchdown * extTouchdown + extLiftoff * extLiftoff + crossing * crossing);
      if (keep && (keptA * c + keptB).minCoeff() < -kSameRegionTolerance)
        cost += switchCost;
      return cost;
    };
    // The distance term of (6.13) from a nominal foothold no lower than the leg reaches: over a
    // gap the terrain under the hip is the floor (1 m below the stones), and the 3D distance from
    // there would prefer the lowest stone around over the nearest one.
    Eigen::Vector3d query = nominal;
    query.z() = std::max(nominal.z(), 0.5 * (hipTouchdown.z() + hipLiftoff.z()) - maxExt);
    const auto region =
        perception::computeConvexFootholdRegion(terrain->regions, query, {}, penalty);
    if (!region)
      return;
    const auto proj = perception::projectOntoRegions(terrain->regions, query, penalty);
    phase.halfSpaceA = region->A;
    phase.halfSpaceB = region->b;
    phase.regionIndex = region->regionIndex;
    phase.touchdownNormal = terrain->regions[static_cast<std::size_t>(region->regionIndex)].normal;
    // The projection lies on the region's plane; the FOOT frame stands offset along the normal
    // of the plane it lands on (the half-space rows contain the normal: unaffected).
    if (proj) {
      const Eigen::Vector3d& n =
          terrain->regions[static_cast<std::size_t>(proj->regionIndex)].normal;
      foothold = proj->point + footOffset * n;
    }
  };

  for (int l = 0; l < kNumLegs; ++l) {
    const auto li = static_cast<std::size_t>(l);
    const auto switches = contactSwitches(modes, l, t0, scheduleEnd);
    std::vector<FootPhase>& phases = feet->legs[li];
    bool firstUpcoming = true;
    for (std::size_t k = 0; k < switches.size(); ++k) {
      FootPhase phase;
      phase.start = switches[k].first;
      phase.end = k + 1 < switches.size() ? switches[k + 1].first : scheduleEnd;
      phase.contact = switches[k].second;
      const FootPhase* previous = nullptr;
      if (k == 0 && previous_) {
        const FootPhase& p = previous_->phaseAt(l, t0);
        if (p.contact == phase.contact && p.start <= t0)
          previous = &p;
      }
      if (phase.contact) {
        if (k == 0) {
          // Ongoing stance: the measured foot is the foothold; keep the previous region.
          phase.touchdown = feetNow[li];
          if (previous) {
            phase.start = previous->start;
            phase.halfSpaceA = previous->halfSpaceA;
            phase.halfSpaceB = previous->halfSpaceB;
            phase.regionIndex = previous->regionIndex;
            phase.touchdownNormal = previous->touchdownNormal;
          } else {
            Eigen::Vector3d ignored;
            project(feetNow[li], l, phase.start, std::min(phase.end, scheduleEnd), phase, ignored,
                    nullptr);
          }
          // The standing foot cannot move: half-spaces (6.21) it already violates (it landed
          // early or off the planned polygon) are moved out to contain it with a margin, or
          // the barrier would fight the contact constraints for the rest of the stance.
          if (phase.halfSpaceB.size() > 0) {
            const Eigen::VectorXd h = phase.halfSpaceA * feetNow[li] + phase.halfSpaceB;
            for (Eigen::Index r = 0; r < h.size(); ++r)
              if (h[r] < kStanceFootholdMargin)
                phase.halfSpaceB[r] += kStanceFootholdMargin - h[r];
          }
        } else {
          const double mid = 0.5 * (phase.start + std::min(phase.end, scheduleEnd));
          Eigen::Vector3d nominal = hipNominalFoothold(l, mid);
          if (firstUpcoming) {
            nominal += feedback;
            nominal.z() = footHeight(nominal.x(), nominal.y());
            firstUpcoming = false;
          }
          // Foothold of a swing past its middle stays frozen (section 6.4.6).
          const FootPhase* swing = k == 1 && !phases.empty() ? &phases.front() : nullptr;
          const bool frozen = swing && previous_ && t0 > 0.5 * (swing->start + swing->end);
          if (frozen) {
            const FootPhase& old = previous_->phaseAt(l, swing->end + 1e-6);
            phase.touchdown = old.touchdown;
            phase.halfSpaceA = old.halfSpaceA;
            phase.halfSpaceB = old.halfSpaceB;
            phase.regionIndex = old.regionIndex;
            phase.touchdownNormal = old.touchdownNormal;
          } else {
            project(nominal, l, phase.start, std::min(phase.end, scheduleEnd), phase,
                    phase.touchdown,
                    previous_ ? sameStance(previous_->legs[li], phase.start) : nullptr);
          }
        }
        phase.liftoff = phase.touchdown;
        phase.liftoffNormal = phase.touchdownNormal;
      } else {
        if (k == 0 && previous) {
          phase.start = previous->start;
          phase.liftoff = previous->liftoff;
          phase.liftoffNormal = previous->liftoffNormal;
        } else if (k == 0) {
          phase.liftoff = feetNow[li];
        } else {
          phase.liftoff = phases.back().touchdown;
          phase.liftoffNormal = phases.back().touchdownNormal;
        }
      }
      phases.push_back(phase);
    }
    // Touch-downs and splines of the swing phases.
    for (std::size_t k = 0; k < phases.size(); ++k) {
      FootPhase& p = phases[k];
      if (p.contact)
        continue;
      if (k + 1 < phases.size()) {
        p.touchdown = phases[k + 1].touchdown;
        p.touchdownNormal = phases[k + 1].touchdownNormal;
        p.halfSpaceA = phases[k + 1].halfSpaceA;
        p.halfSpaceB = phases[k + 1].halfSpaceB;
        p.regionIndex = phases[k + 1].regionIndex;
      } else {
        p.touchdown = hipNominalFoothold(l, p.end);
      }
      double highest = std::max(p.liftoff.z(), p.touchdown.z());
      for (int i = 1; i < 10; ++i) {
        const Eigen::Vector3d q = p.liftoff + (p.touchdown - p.liftoff) * (i / 10.0);
        highest = std::max(highest, footHeight(q.x(), q.y()));
      }
      if (terrain && !terrain->sdf.empty())
        p.liftoffClearance = terrain->sdf.value(p.liftoff);
      const double apex =
          swingApexHeight(highest, p.liftoff.z(), p.touchdown.z(), settings_.swingHeight);
      p.swing = SwingTrajectory(p.start, p.end, p.liftoff, p.touchdown, apex,
                                settings_.liftoffSpeed, settings_.touchdownSpeed);
    }
  }

  // Base and joint references.
  LocomotionTargets out;
  const int n = std::max(2, static_cast<int>(std::ceil((tf - t0) / settings_.sampleInterval)) + 1);
  Eigen::Vector3d legGuess[4];
  for (int l = 0; l < kNumLegs; ++l)
    legGuess[l] = x.segment<3>(S::kJoints + 3 * l);
  for (int k = 0; k < n; ++k) {
    const double t = t0 + (tf - t0) * k / (n - 1);
    const BasePose p = baseAt(t);
    // Least-squares plane z = a + b dx + c dy through the hips (heading frame offsets).
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    // The torso layer sees the floor of gaps (stepping stones: 1 m below the stones): the hips
    // are never planned lower than the lowest planned foothold at this time (the stones). One
    // floor for all hips, so that legs on different steps do not tilt the base (stairs).
    double footholdFloor = std::numeric_limits<double>::infinity();
    for (int l = 0; l < kNumLegs; ++l) {
      const FootPhase& phase = feet->phaseAt(l, t);
      footholdFloor =
          std::min(footholdFloor, phase.contact ? phase.touchdown.z()
                                                : std::min(phase.liftoff.z(), phase.touchdown.z()));
    }
    for (const auto& hip : hipsInBase_) {
      const double hx = p.x + c * hip.x() - s * hip.y(), hy = p.y + s * hip.x() + c * hip.y();
      const double hz =
          std::max(torsoHeight(terrain, fallback, hx, hy), footholdFloor) + settings_.nominalHeight;
      const Eigen::Vector3d row(1.0, hip.x(), hip.y());
      H += row * row.transpose();
      g += row * hz;
    }
    const Eigen::Vector3d plane = H.ldlt().solve(g);
    const Eigen::Vector3d euler(p.yaw, -std::atan(plane[1]), std::atan(plane[2]));
    const Eigen::Vector3d position(p.x, p.y, plane[0]);
    const Eigen::Matrix3d R = model::rotationFromEulerZyx(euler);
    Eigen::VectorXd xr = Eigen::VectorXd::Zero(S::kStateDim);
    xr.segment<3>(S::kEuler) = euler;
    xr.segment<3>(S::kPosition) = position;
    xr.segment<3>(S::kAngularVelocity) = Eigen::Vector3d(0, 0, filtered_.yawRate);
    const Eigen::Vector3d vWorld(c * filtered_.vx - s * filtered_.vy,
                                 s * filtered_.vx + c * filtered_.vy, 0.0);
    xr.segment<3>(S::kLinearVelocity) = R.transpose() * vWorld;
    Eigen::VectorXd ur = Eigen::VectorXd::Zero(S::kInputDim);
    const int mode = modes.modeAt(t);
    const int contacts = numContacts(mode);
    for (int l = 0; l < kNumLegs; ++l) {
      legGuess[l] =
          legInverseKinematics(*robot_, l, euler, position, feet->position(l, t), legGuess[l]);
      xr.segment<3>(S::kJoints + 3 * l) = legGuess[l];
      if (inContact(mode, l) && contacts > 0)
        ur[3 * l + 2] = feet->massTimesGravity / contacts;
    }
    out.targets.times.push_back(t);
    out.targets.states.push_back(xr);
    out.targets.inputs.push_back(ur);
  }
  out.feet = feet;
  previous_ = feet;
  return out;
}

}  // namespace pmpc::locomotion
