#pragma once
// Each subcommand lives in its own file under cli/ and registers itself here with a static
// CommandRegistration, so adding a command never edits a shared list. The executable links the
// cli/ objects directly (not through a static library), so no registration is dropped.
//
// A command file follows STYLE.md's thin-CLI shape: an options struct, a function binding it to
// CLI11, and a run function (in the library, callable from tests) that does the work.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace bpmcal::cli {

// Adds a subcommand to `app` and installs its callback. The callback may throw: InputError for
// bad input (one line, printed as is), anything else is reported as an internal error.
using CommandSetup = void (*)(CLI::App& app);

struct CommandEntry {
  int order;  // position in --help (smaller first)
  CommandSetup setup;
};

std::vector<CommandEntry>& command_registry();

struct CommandRegistration {
  CommandRegistration(int order, CommandSetup setup) { command_registry().push_back({order, setup}); }
};

// Exit status a command sets for main() (0 unless the command says otherwise).
int& command_exit_status();

}  // namespace bpmcal::cli
