#pragma once

#include <stdexcept>
#include <string>

namespace pmpc::config {

/// Raised for every configuration problem. The message always names the file and the key
/// (as a dotted path) and, where it applies, the expected type or range.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pmpc::config
