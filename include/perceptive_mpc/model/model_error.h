#pragma once

#include <stdexcept>
#include <string>

namespace pmpc::model {

/// Raised for every problem with a robot description or a query on it (missing or malformed
/// URDF, no floating base, unknown frame or joint, wrong vector size). The message names the file,
/// frame or joint concerned.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pmpc::model
