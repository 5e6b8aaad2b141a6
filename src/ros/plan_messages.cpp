#include "plan_messages.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::ros_layer {

namespace {

using locomotion::FootPhase;
using locomotion::SwitchedModelState;

geometry_msgs::Point toPoint(const Eigen::Vector3d& p) {
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  out.z = p.z();
  return out;
}

std_msgs::ColorRGBA legColor(int leg, float alpha = 1.0F) {
  // LF red, RF green, LH blue, RH yellow.
  static const float kColors[4][3] = {
      {0.9F, 0.2F, 0.2F}, {0.2F, 0.8F, 0.2F}, {0.2F, 0.4F, 1.0F}, {0.95F, 0.8F, 0.1F}};
  std_msgs::ColorRGBA color;
  color.r = kColors[leg][0];
  color.g = kColors[leg][1];
  color.b = kColors[leg][2];
  color.a = alpha;
  return color;
}

visualization_msgs::Marker baseMarker(const std::string& frame, const ros::Time& stamp,
                                      const std::string& ns, int id, int type) {
  visualization_msgs::Marker marker;
  marker.header.frame_id = frame;
  marker.header.stamp = stamp;
  marker.ns = ns;
  marker.id = id;
  marker.type = type;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.orientation.w = 1.0;
  return marker;
}

/// Stance phases of `leg` that overlap [t0, tf], clipped to it.
template <typename Visit>
void forEachStanceInHorizon(const locomotion::FootReferences& feet, int leg, double t0, double tf,
                            Visit visit) {
  for (const FootPhase& phase : feet.legs[static_cast<std::size_t>(leg)]) {
    if (!phase.contact || phase.end < t0 || phase.start > tf) {
      continue;
    }
    visit(phase, std::max(phase.start, t0), std::min(phase.end, tf));
  }
}

}  // namespace

std::vector<Eigen::Vector3d> convexPolygonFromHalfSpaces(
    const Eigen::Matrix<double, Eigen::Dynamic, 3>& A, const Eigen::VectorXd& b,
    const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  if (A.rows() != b.size()) {
    throw std::invalid_argument("convexPolygonFromHalfSpaces: " + std::to_string(A.rows()) +
                                " rows of A but " + std::to_string(b.size()) + " of b");
  }
  // Zero rows come from zero-length edges (repeated vertices): skip them, so the corner they
  // sit on is still found between their neighbours.
  std::vector<Eigen::Index> rows;
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    if (A.row(k).norm() > 0.0 && A.row(k).allFinite() && std::isfinite(b(k))) {
      rows.push_back(k);
    }
  }
  std::vector<Eigen::Vector3d> vertices;
  const std::size_t m = rows.size();
  for (std::size_t i = 0; i < m && m >= 3; ++i) {
    const Eigen::Index k = rows[i];
    const Eigen::Index next = rows[(i + 1) % m];
    Eigen::Matrix3d system;
    system.row(0) = A.row(k);
    system.row(1) = A.row(next);
    system.row(2) = normal.transpose();
    // Parallel consecutive edges (a vertex in the middle of a straight side): no corner.
    const double scale = A.row(k).norm() * A.row(next).norm() * normal.norm();
    if (!(scale > 0.0) || std::abs(system.determinant()) < 1e-9 * scale) {
      continue;
    }
    const Eigen::Vector3d rhs(-b(k), -b(next), normal.dot(point));
    vertices.push_back(system.partialPivLu().solve(rhs));
  }
  return vertices;
}

