#include "cli/command_registry.h"

#include <stdexcept>

namespace pmpc::cli {

CommandRegistry& CommandRegistry::instance() {
  static CommandRegistry registry;
  return registry;
}

void CommandRegistry::add(Command command) {
  const std::string name = command.name;
  if (!commands_.emplace(name, std::move(command)).second) {
    throw std::logic_error("pmpc: command '" + name + "' registered twice");
  }
}

const Command* CommandRegistry::find(const std::string& name) const {
  const auto it = commands_.find(name);
  return it == commands_.end() ? nullptr : &it->second;
}

}  // namespace pmpc::cli
