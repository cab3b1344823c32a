// balsim — command implementations behind the CLI (src/cli/*.cpp, linked into the executable).
// Each command file provides one register_* function that adds its subcommand(s) to the
// app and the function that runs them; main.cpp calls every register_* in turn.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace balsim::cli {

/// A registered subcommand and the function that runs it (returns the exit status).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};
using Commands = std::vector<Command>;

void register_run(CLI::App& app, Commands& out);          // src/cli/run.cpp
void register_deck_commands(CLI::App& app, Commands& out);  // src/cli/deck_commands.cpp (import-deck)
void register_converge(CLI::App& app, Commands& out);     // src/cli/converge.cpp
void register_compare(CLI::App& app, Commands& out);      // src/cli/compare.cpp
void register_montecarlo(CLI::App& app, Commands& out);   // src/cli/montecarlo.cpp
void register_envelope(CLI::App& app, Commands& out);     // src/cli/envelope.cpp

}  // namespace balsim::cli
