// balsim — command implementations behind the CLI (src/cli/*.cpp, linked into the executable).
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace balsim::cli {

struct RunArgs {
  std::string vehicle;
  std::string integrator = "cvode";
  std::string method = "adams";
  std::optional<double> rtol, atol, dt_burn, dt_coast, sample_dt, t_stop;
  bool no_align = false;
  std::string formulation, attitude;
  std::string output_dir;
  bool quiet = false;
};

void add_run_options(CLI::App& cmd, RunArgs& a);
int cmd_run(const RunArgs& a);

/// Further subcommands (converge, import-deck, compare) register here.
struct ExtraCommands {
  CLI::App* import_deck = nullptr;
  std::string deck_in, yaml_out;
};
void add_extra_commands(CLI::App& app, ExtraCommands& x);
int run_extra_commands(CLI::App& app, const ExtraCommands& x);

}  // namespace balsim::cli
