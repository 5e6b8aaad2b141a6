#include "node_params.h"

#include <cmath>

namespace pmpc::ros_layer {

namespace {

std::string where(const ros::NodeHandle& privateNh, const std::string& name) {
  return "parameter '" + privateNh.resolveName(name) + "'";
}

template <typename T>
T typedParam(const ros::NodeHandle& privateNh, const std::string& name, const T& fallback,
             const char* typeName) {
  if (!privateNh.hasParam(name)) {
    return fallback;
  }
  T value{};
  if (!privateNh.getParam(name, value)) {
    throw std::invalid_argument(where(privateNh, name) + " must be a " + typeName);
  }
  return value;
}

}  // namespace

std::string stringParam(const ros::NodeHandle& privateNh, const std::string& name,
                        const std::string& fallback) {
  return typedParam<std::string>(privateNh, name, fallback, "string");
}

bool boolParam(const ros::NodeHandle& privateNh, const std::string& name, bool fallback) {
  return typedParam<bool>(privateNh, name, fallback, "bool");
}

int intParam(const ros::NodeHandle& privateNh, const std::string& name, int fallback, int min,
             int max) {
  const int value = typedParam<int>(privateNh, name, fallback, "integer");
  if (value < min || value > max) {
    throw std::invalid_argument(where(privateNh, name) + " = " + std::to_string(value) +
                                " is outside [" + std::to_string(min) + ", " + std::to_string(max) +
                                "]");
  }
  return value;
}

double doubleParam(const ros::NodeHandle& privateNh, const std::string& name, double fallback,
                   double min, double max) {
  double value = fallback;
  if (privateNh.hasParam(name)) {
    // XML-RPC keeps 1 and 1.0 apart: accept either for a floating-point parameter.
    int asInt = 0;
    if (!privateNh.getParam(name, value)) {
      if (!privateNh.getParam(name, asInt)) {
        throw std::invalid_argument(where(privateNh, name) + " must be a number");
      }
      value = asInt;
    }
  }
  if (!std::isfinite(value) || value < min || value > max) {
    throw std::invalid_argument(where(privateNh, name) + " = " + std::to_string(value) +
                                " is outside [" + std::to_string(min) + ", " + std::to_string(max) +
                                "]");
  }
  return value;
}

std::string choiceParam(const ros::NodeHandle& privateNh, const std::string& name,
                        const std::string& fallback, const std::vector<std::string>& allowed) {
  const std::string value = stringParam(privateNh, name, fallback);
  for (const std::string& option : allowed) {
    if (option == value) {
      return value;
    }
  }
  std::string list;
  for (const std::string& option : allowed) {
    list += (list.empty() ? "" : " | ") + option;
  }
  throw std::invalid_argument(where(privateNh, name) + " = '" + value + "' must be one of " + list);
}

}  // namespace pmpc::ros_layer
