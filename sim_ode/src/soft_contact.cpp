#include "pmpc_sim/soft_contact.h"

#include <cmath>
#include <stdexcept>

namespace pmpc::sim {

void validateSoftContact(const SoftContact& contact) {
  if (!std::isfinite(contact.kp) || contact.kp <= 0.0) {
    throw std::invalid_argument("soft contact: stiffness kp must be finite and > 0 [N/m], got " +
                                std::to_string(contact.kp));
  }
  if (!std::isfinite(contact.kd) || contact.kd < 0.0) {
    throw std::invalid_argument("soft contact: damping kd must be finite and >= 0 [N s/m], got " +
                                std::to_string(contact.kd));
  }
}

ErpCfm erpCfmFromSpringDamper(const SoftContact& contact, double dt) {
  validateSoftContact(contact);
  if (!std::isfinite(dt) || dt <= 0.0) {
    throw std::invalid_argument("soft contact: time step must be finite and > 0 [s], got " +
                                std::to_string(dt));
  }
  const double denominator = dt * contact.kp + contact.kd;
  return {dt * contact.kp / denominator, 1.0 / denominator};
}

const std::vector<std::string>& groundPresetNames() {
  static const std::vector<std::string> names{"hard", "medium", "soft"};
  return names;
}

SoftContact groundPreset(const std::string& name) {
  if (name == "hard") {
    return {1e6, 100.0};
  }
  if (name == "medium") {
    return {1e5, 50.0};
  }
  if (name == "soft") {
    return {1e4, 30.0};
  }
  throw std::invalid_argument("unknown ground preset '" + name +
                              "' (expected one of: hard, medium, soft)");
}

}  // namespace pmpc::sim
