#pragma once

#include <string>
#include <vector>

#include "perceptive_mpc/model/model.h"

namespace pmpc::model {

/// Builds the floating-base Model of a URDF file (parsed with urdfdom).
///
/// - The root link becomes the floating base. A root link named "world" attached by a fixed
///   (or any non-floating) joint means the robot is bolted down: ModelError. A "world" root
///   with a floating joint is skipped.
/// - Links attached by fixed joints are merged into their parent body (inertia added, link kept
///   as a Frame with its offset).
/// - Revolute and continuous joints only; they are ordered exactly as `jointOrder` (which must
///   name every movable joint, parents before children). urdfdom's own joint map is
///   alphabetical, which is why the order is never taken from it.
/// Errors (missing file, malformed XML, unknown or missing joint, unsupported joint type,
/// massless base) are ModelErrors naming the file and the offending item.
Model buildModelFromUrdfFile(const std::string& urdfPath,
                             const std::vector<std::string>& jointOrder);

/// Same from URDF text; `sourceName` stands for the file in error messages.
Model buildModelFromUrdfString(const std::string& urdfText,
                               const std::vector<std::string>& jointOrder,
                               const std::string& sourceName);

}  // namespace pmpc::model
