// balsim — `compare` command(s): registered by register_compare; not yet implemented
// in this build (no subcommand is added, so `balsim --help` does not list it).
#include "balsim/cli/commands.hpp"

namespace balsim::cli {
void register_compare(CLI::App&, Commands&) {}
}  // namespace balsim::cli
