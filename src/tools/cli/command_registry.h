#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace pmpc::cli {

/// One `pmpc` subcommand. `name` is the words typed after `pmpc` ("model", "bench qp").
/// `run` receives the remaining arguments and returns the process exit status.
struct Command {
  std::string name;
  std::string summary;
  std::function<int(const std::vector<std::string>& args)> run;
};

/// All subcommands linked into the executable; each command file registers itself at static
/// initialisation through PMPC_REGISTER_COMMAND, so adding a command touches no shared file.
class CommandRegistry {
 public:
  static CommandRegistry& instance();
  void add(Command command);
  const Command* find(const std::string& name) const;
  const std::map<std::string, Command>& commands() const { return commands_; }

 private:
  std::map<std::string, Command> commands_;
};

struct CommandRegistrar {
  explicit CommandRegistrar(Command command) { CommandRegistry::instance().add(std::move(command)); }
};

}  // namespace pmpc::cli

#define PMPC_CLI_CONCAT_INNER(a, b) a##b
#define PMPC_CLI_CONCAT(a, b) PMPC_CLI_CONCAT_INNER(a, b)
/// PMPC_REGISTER_COMMAND("bench qp", "Riccati OCP-QP timing", runBenchQp);
#define PMPC_REGISTER_COMMAND(name, summary, function)                              \
  static const ::pmpc::cli::CommandRegistrar PMPC_CLI_CONCAT(pmpcCommand, __LINE__)( \
      ::pmpc::cli::Command{name, summary, function})
