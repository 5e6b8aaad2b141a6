#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pmpc::cli {

/// Bad command-line input; main() prints it with the command's usage hint and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Declarative `--flag value` parser that also writes the help text.
///
///   ArgParser parser("bench qp", "Times the Riccati OCP-QP on a random problem.");
///   parser.addInt("N", 67, "", "number of intervals");
///   if (!parser.parse(args)) return 0;  // --help was printed
///   const int N = parser.getInt("N");
///
/// Every flag has a default (shown in help with its unit); unknown flags, missing values and
/// values of the wrong type are UsageErrors that name the flag.
class ArgParser {
 public:
  ArgParser(std::string command, std::string description);

  void addDouble(const std::string& name, double defaultValue, const std::string& unit,
                 const std::string& help);
  void addInt(const std::string& name, int defaultValue, const std::string& unit,
              const std::string& help);
  void addString(const std::string& name, const std::string& defaultValue, const std::string& help);
  /// A space- or comma-separated list of numbers; an empty default means "not given".
  void addVector(const std::string& name, const std::string& defaultValue, const std::string& unit,
                 const std::string& help);
  void addFlag(const std::string& name, const std::string& help);

  /// Returns false when --help was requested (help already printed to stdout).
  bool parse(const std::vector<std::string>& args);

  double getDouble(const std::string& name) const;
  int getInt(const std::string& name) const;
  const std::string& getString(const std::string& name) const;
  /// Parsed vector; `expectedSize` >= 0 is checked. Empty when not given and no default.
  Eigen::VectorXd getVector(const std::string& name, int expectedSize = -1) const;
  bool getFlag(const std::string& name) const;
  /// True if the user typed the option (as opposed to using its default).
  bool given(const std::string& name) const;

  std::string help() const;

 private:
  enum class Kind { Double, Int, String, Vector, Flag };
  struct Option {
    Kind kind;
    std::string value;
    std::string unit;
    std::string help;
    bool given = false;
  };
  const Option& option(const std::string& name, Kind kind) const;
  void add(const std::string& name, Option option);

  std::string command_;
  std::string description_;
  std::vector<std::string> order_;
  std::map<std::string, Option> options_;
};

}  // namespace pmpc::cli
