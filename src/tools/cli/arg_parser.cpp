#include "cli/arg_parser.h"

#include <cmath>
#include <iostream>
#include <sstream>

namespace pmpc::cli {

namespace {

double parseDouble(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(value)) {
    throw UsageError("--" + flag + ": expected a finite number, got '" + text + "'");
  }
  return value;
}

}  // namespace

ArgParser::ArgParser(std::string command, std::string description)
    : command_(std::move(command)), description_(std::move(description)) {}

void ArgParser::add(const std::string& name, Option opt) {
  order_.push_back(name);
  options_[name] = std::move(opt);
}

void ArgParser::addDouble(const std::string& name, double defaultValue, const std::string& unit,
                          const std::string& help) {
  std::ostringstream text;
  text << defaultValue;
  add(name, {Kind::Double, text.str(), unit, help});
}

void ArgParser::addInt(const std::string& name, int defaultValue, const std::string& unit,
                       const std::string& help) {
  add(name, {Kind::Int, std::to_string(defaultValue), unit, help});
}

void ArgParser::addString(const std::string& name, const std::string& defaultValue,
                          const std::string& help) {
  add(name, {Kind::String, defaultValue, "", help});
}

void ArgParser::addVector(const std::string& name, const std::string& defaultValue,
                          const std::string& unit, const std::string& help) {
  add(name, {Kind::Vector, defaultValue, unit, help});
}

void ArgParser::addFlag(const std::string& name, const std::string& help) {
  add(name, {Kind::Flag, "false", "", help});
}

bool ArgParser::parse(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << help();
      return false;
    }
    if (arg.rfind("--", 0) != 0) {
      throw UsageError("unexpected argument '" + arg + "' (options start with --)");
    }
    std::string name = arg.substr(2);
    std::string value;
    bool inlineValue = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inlineValue = true;
    }
    const auto it = options_.find(name);
    if (it == options_.end()) {
      throw UsageError("unknown option --" + name + " (see `pmpc help " + command_ + "`)");
    }
    Option& opt = it->second;
    if (opt.kind == Kind::Flag) {
      if (inlineValue) {
        throw UsageError("--" + name + " takes no value");
      }
      opt.value = "true";
    } else {
      if (!inlineValue) {
        if (i + 1 >= args.size()) {
          throw UsageError("--" + name + " needs a value");
        }
        value = args[++i];
      }
      opt.value = value;
      // Validate eagerly so the error names the flag even if the command never reads it.
      if (opt.kind == Kind::Double) {
        parseDouble(name, value);
      } else if (opt.kind == Kind::Int) {
        const double number = parseDouble(name, value);
        if (number != std::floor(number) || std::abs(number) > 2e9) {
          throw UsageError("--" + name + ": expected an integer, got '" + value + "'");
        }
      }
    }
    opt.given = true;
  }
  // Check vector syntax of defaults and given values once.
  for (const auto& [name, opt] : options_) {
    if (opt.kind == Kind::Vector) {
      getVector(name);
    }
  }
  return true;
}

const ArgParser::Option& ArgParser::option(const std::string& name, Kind kind) const {
  const auto it = options_.find(name);
  if (it == options_.end() || it->second.kind != kind) {
    throw std::logic_error("pmpc " + command_ + ": option --" + name + " not declared as read");
  }
  return it->second;
}

double ArgParser::getDouble(const std::string& name) const {
  return parseDouble(name, option(name, Kind::Double).value);
}

int ArgParser::getInt(const std::string& name) const {
  return static_cast<int>(parseDouble(name, option(name, Kind::Int).value));
}

const std::string& ArgParser::getString(const std::string& name) const {
  return option(name, Kind::String).value;
}

Eigen::VectorXd ArgParser::getVector(const std::string& name, int expectedSize) const {
  std::string text = option(name, Kind::Vector).value;
  for (char& c : text) {
    if (c == ',') {
      c = ' ';
    }
  }
  std::istringstream stream(text);
  std::vector<double> values;
  std::string token;
  while (stream >> token) {
    values.push_back(parseDouble(name, token));
  }
  if (expectedSize >= 0 && !values.empty() && static_cast<int>(values.size()) != expectedSize) {
    throw UsageError("--" + name + ": expected " + std::to_string(expectedSize) +
                     " numbers, got " + std::to_string(values.size()));
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

bool ArgParser::getFlag(const std::string& name) const {
  return option(name, Kind::Flag).value == "true";
}

bool ArgParser::given(const std::string& name) const {
  const auto it = options_.find(name);
  return it != options_.end() && it->second.given;
}

std::string ArgParser::help() const {
  std::ostringstream out;
  out << "usage: pmpc " << command_ << " [options]\n\n" << description_ << "\n\noptions:\n";
  for (const auto& name : order_) {
    const Option& opt = options_.at(name);
    std::string left = "  --" + name;
    switch (opt.kind) {
      case Kind::Double:
        left += " <number>";
        break;
      case Kind::Int:
        left += " <integer>";
        break;
      case Kind::String:
        left += " <text>";
        break;
      case Kind::Vector:
        left += " \"<numbers>\"";
        break;
      case Kind::Flag:
        break;
    }
    out << left << "\n      " << opt.help;
    if (!opt.unit.empty()) {
      out << " [" << opt.unit << "]";
    }
    // An empty default means the command documents its own fallback in the help text.
    if (opt.kind != Kind::Flag && !opt.value.empty()) {
      out << " (default: " << opt.value << ")";
    }
    out << "\n";
  }
  out << "  --help\n      print this text\n";
  return out.str();
}

}  // namespace pmpc::cli
