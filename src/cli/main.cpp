// balsim — command-line interface.
//   balsim run VEHICLE.yaml [options]     fly one vehicle, write trajectory.csv, events.csv, summary.json
// Exit status: 0 ok, 2 bad input (nothing written), 3 solver failure (what was computed is kept).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "balsim/cli/commands.hpp"
#include "balsim/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"balsim — six-degree-of-freedom trajectories of multistage ballistic rockets\n"
               "(a reimplementation of BALSIM, DRES SM 1081, 1983). SI units inside; see README.md."};
  app.require_subcommand(1);
  balsim::cli::RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "Fly a vehicle file (YAML) and write its trajectory, events and summary");
  balsim::cli::add_run_options(*run, run_args);
  balsim::cli::ExtraCommands extra;
  balsim::cli::add_extra_commands(app, extra);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    if (run->parsed()) return balsim::cli::cmd_run(run_args);
    return balsim::cli::run_extra_commands(app, extra);
  } catch (const balsim::InputError& e) {
    std::fprintf(stderr, "balsim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "balsim: error: %s\n", e.what());
    return 1;
  }
}
