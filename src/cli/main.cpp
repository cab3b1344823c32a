// balsim — command-line interface. `balsim --help` and `balsim <command> --help` document
// every option. Exit status: 0 ok, 2 bad input (nothing written), 3 solver failure (what was
// computed is kept), 1 anything else (e.g. an output file could not be written).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "balsim/cli/commands.hpp"
#include "balsim/balsim.hpp"
#include "balsim/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"balsim — six-degree-of-freedom trajectories of multistage ballistic rockets\n"
               "(a reimplementation of BALSIM, DRES SM 1081, 1983). SI units inside; see README.md."};
  app.set_version_flag("--version", std::string("balsim ") + balsim::library_version());
  app.require_subcommand(1);
  balsim::cli::Commands commands;
  balsim::cli::register_run(app, commands);
  balsim::cli::register_deck_commands(app, commands);
  balsim::cli::register_converge(app, commands);
  balsim::cli::register_compare(app, commands);
  balsim::cli::register_montecarlo(app, commands);
  balsim::cli::register_envelope(app, commands);
  balsim::cli::register_plot(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
    return 2;
  } catch (const balsim::InputError& e) {
    std::fprintf(stderr, "balsim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "balsim: error: %s\n", e.what());
    return 1;
  }
}
