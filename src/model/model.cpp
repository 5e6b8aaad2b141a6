#include "perceptive_mpc/model/model.h"

#include <string>

#include "perceptive_mpc/model/model_error.h"

namespace pmpc::model {
namespace {

std::string listNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) {
    out += (out.empty() ? "" : ", ") + name;
  }
  return out;
}

}  // namespace

double Model::totalMass() const {
  double mass = 0.0;
  for (const Body& body : bodies) {
    mass += body.inertia.mass;
  }
  return mass;
}

bool Model::hasFrame(const std::string& name) const {
  for (const Frame& frame : frames) {
    if (frame.name == name) {
      return true;
    }
  }
  return false;
}

int Model::frameIndex(const std::string& name) const {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].name == name) {
      return static_cast<int>(i);
    }
  }
  throw ModelError("unknown frame '" + name + "' in model of " + sourceFile +
                   " (frames are the URDF link names)");
}

int Model::jointIndex(const std::string& name) const {
  for (std::size_t i = 0; i < jointNames.size(); ++i) {
    if (jointNames[i] == name) {
      return static_cast<int>(i);
    }
  }
  throw ModelError("unknown joint '" + name + "' in model of " + sourceFile +
                   " (joints: " + listNames(jointNames) + ")");
}

void Model::checkConfiguration(const Eigen::VectorXd& q) const {
  if (q.size() != nq()) {
    throw ModelError("configuration q has " + std::to_string(q.size()) + " entries, expected " +
                     std::to_string(nq()) + " (3 base position, 3 ZYX Euler angles, " +
                     std::to_string(numJoints()) + " joint angles)");
  }
}

void Model::checkState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  checkConfiguration(q);
  if (v.size() != nv()) {
    throw ModelError("velocity v has " + std::to_string(v.size()) + " entries, expected " +
                     std::to_string(nv()) + " (3 base linear, 3 base angular in base frame, " +
                     std::to_string(numJoints()) + " joint velocities)");
  }
}

}  // namespace pmpc::model
