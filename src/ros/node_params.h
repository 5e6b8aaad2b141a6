#pragma once
// Typed private parameters with clear errors (the node's name, the parameter, the expected
// range), shared by the nodes in src/nodes. Defaults for paths point at the package's config/.

#include <stdexcept>
#include <string>
#include <vector>

#include <ros/node_handle.h>

namespace pmpc::ros_layer {

/// Private parameter `name` or `fallback`; throws std::invalid_argument if it is set with the
/// wrong type.
std::string stringParam(const ros::NodeHandle& privateNh, const std::string& name,
                        const std::string& fallback);
bool boolParam(const ros::NodeHandle& privateNh, const std::string& name, bool fallback);
int intParam(const ros::NodeHandle& privateNh, const std::string& name, int fallback, int min,
             int max);
double doubleParam(const ros::NodeHandle& privateNh, const std::string& name, double fallback,
                   double min, double max);
/// Must be one of `allowed`.
std::string choiceParam(const ros::NodeHandle& privateNh, const std::string& name,
                        const std::string& fallback, const std::vector<std::string>& allowed);

}  // namespace pmpc::ros_layer
