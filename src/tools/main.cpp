// `pmpc`: in-process scenarios, solvers and benchmarks of perceptive_mpc.
//
// Contract (DESIGN.md): progress on stderr, the result as ONE JSON object on the last stdout line,
// exit 0 on success, non-zero with a clear message on failure or bad arguments.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli/arg_parser.h"
#include "cli/command_registry.h"

namespace {

using pmpc::cli::CommandRegistry;

void printUsage(std::ostream& out) {
  out << "usage: pmpc <command> [options]      (pmpc help <command> for its options)\n\n"
         "commands:\n";
  for (const auto& [name, command] : CommandRegistry::instance().commands()) {
    std::string padded = name;
    padded.resize(std::max<std::size_t>(18, name.size() + 2), ' ');
    out << "  " << padded << command.summary << "\n";
  }
}

/// Longest registered command name that prefixes the arguments ("bench qp --N 3" -> "bench qp").
const pmpc::cli::Command* resolve(const std::vector<std::string>& args, std::size_t& consumed) {
  const pmpc::cli::Command* found = nullptr;
  std::string name;
  for (std::size_t i = 0; i < args.size() && i < 2; ++i) {
    name += (i == 0 ? "" : " ") + args[i];
    if (const auto* command = CommandRegistry::instance().find(name)) {
      found = command;
      consumed = i + 1;
    }
  }
  return found;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    printUsage(args.empty() ? std::cerr : std::cout);
    return args.empty() ? 2 : 0;
  }
  bool helpRequested = false;
  if (args[0] == "help") {
    if (args.size() == 1) {
      printUsage(std::cout);
      return 0;
    }
    args.erase(args.begin());
    helpRequested = true;
  }
  std::size_t consumed = 0;
  const pmpc::cli::Command* command = resolve(args, consumed);
  if (command == nullptr) {
    std::cerr << "pmpc: unknown command '" << args[0] << (args.size() > 1 ? " " + args[1] : "")
              << "'\n\n";
    printUsage(std::cerr);
    return 2;
  }
  std::vector<std::string> rest(args.begin() + static_cast<std::ptrdiff_t>(consumed), args.end());
  if (helpRequested) {
    rest = {"--help"};
  }
  try {
    return command->run(rest);
  } catch (const pmpc::cli::UsageError& error) {
    std::cerr << "pmpc " << command->name << ": " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "pmpc " << command->name << ": error: " << error.what() << "\n";
    return 1;
  }
}
