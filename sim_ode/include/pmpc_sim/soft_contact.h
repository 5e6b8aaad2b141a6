#pragma once

#include <string>
#include <vector>

namespace pmpc::sim {

/// Ground compliance as a spring-damper per contact point: F = kp * depth + kd * depth_rate.
struct SoftContact {
  double kp = 1e6;  ///< stiffness [N/m]
  double kd = 100;  ///< damping [N s/m]
};

/// ODE's constraint relaxation that reproduces a spring-damper with one implicit step of size dt.
struct ErpCfm {
  double erp = 0.0;  ///< error reduction parameter [-]
  double cfm = 0.0;  ///< constraint force mixing [m/(N s)]
};

/// ERP = dt kp / (dt kp + kd), CFM = 1 / (dt kp + kd) (ODE manual, "soft constraint and constraint
/// force mixing"). In steady state the contact force is exactly kp * depth.
/// Throws std::invalid_argument for non-finite or negative kp/kd, kp = 0 or dt <= 0.
ErpCfm erpCfmFromSpringDamper(const SoftContact& contact, double dt);

/// Named ground presets of thesis Table 2.1: hard {1e6, 100}, medium {1e5, 50}, soft {1e4, 30}.
SoftContact groundPreset(const std::string& name);
/// The preset names, in the order hard, medium, soft.
const std::vector<std::string>& groundPresetNames();

/// Throws std::invalid_argument naming the offending field if kp or kd is unusable.
void validateSoftContact(const SoftContact& contact);

}  // namespace pmpc::sim
