#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/config/config_error.h"

namespace pmpc::config {

/// Closed interval [min, max] that a numeric value must lie in.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

/// Typed, strict view of one YAML mapping.
///
/// Every getter reads one key and marks it as used; `finish()` then rejects any key that was never
/// read, so that a typo in a config file is an error instead of a silently ignored setting.
/// Every error names the file, the dotted key path and what was expected.
class ConfigNode {
 public:
  ~ConfigNode();
  ConfigNode(ConfigNode&&) noexcept;
  ConfigNode& operator=(ConfigNode&&) noexcept;

  double getDouble(const std::string& key, Range range = {}) const;
  int getInt(const std::string& key, Range range = {}) const;
  bool getBool(const std::string& key) const;
  std::string getString(const std::string& key) const;
  /// A string that must be one of `allowed`.
  std::string getChoice(const std::string& key, const std::vector<std::string>& allowed) const;
  /// A sequence of numbers; `size` < 0 accepts any length. Each element must lie in `range`.
  Eigen::VectorXd getVector(const std::string& key, int size = -1, Range range = {}) const;
  std::vector<std::string> getStringList(const std::string& key, int size = -1) const;
  /// A nested mapping. Call finish() on it as well.
  ConfigNode child(const std::string& key) const;

  bool has(const std::string& key) const;
  /// Dotted path of this node inside its file ("" for the root).
  const std::string& path() const;
  const std::string& file() const;

  /// Throws ConfigError naming every key of this mapping that no getter asked for.
  void finish() const;

 private:
  struct Impl;
  explicit ConfigNode(std::unique_ptr<Impl> impl);
  friend ConfigNode loadConfigFile(const std::string& filePath);
  friend ConfigNode parseConfigString(const std::string& text, const std::string& name);
  std::unique_ptr<Impl> impl_;
};

/// Parses a YAML file whose top level is a mapping. Unreadable file or malformed YAML: ConfigError.
ConfigNode loadConfigFile(const std::string& filePath);

/// Same as loadConfigFile for text held in memory; `name` stands in for the file in messages.
ConfigNode parseConfigString(const std::string& text, const std::string& name);

/// Path of a file in the package's config/ folder (`configPath("robot.yaml")`).
std::string configPath(const std::string& fileName);

}  // namespace pmpc::config