perceptive_mpc::MpcPlan toPlanMessage(const ocs2::Policy& policy,
                                      const locomotion::FootReferences& feet,
                                      const std::string& worldFrame) {
  if (policy.empty()) {
    throw std::invalid_argument("toPlanMessage: empty policy");
  }
  const double t0 = policy.startTime();
  const double tf = policy.finalTime();
  perceptive_mpc::MpcPlan msg;
  msg.header.frame_id = worldFrame;
  msg.header.stamp = ros::Time(t0);
  const std::size_t nodes = policy.times.size();
  msg.state_dim = static_cast<std::uint32_t>(policy.states.front().size());
  msg.input_dim =
      policy.inputs.empty() ? 0U : static_cast<std::uint32_t>(policy.inputs.front().size());
  msg.times.reserve(nodes);
  msg.states.reserve(nodes * msg.state_dim);
  msg.inputs.reserve(nodes * msg.input_dim);
  for (std::size_t k = 0; k < nodes; ++k) {
    msg.times.push_back(policy.times[k] - t0);
    const Eigen::VectorXd& x = policy.states[k];
    msg.states.insert(msg.states.end(), x.data(), x.data() + x.size());
    if (k < policy.inputs.size()) {
      const Eigen::VectorXd& u = policy.inputs[k];
      msg.inputs.insert(msg.inputs.end(), u.data(), u.data() + u.size());
    } else {  // the last node has no input in a multiple-shooting policy: repeat the previous
      msg.inputs.insert(msg.inputs.end(), msg.inputs.end() - msg.input_dim, msg.inputs.end());
    }
    msg.modes.push_back(policy.modeSchedule.modeAt(policy.times[k]));
  }
  for (int leg = 0; leg < 4; ++leg) {
    forEachStanceInHorizon(
        feet, leg, t0, tf, [&](const FootPhase& phase, double start, double end) {
          perceptive_mpc::PlannedFoothold foothold;
          foothold.leg = static_cast<std::uint8_t>(leg);
          foothold.start = start - t0;
          foothold.end = end - t0;
          foothold.position = toPoint(phase.touchdown);
          foothold.normal.x = phase.touchdownNormal.x();
          foothold.normal.y = phase.touchdownNormal.y();
          foothold.normal.z = phase.touchdownNormal.z();
          foothold.region = phase.regionIndex;
          for (const Eigen::Vector3d& v : convexPolygonFromHalfSpaces(
                   phase.halfSpaceA, phase.halfSpaceB, phase.touchdown, phase.touchdownNormal)) {
            foothold.polygon.push_back(toPoint(v));
          }
          msg.footholds.push_back(std::move(foothold));
        });
  }
  return msg;
}

visualization_msgs::MarkerArray planMarkers(const ocs2::Policy& policy,
                                            const locomotion::FootReferences& feet,
                                            const std::string& worldFrame,
                                            const PlanMarkerSettings& settings) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray markers;
  if (policy.empty()) {
    return markers;
  }
  const double t0 = policy.startTime();
  const double tf = policy.finalTime();
  const ros::Time stamp(t0);
  Marker clear;
  clear.header.frame_id = worldFrame;
  clear.header.stamp = stamp;
  clear.action = Marker::DELETEALL;
  markers.markers.push_back(clear);

  Marker footholds = baseMarker(worldFrame, stamp, "footholds", 0, Marker::SPHERE_LIST);
  footholds.scale.x = footholds.scale.y = footholds.scale.z = settings.footholdDiameter;
  int regionId = 0;
  int swingId = 0;
  for (int leg = 0; leg < 4; ++leg) {
    forEachStanceInHorizon(feet, leg, t0, tf, [&](const FootPhase& phase, double, double) {
      footholds.points.push_back(toPoint(phase.touchdown));
      footholds.colors.push_back(legColor(leg));
      const std::vector<Eigen::Vector3d> polygon = convexPolygonFromHalfSpaces(
          phase.halfSpaceA, phase.halfSpaceB, phase.touchdown, phase.touchdownNormal);
      if (polygon.size() < 3) {
        return;
      }
      Marker ring =
          baseMarker(worldFrame, stamp, "foothold_regions", regionId++, Marker::LINE_STRIP);
      ring.scale.x = settings.lineWidth;
      ring.color = legColor(leg, 0.9F);
      for (std::size_t i = 0; i <= polygon.size(); ++i) {
        // Slightly above the terrain so that rviz does not z-fight with the map.
        ring.points.push_back(toPoint(polygon[i % polygon.size()] + 0.01 * phase.touchdownNormal));
      }
      markers.markers.push_back(std::move(ring));
    });
    for (const FootPhase& phase : feet.legs[static_cast<std::size_t>(leg)]) {
      if (phase.contact || phase.end < t0 || phase.start > tf) {
        continue;
      }
      Marker swing = baseMarker(worldFrame, stamp, "swing", swingId++, Marker::LINE_STRIP);
      swing.scale.x = settings.lineWidth;
      swing.color = legColor(leg, 0.8F);
      const int samples = std::max(2, settings.swingSamples);
      for (int i = 0; i < samples; ++i) {
        const double s = static_cast<double>(i) / (samples - 1);
        swing.points.push_back(
            toPoint(phase.swing.position(phase.start + s * (phase.end - phase.start))));
      }
      markers.markers.push_back(std::move(swing));
    }
  }
  if (!footholds.points.empty()) {
    markers.markers.push_back(std::move(footholds));
  }
  Marker torso = baseMarker(worldFrame, stamp, "torso_path", 0, Marker::LINE_STRIP);
  torso.scale.x = 1.5 * settings.lineWidth;
  torso.color.r = 1.0F;
  torso.color.g = 0.5F;
  torso.color.b = 0.0F;
  torso.color.a = 1.0F;
  for (const Eigen::VectorXd& x : policy.states) {
    torso.points.push_back(toPoint(x.segment<3>(SwitchedModelState::kPosition)));
  }
  markers.markers.push_back(std::move(torso));
  return markers;
}

