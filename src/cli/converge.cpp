// balsim — `converge` command(s): registered by register_converge; not yet implemented
// in this build (no subcommand is added, so `balsim --help` does not list it).
#include "balsim/cli/commands.hpp"

namespace balsim::cli {
void register_converge(CLI::App&, Commands&) {}
}  // namespace balsim::cli
