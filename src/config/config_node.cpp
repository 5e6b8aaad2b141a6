#include "perceptive_mpc/config/config_node.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "perceptive_mpc/pmpc_paths.h"

namespace pmpc::config {

struct ConfigNode::Impl {
  std::shared_ptr<const std::string> file;
  std::string path;
  YAML::Node node;
  mutable std::set<std::string> used;

  std::string keyPath(const std::string& key) const { return path.empty() ? key : path + "." + key; }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError(*file + ": key '" + keyPath(key) + "': " + what);
  }

  YAML::Node lookup(const std::string& key) const {
    const YAML::Node value = node[key];
    if (!value.IsDefined()) {
      fail(key, "missing");
    }
    used.insert(key);
    return value;
  }

  static std::string describe(const YAML::Node& value) {
    if (value.IsScalar()) {
      return "'" + value.Scalar() + "'";
    }
    if (value.IsSequence()) {
      return "a sequence";
    }
    if (value.IsMap()) {
      return "a mapping";
    }
    return "null";
  }

  double toDouble(const std::string& key, const YAML::Node& value, const char* expected) const {
    if (!value.IsScalar()) {
      fail(key, std::string("expected ") + expected + ", got " + describe(value));
    }
    double result = 0.0;
    try {
      result = value.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, std::string("expected ") + expected + ", got " + describe(value));
    }
    if (std::isnan(result)) {
      fail(key, std::string("expected ") + expected + ", got NaN");
    }
    return result;
  }

  void checkRange(const std::string& key, double value, Range range) const {
    if (value < range.min || value > range.max) {
      std::ostringstream message;
      message << "value " << value << " out of range [" << range.min << ", " << range.max << "]";
      fail(key, message.str());
    }
  }
};

ConfigNode::ConfigNode(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ConfigNode::~ConfigNode() = default;
ConfigNode::ConfigNode(ConfigNode&&) noexcept = default;
ConfigNode& ConfigNode::operator=(ConfigNode&&) noexcept = default;

double ConfigNode::getDouble(const std::string& key, Range range) const {
  const double value = impl_->toDouble(key, impl_->lookup(key), "a number");
  impl_->checkRange(key, value, range);
  return value;
}

int ConfigNode::getInt(const std::string& key, Range range) const {
  const YAML::Node value = impl_->lookup(key);
  long long parsed = 0;
  try {
    if (!value.IsScalar()) {
      throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
    }
    parsed = value.as<long long>();
  } catch (const YAML::Exception&) {
    impl_->fail(key, "expected an integer, got " + Impl::describe(value));
  }
  if (parsed < std::numeric_limits<int>::min() || parsed > std::numeric_limits<int>::max()) {
    impl_->fail(key, "integer " + std::to_string(parsed) + " does not fit in 32 bits");
  }
  impl_->checkRange(key, static_cast<double>(parsed), range);
  return static_cast<int>(parsed);
}

bool ConfigNode::getBool(const std::string& key) const {
  const YAML::Node value = impl_->lookup(key);
  try {
    if (value.IsScalar()) {
      return value.as<bool>();
    }
  } catch (const YAML::Exception&) {
  }
  impl_->fail(key, "expected true or false, got " + Impl::describe(value));
}

std::string ConfigNode::getString(const std::string& key) const {
  const YAML::Node value = impl_->lookup(key);
  if (!value.IsScalar()) {
    impl_->fail(key, "expected a string, got " + Impl::describe(value));
  }
  return value.Scalar();
}

std::string ConfigNode::getChoice(const std::string& key,
                                  const std::vector<std::string>& allowed) const {
  const std::string value = getString(key);
  for (const auto& option : allowed) {
    if (option == value) {
      return value;
    }
  }
  std::string options;
  for (const auto& option : allowed) {
    options += (options.empty() ? "" : ", ") + option;
  }
  impl_->fail(key, "'" + value + "' is not one of {" + options + "}");
}

Eigen::VectorXd ConfigNode::getVector(const std::string& key, int size, Range range) const {
  const YAML::Node value = impl_->lookup(key);
  if (!value.IsSequence()) {
    impl_->fail(key, "expected a sequence of numbers, got " + Impl::describe(value));
  }
  if (size >= 0 && static_cast<int>(value.size()) != size) {
    impl_->fail(key, "expected " + std::to_string(size) + " numbers, got " +
                         std::to_string(value.size()));
  }
  Eigen::VectorXd result(static_cast<Eigen::Index>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string element = key + "[" + std::to_string(i) + "]";
    result[static_cast<Eigen::Index>(i)] = impl_->toDouble(element, value[i], "a number");
    impl_->checkRange(element, result[static_cast<Eigen::Index>(i)], range);
  }
  return result;
}

std::vector<std::string> ConfigNode::getStringList(const std::string& key, int size) const {
  const YAML::Node value = impl_->lookup(key);
  if (!value.IsSequence()) {
    impl_->fail(key, "expected a sequence of strings, got " + Impl::describe(value));
  }
  if (size >= 0 && static_cast<int>(value.size()) != size) {
    impl_->fail(key, "expected " + std::to_string(size) + " strings, got " +
                         std::to_string(value.size()));
  }
  std::vector<std::string> result;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].IsScalar()) {
      impl_->fail(key + "[" + std::to_string(i) + "]",
                  "expected a string, got " + Impl::describe(value[i]));
    }
    result.push_back(value[i].Scalar());
  }
  return result;
}

ConfigNode ConfigNode::child(const std::string& key) const {
  const YAML::Node value = impl_->lookup(key);
  if (!value.IsMap()) {
    impl_->fail(key, "expected a mapping, got " + Impl::describe(value));
  }
  auto impl = std::make_unique<Impl>();
  impl->file = impl_->file;
  impl->path = impl_->keyPath(key);
  impl->node = value;
  return ConfigNode(std::move(impl));
}

bool ConfigNode::has(const std::string& key) const { return impl_->node[key].IsDefined(); }

const std::string& ConfigNode::path() const { return impl_->path; }

const std::string& ConfigNode::file() const { return *impl_->file; }

void ConfigNode::finish() const {
  std::string unknown;
  for (const auto& entry : impl_->node) {
    const std::string key = entry.first.Scalar();
    if (impl_->used.count(key) == 0) {
      unknown += (unknown.empty() ? "'" : ", '") + impl_->keyPath(key) + "'";
    }
  }
  if (!unknown.empty()) {
    throw ConfigError(*impl_->file + ": unknown key(s) " + unknown);
  }
}


ConfigNode parseConfigString(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw ConfigError(name + ": malformed YAML: " + error.what());
  }
  if (!root.IsMap()) {
    throw ConfigError(name + ": top level must be a mapping of keys to values");
  }
  auto impl = std::make_unique<ConfigNode::Impl>();
  impl->file = std::make_shared<const std::string>(name);
  impl->node = root;
  return ConfigNode(std::move(impl));
}

ConfigNode loadConfigFile(const std::string& filePath) {
  std::ifstream stream(filePath);
  if (!stream) {
    throw ConfigError(filePath + ": cannot open config file");
  }
  std::stringstream buffer;
  buffer << stream.rdbuf();
  return parseConfigString(buffer.str(), filePath);
}

std::string configPath(const std::string& fileName) {
  return std::string(paths::kSourceDir) + "/config/" + fileName;
}

}  // namespace pmpc::config
