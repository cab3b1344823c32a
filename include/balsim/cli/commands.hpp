// balsim — command implementations behind the CLI (src/cli/*.cpp, linked into the executable).
// Each command file provides one register_* function that adds its subcommand(s) to the
// app and the function that runs them; main.cpp calls every register_* in turn.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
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
void register_plot(CLI::App& app, Commands& out);         // src/cli/plot.cpp

/// The data directory (src/cli/data_dir.cpp): $BALSIM_DATA_DIR, else PREFIX/share/balsim next
/// to the executable's bin/, else BUILD/share/balsim of the build tree.
std::filesystem::path data_dir();
/// data_dir()/scripts/NAME: a plotting script shipped with balsim.
std::filesystem::path script_path(const std::string& name);

/// Runs `python SCRIPT ARGS…` after removing DIR/OUTPUTS (so a stale plot never counts); returns ""
/// when it exited 0 and wrote every output, else the reason (exit 3: matplotlib is missing).
std::string run_python_script(const std::string& python, const std::filesystem::path& script,
                              const std::vector<std::string>& args, const std::filesystem::path& dir,
                              const std::vector<std::string>& outputs);

/// Draws trajectory.png and flight.png of the run in `dir` (scripts/plot_run.py, Debian's
/// python3 with matplotlib; src/cli/plot.cpp). Returns "" when both were written, else why not.
std::string plot_run_dir(const std::filesystem::path& dir);

}  // namespace balsim::cli
