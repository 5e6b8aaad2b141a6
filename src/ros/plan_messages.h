#pragma once
// The MPC plan as ROS messages: perceptive_mpc/MpcPlan (policy + planned footholds with their
// convex regions) and rviz markers (footholds, convex foothold polygons, swing trajectories, the
// predicted torso path, contact forces with friction cones). Shared by planner_node and
// controller_node. Times are the MPC's, which both nodes run on ROS (sim) time in seconds.

#include <array>
#include <string>
#include <vector>

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>
#include <Eigen/Core>

#include "ocs2_core/policy/policy.h"
#include "perceptive_mpc/MpcPlan.h"
#include "perceptive_mpc/locomotion/locomotion_reference.h"

namespace pmpc::ros_layer {

/// Vertices (world, in the order of the rows) of the convex foothold polygon whose half-spaces
/// (6.21) are A p + b >= 0, each row the plane through one polygon edge containing the normal:
/// consecutive edge planes intersected with the foothold plane (normal `normal` through `point`).
/// Consecutive parallel rows (collinear edges) give no vertex. Empty for an empty A.
std::vector<Eigen::Vector3d> convexPolygonFromHalfSpaces(
    const Eigen::Matrix<double, Eigen::Dynamic, 3>& A, const Eigen::VectorXd& b,
    const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

/// Policy nodes (times relative to the policy's start = header.stamp), contact modes per node,
/// and per leg its stance phases overlapping the horizon (clipped to it) with their footholds,
/// normals, regions and convex polygons. Throws std::invalid_argument for an empty policy.
perceptive_mpc::MpcPlan toPlanMessage(const ocs2::Policy& policy,
                                      const locomotion::FootReferences& feet,
                                      const std::string& worldFrame);

struct PlanMarkerSettings {
  int swingSamples = 16;           ///< points per swing trajectory
  double footholdDiameter = 0.05;  ///< [m]
  double lineWidth = 0.01;         ///< [m]
};

/// DELETEALL, then: "footholds" (spheres, one colour per leg), "foothold_regions" (closed convex
/// polygons), "swing" (swing trajectories of the horizon), "torso_path" (base positions of the
/// policy), all in `worldFrame`, stamped with the policy start.
visualization_msgs::MarkerArray planMarkers(const ocs2::Policy& policy,
                                            const locomotion::FootReferences& feet,
                                            const std::string& worldFrame,
                                            const PlanMarkerSettings& settings = {});

/// Contact forces of the feet in contact as arrows from the foot ("contact_forces", length
/// `metersPerNewton` per N) and their friction cones mu around the terrain normal
/// ("friction_cones", `coneHeight` high, 8 generators and the rim as a line list).
visualization_msgs::MarkerArray contactMarkers(
    const std::array<Eigen::Vector3d, 4>& feetPositions,
    const std::array<Eigen::Vector3d, 4>& forces, const std::array<Eigen::Vector3d, 4>& normals,
    const std::array<bool, 4>& contacts, double frictionCoefficient, const std::string& worldFrame,
    const ros::Time& stamp, double metersPerNewton = 0.002, double coneHeight = 0.12);

}  // namespace pmpc::ros_layer