visualization_msgs::MarkerArray contactMarkers(
    const std::array<Eigen::Vector3d, 4>& feetPositions,
    const std::array<Eigen::Vector3d, 4>& forces, const std::array<Eigen::Vector3d, 4>& normals,
    const std::array<bool, 4>& contacts, double frictionCoefficient, const std::string& worldFrame,
    const ros::Time& stamp, double metersPerNewton, double coneHeight) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray markers;
  for (int leg = 0; leg < 4; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    Marker arrow = baseMarker(worldFrame, stamp, "contact_forces", leg, Marker::ARROW);
    Marker cone = baseMarker(worldFrame, stamp, "friction_cones", leg, Marker::LINE_LIST);
    if (!contacts[l] || !feetPositions[l].allFinite() || !forces[l].allFinite()) {
      arrow.action = Marker::DELETE;
      cone.action = Marker::DELETE;
      markers.markers.push_back(arrow);
      markers.markers.push_back(cone);
      continue;
    }
    arrow.scale.x = 0.015;  // shaft diameter
    arrow.scale.y = 0.03;   // head diameter
    arrow.scale.z = 0.04;   // head length
    arrow.color = legColor(leg);
    arrow.points.push_back(toPoint(feetPositions[l]));
    arrow.points.push_back(toPoint(feetPositions[l] + metersPerNewton * forces[l]));
    markers.markers.push_back(std::move(arrow));

    // Cone of half-angle atan(mu) around the normal, apex at the foot.
    const Eigen::Vector3d n = normals[l].normalized();
    const Eigen::Vector3d e1 = n.unitOrthogonal();
    const Eigen::Vector3d e2 = n.cross(e1);
    const double radius = frictionCoefficient * coneHeight;
    cone.scale.x = 0.004;
    cone.color = legColor(leg, 0.6F);
    constexpr int kGenerators = 8;
    constexpr int kRim = 24;
    const auto rim = [&](double angle) {
      return feetPositions[l] + coneHeight * n +
             radius * (std::cos(angle) * e1 + std::sin(angle) * e2);
    };
    for (int i = 0; i < kGenerators; ++i) {
      cone.points.push_back(toPoint(feetPositions[l]));
      cone.points.push_back(toPoint(rim(2.0 * M_PI * i / kGenerators)));
    }
    for (int i = 0; i < kRim; ++i) {
      cone.points.push_back(toPoint(rim(2.0 * M_PI * i / kRim)));
      cone.points.push_back(toPoint(rim(2.0 * M_PI * (i + 1) / kRim)));
    }
    markers.markers.push_back(std::move(cone));
  }
  return markers;
}

}  // namespace pmpc::ros_layer
